#pragma once
/// @file
/// The interface through which the trajectory optimizer (and any other caller that should not
/// depend on one solver) solves an NlpProblem. The IPOPT adapter implements it
/// (IpoptNlpSolver, ipopt_solver.hpp).

#include "jumpopt/solve/nlp.hpp"
#include "jumpopt/solve/result.hpp"
#include "jumpopt/solve/solver_options.hpp"

namespace jumpopt {

/// A solver of NlpProblems, configured with its own options at construction. Immutable once
/// built, so one object may be shared (std::shared_ptr<const NlpSolver>) by copies of the
/// options that carry it, by threads and by forked processes.
class NlpSolver {
 public:
  virtual ~NlpSolver() = default;

  /// Solves `problem` from its initial point as `options` ask (warm-started if
  /// SolverOptions::warm_start or primal_warm_start says so). Never throws for solver or
  /// callback failures: they are reported in the result. Calls problem.finalizeSolution(result)
  /// before returning. Safe to call from several threads at once, each with its own problem.
  virtual SolveResult solve(NlpProblem& problem, const SolverOptions& options) const = 0;
};

}  // namespace jumpopt
