#pragma once
/// @file
/// Solver-independent options of an NLP solve: what any solver behind NlpSolver
/// (nlp_solver.hpp) is asked to do. A solver's own settings live with its adapter (IPOPT's:
/// ipopt_options.hpp), and so does how these map onto its options (ipopt_solver.hpp).

#include <limits>

#include <Eigen/Core>

namespace jumpopt {

/// How second derivatives are obtained.
enum class HessianMode {
  Exact,         ///< the problem's hessianValues() (requires NlpProblem::hasExactHessian())
  LimitedMemory  ///< a limited-memory quasi-Newton (L-BFGS) approximation
};

struct SolverOptions {
  /// Convergence tolerance on the scaled optimality (KKT) error.
  double tolerance = 1e-8;
  /// Tolerance at which a solve that stalls is accepted as SolveStatus::AcceptableLevel.
  double acceptable_tolerance = 1e-6;
  /// Largest absolute constraint violation of a converged point. Also the threshold below which
  /// a point counts as feasible when the best point is tracked.
  double constraint_tolerance = 1e-4;
  int max_iterations = 3000;
  /// Wall-clock limit of one solve [s]; infinity for none. Checked once per iteration.
  double max_wall_time = std::numeric_limits<double>::infinity();
  /// Solver output on stdout: 0 (none, default) to 12 (everything); 5 prints one line per
  /// iteration. The solver banner is never printed.
  int print_level = 0;
  HessianMode hessian = HessianMode::Exact;

  /// Start from the problem's initial point together with the multipliers below: a warm start
  /// near a previous optimum, which the solver should leave as little as it can. Empty
  /// multiplier vectors are taken as zeros.
  bool warm_start = false;
  Eigen::VectorXd warm_start_lambda;   ///< constraint multipliers, size m (or empty)
  Eigen::VectorXd warm_start_z_lower;  ///< lower-bound multipliers, size n (or empty)
  Eigen::VectorXd warm_start_z_upper;  ///< upper-bound multipliers, size n (or empty)
  /// The problem's initial point is a previous solution (of this or a neighbouring problem)
  /// given without its multipliers, so it sits on the bounds active there: a solver whose start
  /// depends on how close the point is starts accordingly. Set by the trajectory optimizer for
  /// its warm start; ignored when `warm_start` is set.
  bool primal_warm_start = false;
};

}  // namespace jumpopt
