#include "jumpopt/sim/grid_search.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string formatNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

int workerCount(int requested, std::size_t jobs) {
  int workers = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  workers = std::max(workers, 1);
  return static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(workers), std::max<std::size_t>(jobs, 1)));
}

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

void GridRange::validate(const std::string& name) const {
  const std::string prefix = name.empty() ? std::string() : name + ": ";
  if (!std::isfinite(start) || !std::isfinite(stop) || !std::isfinite(step))
    throw std::invalid_argument(prefix + "the range must be finite");
  if (!(step > 0)) throw std::invalid_argument(prefix + "the step must be > 0");
  if (stop < start) throw std::invalid_argument(prefix + "expected start <= stop");
  if ((stop - start) / step > 1e7) throw std::invalid_argument(prefix + "more than 1e7 values");
}

int GridRange::count() const {
  if (!(step > 0) || stop < start) return 0;
  return static_cast<int>(std::floor((stop - start) / step + 1e-9)) + 1;
}

double JumpPoint::height(HeightMetric metric) const {
  if (!feasible) return -kInf;
  return metric == HeightMetric::CentreOfMass ? h_max_com : h_max_body;
}

int GridSearchResult::feasibleCount() const {
  return static_cast<int>(std::count_if(points.begin(), points.end(),
                                        [](const JumpPoint& point) { return point.feasible; }));
}

StartPosture startPosture(const Model& model, double p, double z1,
                          const JumpSearchOptions& options) {
  StartPosture posture;
  const int n = model.dof();
  const int joints = static_cast<int>(model.joints.size());
  if (options.foot < 0 || options.foot >= static_cast<int>(model.feet.size()))
    throw std::invalid_argument("grid search: the robot has no foot " +
                                std::to_string(options.foot));
  if (static_cast<int>(options.joint_seed.size()) != joints)
    throw std::invalid_argument("grid search: the joint seed has " +
                                std::to_string(options.joint_seed.size()) + " angles, the robot " +
                                std::to_string(joints) + " joints");
  const int z_index = model.bodyIndex(BodyAxis::Z);
  if (z_index < 0 ||
      model.body.coordinates[static_cast<int>(BodyAxis::Z)].mode != CoordinateMode::Free)
    throw std::invalid_argument("grid search: the body's z coordinate must be free");

  DofVector<double> q = DofVector<double>::Zero(n);
  for (int a = 0; a < 3; ++a) {
    const BodyCoordinate& c = model.body.coordinates[a];
    if (c.index >= 0) q[c.index] = c.value;
  }
  q[z_index] = z1;
  for (int j = 0; j < joints; ++j) q[model.joints[j].index] = options.joint_seed[j];

  const Ground& ground = options.simulation.ground;
  const Vec2<double> target = p * ground.tangent();
  if (!solveStancePosture(model, {options.foot}, {target}, q)) {
    posture.reason = "inverse kinematics did not converge (foot out of reach?)";
    return posture;
  }
  for (const Joint<double>& joint : model.joints) {
    const double angle = q[joint.index];
    if (angle < joint.lower_limit || angle > joint.upper_limit) {
      posture.reason = "joint '" + joint.name + "' at " + formatNumber(angle) +
                       " rad is outside its limits [" + formatNumber(joint.lower_limit) + ", " +
                       formatNumber(joint.upper_limit) + "]";
      return posture;
    }
  }
  const DofVector<double> zero = DofVector<double>::Zero(n);
  const FrameKinematics<double> kin = forwardKinematics(model, q, zero);
  for (int frame = 1; frame < model.frameCount(); ++frame) {
    const double height = ground.height(kin.origin.col(frame));
    if (height < 0) {
      posture.reason = "joint '" + model.joints[frame - 1].name + "' is below the ground (" +
                       formatNumber(height) + " m)";
      return posture;
    }
  }
  posture.ok = true;
  posture.state = {q, zero};
  return posture;
}

