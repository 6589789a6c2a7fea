#pragma once
// Multistart in worker processes (internal): Debian's MUMPS keeps its state in Fortran module
// variables, so IPOPT solves cannot run in threads of one process; the starts run in the one
// process pool (io/process_pool.hpp) that the sweep's blocks run in too, each start's
// SolveResult its message, as JSON.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "jumpopt/solve/result.hpp"

namespace jumpopt::trajopt::detail {

/// Runs solve(start) for every start in 0..starts−1, at most `processes` at a time, each in a
/// worker process that sends its SolveResult back. A child that throws, crashes or
/// is killed yields a result with status InternalError and a message that says so.
/// Call it from a single-threaded process state (fork copies only the calling thread).
std::vector<SolveResult> solveInChildProcesses(int starts, int processes,
                                               const std::function<SolveResult(int)>& solve);

/// The pool message of a SolveResult and back, exact to the bit (JSON with the shortest text of
/// every double; NaN and infinities as strings). Decoding throws for a malformed message.
std::string encodeSolveResult(const SolveResult& result);
SolveResult decodeSolveResult(std::string_view payload);

}  // namespace jumpopt::trajopt::detail
