// `jumpopt solve TASK.yaml -o OUTDIR`: the trajectory optimizer, its open-loop verification in
// the simulator, and the result files (solution.json, knots.csv, torque.csv, simulation.*).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "jumpopt/files/solution_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/study/solve_summary.hpp"
#include "jumpopt/study/task_settings.hpp"
#include "jumpopt/study/verified_solve.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "option_conflicts.hpp"
#include "solve_sequence.hpp"

namespace jumpopt::cli {

namespace {

/// A plan the solver solved and the open-loop simulation contradicts (main.cpp has the others:
/// 0 success, 1 invalid input or a failed solve, 2 usage).
constexpr int kExitContradicted = 3;

struct SolveArgs {
  std::string task;
  std::string output = "out/solve";
  int starts = cli::kNotGiven;
  int threads = 0;
  int processes = 0;
  int knots = cli::kNotGiven;
  int order = cli::kNotGiven;
  std::string transcription;
  std::string scheme;
  std::string motor_envelope;
  std::optional<double> friction;
  std::vector<std::string> sets;  ///< --set NAME=VALUE, in order
  std::string warm_start;
  int print_level = cli::kNotGiven;
  bool no_verify = false;
  bool no_report = false;
  bool accept_unverified = false;
  bool mat = false;
};

/// The outcome on stderr (where the README says errors go; stdout has the summary) and as the
/// exit code: a failed solve 1, a contradicted plan kExitContradicted unless accepted.
int exitCode(const study::VerifiedSolve& solve, bool accept_unverified) {
  const trajopt::JumpSolution& s = solve.solution;
  if (!s.success()) {
    std::cerr << fmt::format("jumpopt: error: the solve failed: {} ({}){}\n", solve.statusText(),
                             s.result.solver_status,
                             s.result.message.empty() ? "" : ": " + s.result.message);
    return 1;
  }
  if (!solve.contradicted()) return 0;
  const std::string reason = s.verification.reason;
  if (accept_unverified) {
    std::cerr << "jumpopt: warning: the open-loop simulation contradicts the plan (" << reason
              << "); accepted (--accept-unverified)\n";
    return 0;
  }
  std::cerr << "jumpopt: error: the open-loop simulation contradicts the plan: " << reason
            << " (pass --accept-unverified to accept it)\n";
  return kExitContradicted;
}

int runSolve(const SolveArgs& args) {
  TaskFile file = loadTaskFile(args.task);
  trajopt::JumpTask& task = file.task;
  if (args.knots != cli::kNotGiven)
    task.knots = study::checkedWholeNumber("--knots", args.knots, 2, 2000);
  // A sequence (issue 21): --knots is every phase's N.
  if (args.knots != cli::kNotGiven)
    for (trajopt::ContactPhase& phase : task.phases) phase.knots = task.knots;
  if (args.order != cli::kNotGiven)
    task.order = study::checkedWholeNumber("--order", args.order, 0, 2000);
  if (!args.transcription.empty()) {
    const auto transcription = trajopt::transcriptionFromName(args.transcription);
    if (!transcription)
      throw InputError("--transcription", "",
                       "expected " + trajopt::namesText(trajopt::kTranscriptionNames));
    task.transcription = *transcription;
  }
  if (!args.scheme.empty()) {
    const auto scheme = trajopt::schemeFromName(args.scheme);
    if (!scheme)
      throw InputError("--scheme", "", "expected " + trajopt::namesText(trajopt::kSchemeNames));
    task.scheme = *scheme;
  }
  study::applyMotorEnvelope(task, args.motor_envelope, "--motor-envelope");
  if (args.friction) study::applyGuideFriction(file, *args.friction, "--friction");
  study::applySettings(file, args.sets, "--set");
  if (task.isSequence())
    return runSequenceSolve(file,
                            {args.output, args.starts, args.print_level, args.warm_start, args.mat,
                             args.no_report, args.no_verify, args.accept_unverified});
  study::VerifiedSolveOptions verified = study::optionsFor(file);
  trajopt::JumpSolveOptions& options = verified.solve;
  if (args.print_level != cli::kNotGiven)
    options.solver.print_level =
        study::checkedWholeNumber("--print-level", args.print_level, 0, 12);
  if (args.starts != cli::kNotGiven)
    options.starts = study::checkedWholeNumber("--starts", args.starts, 1, 10000);
  options.threads = study::checkedWholeNumber("--threads", args.threads, 0, 1024);
  if (study::checkedWholeNumber("--processes", args.processes, 0, 1024) > 0)
    options.processes = args.processes;
  options.verify = !args.no_verify;
  if (!args.warm_start.empty()) options.warm_start = files::readWarmStart(args.warm_start, task);

  // Claimed before the solve, so that a second run into the same folder fails at once rather
  // than after minutes of solving (the library's writer claims it again, re-entrantly).
  const std::filesystem::path dir(args.output);
  const io::FolderLock claim = io::FolderLock::claim(dir);
  const study::VerifiedSolve solve = study::solveVerified(file, verified, args.task);
  study::writeSolutionFolder(dir, file, solve);

  for (const study::SummaryLine& line : study::summaryLines(file, solve))
    std::cout << fmt::format("{:<12}{}\n", line.label, line.text);
  if (solve.has_design)
    std::cout << "robot       " << (dir / "robot.yaml").string() << " (the optimized design)\n";
  std::cout << "results     " << (dir / "solution.json").string() << "\n";
  if (!args.no_report) writeReportFor(dir.string(), "");
  if (args.mat) writeMatFor(dir.string());
  return exitCode(solve, args.accept_unverified);
}

}  // namespace

void addSolveCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "solve", "Optimize a jump (direct collocation on IPOPT) and verify it by simulation");
  cmd->add_option("task", args->task, "Task file (YAML)")->required();
  cmd->add_option("-o,--output", args->output, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_option("--starts", args->starts,
                  "Multistart: solve from K perturbed guesses, keep the best");
  CLI::Option* processes = cmd->add_option(
      "--processes", args->processes,
      "Worker processes for the starts, solved side by side (0: one per core; 1: in "
      "this process, see --threads)");
  CLI::Option* threads =
      cmd->add_option("--threads", args->threads,
                      "With --processes 1: worker threads for the starts' guesses (0: all cores)");
  CLI::Option* knots = cmd->add_option("--knots", args->knots, "Override the task's N");
  CLI::Option* order = cmd->add_option("--order", args->order, "Override the task's S");
  cmd->add_option("--transcription", args->transcription,
                  trajopt::namesText(trajopt::kTranscriptionNames));
  cmd->add_option("--scheme", args->scheme,
                  trajopt::namesText(trajopt::kSchemeNames) + " (with transcription acceleration)");
  CLI::Option* friction =
      cmd->add_option("--friction", args->friction, "Guide friction d_f on the body's z rail [N]");
  cmd->add_option(
      "--set", args->sets,
      "NAME=VALUE: hold a task parameter at a value (the names of sweep --vary; repeatable)");
  cmd->add_option(
      "--motor-envelope", args->motor_envelope,
      "paper (eq. 17: braking limited like driving) or robot (each motor's braking, as simulated)");
  cmd->add_option("--warm-start", args->warm_start,
                  "Start from a previous solution.json (a sequence: its sequence.json)");
  cmd->add_option("--print-level", args->print_level, "IPOPT output level (0-12)");
  cmd->add_flag("--no-verify", args->no_verify, "Skip the open-loop simulation");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html");
  cmd->add_flag("--accept-unverified", args->accept_unverified,
                "Exit 0 for a plan the open-loop simulation contradicts (else exit code 3)");
  addMatFlag(*cmd, args->mat, "Also write OUTDIR/solution.mat");
  threads->needs(processes);
  cmd->callback([args, threads, knots, order, friction, &action]() {
    // --threads is for the starts' guesses in this process: other --processes ignore it.
    if (threads->count() > 0 && args->processes != 1)
      throw CLI::ValidationError("--threads", "needs --processes 1 (got --processes " +
                                                  std::to_string(args->processes) + ")");
    std::map<std::string, std::string> given;
    if (knots->count() > 0) given["knots"] = "--knots";
    if (order->count() > 0) given["order"] = "--order";
    if (friction->count() > 0) given["guide_friction"] = "--friction";
    checkSettings(args->sets, "--set", given);
    action = [args]() { return runSolve(*args); };
  });
}

}  // namespace jumpopt::cli
