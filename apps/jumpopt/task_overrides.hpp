#pragma once
// The command line's overrides of a task shared by `solve` and `sweep`: `--set NAME=VALUE` and
// `--motor-envelope`.

#include <limits>
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"

namespace jumpopt::cli {

/// Applies each NAME=VALUE in order, with the names and checks of a sweep parameter
/// (trajopt::applySweepParameter). Errors are InputError naming `--set`.
void applySettings(TaskFile& file, const std::vector<std::string>& settings);

/// `--friction D_F`: the guide friction with the checks of the sweep parameter guide_friction
/// (finite, >= 0, a z rail to have it); errors are InputError naming `--friction`.
void applyFriction(TaskFile& file, double guide_friction);

/// The value of a whole-number option that was not given (its default).
inline constexpr int kNotGiven = std::numeric_limits<int>::min();

/// `value` if lowest <= value <= highest, else an InputError naming `option` (the same ranges
/// as the task file's keys, so that `--knots 0` fails as `knots: 0` does).
int wholeNumberOption(const std::string& option, int value, int lowest, int highest);

/// `--motor-envelope paper|robot` (trajopt::MotorEnvelope); an empty text leaves the task's.
/// Other text is an InputError naming `--motor-envelope`.
void applyMotorEnvelope(trajopt::JumpTask& task, const std::string& text);

}  // namespace jumpopt::cli
