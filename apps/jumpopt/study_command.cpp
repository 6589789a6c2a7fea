// `jumpopt study TASK.yaml --vary A=... --vary B=... -o OUTDIR` (or --sample N --box ..., or
// --points FILE.csv) and `jumpopt study merge OUT DIR...`: the design-study runner of the library
// (study/design_study.hpp) with the command line's options, progress on stderr and the stop
// signals. The options and their meanings are the sweep's (sweep_command.cpp) where they share
// a name.
#include <unistd.h>

#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/study/design_study.hpp"
#include "option_conflicts.hpp"
#include "stop_signals.hpp"

namespace jumpopt::cli {

namespace {

namespace fs = std::filesystem;

constexpr int kExitInterrupted = 130;

struct StudyArgs {
  study::StudySetup setup;
  int knots = kNotGiven, starts = kNotGiven, print_level = kNotGiven;
  std::optional<double> friction;
  std::string output = "out/study";
  int processes = 0;
  bool resume = false, retry_failed = false, overwrite = false;
  bool simulation_files = false, no_report = false;
};

struct StudyMergeArgs {
  std::string output;
  std::vector<std::string> inputs;
  std::string pareto;
  bool overwrite = false, no_report = false;
};

void printSummary(const files::StudyTable& table) {
  for (const study::SummaryLine& line : study::studySummaryLines(table))
    std::cout << fmt::format("{:<12}{}\n", line.label, line.text);
}

int runStudy(StudyArgs args) {
  if (args.knots != kNotGiven) args.setup.knots = args.knots;
  if (args.starts != kNotGiven) args.setup.starts = args.starts;
  if (args.print_level != kNotGiven) args.setup.print_level = args.print_level;
  args.setup.friction = args.friction;
  const study::StudyRequest request = study::prepareStudy(args.setup);
  const io::FolderLock claim = io::FolderLock::claim(args.output);
  study::StudyRunOptions options;
  options.output = args.output;
  options.existing = args.resume      ? study::ExistingSweep::Resume
                     : args.overwrite ? study::ExistingSweep::Overwrite
                                      : study::ExistingSweep::Refuse;
  options.retry_failed = args.retry_failed;
  options.simulation_files = args.simulation_files;
  options.processes = args.processes;
  options.stop = StopSignals::token();
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  files::StudyTable header;
  header.kind = study::toString(request.points.kind);
  header.parameters = request.points.names;
  options.on_plan = [&](const study::SweepPlan& plan) {
    if (args.resume && plan.finished > 0)
      std::cerr << fmt::format("resuming: {} of this shard's {} points already finished\n",
                               plan.finished, plan.shard_points);
    std::cout << fmt::format("study       {} of {} points over {}, shard {}/{}: {} to run{}\n",
                             header.kind, plan.values, fmt::join(header.parameters, ", "),
                             request.shard_index, request.shard_count, plan.to_run,
                             plan.workers > 1 ? fmt::format(" in {} processes", plan.workers)
                                              : std::string());
  };
  options.on_point = [&](const study::StudyProgress& p) {
    std::cerr << study::progressText(header, p, tty) << std::flush;
  };
  options.on_warning = [](const std::string& w) { std::cerr << "warning: " << w << "\n"; };
  const StopSignals signals;
  const study::StudyRun run = study::runStudy(request, options);
  if (tty) std::cerr << "\n";
  printSummary(run.table);
  std::cout << "results     " << (fs::path(args.output) / "study.csv").string() << "\n";
  if (!run.worker_failure.empty()) {
    std::cerr << "jumpopt: " << run.worker_failure
              << "; run the same command with --resume to solve its points\n";
    return 1;
  }
  if (run.interrupted) {
    std::cerr << fmt::format(
        "jumpopt: study interrupted by signal {}: {} of this shard's {} points left; run the "
        "same command with --resume to continue\n",
        StopSignals::signal(), run.left, run.plan.shard_points);
    return kExitInterrupted;
  }
  if (!args.no_report) writeReportFor(args.output, "");
  if (!run.table.rows.empty() && !run.anySolved()) {
    std::cerr << "jumpopt: no point of the study was solved (see the failed rows above)\n";
    return 1;
  }
  return 0;
}

int runStudyMerge(const StudyMergeArgs& args) {
  std::vector<fs::path> inputs(args.inputs.begin(), args.inputs.end());
  const io::FolderLock claim = io::FolderLock::claim(args.output);
  const files::StudyTable merged =
      study::mergeStudyFolders(args.output, inputs, args.overwrite, args.pareto);
  printSummary(merged);
  std::cout << "results     " << (fs::path(args.output) / "study.csv").string() << "\n";
  if (!args.no_report) writeReportFor(args.output, "");
  return 0;
}

void addRunOptions(CLI::App& cmd, StudyArgs& args) {
  study::StudySetup& setup = args.setup;
  cmd.add_option("task", setup.task_path, "Task file (YAML)");
  cmd.add_option("--vary", setup.varies,
                 "NAME=START:STOP:STEP or NAME=V1,V2,...: one axis of a grid (repeatable; the "
                 "names of `jumpopt sweep --vary`)");
  cmd.add_option("--sample", setup.sample, "N: a sample of N points of the --box");
  cmd.add_option("--box", setup.box, "NAME=LO:HI: one side of the sampled box (repeatable)");
  cmd.add_option("--seed", setup.seed, "Seed of the sample")->capture_default_str();
  cmd.add_option("--method", setup.method, "lhs (Latin hypercube) or sobol")->capture_default_str();
  cmd.add_option("--points", setup.points_file,
                 "FILE.csv: a header of parameter names, one row of values per point");
  cmd.add_option("--pareto", setup.pareto,
                 "COL1:max|min,COL2:max|min: mark the Pareto front of two study.csv columns, "
                 "e.g. simulated_apex:max,energy:min");
  cmd.add_option("-o,--output", args.output, "Output directory (created if missing)")
      ->capture_default_str();
  cmd.add_option("--shard", setup.shard, "i/n: run every n-th point starting at the i-th");
  cmd.add_option("--knots", args.knots, "Override the task's N");
  cmd.add_option("--set", setup.sets, "NAME=VALUE: hold a task parameter at a value (repeatable)");
  cmd.add_option("--motor-envelope", setup.motor_envelope, "paper or robot");
  cmd.add_option("--friction", args.friction, "Guide friction d_f on the body's z rail [N]");
  cmd.add_option("--starts", args.starts, "Multistart per point (default: the task file's)");
  cmd.add_option("--print-level", args.print_level, "IPOPT output level (0-12)");
  cmd.add_option("--processes", args.processes,
                 "Worker processes, each a contiguous block of the run order (0: one per core)");
  cmd.add_flag("--no-report", args.no_report, "Do not write report.html");
}

}  // namespace

void addStudyCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<StudyArgs>();
  auto merge = std::make_shared<StudyMergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "study", "Solve a task over a grid, a sample or a list of points of several parameters");
  addRunOptions(*cmd, *args);
  CLI::Option* resume = cmd->add_flag("--resume", args->resume, "Continue the study in OUTDIR");
  CLI::Option* retry = cmd->add_flag("--retry-failed", args->retry_failed,
                                     "With --resume: solve failed points again");
  CLI::Option* overwrite =
      cmd->add_flag("--overwrite", args->overwrite, "Discard an existing study in OUTDIR");
  CLI::Option* cold = cmd->add_flag("--cold", args->setup.cold, "No warm starts");
  CLI::Option* primal = cmd->add_flag("--primal-warm-start", args->setup.primal_only,
                                      "Warm-start from the trajectory only, not the multipliers");
  CLI::Option* no_verify =
      cmd->add_flag("--no-verify", args->setup.no_verify, "Skip the open-loop simulations");
  CLI::Option* simulation_files = cmd->add_flag("--simulation-files", args->simulation_files,
                                                "Also write each point's simulation files");
  resume->excludes(overwrite);
  retry->needs(resume);
  cold->excludes(primal);
  no_verify->excludes(simulation_files);
  cmd->require_subcommand(0, 1);

  CLI::App* merge_cmd = cmd->add_subcommand("merge", "Join the output folders of study shards");
  merge_cmd->add_option("out", merge->output, "Output directory of the merged study")->required();
  merge_cmd->add_option("dirs", merge->inputs, "Shard output directories")->required();
  merge_cmd->add_option("--pareto", merge->pareto,
                        "COL:max|min,COL:max|min (default: the shards')");
  merge_cmd->add_flag("--overwrite", merge->overwrite, "Replace an existing merged study in OUT");
  merge_cmd->add_flag("--no-report", merge->no_report, "Do not write report.html");
  merge_cmd->callback([merge, &action]() { action = [merge]() { return runStudyMerge(*merge); }; });

  cmd->callback([args, merge_cmd, &action]() {
    if (merge_cmd->parsed()) return;
    if (args->setup.task_path.empty()) throw CLI::RequiredError("task");
    // A parameter the study varies cannot also be held by --set.
    std::map<std::string, std::string> given;
    for (const std::string& vary : args->setup.varies) given[settingName(vary)] = "--vary " + vary;
    for (const std::string& side : args->setup.box) given[settingName(side)] = "--box " + side;
    checkSettings(args->setup.sets, "--set", given);
    action = [args]() { return runStudy(*args); };
  });
}

}  // namespace jumpopt::cli
