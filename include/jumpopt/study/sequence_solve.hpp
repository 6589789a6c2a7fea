#pragma once
/// @file
/// `jumpopt solve` on a task of two or more phases, as library calls (the CLI parses, calls and
/// prints): the task file's solver options, the result folder, the summary lines and the exit
/// code, so each can be tested without running the binary.
#include <filesystem>
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/solve_summary.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"

namespace jumpopt::study {

/// The task file's solver options (IPOPT with its `solver:` keys), its `starts` as
/// trajopt::sequenceFlightSpeeds(task, starts) and its `verification:` keys.
trajopt::SequenceSolveOptions sequenceSolveOptions(const TaskFile& file);

/// Writes a solved sequence's result folder `dir` (created if missing, claimed while written):
/// sequence.json, sequence_knots.csv (files/sequence_files.hpp) and robot.yaml (a copy of the
/// task's robot file, for the report's drawing).
void writeSequenceFolder(const std::filesystem::path& dir, const TaskFile& file,
                         const trajopt::SequenceResult& result);

/// The task and its transcription, the status, the objective, the distance, flight time, apex
/// and energy, the phases' durations, the multistart's count of converged starts and the
/// verification's verdict.
std::vector<SummaryLine> sequenceSummaryLines(const TaskFile& file,
                                              const trajopt::SequenceResult& result);

/// The exit code of a sequence's solve and, in `message`, what to say on stderr ("" for none):
/// 0 solved, 1 a failed solve, 3 a plan the simulation contradicts (0 with a warning when
/// `accept_unverified`), as for a single jump.
int sequenceExitCode(const trajopt::SequenceResult& result, bool accept_unverified,
                     std::string& message);

}  // namespace jumpopt::study
