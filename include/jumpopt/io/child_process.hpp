#pragma once
/// @file
/// The plumbing shared by the work that runs in forked child processes (the multistart's starts,
/// the sweep's workers): IPOPT with Debian's MUMPS solves one problem at a time per process.

#include <sys/types.h>

#include <functional>
#include <string>
#include <string_view>

namespace jumpopt::io {

/// A forked child and the read end of the pipe it writes to.
struct ChildPipe {
  pid_t pid = -1;
  int fd = -1;
};

/// Forks a child that runs `body(write_fd)` and leaves with its return value as exit code (5 if
/// it throws) through _exit, so that none of this process's exit handlers run twice; stdout and
/// stderr are flushed first so that the child cannot print this process's pending output again.
/// The child dies with this process (PR_SET_PDEATHSIG; note that Linux sends it when the thread
/// that forked ends, so callers wait for their children before returning). Throws
/// std::runtime_error naming the failed call ("pipe: ...", "fork: ...").
ChildPipe forkWithPipe(const std::function<int(int write_fd)>& body);

/// Writes all of `bytes` to `fd`, retrying interrupted and short writes; false if the reader is
/// gone (or another write error).
bool writeAll(int fd, std::string_view bytes);

/// Reads `fd` to its end (retrying interrupted reads).
std::string readAll(int fd);

/// Waits for the child `pid` (retrying on EINTR) and returns its wait status.
int waitForExit(pid_t pid);

/// Whether the wait status is a normal exit with code 0.
bool exitedCleanly(int status);

/// "exited with code 5" or "was killed by signal 6 (Aborted)".
std::string describeExit(int status);

}  // namespace jumpopt::io
