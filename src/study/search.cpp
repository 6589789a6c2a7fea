#include "jumpopt/study/search.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/study/simulate_run.hpp"

namespace jumpopt::study {

namespace {

/// The default seed when the setup gives none.
std::vector<double> jointSeed(const SearchSetup& setup) {
  return setup.joint_seed.empty() ? sim::JumpSearchOptions{}.joint_seed : setup.joint_seed;
}

void validateRange(const sim::GridRange& range, const char* field) {
  try {
    range.validate("");  // the InputError names the field once
  } catch (const std::invalid_argument& e) {
    throw InputError("", field, e.what());
  }
}

sim::JumpSearchOptions searchOptions(const SearchSetup& setup) {
  sim::JumpSearchOptions options;
  options.metric = setup.metric;
  options.threads = setup.threads;
  options.resolution = setup.resolution;
  setTolerances(options.simulation, setup.rtol);
  options.joint_seed = jointSeed(setup);
  return options;
}

}  // namespace

void validate(const SearchSetup& setup) {
  validateRange(setup.p, "p");
  validateRange(setup.z1, "z1");
  if (!(setup.friction >= 0)) throw InputError("", "friction", "expected d_f >= 0 [N]");
  if (setup.threads < 0) throw InputError("", "threads", "expected a count >= 0 (0: all cores)");
  if (!(setup.rtol > 0 && setup.rtol < 1)) throw InputError("", "rtol", "expected 0 < rtol < 1");
  if (!(setup.resolution > 0)) throw InputError("", "resolution", "expected a length > 0 [m]");
  if (setup.calibrate_to && !(*setup.calibrate_to > 0))
    throw InputError("", "calibrate_to", "expected a height > 0 [m]");
  const Model& robot = setup.robot;
  if (robot.feet.empty()) throw InputError(setup.robot_file, "feet", "the robot has no foot");
  const std::size_t seed = jointSeed(setup).size();
  if (seed != robot.joints.size())
    throw InputError("", "joint_seed",
                     setup.joint_seed.empty()
                         ? fmt::format("this robot has {} joints and the default seed (the single "
                                       "leg's) {} angles: give one angle per joint",
                                       robot.joints.size(), seed)
                         : fmt::format("expected {} joint angles, got {}", robot.joints.size(),
                                       seed));
  const auto z = static_cast<int>(BodyAxis::Z);
  if (robot.bodyIndex(BodyAxis::Z) < 0 || robot.body.coordinates[z].mode != CoordinateMode::Free)
    throw InputError(setup.robot_file, "body.coordinates.z.mode", "the search needs a free body z");
}

int threadCount(const SearchSetup& setup) {
  if (setup.threads > 0) return setup.threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

SearchResult searchGrid(const SearchSetup& setup, const sim::ProgressCallback& progress) {
  validate(setup);
  SearchResult result;
  result.model = sim::withBodyRailFriction(setup.robot, setup.friction);
  result.options = searchOptions(setup);
  result.threads = threadCount(setup);
  result.grid = sim::gridSearch(result.model, setup.p, setup.z1, result.options, progress);
  return result;
}

void calibrateSearch(const SearchSetup& setup, SearchResult& result,
                     const sim::ProgressCallback& progress) {
  if (!setup.calibrate_to) throw std::invalid_argument("calibrateSearch: no calibrate_to height");
  if (!result.feasible()) throw std::invalid_argument("calibrateSearch: no feasible grid point");
  // The grid just searched is the calibration's frictionless grid when it had no friction.
  const sim::GridSearchResult* frictionless = setup.friction == 0.0 ? &result.grid : nullptr;
  constexpr double kHeightTolerance = 1e-5;  // [m], sim::calibrateToHeight's default
  result.calibration =
      SearchCalibration{*setup.calibrate_to,
                        sim::calibrateToHeight(result.model, setup.p, setup.z1, *setup.calibrate_to,
                                               result.options, frictionless, kHeightTolerance,
                                               progress)};
}

SearchResult runSearch(const SearchSetup& setup, const sim::ProgressCallback& grid_progress,
                       const sim::ProgressCallback& check_progress) {
  SearchResult result = searchGrid(setup, grid_progress);
  if (setup.calibrate_to && result.feasible()) calibrateSearch(setup, result, check_progress);
  return result;
}

std::string pointText(const sim::JumpPoint& point, sim::HeightMetric metric) {
  if (!point.feasible) return "none (" + point.reason + ")";
  return fmt::format("h_max {:.4f} m ({} metric; com {:.4f} m, body {:.4f} m) at p = {:.2f} cm, "
                     "z1 = {:.2f} cm, T = {:.1f} ms",
                     point.height(metric), sim::toString(metric), point.h_max_com, point.h_max_body,
                     100 * point.p, 100 * point.z1, 1e3 * point.take_off_time);
}

std::string gridSummary(const SearchResult& result) {
  const sim::GridSearchResult& grid = result.grid;
  const sim::HeightMetric metric = result.options.metric;
  std::string out = fmt::format("{} feasible points of {} ({:.2f} s wall, {:.0f} points/s)\n",
                                grid.feasibleCount(), grid.points.size(), grid.grid_seconds,
                                grid.points.size() / std::max(grid.grid_seconds, 1e-9));
  if (!result.feasible()) return out;
  out += "best grid point: " + pointText(grid.points[grid.best], metric) + "\n";
  out += "refined optimum: " + pointText(grid.refined.point, metric) +
         fmt::format(" ({} simulations, final step {:.3g} mm, {:.2f} s)\n",
                     grid.refined.evaluations, 1e3 * grid.refined.final_step, grid.refine_seconds);
  return out;
}

std::string calibrationSummary(const SearchResult& result) {
  if (!result.calibration) return "";
  const sim::HeightMetric metric = result.options.metric;
  const sim::FrictionCalibration& c = result.calibration->result.calibration;
  const int rounds = result.calibration->result.rounds;
  return fmt::format("calibrated d_f = {:.6g} N ({}, {} refined searches, {} round{})\n",
                     c.friction, c.converged ? "converged" : "NOT converged", c.iterations, rounds,
                     rounds == 1 ? "" : "s") +
         "optimum at that d_f: " + pointText(c.optimum.point, metric) + "\n" +
         "check, whole grid at that d_f: " +
         pointText(result.calibration->result.grid.refined.point, metric) + "\n";
}

}  // namespace jumpopt::study
