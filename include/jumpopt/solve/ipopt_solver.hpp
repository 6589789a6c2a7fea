#pragma once
/// @file
/// The IPOPT adapter (target jumpopt::ipopt). It adds no functionality to IPOPT, it only
/// delegates: NlpProblem callbacks become IPOPT's TNLP callbacks, SolverOptions and IpoptOptions
/// become IPOPT options, IPOPT's return codes become a SolveResult. IPOPT headers stay inside the
/// library.
///
/// SolverOptions in IPOPT's names: tolerance → tol, acceptable_tolerance → acceptable_tol,
/// constraint_tolerance → constr_viol_tol, max_iterations → max_iter, print_level →
/// print_level, hessian → hessian_approximation (exact | limited-memory), warm_start →
/// warm_start_init_point with IpoptOptions::warm_start_mu_init and warm_start_bound_push,
/// primal_warm_start → mu_init = IpoptOptions::primal_warm_start_mu_init. max_wall_time is
/// checked by the adapter once per iteration (IPOPT's own limit is on CPU time). The
/// IpoptOptions passthrough maps are applied last and override all of these.
///
/// What it guarantees on top of a bare IPOPT call:
/// - options are passed in code only; a stray ./ipopt.opt in the working directory is not read;
/// - nothing is printed unless SolverOptions::print_level > 0, and never the banner;
/// - an exception thrown by a problem callback stops the solve with SolveStatus::CallbackError and
///   its message; it never propagates through IPOPT;
/// - a NaN or Inf from a callback is rejected (IPOPT may then shorten the step and recover); if
///   the solve fails, the message says where the first one appeared;
/// - objective and constraint violation of the final x are evaluated here, not taken from IPOPT;
/// - the best evaluated point is returned, for failed solves in particular.
///
/// Two process-wide side effects:
/// - on glibc the first solve raises malloc's mmap and trim thresholds to 32 and 64 MB
///   (mallopt), so that MUMPS's workspace, allocated at every factorization, is reused instead
///   of page-faulted in again; the process may then keep up to 64 MB of freed memory instead of
///   returning it to the kernel;
/// - the library defines Ipopt::CpuTime() and Ipopt::SysTime(), which replace IPOPT's (ELF
///   symbol interposition) in every program that links it: they read the kernel's CPU times at
///   most once a millisecond per thread instead of at every start and end of IPOPT's ~240 timed
///   tasks a solve (a system call each), so IPOPT's CPU-time figures and its max_cpu_time
///   limit are right to a millisecond (src/solve/ipopt/ipopt_process.cpp).

#include <memory>

#include "jumpopt/solve/ipopt_options.hpp"
#include "jumpopt/solve/nlp.hpp"
#include "jumpopt/solve/nlp_solver.hpp"
#include "jumpopt/solve/result.hpp"
#include "jumpopt/solve/solver_options.hpp"

namespace jumpopt {

/// A reusable IPOPT solver. Keep one per problem for sweeps: resolve() restarts IPOPT from the
/// previous solution (warm start) and reuses IPOPT's internal structures (ReOptimizeTNLP).
class IpoptSolver {
 public:
  explicit IpoptSolver(SolverOptions options = {}, IpoptOptions ipopt = {});
  ~IpoptSolver();
  IpoptSolver(IpoptSolver&&) noexcept;
  IpoptSolver& operator=(IpoptSolver&&) noexcept;
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  const SolverOptions& options() const;
  const IpoptOptions& ipoptOptions() const;
  /// New options take effect at the next solve() or resolve().
  void setOptions(SolverOptions options);
  void setIpoptOptions(IpoptOptions ipopt);

  /// Solves from the problem's initial point (warm-started with the option's multipliers if
  /// SolverOptions::warm_start is set). Never throws for solver or callback failures: these are
  /// reported in the result. Calls problem.finalizeSolution(result) before returning.
  SolveResult solve(NlpProblem& problem);

  /// Solves again from the last result of this solver (x and all multipliers, warm start), after
  /// the problem's data changed (bounds, parameters), but not its sizes or sparsity. Reuses
  /// IPOPT's structures when the problem is the one of the last solve and its fixed variables and
  /// equality rows are unchanged; otherwise does a fresh IPOPT solve from the same warm point.
  /// Without a previous result it is solve(). Throws std::invalid_argument if the number of
  /// variables or constraints differs from the last solve's.
  SolveResult resolve(NlpProblem& problem);

  /// The result of the last solve() or resolve() (status NotSolved before the first).
  const SolveResult& lastResult() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: IpoptSolver(options, ipopt).solve(problem).
SolveResult solveWithIpopt(NlpProblem& problem, const SolverOptions& options = {},
                           const IpoptOptions& ipopt = {});

/// IPOPT behind the solver-independent interface: each solve() is a fresh
/// IpoptSolver(options, ipoptOptions()).solve(problem). Solves from several threads run one at
/// a time (Debian's MUMPS is not thread-safe); forked processes solve side by side.
class IpoptNlpSolver final : public NlpSolver {
 public:
  explicit IpoptNlpSolver(IpoptOptions ipopt = {});
  const IpoptOptions& ipoptOptions() const { return ipopt_; }
  SolveResult solve(NlpProblem& problem, const SolverOptions& options) const override;

 private:
  IpoptOptions ipopt_;
};

}  // namespace jumpopt
