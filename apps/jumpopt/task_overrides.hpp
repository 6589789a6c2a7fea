#pragma once
// The command line's `--set NAME=VALUE` overrides of a task, shared by `solve` and `sweep`.

#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"

namespace jumpopt::cli {

/// Applies each NAME=VALUE in order, with the names and checks of a sweep parameter
/// (trajopt::applySweepParameter). Errors are InputError naming `--set`.
void applySettings(TaskFile& file, const std::vector<std::string>& settings);

}  // namespace jumpopt::cli
