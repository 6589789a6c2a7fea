#include "jumpopt/solve/ipopt_solver.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <coin/IpIpoptApplication.hpp>

#include "ipopt_internal.hpp"
#include "ipopt_process.hpp"

namespace jumpopt {
namespace {
using Eigen::VectorXd;
using ipopt_internal::applicationStatusName;
using ipopt_internal::boundViolation;
using ipopt_internal::Clock;
using ipopt_internal::formatNumber;
using ipopt_internal::Layout;
using ipopt_internal::mapStatus;
using ipopt_internal::readLayout;
using ipopt_internal::seconds;
using ipopt_internal::solverReturnName;
using ipopt_internal::StartPoint;
using ipopt_internal::TnlpAdapter;

std::mutex& mumpsMutex() {
  static std::mutex mutex;
  return mutex;
}

/// A solve that ends before IPOPT runs, with the status to report.
class SetupError : public std::runtime_error {
 public:
  SetupError(SolveStatus status, const std::string& message)
      : std::runtime_error(message), status(status) {}
  SolveStatus status;
};

/// Sets an option and records a failure.
class OptionSetter {
 public:
  explicit OptionSetter(Ipopt::OptionsList& options) : options_(options) {}

  void set(const std::string& name, const std::string& value) {
    if (!options_.SetStringValue(name, value)) fail(name, "\"" + value + "\"");
  }
  void set(const std::string& name, const char* value) { set(name, std::string(value)); }
  void set(const std::string& name, double value) {
    if (!options_.SetNumericValue(name, value)) fail(name, formatNumber(value));
  }
  void set(const std::string& name, int value) {
    if (!options_.SetIntegerValue(name, value)) fail(name, std::to_string(value));
  }
  const std::string& errors() const { return errors_; }

 private:
  void fail(const std::string& name, const std::string& value) {
    if (!errors_.empty()) errors_ += "; ";
    errors_ += "option " + name + " = " + value + " was rejected (unknown name or invalid value)";
  }

  Ipopt::OptionsList& options_;
  std::string errors_;
};

}  // namespace

struct IpoptSolver::Impl {
  SolverOptions options;
  IpoptOptions ipopt;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<TnlpAdapter> tnlp;
  /// Whether IPOPT ran its algorithm on `tnlp`, so that ReOptimizeTNLP may be used.
  bool can_reoptimize = false;
  SolveResult last;
  /// The linear solver of the solve under way (ipopt.linear_solver, or MUMPS as the fallback).
  LinearSolver linear_solver = LinearSolver::Mumps;

  Impl(SolverOptions opts, IpoptOptions ipopt_opts)
      : options(std::move(opts)), ipopt(std::move(ipopt_opts)) {}

  /// Creates the application on first use (never in a constructor that must not throw).
  void ensureApplication() {
    if (Ipopt::IsNull(app)) {
      app = new Ipopt::IpoptApplication();
      app->RethrowNonIpoptException(false);
    }
  }

  /// Silences the console until Initialize() sets the requested print level, so that rejected
  /// options are not reported on stdout.
  void silenceConsole() {
    Ipopt::SmartPtr<Ipopt::Journal> console = app->Jnlst()->GetJournal("console");
    if (Ipopt::IsValid(console)) console->SetAllPrintLevels(Ipopt::J_NONE);
  }

