#pragma once
// The CLI's subcommands. Each add*Commands() registers its CLI11 subcommands on the application;
// when one of them is chosen on the command line, its parse callback stores the work to do in
// `action`, which main() runs after parsing (so that every error of the work itself is reported
// the same way, with exit code 1). A new subcommand family (simulate, solve, search, sweep,
// report) goes in its own file with its own add*Commands().

#include <functional>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>

namespace jumpopt::cli {

/// The value of a whole-number option that was not given (its default).
inline constexpr int kNotGiven = std::numeric_limits<int>::min();

/// The work of the chosen subcommand; returns the process exit code.
using Action = std::function<int()>;

/// `jumpopt model describe ROBOT.yaml` and `jumpopt model check ROBOT.yaml`.
void addModelCommands(CLI::App& app, Action& action);

/// `jumpopt model export ROBOT.yaml --mjcf -o FILE` (model_export_command.cpp).
void addModelExportCommand(CLI::App& model, Action& action);

/// `jumpopt validate OUTDIR --engine mujoco`: a solution replayed in MuJoCo (validate_command.cpp).
void addValidateCommand(CLI::App& app, Action& action);

/// `jumpopt simulate ROBOT.yaml ...`: one forward simulation (simulate_command.cpp).
void addSimulateCommand(CLI::App& app, Action& action);

/// `jumpopt search ROBOT.yaml ...`: the max-torque grid search over (p, z1) (search_command.cpp).
void addSearchCommand(CLI::App& app, Action& action);

/// `jumpopt report DIR`: the HTML report of a result folder (report_command.cpp).
void addReportCommand(CLI::App& app, Action& action);

/// `jumpopt solve TASK.yaml ...`: the trajectory optimizer (solve_command.cpp).
void addSolveCommand(CLI::App& app, Action& action);

/// `jumpopt sweep TASK.yaml --vary NAME=...` and `jumpopt sweep merge OUT DIR...`: parameter
/// sweeps (sweep_command.cpp).
void addSweepCommand(CLI::App& app, Action& action);

/// `jumpopt study TASK.yaml --vary A=... --vary B=...` (or --sample, --points) and `jumpopt
/// study merge OUT DIR...`: design studies over several parameters (study_command.cpp).
void addStudyCommand(CLI::App& app, Action& action);

/// `jumpopt export DIR --mat`: solution.mat / sweep.mat beside a folder's results
/// (export_command.cpp).
void addExportCommand(CLI::App& app, Action& action);

/// Adds the --mat flag (`what`: the files it writes) to `cmd`; in a build without matio the
/// flag is refused while parsing, with a message saying what to install.
CLI::Option* addMatFlag(CLI::App& cmd, bool& mat, const std::string& what);

/// Writes DIR/solution.mat and/or DIR/sweep.mat from the folder's files and prints their paths.
/// Throws InputError for a folder without results, std::runtime_error without matio.
void writeMatFor(const std::string& dir);

/// Writes `text` to `path` atomically (and says so on stderr), or to stdout for "" or "-".
void writeOrPrint(const std::string& path, const std::string& text);

/// Writes DIR/report.html for a command that produced results there (robot: the robot file, or
/// empty for DIR/robot.yaml); prints its path. Throws as report::writeReport() does.
int writeReportFor(const std::string& dir, const std::string& robot = "");

}  // namespace jumpopt::cli