JumpPoint evaluateJump(const Model& model, double p, double z1, const JumpSearchOptions& options) {
  JumpPoint point;
  point.p = p;
  point.z1 = z1;
  const StartPosture posture = startPosture(model, p, z1, options);
  if (!posture.ok) {
    point.reason = posture.reason;
    return point;
  }
  SimulationOptions sim = options.simulation;
  sim.stop = StopAt::TakeOff;
  sim.record_history = false;
  sim.end_time = std::min(sim.end_time, 1.0);
  const std::vector<int> stance = {options.foot};
  const MaxTorque push(model, pushDirections(model, posture.state, stance));
  const ZeroTorque off(model);
  const SimulationResult result = simulate(model, posture.state, stance, push, off, sim);
  point.steps = result.steps;
  point.rhs_evaluations = result.rhs_evaluations;
  if (!result.ok()) {
    point.reason = std::string("simulation ") + toString(result.status) + ": " + result.message;
    return point;
  }
  const auto take_off = std::find_if(result.events.begin(), result.events.end(),
                                     [](const Event& e) { return e.kind == EventKind::TakeOff; });
  if (take_off == result.events.end() || result.phases.empty()) {
    point.reason = "no take-off";
    return point;
  }
  // With StopAt::TakeOff the run ends with the stance phase that ended at the take-off.
  const State& state = result.phases.back().end;
  const int z = model.bodyIndex(BodyAxis::Z);
  point.feasible = true;
  point.take_off_time = take_off->time;
  point.take_off_z = state.q[z];
  point.take_off_zd = state.qd[z];
  point.h_max_com = ballisticComApex(model, state);
  point.h_max_body = ballisticBodyApex(model, state);
  return point;
}

std::vector<JumpPoint> evaluateJumps(const Model& model,
                                     const std::vector<std::pair<double, double>>& points,
                                     const JumpSearchOptions& options,
                                     const ProgressCallback& progress) {
  const std::size_t total = points.size();
  std::vector<JumpPoint> results(total);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable finished;

  auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= total || failed.load()) break;
      try {
        results[i] = evaluateJump(model, points[i].first, points[i].second, options);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
      if (done.fetch_add(1) + 1 == total) {
        const std::lock_guard<std::mutex> lock(mutex);
        finished.notify_all();
      }
    }
  };

  const int workers = workerCount(options.threads, total);
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(workers));
  for (int w = 0; w < workers; ++w) threads.emplace_back(work);
  if (progress) {
    // Reports from this thread only (the callback need not be thread-safe), the last one with
    // done == total.
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      finished.wait_for(lock, std::chrono::milliseconds(100),
                        [&] { return done.load() >= total || failed.load(); });
      const std::size_t now = done.load();
      lock.unlock();
      // A throwing callback must not leave the workers joinable (std::terminate): stop them,
      // join, and rethrow below.
      if (!failed.load()) {
        try {
          progress(now, total);
        } catch (...) {
          const std::lock_guard<std::mutex> error_lock(mutex);
          if (!error) error = std::current_exception();
          failed = true;
        }
      }
      lock.lock();
      if (now >= total || failed.load()) break;
    }
  }
  for (std::thread& thread : threads) thread.join();
  if (error) std::rethrow_exception(error);
  return results;
}