  /// Both option sets in IPOPT's names (the mapping is in ipopt_solver.hpp); the passthrough
  /// maps last, so that they override the rest. Returns the rejected options, empty if none.
  std::string applyOptions(bool warm_start) {
    Ipopt::OptionsList& list = *app->Options();
    list.clear();
    OptionSetter set(list);
    set.set("sb", "yes");
    set.set("print_level", options.print_level);
    set.set("tol", options.tolerance);
    set.set("acceptable_tol", options.acceptable_tolerance);
    set.set("constr_viol_tol", options.constraint_tolerance);
    set.set("max_iter", options.max_iterations);
    set.set("hessian_approximation",
            options.hessian == HessianMode::Exact ? "exact" : "limited-memory");
    set.set("mu_strategy", ipopt.mu_strategy == MuStrategy::Monotone ? "monotone" : "adaptive");
    set.set("mu_init", initialBarrier(warm_start));
    applyLinearSolverOptions(set);
    if (warm_start) {
      set.set("warm_start_init_point", "yes");
      for (const char* name :
           {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
            "warm_start_slack_bound_frac", "warm_start_mult_bound_push"}) {
        set.set(name, ipopt.warm_start_bound_push);
      }
    }
    for (const auto& [name, value] : ipopt.string_options) set.set(name, value);
    for (const auto& [name, value] : ipopt.numeric_options) set.set(name, value);
    for (const auto& [name, value] : ipopt.integer_options) set.set(name, value);
    return set.errors();
  }

  /// IPOPT's mu_init: a start with multipliers sits at the optimum's complementarity already, a
  /// previous solution without them on its active bounds; a cold start needs room.
  double initialBarrier(bool warm_start) const {
    if (warm_start) return ipopt.warm_start_mu_init;
    return options.primal_warm_start ? ipopt.primal_warm_start_mu_init : ipopt.mu_init;
  }

  /// MUMPS settings. On the KKT systems of this library (a few hundred to a few thousand rows)
  /// MUMPS's cost is mostly per factorization, not per nonzero: its scaling pass (MC64-type
  /// permuting scaling plus row/column scaling) took a large part of the N = 15 solve
  /// (bench/README.md), and IPOPT's own scaling of the NLP already balances the rows. The
  /// workspace: MUMPS's estimate leaves out the pivots it delays, and on every shipped task it
  /// needed 40 to 160 % more. Each shortfall is a failed factorization after which IPOPT doubles
  /// the margin (4 or 5 of them at the first iteration from a margin of 5 %), so the margin is
  /// 200 %; ipopt_process::prepare() makes the larger block cost no page faults.
  void applyLinearSolverOptions(OptionSetter& set) const {
    if (linear_solver == LinearSolver::Knot) {
      ipopt_internal::serveKnotSolverAsMa27();
      set.set("linear_solver", "ma27");
    }
    set.set("mumps_mem_percent", 200);
    if (!ipopt.linear_solver_scaling) {
      set.set("mumps_permuting_scaling", 0);
      set.set("mumps_scaling", 0);
    }
  }

  /// One solve on the requested linear solver, and if the knot solver's does not succeed, again
  /// on MUMPS (a time limit is not retried: the second solve would take as long again).
  SolveResult run(NlpProblem& problem, std::optional<StartPoint> start, bool warm,
                  bool allow_reoptimize) {
    SolveResult result = runWithFallback(problem, std::move(start), warm, allow_reoptimize);
    finalize(problem, result);
    return result;
  }

  /// The solve on the requested linear solver, then on MUMPS if the knot solver's fails; the
  /// problem is finalized once, by run(), with the result that is returned.
  SolveResult runWithFallback(NlpProblem& problem, std::optional<StartPoint> start, bool warm,
                              bool allow_reoptimize) {
    linear_solver = ipopt_internal::effectiveLinearSolver(ipopt.linear_solver);
    if (linear_solver == LinearSolver::Mumps)
      return runOnce(problem, std::move(start), warm, allow_reoptimize);
    SolveResult knot = runOnce(problem, start, warm, allow_reoptimize);
    if (knot.success() || ipopt_internal::knotFallbackDisabled() ||
        knot.status == SolveStatus::TimeLimit || knot.status == SolveStatus::InvalidOption ||
        knot.status == SolveStatus::InvalidProblem || knot.status == SolveStatus::CallbackError)
      return knot;
    linear_solver = LinearSolver::Mumps;
    SolveResult mumps = runOnce(problem, std::move(start), warm, false);
    mumps.message += "; solved again with MUMPS after the knot solver's " +
                     std::string(toString(knot.status)) + " in " + std::to_string(knot.iterations) +
                     " iterations";
    return mumps;
  }

