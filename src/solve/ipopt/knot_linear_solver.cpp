// The knot solver's hook into IPOPT: its MA27 entry points handed to IPOPT's HSL loader.
#include <cstdlib>
#include <cstring>
#include <mutex>

#include <HSLLoader.h>

#include "ipopt_internal.hpp"
#include "ma27_entry.hpp"

namespace jumpopt::ipopt_internal {

LinearSolver effectiveLinearSolver(LinearSolver requested) {
  const char* forced = std::getenv("JUMPOPT_LINEAR_SOLVER");
  if (forced && (std::strcmp(forced, "knot") == 0 || std::strcmp(forced, "knot-only") == 0))
    return LinearSolver::Knot;
  if (forced && std::strcmp(forced, "mumps") == 0) return LinearSolver::Mumps;
  return requested;
}

bool knotFallbackDisabled() {
  const char* forced = std::getenv("JUMPOPT_LINEAR_SOLVER");
  return forced && std::strcmp(forced, "knot-only") == 0;
}

void serveKnotSolverAsMa27() {
  // Once a process: IPOPT's loader keeps the pointers; `linear_solver ma27` then reaches them.
  static std::once_flag once;
  std::call_once(once, [] {
    LSL_setMA27(jumpopt_kkt_ma27ad, jumpopt_kkt_ma27bd, jumpopt_kkt_ma27cd, jumpopt_kkt_ma27id);
  });
}

}  // namespace jumpopt::ipopt_internal
