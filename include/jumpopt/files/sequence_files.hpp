#pragma once
/// @file
/// A solved contact sequence's result files, the one writer of each: sequence.json
/// (kSequenceJson) and sequence_knots.csv (kSequenceKnotsCsv). Their readers are
/// files/sequence_data.hpp; docs/formats.md documents both. Every number is written with 17
/// significant digits (nlohmann's shortest round-trip form in the JSON), so a reader gets back
/// exactly the doubles of the plan.
#include <filesystem>
#include <string>

#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/trajopt/jump_task.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"

namespace jumpopt::files {

/// What a sequence's NLP minimizes, its terms with their weights joined by " + ", e.g.
/// "-(body x at the last knot) [m] + 0.0001 x (sum of squared torque coefficients)".
std::string sequenceObjectiveName(const trajopt::JumpTask& task);

/// sequence.json's text.
std::string sequenceJsonText(const trajopt::JumpTask& task, const trajopt::SequenceResult& result);
/// sequence_knots.csv's text.
std::string sequenceKnotsCsv(const trajopt::JumpTask& task, const trajopt::SequencePlan& plan);

/// Writes DIR/sequence.json and DIR/sequence_knots.csv, each atomically. DIR must exist.
void writeSequenceFiles(const std::filesystem::path& dir, const trajopt::JumpTask& task,
                        const trajopt::SequenceResult& result);

/// A previous sequence.json as a warm start for `task` (SequenceSolveOptions::warm_start): read
/// by readSequenceJson (its checks of a file from anyone), then its robot's coordinates and
/// actuators, its phases' feet and knot counts must be the task's, and every q, q̇ and τ finite.
/// Throws InputError naming the file and the field that does not fit.
trajopt::SequencePlan readSequenceWarmStart(const std::filesystem::path& file,
                                            const trajopt::JumpTask& task);

}  // namespace jumpopt::files