RefinedOptimum refineOptimum(const Model& model, const JumpPoint& start, double initial_step,
                             const SearchBounds& bounds, const JumpSearchOptions& options) {
  RefinedOptimum refined;
  refined.point = start;
  if (!start.feasible) return refined;
  if (!(initial_step > 0) || !(options.resolution > 0))
    throw std::invalid_argument("refinement: the steps must be > 0");
  const HeightMetric metric = options.metric;

  // Points on a 1e-9 m lattice, so that a revisited point is not simulated again.
  auto key = [](double p, double z1) {
    return std::make_pair(std::llround(p * 1e9), std::llround(z1 * 1e9));
  };
  std::map<std::pair<long long, long long>, JumpPoint> cache;
  cache.emplace(key(start.p, start.z1), start);

  JumpPoint best = start;
  double step = initial_step;
  for (;;) {
    std::vector<std::pair<double, double>> candidates;
    for (int dp = -1; dp <= 1; ++dp) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dp == 0 && dz == 0) continue;
        const double p = std::clamp(best.p + dp * step, bounds.p_min, bounds.p_max);
        const double z1 = std::clamp(best.z1 + dz * step, bounds.z1_min, bounds.z1_max);
        if (cache.count(key(p, z1))) continue;
        if (std::find(candidates.begin(), candidates.end(), std::make_pair(p, z1)) ==
            candidates.end())
          candidates.emplace_back(p, z1);
      }
    }
    const std::vector<JumpPoint> evaluated = evaluateJumps(model, candidates, options);
    refined.evaluations += static_cast<int>(evaluated.size());
    for (const JumpPoint& point : evaluated) cache.emplace(key(point.p, point.z1), point);

    // The best of the whole neighbourhood, cached points included, in a fixed order.
    const JumpPoint* improved = nullptr;
    for (int dp = -1; dp <= 1; ++dp) {
      for (int dz = -1; dz <= 1; ++dz) {
        const double p = std::clamp(best.p + dp * step, bounds.p_min, bounds.p_max);
        const double z1 = std::clamp(best.z1 + dz * step, bounds.z1_min, bounds.z1_max);
        const JumpPoint& point = cache.at(key(p, z1));
        const double reference = improved ? improved->height(metric) : best.height(metric);
        if (point.height(metric) > reference) improved = &point;
      }
    }
    if (improved) {
      best = *improved;
      continue;
    }
    refined.final_step = step;
    if (step <= options.resolution) break;
    step = std::max(0.5 * step, options.resolution);
  }
  refined.point = best;
  return refined;
}

GridSearchResult gridSearch(const Model& model, const GridRange& p, const GridRange& z1,
                            const JumpSearchOptions& options, const ProgressCallback& progress) {
  p.validate("p");
  z1.validate("z1");
  GridSearchResult result;
  result.p = p;
  result.z1 = z1;
  const int np = p.count();
  const int nz = z1.count();
  // Each point keeps a result of ~100 bytes: 1e8 points is already 10 GB.
  if (static_cast<double>(np) * nz > 1e8)
    throw std::invalid_argument("grid search: " + std::to_string(np) + " x " + std::to_string(nz) +
                                " points is more than 1e8; use coarser steps");
  std::vector<std::pair<double, double>> points;
  points.reserve(static_cast<std::size_t>(np) * static_cast<std::size_t>(nz));
  for (int i = 0; i < np; ++i)
    for (int k = 0; k < nz; ++k) points.emplace_back(p.at(i), z1.at(k));

  auto start = std::chrono::steady_clock::now();
  result.points = evaluateJumps(model, points, options, progress);
  result.grid_seconds = seconds(start);

  for (int i = 0; i < static_cast<int>(result.points.size()); ++i) {
    const JumpPoint& point = result.points[i];
    if (point.feasible &&
        (result.best < 0 ||
         point.height(options.metric) > result.points[result.best].height(options.metric)))
      result.best = i;
  }
  if (result.best < 0) {
    result.refined.point.feasible = false;
    result.refined.point.reason = "no feasible grid point";
    return result;
  }
  start = std::chrono::steady_clock::now();
  const SearchBounds bounds{p.start, p.at(np - 1), z1.start, z1.at(nz - 1)};
  const double step = std::max(np > 1 ? p.step : 0.0, nz > 1 ? z1.step : 0.0);
  result.refined = refineOptimum(model, result.points[result.best],
                                 step > 0 ? step : 16 * options.resolution, bounds, options);
  result.refine_seconds = seconds(start);
  return result;
}

Model withBodyRailFriction(const Model& model, double friction) {
  if (!(friction >= 0) || !std::isfinite(friction))
    throw std::invalid_argument("guide friction: expected a finite d_f >= 0");
  Model copy = model;
  copy.body.coordinates[static_cast<int>(BodyAxis::Z)].friction = friction;
  return copy;
}