  /// NlpProblem::finalizeSolution, whose exception is a CallbackError of the solve.
  static void finalize(NlpProblem& problem, SolveResult& result) {
    try {
      problem.finalizeSolution(result);
    } catch (const std::exception& e) {
      result.status = SolveStatus::CallbackError;
      result.message += "; finalizeSolution threw: " + std::string(e.what());
    } catch (...) {
      result.status = SolveStatus::CallbackError;
      result.message += "; finalizeSolution threw an exception of unknown type";
    }
  }

  /// One solve. `start` is taken from the problem when empty; `warm` selects IPOPT's warm start;
  /// `allow_reoptimize` lets IPOPT reuse its structures from the last solve if they still fit.
  SolveResult runOnce(NlpProblem& problem, std::optional<StartPoint> start, bool warm,
                      bool allow_reoptimize) {
    // MUMPS (Debian's sequential build) keeps state in Fortran module variables: two solves at
    // once in one process crash in dmumps_load. Solves in threads therefore run one at a time.
    const std::lock_guard<std::mutex> lock(mumpsMutex());
    const Clock::time_point start_time = Clock::now();
    SolveResult result;
    Ipopt::ApplicationReturnStatus app_status = Ipopt::Internal_Error;
    bool ran_ipopt = false;
    try {
      ipopt_process::prepare();
      ensureApplication();
      const bool exact = options.hessian == HessianMode::Exact;
      if (exact && !problem.hasExactHessian()) {
        throw SetupError(SolveStatus::InvalidOption,
                         "HessianMode::Exact was requested but the problem has no exact "
                         "Hessian; use HessianMode::LimitedMemory");
      }
      Layout layout = readProblem(problem, exact);
      if (!start) start = startFromProblem(problem, layout, warm);
      const Eigen::Index bad = firstNonFiniteIndex(start->x);
      if (bad >= 0) {
        throw SetupError(SolveStatus::InvalidProblem, "initial point x[" + std::to_string(bad) +
                                                          "] = " + formatNumber(start->x[bad]) +
                                                          " is not finite");
      }

      const bool reoptimize = allow_reoptimize && can_reoptimize && Ipopt::IsValid(tnlp) &&
                              &tnlp->problem() == &problem && tnlp->layout().sameStructure(layout);
      if (!reoptimize) {
        tnlp = new TnlpAdapter(problem);
        can_reoptimize = false;
      }
      tnlp->beginSolve(std::move(layout), std::move(*start), options.constraint_tolerance,
                       options.max_wall_time, start_time);

      silenceConsole();
      const std::string option_errors = applyOptions(warm);
      if (!option_errors.empty()) throw SetupError(SolveStatus::InvalidOption, option_errors);
      // Initialize("") skips the options file: a stray ./ipopt.opt is never read.
      const Ipopt::ApplicationReturnStatus init = app->Initialize(std::string());
      if (init != Ipopt::Solve_Succeeded) {
        throw SetupError(SolveStatus::InvalidOption,
                         std::string("IPOPT Initialize failed: ") + applicationStatusName(init));
      }
      can_reoptimize = false;
      ran_ipopt = true;
      app_status = reoptimize ? app->ReOptimizeTNLP(tnlp) : app->OptimizeTNLP(tnlp);
      can_reoptimize = tnlp->lastIteration() >= 0;  // IPOPT got as far as its iterations
      fillFromIpopt(result, app_status);
    } catch (const SetupError& e) {
      setFailure(result, e.status, e.what(), "not run");
    } catch (const std::exception& e) {
      // Before IPOPT: the problem's own size, bound or pattern checks. During: IPOPT threw.
      setFailure(result, ran_ipopt ? SolveStatus::InternalError : SolveStatus::InvalidProblem,
                 e.what(), ran_ipopt ? "exception" : "not run");
    } catch (...) {
      setFailure(result, SolveStatus::InternalError, "exception of unknown type",
                 ran_ipopt ? "exception" : "not run");
    }
    if (ran_ipopt) evaluateFinalPoint(problem, result);
    result.wall_time = seconds(start_time);
    return result;
  }

