#pragma once
// Multistart in child processes (internal): Debian's MUMPS keeps its state in Fortran module
// variables, so IPOPT solves cannot run in threads of one process; forked children each have
// their own copy and solve side by side.
#include <functional>
#include <string>
#include <vector>

#include "jumpopt/solve/result.hpp"

namespace jumpopt::trajopt::detail {

/// Runs solve(start) for every start in 0..starts−1, at most `processes` at a time, each in a
/// forked child that sends its SolveResult back through a pipe. A child that throws, crashes or
/// is killed yields a result with status InternalError and a message that says so.
/// Call it from a single-threaded process state (fork copies only the calling thread).
std::vector<SolveResult> solveInChildProcesses(int starts, int processes,
                                               const std::function<SolveResult(int)>& solve);

}  // namespace jumpopt::trajopt::detail
