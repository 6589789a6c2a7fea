#pragma once
/// @file
/// Options of an NLP solve. The named fields cover what jumpopt tunes; anything else reaches the
/// solver unchanged through the passthrough maps (IPOPT option names), which are applied last and
/// so override the named fields.

#include <limits>
#include <map>
#include <string>

#include <Eigen/Core>

namespace jumpopt {

/// How second derivatives are obtained.
enum class HessianMode {
  Exact,         ///< the problem's hessianValues() (requires NlpProblem::hasExactHessian())
  LimitedMemory  ///< a limited-memory quasi-Newton (L-BFGS) approximation
};

/// How the barrier parameter is updated (IPOPT's mu_strategy).
enum class MuStrategy {
  Monotone,  ///< Fiacco-McCormick: decrease mu once each barrier problem is solved (default)
  Adaptive   ///< choose mu in every iteration (often fewer iterations on hard problems)
};

struct SolverOptions {
  /// Convergence tolerance on the scaled KKT error (IPOPT tol).
  double tolerance = 1e-8;
  /// Tolerance at which a solve that stalls is accepted as AcceptableLevel (IPOPT acceptable_tol).
  double acceptable_tolerance = 1e-6;
  /// Largest absolute constraint violation of a converged point (IPOPT constr_viol_tol). Also the
  /// threshold below which a point counts as feasible when the best point is tracked.
  double constraint_tolerance = 1e-4;
  int max_iterations = 3000;
  /// Wall-clock limit of one solve [s]; infinity for none. Checked once per iteration.
  double max_wall_time = std::numeric_limits<double>::infinity();
  /// Solver output on stdout: 0 (none, default) to 12 (everything); 5 prints one line per
  /// iteration. The solver banner is never printed.
  int print_level = 0;
  HessianMode hessian = HessianMode::Exact;
  MuStrategy mu_strategy = MuStrategy::Monotone;
  /// Initial barrier parameter of a cold start (IPOPT mu_init). IPOPT's 0.1 suits a rough guess;
  /// a guess already near the optimum (e.g. the simulated maximum-torque push of a max-height
  /// task) converges in fewer iterations from 1e-3, because a large mu first pushes the iterate
  /// away from the active bounds it already sits on.
  double mu_init = 0.1;
  /// Initial barrier parameter when the problem's initial point is a previous solution given
  /// without its multipliers (jumpopt solve --warm-start, a sweep with --primal-warm-start). The
  /// cold start's mu_init would first push such a point away from the bounds it sits on. On the
  /// shipped tasks, from their own solutions or from a neighbouring task's (another mass,
  /// friction, slope, gear ratio, d_f or goal height), 1e-4 took fewer iterations than the cold
  /// mu_init in 14 of 15 cases, e.g. the gait 16 against 44 (bench/README.md, "Warm starts from a
  /// previous solution"). Used by the trajectory optimizer, not by IpoptSolver itself.
  double primal_warm_start_mu_init = 1e-4;
  /// Scaling of the KKT matrices inside MUMPS (its permuting scaling and row/column scaling,
  /// IPOPT mumps_permuting_scaling / mumps_scaling). Off by default: see applyOptions().
  bool linear_solver_scaling = false;

  /// Start from the problem's initial point together with the multipliers below, with a small
  /// initial barrier parameter and small bound pushes (IPOPT warm_start_init_point). Empty
  /// multiplier vectors are taken as zeros. IpoptSolver::resolve() warm-starts from its last
  /// result regardless of this flag.
  bool warm_start = false;
  Eigen::VectorXd warm_start_lambda;   ///< constraint multipliers, size m (or empty)
  Eigen::VectorXd warm_start_z_lower;  ///< lower-bound multipliers, size n (or empty)
  Eigen::VectorXd warm_start_z_upper;  ///< upper-bound multipliers, size n (or empty)
  /// Initial barrier parameter of a warm start (IPOPT mu_init).
  double warm_start_mu_init = 1e-6;
  /// Bound push and fraction of a warm start (all of IPOPT's warm_start_*_push / _frac).
  double warm_start_bound_push = 1e-9;

  /// Passthrough options by IPOPT name, for example {"linear_solver", "mumps"},
  /// {"max_cpu_time", 10.0}, {"acceptable_iter", 5}. An unknown name or a bad value makes the
  /// solve end with SolveStatus::InvalidOption.
  std::map<std::string, std::string> string_options;
  std::map<std::string, double> numeric_options;
  std::map<std::string, int> integer_options;
};

}  // namespace jumpopt
