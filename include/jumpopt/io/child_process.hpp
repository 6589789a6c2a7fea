#pragma once
/// @file
/// The plumbing shared by the work that runs in forked child processes (the multistart's starts,
/// the sweep's workers): IPOPT with Debian's MUMPS solves one problem at a time per process.

#include <sys/types.h>

#include <string>
#include <string_view>

namespace jumpopt::io {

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
