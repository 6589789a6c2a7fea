#include "ipopt_process.hpp"

#include <sys/resource.h>

#include <chrono>
#include <mutex>

#include <coin/IpUtils.hpp>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace jumpopt::ipopt_process {
namespace {

/// MUMPS allocates its factorization workspace afresh at every factorization (one to a few MB
/// on the gait's KKT systems). glibc serves such blocks with mmap, or trims them off the top of
/// the heap on free, so every factorization page-faulted its workspace in again: 154 000 minor
/// faults, 1.3 s of 4.7 s in the kernel, for ten gait solves (bench/README.md).
/// Raising the mmap and trim thresholds to glibc's own dynamic maximum (32 MB) keeps those
/// blocks in the heap for reuse; the process keeps at most 64 MB it has freed.
void keepSolverWorkspaceInTheHeap() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

/// The last kernel reading of this thread, and when (monotonic clock) it was taken.
struct CoarseUsage {
  double user = 0.0;
  double system = 0.0;
  std::chrono::steady_clock::time_point read_at{};
  bool valid = false;
  ClockCounts counts;
};

CoarseUsage& usageOfThisThread() {
  thread_local CoarseUsage usage;
  return usage;
}

const CoarseUsage& refreshedUsage() {
  CoarseUsage& usage = usageOfThisThread();
  ++usage.counts.requests;
  const auto now = std::chrono::steady_clock::now();  // vDSO: no system call
  if (!usage.valid ||
      std::chrono::duration<double>(now - usage.read_at).count() >= kClockRefreshSeconds) {
    rusage r{};
    getrusage(RUSAGE_SELF, &r);
    usage.user = seconds(r.ru_utime);
    usage.system = seconds(r.ru_stime);
    usage.read_at = now;
    usage.valid = true;
    ++usage.counts.kernel_reads;
  }
  return usage;
}

}  // namespace

void prepare() {
  static std::once_flag once;
  std::call_once(once, keepSolverWorkspaceInTheHeap);
}

ClockCounts clockCounts() { return usageOfThisThread().counts; }

}  // namespace jumpopt::ipopt_process

// IPOPT 3.11 times each of its tasks (every callback, every linear solve, every phase of an
// iteration: about 240 timed tasks in the paper's N = 15 solve) by calling Ipopt::CpuTime() and
// Ipopt::SysTime() at the task's start and end. Each is a getrusage system call: 984 calls in
// that solve, whose time fell by 11 % without them (bench/README.md). IPOPT 3.14 stopped
// collecting these statistics by default for that reason; Debian 12 ships 3.11.9, where they
// cannot be switched off. This library never reads them, and IPOPT uses the CPU time otherwise
// only for its max_cpu_time limit (not set by this library; the wall-time limit is its own).
//
// These two definitions replace IPOPT's: libipopt.so calls them through its procedure linkage
// table, and a definition in the executable takes precedence over the shared library's (ELF
// symbol interposition). They read the kernel at most once a millisecond of wall time per thread
// and serve the last reading in between, so a total CPU time is still right to a millisecond.
// They are in this file, which ipopt_solver.cpp needs for prepare(), so that every program that
// links the adapter gets them. WallclockTime() is left alone: it is a vDSO call already.
namespace Ipopt {

Number CpuTime() { return jumpopt::ipopt_process::refreshedUsage().user; }

Number SysTime() { return jumpopt::ipopt_process::refreshedUsage().system; }

}  // namespace Ipopt
