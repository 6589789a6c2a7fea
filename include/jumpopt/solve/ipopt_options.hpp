#pragma once
/// @file
/// IPOPT's own options: what the IPOPT adapter (ipopt_solver.hpp) sets beyond the solver-
/// independent SolverOptions. IPOPT and MUMPS vocabulary lives here and nowhere else. Plain data,
/// no IPOPT headers: a task file's `solver:` section fills one (io/task_file.hpp).

#include <map>
#include <string>

namespace jumpopt {

/// How the barrier parameter is updated (IPOPT's mu_strategy).
enum class MuStrategy {
  Monotone,  ///< Fiacco-McCormick: decrease mu once each barrier problem is solved (default)
  Adaptive   ///< choose mu in every iteration (often fewer iterations on hard problems)
};

/// The sparse symmetric indefinite solver of IPOPT's KKT systems.
enum class LinearSolver {
  Mumps,  ///< MUMPS, IPOPT's own (default)
  /// The knot solver (src/solve/kkt/): a block LDLᵀ in chain order with the design variables as a
  /// border, served through MA27's entry points. A solve that does not succeed with it is solved
  /// again with MUMPS, so it is never less robust. The environment variable
  /// JUMPOPT_LINEAR_SOLVER=knot (or =mumps) overrides this field in every solve of a process.
  Knot
};

struct IpoptOptions {
  MuStrategy mu_strategy = MuStrategy::Monotone;
  /// Initial barrier parameter of a cold start (IPOPT mu_init). IPOPT's 0.1 suits a rough guess;
  /// a guess already near the optimum (e.g. the simulated maximum-torque push of a max-height
  /// task) converges in fewer iterations from 1e-3, because a large mu first pushes the iterate
  /// away from the active bounds it already sits on.
  double mu_init = 0.1;
  /// Initial barrier parameter when the problem's initial point is a previous solution given
  /// without its multipliers (SolverOptions::primal_warm_start: jumpopt solve --warm-start, a
  /// sweep with --primal-warm-start). The cold start's mu_init would first push such a point
  /// away from the bounds it sits on. On the shipped tasks, from their own solutions or from a
  /// neighbouring task's (another mass, friction, slope, gear ratio, d_f or goal height), 1e-4
  /// took fewer iterations than the cold mu_init in 14 of 15 cases, e.g. the gait 16 against 44
  /// (bench/README.md, "Warm starts from a previous solution").
  double primal_warm_start_mu_init = 1e-4;
  /// Initial barrier parameter of a warm start with multipliers (SolverOptions::warm_start and
  /// IpoptSolver::resolve(); IPOPT mu_init with warm_start_init_point).
  double warm_start_mu_init = 1e-6;
  /// Bound push and fraction of a warm start with multipliers (all of IPOPT's
  /// warm_start_*_push / _frac).
  double warm_start_bound_push = 1e-9;
  /// Scaling of the KKT matrices inside MUMPS, IPOPT's linear solver here (its permuting
  /// scaling and row/column scaling, IPOPT mumps_permuting_scaling / mumps_scaling). Off by
  /// default: see ipopt_solver.cpp, applyLinearSolverOptions().
  bool linear_solver_scaling = false;
  LinearSolver linear_solver = LinearSolver::Mumps;

  /// Passthrough options by IPOPT name, for example {"linear_solver", "mumps"},
  /// {"max_cpu_time", 10.0}, {"acceptable_iter", 5}. Applied last, so they override the named
  /// fields here and in SolverOptions. An unknown name or a bad value makes the solve end with
  /// SolveStatus::InvalidOption.
  std::map<std::string, std::string> string_options;
  std::map<std::string, double> numeric_options;
  std::map<std::string, int> integer_options;
};

}  // namespace jumpopt
