// `jumpopt search ROBOT.yaml ...`: the paper's Fig. 7 grid search over the start posture (p, z1)
// with maximum torque, its local refinement, and optionally the calibration of the guide friction
// d_f to a target height. Results in OUTDIR/search.csv (every grid point) and OUTDIR/search.json.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "text_parsing.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/sim/grid_search.hpp"

namespace jumpopt::cli {

namespace {

using json = nlohmann::ordered_json;

struct SearchArgs {
  std::string robot;
  std::string p = "0.0:0.2:0.0025";
  std::string z1 = "0.03:0.30:0.0025";
  std::string metric = "com";
  double friction = 0.0;
  std::optional<double> calibrate_to;
  int threads = 0;
  double rtol = 1e-8;
  double resolution = 1e-4;
  std::string seed;
  std::string output = ".";
  bool no_report = false;
};

/// START:STOP:STEP, or a single value.
sim::GridRange parseRange(const std::string& text, const std::string& what) {
  const std::vector<std::string> parts = split(text, ':');
  sim::GridRange range;
  if (parts.size() == 1) {
    range.start = range.stop = parseNumber(parts[0], what);
    range.step = 1.0;
  } else if (parts.size() == 3) {
    range.start = parseNumber(parts[0], what);
    range.stop = parseNumber(parts[1], what);
    range.step = parseNumber(parts[2], what);
  } else {
    throw InputError("", what, "expected START:STOP:STEP (or one value), got '" + text + "'");
  }
  try {
    range.validate("");  // the error names `what` once
  } catch (const std::invalid_argument& e) {
    throw InputError("", what, e.what());
  }
  return range;
}

std::string csvQuote(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string gridCsv(const sim::GridSearchResult& grid) {
  std::string out =
      "p [m],z1 [m],feasible,h_max_com [m],h_max_body [m],T [s],takeoff.z [m],takeoff.zd [m/s],"
      "steps,reason\n";
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); };
  for (const sim::JumpPoint& point : grid.points) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", point.p, point.z1, point.feasible ? 1 : 0,
                       num(point.h_max_com), num(point.h_max_body), num(point.take_off_time),
                       num(point.take_off_z), num(point.take_off_zd), point.steps,
                       csvQuote(point.reason));
  }
  return out;
}

json number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json pointJson(const sim::JumpPoint& point) {
  return {{"p", number(point.p)},
          {"z1", number(point.z1)},
          {"feasible", point.feasible},
          {"reason", point.reason},
          {"h_max_com", number(point.h_max_com)},
          {"h_max_body", number(point.h_max_body)},
          {"take_off_time", number(point.take_off_time)},
          {"take_off_z", number(point.take_off_z)},
          {"take_off_zd", number(point.take_off_zd)},
          {"steps", point.steps}};
}

json rangeJson(const sim::GridRange& range) {
  return {{"start", range.start}, {"stop", range.stop}, {"step", range.step}, {"count", range.count()}};
}

json gridJson(const sim::GridSearchResult& grid, double friction, const std::string& csv_name) {
  return {{"friction", friction},
          {"csv", csv_name},
          {"p", rangeJson(grid.p)},
          {"z1", rangeJson(grid.z1)},
          {"points", grid.points.size()},
          {"feasible", grid.feasibleCount()},
          {"grid_seconds", grid.grid_seconds},
          {"refine_seconds", grid.refine_seconds},
          {"best", grid.best >= 0 ? pointJson(grid.points[grid.best]) : json(nullptr)},
          {"refined", pointJson(grid.refined.point)},
          {"refine_evaluations", grid.refined.evaluations},
          {"refine_final_step", grid.refined.final_step}};
}

std::string pointText(const sim::JumpPoint& point, sim::HeightMetric metric) {
  if (!point.feasible) return "none (" + point.reason + ")";
  return fmt::format("h_max {:.4f} m ({} metric; com {:.4f} m, body {:.4f} m) at p = {:.2f} cm, "
                     "z1 = {:.2f} cm, T = {:.1f} ms",
                     point.height(metric), sim::toString(metric), point.h_max_com,
                     point.h_max_body, 100 * point.p, 100 * point.z1, 1e3 * point.take_off_time);
}

