#pragma once
/// @file
/// Changes of a task that a user states beside its file (the command line's --set, --friction,
/// --motor-envelope, --knots; a script's keyword arguments), with the task file's checks. Each
/// error is an InputError naming `option`, the place the value came from.
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"

namespace jumpopt::study {

/// `value` if lowest <= value <= highest (the task file's range for the same key, so that
/// `--knots 0` fails as `knots: 0` does), else an InputError naming `option`.
int checkedWholeNumber(const std::string& option, int value, int lowest, int highest);

/// Each NAME=VALUE in order, with the names and checks of a sweep parameter
/// (trajopt::applySweepParameter).
void applySettings(TaskFile& file, const std::vector<std::string>& settings,
                   const std::string& option);

/// The guide friction d_f of the body's z rail, with the checks of the sweep parameter
/// guide_friction (finite, >= 0, a z rail to have it).
void applyGuideFriction(TaskFile& file, double guide_friction, const std::string& option);

/// "paper" or "robot" (trajopt::MotorEnvelope); an empty text leaves the task's.
void applyMotorEnvelope(trajopt::JumpTask& task, const std::string& text,
                        const std::string& option);

}  // namespace jumpopt::study
