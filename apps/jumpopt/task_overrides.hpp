#pragma once
// The command line's overrides of a task shared by `solve` and `sweep`: `--set NAME=VALUE` and
// `--motor-envelope`.

#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"

namespace jumpopt::cli {

/// Applies each NAME=VALUE in order, with the names and checks of a sweep parameter
/// (trajopt::applySweepParameter). Errors are InputError naming `--set`.
void applySettings(TaskFile& file, const std::vector<std::string>& settings);

/// `--motor-envelope paper|robot` (trajopt::MotorEnvelope); an empty text leaves the task's.
/// Other text is an InputError naming `--motor-envelope`.
void applyMotorEnvelope(trajopt::JumpTask& task, const std::string& text);

}  // namespace jumpopt::cli
