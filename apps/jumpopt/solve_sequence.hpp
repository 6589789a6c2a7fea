#pragma once
// `jumpopt solve` on a sequence task (solve_sequence.cpp); solve_command.cpp dispatches to it.
#include <string>

#include "jumpopt/io/task_file.hpp"

namespace jumpopt::cli {

/// The solve flags a sequence reads (the others are refused or do not apply).
struct SequenceSolveArgs {
  std::string output;
  int starts = 0;          ///< kNotGiven: the task file's
  int print_level = 0;     ///< kNotGiven: the task file's
  std::string warm_start;  ///< --warm-start: a previous sequence.json, "" none
  bool mat = false;
  bool no_report = false;
  bool no_verify = false;
  bool accept_unverified = false;
};

/// Solves `file`'s sequence, writes its folder and report, prints the summary; the exit code.
int runSequenceSolve(const TaskFile& file, const SequenceSolveArgs& args);

}  // namespace jumpopt::cli
