#pragma once
/// @file
/// Process-wide settings that Debian 12's IPOPT 3.11 and MUMPS 5.5 need to run fast on this
/// library's small problems. Internal to the IPOPT adapter.

#include <cstdint>

namespace jumpopt::ipopt_process {

/// Applies the settings once per process (later calls do nothing): see ipopt_process.cpp.
void prepare();

/// How many times IPOPT's timers have read the process's CPU time from the kernel (getrusage)
/// in this thread, and how many readings it asked for: the coarse clock serves most of them from
/// its last reading. A test checks through these that IPOPT calls this library's clock.
struct ClockCounts {
  std::int64_t requests = 0;
  std::int64_t kernel_reads = 0;
};
ClockCounts clockCounts();

/// How old, in wall-clock seconds, a served CPU time may be.
inline constexpr double kClockRefreshSeconds = 1e-3;

}  // namespace jumpopt::ipopt_process
