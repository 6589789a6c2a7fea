#pragma once
/// @file
/// The one pool of worker processes that the multistart's starts and the sweep's blocks run in:
/// IPOPT with Debian's MUMPS keeps its state in Fortran module variables, so solves cannot run
/// side by side in threads of one process; forked workers each have their own copy.
///
/// Wire format (one for every user): a worker sends any number of messages to the parent
/// through its pipe, each framed as "<decimal length>\n<payload bytes>"; the payload is the
/// user's text (a JSON document for the multistart's SolveResult and the sweep's rows).
#include <atomic>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace jumpopt::io {

/// Asks long work to stop after the piece it is on. It reads a flag that a signal handler may
/// set (std::atomic<bool> is lock-free here) or another thread; a default token never stops.
class StopToken {
 public:
  StopToken() = default;
  explicit StopToken(const std::atomic<bool>* flag) : flag_(flag) {}
  bool requested() const;

 private:
  const std::atomic<bool>* flag_ = nullptr;
};

/// What a worker's job gets to send messages to the parent with; false once the parent has
/// stopped reading (the job should then end).
using SendMessage = std::function<bool(std::string_view payload)>;

struct ProcessPoolJobs {
  int count = 0;         ///< jobs 0 .. count − 1, one worker process each
  int max_parallel = 1;  ///< workers alive at once (>= 1)
  /// Runs in the worker for job j; returns its exit code (0: done). An exception becomes exit
  /// code 5. `stop` is requested when the parent passed on a stop (SIGTERM to the worker).
  std::function<int(int job, const SendMessage& send, const StopToken& stop)> run;
  /// Runs in the parent for every message, in the order each worker sent them.
  std::function<void(int job, std::string_view payload)> receive;
};

/// Runs the jobs; a stop requested on `stop` is passed on to the running workers (SIGTERM), and
/// jobs not yet started are not started. Returns, per job, what went wrong with its worker
/// (empty when it exited cleanly, or was never started because of a stop): a crash, a kill, a
/// non-zero exit, a failed fork. Workers die with this process. Call it from a
/// single-threaded process state (fork copies only the calling thread).
std::vector<std::string> runInWorkerProcesses(const ProcessPoolJobs& jobs,
                                              const StopToken& stop = {});

/// One message's frame ("<length>\n<payload>"), and the complete frames at the front of
/// `buffer` taken out of it (for tests of the wire format; the pool uses them).
std::string frameMessage(std::string_view payload);
std::vector<std::string> takeFrames(std::string& buffer);

}  // namespace jumpopt::io
