// `jumpopt sweep TASK.yaml --vary NAME=START:STOP:STEP -o OUTDIR` and `jumpopt sweep merge OUT
// DIR...`: the sweep runner of the library (study/sweep_runner.hpp) with the command line's
// options, a progress display on stderr and the stop signals.
#include <unistd.h>

#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/study/solve_summary.hpp"
#include "jumpopt/study/sweep_runner.hpp"
#include "option_conflicts.hpp"
#include "stop_signals.hpp"

namespace jumpopt::cli {

namespace {

namespace fs = std::filesystem;
using trajopt::SweepRow;
using trajopt::SweepTable;

constexpr int kExitInterrupted = 130;

struct SweepArgs {
  study::SweepSetup setup;
  int knots = kNotGiven, starts = kNotGiven, print_level = kNotGiven;
  std::optional<double> friction;
  std::string output = "out/sweep";
  int processes = 0;
  bool resume = false, retry_failed = false, overwrite = false;
  bool simulation_files = false, no_report = false;
  bool mat = false;
};

struct MergeArgs {
  std::string output;
  std::vector<std::string> inputs;
  bool overwrite = false;
  bool no_report = false;
  bool mat = false;
};

/// Progress on stderr: one redrawn bar on a terminal, one line per point otherwise.
void showPoint(const std::string& parameter, const study::SweepProgress& p, bool tty) {
  const std::string what = study::pointText(parameter, p.row);
  if (!tty) {
    std::cerr << fmt::format("[{}/{}] {}", p.done, p.total, what)
              << (p.row.solved() ? "" : ": " + p.row.message) << "\n";
    return;
  }
  constexpr int kWidth = 30;
  const int filled = p.total > 0 ? kWidth * p.done / p.total : kWidth;
  std::cerr << fmt::format("\r\x1b[2K[{}{}] {}/{} {} | ETA {:.1f} s", std::string(filled, '#'),
                           std::string(kWidth - filled, '.'), p.done, p.total, what,
                           study::secondsLeft(p))
            << std::flush;
}

void printSummary(const SweepTable& table) {
  for (const study::SummaryLine& line : study::sweepSummaryLines(table))
    std::cout << fmt::format("{:<12}{}\n", line.label, line.text);
}

int runSweep(SweepArgs args) {
  if (args.knots != kNotGiven) args.setup.knots = args.knots;
  if (args.starts != kNotGiven) args.setup.starts = args.starts;
  if (args.print_level != kNotGiven) args.setup.print_level = args.print_level;
  args.setup.friction = args.friction;
  const study::SweepRequest request = study::prepareSweep(args.setup);
  // One writer per folder, claimed for the sweep and its report (io/folder_lock.hpp).
  const io::FolderLock claim = io::FolderLock::claim(args.output);
  const trajopt::SweepSpec& spec = request.spec;
  study::SweepRunOptions options;
  options.output = args.output;
  options.existing = args.resume      ? study::ExistingSweep::Resume
                     : args.overwrite ? study::ExistingSweep::Overwrite
                                      : study::ExistingSweep::Refuse;
  options.retry_failed = args.retry_failed;
  options.simulation_files = args.simulation_files;
  options.processes = args.processes;
  options.stop = StopSignals::token();
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  options.on_plan = [&](const study::SweepPlan& plan) {
    if (args.resume && plan.finished > 0)
      std::cerr << fmt::format("resuming: {} of this shard's {} points already finished\n",
                               plan.finished, plan.shard_points);
    std::cout << fmt::format(
        "sweep       {} over {} values ({} to {}), shard {}/{}: {} points to run{}\n",
        spec.parameter, spec.values.size(), spec.values.front(), spec.values.back(),
        spec.shard_index, spec.shard_count, plan.to_run,
        plan.workers > 1 ? fmt::format(" in {} processes", plan.workers) : std::string());
  };
  options.on_point = [&](const study::SweepProgress& p) { showPoint(spec.parameter, p, tty); };
  options.on_warning = [](const std::string& w) { std::cerr << "warning: " << w << "\n"; };

  const StopSignals signals;
  const study::SweepRun run = study::runSweep(request, options);
  if (tty) std::cerr << "\n";
  printSummary(run.table);
  const fs::path dir(args.output);
  std::cout << "results     " << (dir / "sweep.csv").string() << "\n";
  if (!run.worker_failure.empty()) {
    std::cerr << "jumpopt: " << run.worker_failure
              << "; run the same command with --resume to solve its points\n";
    return 1;
  }
  if (run.interrupted) {
    std::cerr << fmt::format(
        "jumpopt: sweep interrupted by signal {}: {} of this shard's {} points left; run the "
        "same command with --resume to continue\n",
        StopSignals::signal(), run.left, run.plan.shard_points);
    return kExitInterrupted;
  }
  if (!args.no_report) writeReportFor(dir.string(), "");
  if (args.mat) writeMatFor(dir.string());
  // Failed points are results (their rows say why), but a sweep without one solved point is a
  // failure for a script that runs it: every value invalid, or the task infeasible throughout.
  if (!run.table.rows.empty() && !run.anySolved()) {
    std::cerr << "jumpopt: no point of the sweep was solved (see the failed rows above)\n";
    return 1;
  }
  return 0;
}

int runMerge(const MergeArgs& args) {
  std::vector<fs::path> inputs(args.inputs.begin(), args.inputs.end());
  const io::FolderLock claim = io::FolderLock::claim(args.output);
  const SweepTable merged = study::mergeSweepFolders(args.output, inputs, args.overwrite);
  printSummary(merged);
  std::cout << "results     " << (fs::path(args.output) / "sweep.csv").string() << "\n";
  if (!args.no_report) writeReportFor(args.output, "");
  if (args.mat) writeMatFor(args.output);
  return 0;
}

}  // namespace

void addSweepCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SweepArgs>();
  auto merge = std::make_shared<MergeArgs>();
  study::SweepSetup& setup = args->setup;
  CLI::App* cmd =
      app.add_subcommand("sweep", "Solve a task at every value of a parameter, warm-starting each "
                                  "point from its neighbour (Fig. 8)");
  cmd->add_option("task", setup.task_path, "Task file (YAML)");
  cmd->add_option(
      "--vary", setup.vary,
      "NAME=START:STOP:STEP (STOP included when on the grid, else the last value before it) or "
      "NAME=V1,V2,...; NAME is goal_height [m], guide_friction [N], slope [deg], mu, "
      "gear_ratio[.JOINT], link_length.LINK [m], body_mass [kg], link_mass.LINK [kg], knots, "
      "order, "
      "p [m], foot_x.FOOT [m], z1 [m], duration [s], gravity, min_takeoff_velocity");
  cmd->add_option("-o,--output", args->output, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_option("--shard", setup.shard,
                  "i/n: run every n-th point starting at the i-th (1 <= i <= n)");
  CLI::Option* resume = cmd->add_flag("--resume", args->resume,
                                      "Continue the sweep in OUTDIR: skip its finished points");
  CLI::Option* retry = cmd->add_flag("--retry-failed", args->retry_failed,
                                     "With --resume: solve the failed points again");
  CLI::Option* overwrite =
      cmd->add_flag("--overwrite", args->overwrite, "Discard an existing sweep in OUTDIR");
  CLI::Option* knots = cmd->add_option("--knots", args->knots, "Override the task's N");
  cmd->add_option("--set", setup.sets,
                  "NAME=VALUE: hold a task parameter at a value (any NAME of --vary; repeatable)");
  cmd->add_option(
      "--motor-envelope", setup.motor_envelope,
      "paper (eq. 17: braking limited like driving) or robot (each motor's braking, as simulated)");
  CLI::Option* friction =
      cmd->add_option("--friction", args->friction, "Guide friction d_f on the body's z rail [N]");
  cmd->add_option("--starts", args->starts, "Multistart per point (default: the task file's)");
  cmd->add_option("--print-level", args->print_level, "IPOPT output level (0-12)");
  cmd->add_option(
      "--processes", args->processes,
      "Worker processes, each solving a contiguous block of the points as a warm-started chain "
      "(0: one per core, at most one per 4 points; 1: in this process)");
  CLI::Option* cold = cmd->add_flag("--cold", setup.cold,
                                    "Start every point from the default guess (no warm start)");
  CLI::Option* primal =
      cmd->add_flag("--primal-warm-start", setup.primal_only,
                    "Warm-start from the neighbour's trajectory only, not its multipliers");
  CLI::Option* no_verify =
      cmd->add_flag("--no-verify", setup.no_verify, "Skip the open-loop simulations");
  CLI::Option* simulation_files =
      cmd->add_flag("--simulation-files", args->simulation_files,
                    "Also write each point's simulation.{json,csv} (about 0.5 MB a point)");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html");
  addMatFlag(*cmd, args->mat, "Also write OUTDIR/sweep.mat");
  // Contradictions are usage errors (exit 2), not a silent choice of one of the two.
  resume->excludes(overwrite);
  retry->needs(resume);
  cold->excludes(primal);
  no_verify->excludes(simulation_files);  // the simulation files are the verification's
  cmd->require_subcommand(0, 1);

  CLI::App* merge_cmd =
      cmd->add_subcommand("merge", "Join the output folders of shards into one sweep");
  merge_cmd->add_option("out", merge->output, "Output directory of the merged sweep")->required();
  merge_cmd->add_option("dirs", merge->inputs, "Shard output directories")->required();
  merge_cmd->add_flag("--overwrite", merge->overwrite, "Replace an existing merged sweep in OUT");
  merge_cmd->add_flag("--no-report", merge->no_report, "Do not write report.html");
  addMatFlag(*merge_cmd, merge->mat, "Also write OUT/sweep.mat");
  merge_cmd->callback([merge, &action]() { action = [merge]() { return runMerge(*merge); }; });

  cmd->callback([args, merge_cmd, knots, friction, &action]() {
    if (merge_cmd->parsed()) return;
    if (args->setup.task_path.empty()) throw CLI::RequiredError("task");
    std::map<std::string, std::string> given;
    if (knots->count() > 0) given["knots"] = "--knots";
    if (friction->count() > 0) given["guide_friction"] = "--friction";
    if (const std::string varied = settingName(args->setup.vary); !varied.empty()) {
      if (given.count(varied) > 0)
        throw CLI::ValidationError("--vary", "varies " + varied + ", which " + given[varied] +
                                                 " holds at one value");
      given[varied] = "--vary " + args->setup.vary;
    }
    checkSettings(args->setup.sets, "--set", given);
    action = [args]() { return runSweep(*args); };
  });
}

}  // namespace jumpopt::cli