  void setFailure(SolveResult& result, SolveStatus status, const std::string& what,
                  const char* solver_status) {
    if (status == SolveStatus::InternalError) can_reoptimize = false;
    result.status = status;
    result.message = std::string(toString(status)) + ": " + what;
    result.solver_status = solver_status;
  }

  /// Sizes, bounds and sparsity; a problem that fails its own checks is an InvalidProblem.
  static Layout readProblem(const NlpProblem& problem, bool exact_hessian) {
    try {
      return readLayout(problem, exact_hessian);
    } catch (const std::exception& e) {
      throw SetupError(SolveStatus::InvalidProblem, e.what());
    }
  }

  StartPoint startFromProblem(const NlpProblem& problem, const Layout& layout, bool warm) const {
    StartPoint point;
    point.x.resize(layout.n);
    try {
      problem.initialPoint(point.x);
    } catch (const std::exception& e) {
      throw SetupError(SolveStatus::InvalidProblem, e.what());
    }
    if (warm) {
      point.with_multipliers = true;
      point.lambda = multipliersOrZero(options.warm_start_lambda, layout.m, "lambda");
      point.z_lower = multipliersOrZero(options.warm_start_z_lower, layout.n, "z_lower");
      point.z_upper = multipliersOrZero(options.warm_start_z_upper, layout.n, "z_upper");
    }
    return point;
  }

  static VectorXd multipliersOrZero(const VectorXd& given, int size, const char* name) {
    if (given.size() == 0) return VectorXd::Zero(size);
    if (given.size() != size) {
      throw SetupError(SolveStatus::InvalidOption,
                       std::string("SolverOptions::warm_start_") + name + " has size " +
                           std::to_string(given.size()) + ", expected " + std::to_string(size));
    }
    return given;
  }

  static Eigen::Index firstNonFiniteIndex(const VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) return i;
    }
    return -1;
  }

  void fillFromIpopt(SolveResult& result, Ipopt::ApplicationReturnStatus app_status) {
    const TnlpAdapter& t = *tnlp;
    auto [status, explanation] = mapStatus(app_status);
    std::string text = explanation;
    if (!t.callbackError().empty()) {
      status = SolveStatus::CallbackError;
      text = "a problem callback failed: " + t.callbackError();
    } else if (t.timeLimitHit() && app_status == Ipopt::User_Requested_Stop) {
      status = SolveStatus::TimeLimit;
      text = "the wall-time limit of " + formatNumber(options.max_wall_time) + " s was reached";
    }
    if (t.nonFiniteCount() > 0 &&
        !(status == SolveStatus::Success || status == SolveStatus::AcceptableLevel)) {
      if (app_status == Ipopt::Invalid_Number_Detected || status == SolveStatus::UserStop) {
        status = SolveStatus::NumericalError;
      }
      text += "; " + std::to_string(t.nonFiniteCount()) +
              " evaluation(s) returned NaN/Inf, the first: " + t.firstNonFinite();
    }
    result.status = status;
    result.solver_status = applicationStatusName(app_status);
    if (t.finalized()) {
      result.solver_status += std::string(" (") + solverReturnName(t.solverReturn()) + ")";
    }
    result.message = std::string(toString(status)) + ": " + text;
    result.iterations = std::max(t.lastIteration(), 0);
    if (t.finalized()) {
      result.x = t.finalX();
      result.z_lower = t.finalZLower();
      result.z_upper = t.finalZUpper();
      result.lambda = t.finalLambda();
    }
  }

  /// Objective and constraint violation of the final x, evaluated here; the best point.
  void evaluateFinalPoint(NlpProblem& problem, SolveResult& result) {
    const bool have_tnlp = Ipopt::IsValid(tnlp) && &tnlp->problem() == &problem;
    if (have_tnlp) result.best = tnlp->best();
    if (result.x.size() == 0 || !have_tnlp) return;
    const Layout& layout = tnlp->layout();
    if (result.x.size() != layout.n) return;
    try {
      result.objective = problem.objective(result.x);
      result.constraint_values.resize(layout.m);
      problem.constraints(result.x, result.constraint_values);
      const double g_violation =
          boundViolation(result.constraint_values, layout.g_lower, layout.g_upper);
      const double x_violation = boundViolation(result.x, layout.x_lower, layout.x_upper);
      result.constraint_violation = (std::isnan(g_violation) || std::isnan(x_violation))
                                        ? std::numeric_limits<double>::quiet_NaN()
                                        : std::max(g_violation, x_violation);
      tnlp->considerBest(result.x, result.objective, g_violation);
      result.best = tnlp->best();
    } catch (const std::exception& e) {
      result.message += "; evaluating the final point threw: " + std::string(e.what());
      if (result.success()) result.status = SolveStatus::CallbackError;
    } catch (...) {
      result.message += "; evaluating the final point threw an exception of unknown type";
      if (result.success()) result.status = SolveStatus::CallbackError;
    }
    if (result.success() && !std::isfinite(result.objective)) {
      result.status = SolveStatus::NumericalError;
      result.message += "; the objective at the final point is not finite";
    }
  }
};

