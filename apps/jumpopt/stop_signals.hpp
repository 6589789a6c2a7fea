#pragma once
// SIGINT and SIGTERM while a sweep or a design study runs: the first asks the run to stop after
// its current point, through an io::StopToken; the handler then restores the default action, so
// a second signal ends the process at once (which loses nothing either: every file is written
// atomically).
#include "jumpopt/io/process_pool.hpp"

namespace jumpopt::cli {

/// Installs the handlers for its lifetime (one at a time in a process) and clears the request.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// Requested once a signal has come (a token may be made before the handlers are installed).
  static io::StopToken token();
  /// The signal that asked to stop, 0 if none has.
  static int signal();
};

}  // namespace jumpopt::cli