FrictionCalibration calibrateGuideFriction(const Model& model, double target,
                                           const JumpPoint& start, double initial_step,
                                           const SearchBounds& bounds,
                                           const JumpSearchOptions& options, double tolerance) {
  if (!std::isfinite(target)) throw std::invalid_argument("calibration: the target must be finite");
  if (!start.feasible) throw std::invalid_argument("calibration: the start point is infeasible");
  FrictionCalibration calibration;
  JumpPoint from = start;
  auto search = [&](double friction) {
    const Model rubbing = withBodyRailFriction(model, friction);
    // The start point is re-simulated at this friction before refining from it.
    JumpPoint seed = evaluateJump(rubbing, from.p, from.z1, options);
    RefinedOptimum optimum = refineOptimum(rubbing, seed, initial_step, bounds, options);
    ++calibration.iterations;
    calibration.trace.emplace_back(friction, optimum.point.height(options.metric));
    if (optimum.point.feasible) from = optimum.point;
    return optimum;
  };

  double lo = 0.0;
  RefinedOptimum at_lo = search(lo);
  const double h0 = at_lo.point.height(options.metric);
  if (!(h0 >= target - tolerance)) {
    throw std::invalid_argument("calibration: the target height " + formatNumber(target) +
                                " m is above the optimum without friction, " + formatNumber(h0) +
                                " m");
  }
  calibration.friction = lo;
  calibration.optimum = at_lo;
  if (std::abs(h0 - target) <= tolerance) {
    calibration.converged = true;
    return calibration;
  }
  // Bracket: d_f up to a tenth of the robot's weight, doubled until the optimum is below.
  double hi = 0.1 * model.totalMass() * model.gravity;
  RefinedOptimum at_hi = search(hi);
  for (int k = 0; k < 40 && at_hi.point.height(options.metric) > target; ++k) {
    lo = hi;
    at_lo = at_hi;
    hi *= 2;
    at_hi = search(hi);
  }
  if (at_hi.point.height(options.metric) > target)
    throw std::invalid_argument("calibration: no friction lowers the optimum to the target");

  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    const RefinedOptimum at_mid = search(mid);
    const double h = at_mid.point.height(options.metric);
    calibration.friction = mid;
    calibration.optimum = at_mid;
    if (std::abs(h - target) <= tolerance) {
      calibration.converged = true;
      break;
    }
    if (h > target)
      lo = mid;
    else
      hi = mid;
    if (hi - lo <= 1e-12 * std::max(1.0, hi)) break;
  }
  return calibration;
}

HeightCalibration calibrateToHeight(const Model& model, const GridRange& p, const GridRange& z1,
                                    double target, const JumpSearchOptions& options,
                                    const GridSearchResult* frictionless, double tolerance,
                                    const ProgressCallback& progress) {
  HeightCalibration out;
  const Model base = withBodyRailFriction(model, 0.0);
  GridSearchResult grid = frictionless ? *frictionless : gridSearch(base, p, z1, options, progress);
  if (grid.best < 0) throw std::invalid_argument("calibration: no feasible grid point");
  const SearchBounds bounds{p.start, p.at(p.count() - 1), z1.start, z1.at(z1.count() - 1)};
  const double step = std::max(p.count() > 1 ? p.step : 0.0, z1.count() > 1 ? z1.step : 0.0);
  const double initial_step = step > 0 ? step : 16 * options.resolution;
  JumpPoint start = grid.refined.point;
  for (out.rounds = 1; out.rounds <= 3; ++out.rounds) {
    out.calibration =
        calibrateGuideFriction(base, target, start, initial_step, bounds, options, tolerance);
    out.grid =
        gridSearch(withBodyRailFriction(base, out.calibration.friction), p, z1, options, progress);
    const JumpPoint& check = out.grid.refined.point;
    // Done if the whole grid finds nothing better than the calibrated optimum.
    if (!check.feasible || check.height(options.metric) <=
                               out.calibration.optimum.point.height(options.metric) + tolerance)
      break;
    start = check;
  }
  out.rounds = std::min(out.rounds, 3);
  return out;
}

}  // namespace jumpopt::sim