IpoptSolver::IpoptSolver(SolverOptions options, IpoptOptions ipopt)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(ipopt))) {}
IpoptSolver::~IpoptSolver() = default;
IpoptSolver::IpoptSolver(IpoptSolver&&) noexcept = default;
IpoptSolver& IpoptSolver::operator=(IpoptSolver&&) noexcept = default;

const SolverOptions& IpoptSolver::options() const { return impl_->options; }
const IpoptOptions& IpoptSolver::ipoptOptions() const { return impl_->ipopt; }
void IpoptSolver::setOptions(SolverOptions options) { impl_->options = std::move(options); }
void IpoptSolver::setIpoptOptions(IpoptOptions ipopt) { impl_->ipopt = std::move(ipopt); }
const SolveResult& IpoptSolver::lastResult() const { return impl_->last; }

SolveResult IpoptSolver::solve(NlpProblem& problem) {
  impl_->last = impl_->run(problem, std::nullopt, impl_->options.warm_start, false);
  return impl_->last;
}

SolveResult IpoptSolver::resolve(NlpProblem& problem) {
  const SolveResult& last = impl_->last;
  if (last.x.size() == 0 && last.best.x.size() == 0) return solve(problem);
  const int n = problem.numVariables();
  const int m = problem.numConstraints();
  const Eigen::Index last_n = last.x.size() != 0 ? last.x.size() : last.best.x.size();
  if (n != last_n || (last.lambda.size() != 0 && m != last.lambda.size())) {
    throw std::invalid_argument("IpoptSolver::resolve: the problem has n = " + std::to_string(n) +
                                ", m = " + std::to_string(m) +
                                ", unlike the last solve; call solve()");
  }
  StartPoint start;
  start.with_multipliers = true;
  if (last.x.size() == n && last.x.allFinite() && last.lambda.size() == m &&
      last.lambda.allFinite() && last.z_lower.allFinite() && last.z_upper.allFinite()) {
    start.x = last.x;
    start.lambda = last.lambda;
    start.z_lower = last.z_lower;
    start.z_upper = last.z_upper;
  } else if (last.best.x.size() == n) {
    start.x = last.best.x;
    start.lambda = VectorXd::Zero(m);
    start.z_lower = VectorXd::Zero(n);
    start.z_upper = VectorXd::Zero(n);
  } else {
    return solve(problem);
  }
  impl_->last = impl_->run(problem, std::move(start), true, true);
  return impl_->last;
}

SolveResult solveWithIpopt(NlpProblem& problem, const SolverOptions& options,
                           const IpoptOptions& ipopt) {
  IpoptSolver solver(options, ipopt);
  return solver.solve(problem);
}

IpoptNlpSolver::IpoptNlpSolver(IpoptOptions ipopt) : ipopt_(std::move(ipopt)) {}

SolveResult IpoptNlpSolver::solve(NlpProblem& problem, const SolverOptions& options) const {
  return solveWithIpopt(problem, options, ipopt_);
}

}  // namespace jumpopt