/// A progress bar on stderr, redrawn in place; silent when stderr is not a terminal.
sim::ProgressCallback progressBar(const std::string& label) {
  if (!::isatty(STDERR_FILENO)) return {};
  auto start = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [label, start](std::size_t done, std::size_t total) {
    const double fraction = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    constexpr int kWidth = 40;
    const int filled = static_cast<int>(fraction * kWidth);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - *start).count();
    std::cerr << fmt::format("\r{} [{}{}] {:3.0f}% {}/{} points, {:.1f} s", label,
                             std::string(filled, '#'), std::string(kWidth - filled, '.'),
                             100 * fraction, done, total, elapsed);
    if (done >= total) std::cerr << "\n";
    std::cerr.flush();
  };
}

int runSearch(const SearchArgs& args) {
  const Model loaded = loadRobotFile(args.robot);
  const sim::GridRange p = parseRange(args.p, "--p");
  const sim::GridRange z1 = parseRange(args.z1, "--z1");
  sim::JumpSearchOptions options;
  const std::optional<sim::HeightMetric> metric = sim::heightMetricFromName(args.metric);
  if (!metric) throw InputError("", "--metric", "expected com or body, got '" + args.metric + "'");
  options.metric = *metric;
  if (!(args.friction >= 0)) throw InputError("", "--friction", "expected d_f >= 0 [N]");
  if (args.threads < 0) throw InputError("", "--threads", "expected a count >= 0 (0: all cores)");
  if (!(args.rtol > 0 && args.rtol < 1)) throw InputError("", "--rtol", "expected 0 < rtol < 1");
  if (!(args.resolution > 0)) throw InputError("", "--resolution", "expected a length > 0 [m]");
  if (args.calibrate_to && !(*args.calibrate_to > 0))
    throw InputError("", "--calibrate-to", "expected a height > 0 [m]");
  options.threads = args.threads;
  options.resolution = args.resolution;
  options.simulation.relative_tolerance = args.rtol;
  options.simulation.absolute_tolerance = std::min(1e-10, args.rtol * 1e-2);
  if (loaded.feet.empty()) throw InputError(args.robot, "feet", "the robot has no foot");
  if (!args.seed.empty()) {
    options.joint_seed.clear();
    for (const std::string& part : split(args.seed, ',')) options.joint_seed.push_back(parseNumber(part, "--seed"));
  }
  if (options.joint_seed.size() != loaded.joints.size())
    throw InputError("", "--seed",
                     args.seed.empty()
                         ? fmt::format("this robot has {} joints and the default seed (the single leg's) {} angles: "
                                       "give --seed with {} joint angles",
                                       loaded.joints.size(), options.joint_seed.size(), loaded.joints.size())
                         : fmt::format("expected {} joint angles, got {}", loaded.joints.size(),
                                       options.joint_seed.size()));
  const int z_index = loaded.bodyIndex(BodyAxis::Z);
  if (z_index < 0 || loaded.body.coordinates[static_cast<int>(BodyAxis::Z)].mode != CoordinateMode::Free)
    throw InputError(args.robot, "body.coordinates.z.mode", "the search needs a free body z");

  const std::filesystem::path dir(args.output);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error("cannot create the output directory '" + dir.string() + "': " + ec.message());

  const int threads = args.threads > 0 ? args.threads
                                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const Model model = sim::withBodyRailFriction(loaded, args.friction);
  std::cout << fmt::format("robot: {} ({}); metric: {}; guide friction d_f = {:.6g} N (body rail)\n",
                           model.name, args.robot, sim::toString(options.metric), args.friction);
  std::cout << fmt::format("grid: p {}:{}:{} m ({} values) x z1 {}:{}:{} m ({} values) = {} points, "
                           "{} threads\n",
                           p.start, p.stop, p.step, p.count(), z1.start, z1.stop, z1.step, z1.count(),
                           static_cast<long long>(p.count()) * z1.count(), threads);

  const sim::GridSearchResult grid = sim::gridSearch(model, p, z1, options, progressBar("search"));
  std::cout << fmt::format("{} feasible points of {} ({:.2f} s wall, {:.0f} points/s)\n",
                           grid.feasibleCount(), grid.points.size(), grid.grid_seconds,
                           grid.points.size() / std::max(grid.grid_seconds, 1e-9));
  if (grid.best < 0) {
    std::cerr << "jumpopt: error: no feasible start posture in the grid\n";
    io::writeFileAtomically(dir / "search.csv", gridCsv(grid));
    return 1;
  }
  std::cout << "best grid point: " << pointText(grid.points[grid.best], options.metric) << "\n";
  std::cout << "refined optimum: " << pointText(grid.refined.point, options.metric)
            << fmt::format(" ({} simulations, final step {:.3g} mm, {:.2f} s)\n",
                           grid.refined.evaluations, 1e3 * grid.refined.final_step,
                           grid.refine_seconds);

  json out = {{"format", "jumpopt-search"},
              {"version", 1},
              {"robot", model.name},
              {"robot_file", args.robot},
              {"metric", sim::toString(options.metric)},
              {"units",
               {{"p", "m"}, {"z1", "m"}, {"h_max", "m"}, {"take_off_time", "s"},
                {"take_off_z", "m"}, {"take_off_zd", "m/s"}, {"friction", "N"}, {"seconds", "s"}}},
              {"relative_tolerance", args.rtol},
              {"resolution", args.resolution},
              {"threads", threads},
              {"joint_seed", options.joint_seed},
              {"friction_placement", "all of d_f on the body's vertical rail"},
              {"search", gridJson(grid, args.friction, "search.csv")}};
  io::writeFileAtomically(dir / "search.csv", gridCsv(grid));

  if (args.calibrate_to) {
    const double target = *args.calibrate_to;
    std::cout << fmt::format("calibrating d_f for a {} optimum of {} m ...\n",
                             sim::toString(options.metric), target);
    const sim::HeightCalibration result = sim::calibrateToHeight(
        model, p, z1, target, options, args.friction == 0.0 ? &grid : nullptr, 1e-5,
        progressBar("check"));
    const sim::FrictionCalibration& c = result.calibration;
    std::cout << fmt::format("calibrated d_f = {:.6g} N ({}, {} refined searches, {} round{})\n",
                             c.friction, c.converged ? "converged" : "NOT converged", c.iterations,
                             result.rounds, result.rounds == 1 ? "" : "s");
    std::cout << "optimum at that d_f: " << pointText(c.optimum.point, options.metric) << "\n";
    std::cout << "check, whole grid at that d_f: "
              << pointText(result.grid.refined.point, options.metric) << "\n";
    json trace = json::array();
    for (const auto& [friction, height] : c.trace) trace.push_back({friction, number(height)});
    out["calibration"] = {{"target", target},
                          {"metric", sim::toString(options.metric)},
                          {"friction", c.friction},
                          {"converged", c.converged},
                          {"iterations", c.iterations},
                          {"rounds", result.rounds},
                          {"optimum", pointJson(c.optimum.point)},
                          {"trace", trace},
                          {"grid", gridJson(result.grid, c.friction, "search_calibrated.csv")}};
    io::writeFileAtomically(dir / "search_calibrated.csv", gridCsv(result.grid));
  }
  io::writeFileAtomically(dir / "search.json", out.dump(2) + "\n");
  std::cout << "wrote " << (dir / "search.csv").string() << " and " << (dir / "search.json").string()
            << (args.calibrate_to ? " (and search_calibrated.csv)" : "") << "\n";
  report::copyRobotFile(args.robot, dir);  // the folder is self-contained: `jumpopt report DIR`
  if (!args.no_report) writeReportFor(dir.string());
  return 0;
}

}  // namespace

void addSearchCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SearchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "search",
      "Grid search of the highest max-torque jump over the start posture (p, z1) (paper Fig. 7)");
  cmd->add_option("robot", args->robot, "Robot file (YAML) with one stance foot")->required();
  cmd->add_option("--p", args->p, "Foot positions START:STOP:STEP [m], STOP included")
      ->capture_default_str();
  cmd->add_option("--z1", args->z1, "Initial body heights START:STOP:STEP [m]; START is also the "
                                    "lower bound of the refinement")
      ->capture_default_str();
  cmd->add_option("--metric", args->metric,
                  "h_max: com (ballistic CoM apex, eq. 10) or body (ballistic body apex, eq. 11)")
      ->capture_default_str();
  cmd->add_option("--friction", args->friction, "Guide friction d_f [N], all on the body rail")
      ->capture_default_str();
  cmd->add_option("--calibrate-to", args->calibrate_to,
                  "Find the d_f whose optimum (in the chosen metric) is this height [m]");
  cmd->add_option("--threads", args->threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("--rtol", args->rtol, "Relative tolerance of the integrator")->capture_default_str();
  cmd->add_option("--resolution", args->resolution, "Final step of the local refinement [m]")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed,
                  "Inverse-kinematics seed, one angle per joint [rad] (default -1,2.7)");
  cmd->add_option("-o,--output", args->output, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_flag("--no-report", args->no_report,
                "Do not write OUTDIR/report.html and OUTDIR/figures/ (jumpopt report OUTDIR does)");
  cmd->callback([&action, args] {
    action = [args] { return runSearch(*args); };
  });
}

}  // namespace jumpopt::cli
