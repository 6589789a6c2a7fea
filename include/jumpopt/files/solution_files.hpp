#pragma once
/// @file
/// The optimizer's result files, written by every verified solve and every sweep point:
/// solution.json (format kSolutionJson; its reader is files/solution_data.hpp, which
/// readWarmStart builds on), knots.csv, midpoints.csv, torque.csv and the verification's
/// simulation.*.

#include <filesystem>
#include <string>

#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt::files {

/// "solved" or the SolveStatus name.
std::string statusWord(const SolveResult& result);

/// What the task's NLP minimizes, as solution.json's summary.objective_name says it: its terms
/// with their weights (a weight of 1 unwritten), joined by " + ", e.g. "-(body apex), eq. (11)",
/// "mechanical energy [J], eq. (13) + 1e-06 x (sum of squared torque coefficients)".
std::string objectiveName(const trajopt::JumpTask& task);

/// solution.json's text.
std::string solutionJsonText(const TaskFile& file, const trajopt::JumpSolution& solution);
std::string knotsCsv(const TaskFile& file, const trajopt::JumpTrajectory& trajectory);
/// Hermite–Simpson: the same columns at the intervals' midpoints (midpoints.csv); "" otherwise.
std::string midpointsCsv(const TaskFile& file, const trajopt::JumpTrajectory& trajectory);
/// τ's polynomial coefficients (only meaningful when the trajectory has them).
std::string torqueCsv(const TaskFile& file, const trajopt::JumpTrajectory& trajectory);

/// Writes DIR/solution.json, DIR/knots.csv, DIR/midpoints.csv (Hermite–Simpson only),
/// DIR/torque.csv (polynomial τ only) and, when the verification ran and `simulation` is true,
/// DIR/simulation.{json,csv} (about 0.5 MB); each file atomically. DIR must exist.
void writeSolutionFiles(const std::filesystem::path& dir, const TaskFile& file,
                        const trajopt::JumpSolution& solution, bool simulation = true);

/// A previous solution.json as a warm start for `task` (its robot and stance must match).
/// Throws InputError naming the file.
trajopt::JumpTrajectory readWarmStart(const std::string& path, const trajopt::JumpTask& task);

}  // namespace jumpopt::files
