// `jumpopt search ROBOT.yaml ...`: the paper's Fig. 7 grid search over the start posture (p, z1)
// with maximum torque, its local refinement, and optionally the calibration of the guide friction
// d_f to a target height (study/search.hpp). Results in OUTDIR/search.csv (every grid point) and
// OUTDIR/search.json (files/search_files.hpp).

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "jumpopt/files/search_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/output_folder.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/sim/grid_search.hpp"
#include "jumpopt/study/search.hpp"
#include "text_parsing.hpp"

namespace jumpopt::cli {

namespace {

struct SearchArgs {
  std::string robot;
  std::string p = "0.0:0.2:0.0025";
  std::string z1 = "0.03:0.30:0.0025";
  std::string metric = "com";
  study::SearchSetup setup;  ///< friction, calibrate_to, threads, rtol, resolution
  std::string seed;
  std::string output = ".";
  bool no_report = false;
};

/// START:STOP:STEP, or a single value.
sim::GridRange parseRange(const std::string& text, const std::string& what) {
  sim::GridRange range;
  if (text.find(':') == std::string::npos) {  // one value
    range.start = range.stop = parseNumber(text, what);
    range.step = 1.0;
    return range;
  }
  const io::RangeText r = io::parseRangeText(text, "", what);
  range.start = r.start;
  range.stop = r.stop;
  range.step = r.step;
  return range;
}

/// The setup from the command line; the library's errors name SearchSetup's fields, the user
/// knows the flags.
study::SearchSetup setupFrom(const SearchArgs& args) {
  study::SearchSetup setup = args.setup;
  setup.robot = loadRobotFile(args.robot);
  setup.robot_file = args.robot;
  setup.p = parseRange(args.p, "--p");
  setup.z1 = parseRange(args.z1, "--z1");
  const std::optional<sim::HeightMetric> metric = sim::heightMetricFromName(args.metric);
  if (!metric) throw InputError("", "--metric", "expected com or body, got '" + args.metric + "'");
  setup.metric = *metric;
  for (const std::string& part :
       args.seed.empty() ? std::vector<std::string>{} : io::split(args.seed, ','))
    setup.joint_seed.push_back(parseNumber(part, "--seed"));
  const std::size_t joints = setup.robot.joints.size();
  if (args.seed.empty() && sim::JumpSearchOptions{}.joint_seed.size() != joints)
    throw InputError("", "--seed",
                     fmt::format("this robot has {} joints and the default seed (the single leg's) "
                                 "{} angles: give --seed with {} joint angles",
                                 joints, sim::JumpSearchOptions{}.joint_seed.size(), joints));
  static const std::map<std::string, std::string> kFlags = {{"p", "--p"},
                                                            {"z1", "--z1"},
                                                            {"friction", "--friction"},
                                                            {"threads", "--threads"},
                                                            {"rtol", "--rtol"},
                                                            {"resolution", "--resolution"},
                                                            {"calibrate_to", "--calibrate-to"},
                                                            {"joint_seed", "--seed"}};
  try {
    study::validate(setup);
  } catch (const InputError& e) {
    const auto flag = kFlags.find(e.field());
    if (!e.file().empty() || flag == kFlags.end()) throw;
    throw InputError("", flag->second, e.message());
  }
  return setup;
}

/// A progress bar on stderr, redrawn in place; silent when stderr is not a terminal.
sim::ProgressCallback progressBar(const std::string& label) {
  if (!::isatty(STDERR_FILENO)) return {};
  const auto start = std::chrono::steady_clock::now();
  return [label, start](std::size_t done, std::size_t total) {
    const double fraction = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    constexpr int kWidth = 40;
    const int filled = static_cast<int>(fraction * kWidth);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << fmt::format("\r{} [{}{}] {:3.0f}% {}/{} points, {:.1f} s", label,
                             std::string(filled, '#'), std::string(kWidth - filled, '.'),
                             100 * fraction, done, total, elapsed);
    if (done >= total) std::cerr << "\n";
    std::cerr.flush();
  };
}

int runSearch(const SearchArgs& args) {
  const study::SearchSetup setup = setupFrom(args);
  const std::filesystem::path dir(args.output);
  io::createOutputFolder(dir);
  // One writer per folder, claimed for the whole run (io/folder_lock.hpp).
  const io::FolderLock claim = io::FolderLock::claim(dir);

  const sim::GridRange& p = setup.p;
  const sim::GridRange& z1 = setup.z1;
  std::cout << fmt::format(
      "robot: {} ({}); metric: {}; guide friction d_f = {:.6g} N (body rail)\n", setup.robot.name,
      args.robot, sim::toString(setup.metric), setup.friction);
  const int threads = study::threadCount(setup);
  std::cout << fmt::format("grid: p {}:{}:{} m ({} values) x z1 {}:{}:{} m ({} values) = {} "
                           "points, {} threads\n",
                           p.start, p.stop, p.step, p.count(), z1.start, z1.stop, z1.step,
                           z1.count(), static_cast<long long>(p.count()) * z1.count(), threads);
  study::SearchResult result = study::searchGrid(setup, progressBar("search"));
  std::cout << study::gridSummary(result);
  // The grid is kept even when there is no optimum or the calibration fails.
  io::writeFileAtomically(dir / "search.csv", files::searchCsv(result.grid));
  if (!result.feasible()) {
    std::cerr << "jumpopt: error: no feasible start posture in the grid\n";
    return 1;
  }
  if (setup.calibrate_to) {
    std::cout << fmt::format("calibrating d_f for a {} optimum of {} m ...\n",
                             sim::toString(setup.metric), *setup.calibrate_to);
    study::calibrateSearch(setup, result, progressBar("check"));
    std::cout << study::calibrationSummary(result);
  }
  files::writeSearchFolder(dir, setup, result);
  std::cout << "wrote " << (dir / "search.csv").string() << " and "
            << (dir / "search.json").string()
            << (setup.calibrate_to ? " (and search_calibrated.csv)" : "") << "\n";
  if (!args.no_report) writeReportFor(dir.string());
  return 0;
}

}  // namespace

void addSearchCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SearchArgs>();
  study::SearchSetup& setup = args->setup;
  CLI::App* cmd = app.add_subcommand(
      "search",
      "Grid search of the highest max-torque jump over the start posture (p, z1) (paper Fig. 7)");
  cmd->add_option("robot", args->robot, "Robot file (YAML) with one stance foot")->required();
  cmd->add_option("--p", args->p, "Foot positions START:STOP:STEP [m], STOP included")
      ->capture_default_str();
  cmd->add_option("--z1", args->z1,
                  "Initial body heights START:STOP:STEP [m]; START is also the lower bound of "
                  "the refinement")
      ->capture_default_str();
  cmd->add_option("--metric", args->metric,
                  "h_max: com (ballistic CoM apex, eq. 10) or body (ballistic body apex, eq. 11)")
      ->capture_default_str();
  cmd->add_option("--friction", setup.friction, "Guide friction d_f [N], all on the body rail")
      ->capture_default_str();
  cmd->add_option("--calibrate-to", setup.calibrate_to,
                  "Find the d_f whose optimum (in the chosen metric) is this height [m]");
  cmd->add_option("--threads", setup.threads, "Worker threads (0: all cores)")
      ->capture_default_str();
  cmd->add_option("--rtol", setup.rtol, "Relative tolerance of the integrator")
      ->capture_default_str();
  cmd->add_option("--resolution", setup.resolution, "Final step of the local refinement [m]")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed,
                  "Inverse-kinematics seed, one angle per joint [rad] (default -1,2.7)");
  cmd->add_option("-o,--output", args->output, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_flag("--no-report", args->no_report,
                "Do not write OUTDIR/report.html and OUTDIR/figures/ (jumpopt report OUTDIR does)");
  cmd->callback([&action, args] { action = [args] { return runSearch(*args); }; });
}

}  // namespace jumpopt::cli
