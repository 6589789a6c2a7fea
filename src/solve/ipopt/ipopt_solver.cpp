#include "jumpopt/solve/ipopt_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

#include "ipopt_process.hpp"

namespace jumpopt {
namespace {
std::mutex& mumpsMutex() {
  static std::mutex mutex;
  return mutex;
}

using Clock = std::chrono::steady_clock;
using Eigen::VectorXd;
using Ipopt::Index;
using Ipopt::Number;

/// Bounds at or beyond IPOPT's nlp_lower/upper_bound_inf (+-1e19) mean "no bound".
constexpr double kIpoptInfinity = 1e20;

double seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string formatNumber(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

/// Index of the first NaN or Inf in values, -1 if there is none.
Index indexOfNonFinite(const Number* values, Index size) {
  for (Index i = 0; i < size; ++i) {
    if (!std::isfinite(values[i])) return i;
  }
  return -1;
}

/// Largest violation of lower <= value <= upper over all rows (0 if satisfied, NaN if a value is
/// NaN).
double boundViolation(const Eigen::Ref<const VectorXd>& value, const VectorXd& lower,
                      const VectorXd& upper) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < value.size(); ++i) {
    if (std::isnan(value[i])) return std::numeric_limits<double>::quiet_NaN();
    worst = std::max({worst, lower[i] - value[i], value[i] - upper[i]});
  }
  return worst;
}

const char* applicationStatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "unknown ApplicationReturnStatus";
}

const char* solverReturnName(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS:
      return "SUCCESS";
    case Ipopt::MAXITER_EXCEEDED:
      return "MAXITER_EXCEEDED";
    case Ipopt::CPUTIME_EXCEEDED:
      return "CPUTIME_EXCEEDED";
    case Ipopt::STOP_AT_TINY_STEP:
      return "STOP_AT_TINY_STEP";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "STOP_AT_ACCEPTABLE_POINT";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "LOCAL_INFEASIBILITY";
    case Ipopt::USER_REQUESTED_STOP:
      return "USER_REQUESTED_STOP";
    case Ipopt::FEASIBLE_POINT_FOUND:
      return "FEASIBLE_POINT_FOUND";
    case Ipopt::DIVERGING_ITERATES:
      return "DIVERGING_ITERATES";
    case Ipopt::RESTORATION_FAILURE:
      return "RESTORATION_FAILURE";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "ERROR_IN_STEP_COMPUTATION";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "INVALID_NUMBER_DETECTED";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      return "TOO_FEW_DEGREES_OF_FREEDOM";
    case Ipopt::INVALID_OPTION:
      return "INVALID_OPTION";
    case Ipopt::OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case Ipopt::INTERNAL_ERROR:
      return "INTERNAL_ERROR";
    case Ipopt::UNASSIGNED:
      return "UNASSIGNED";
  }
  return "unknown SolverReturn";
}

/// IPOPT's return code as a SolveStatus with a one-line explanation.
std::pair<SolveStatus, const char*> mapStatus(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return {SolveStatus::Success, "converged to the requested tolerance"};
    case Ipopt::Solved_To_Acceptable_Level:
      return {SolveStatus::AcceptableLevel, "converged to the acceptable tolerance only"};
    case Ipopt::Infeasible_Problem_Detected:
      return {SolveStatus::Infeasible,
              "the constraints appear locally infeasible: the solver converged to a point that "
              "minimizes the constraint violation"};
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return {SolveStatus::StepTooSmall, "the search direction became too small to make progress"};
    case Ipopt::Diverging_Iterates:
      return {SolveStatus::Diverging, "the iterates diverged (the problem may be unbounded)"};
    case Ipopt::User_Requested_Stop:
      return {SolveStatus::UserStop, "stopped on request"};
    case Ipopt::Feasible_Point_Found:
      return {SolveStatus::UserStop, "stopped at a feasible point (square problem mode)"};
    case Ipopt::Maximum_Iterations_Exceeded:
      return {SolveStatus::IterationLimit, "the iteration limit was reached"};
    case Ipopt::Restoration_Failed:
      return {SolveStatus::RestorationFailed,
              "the feasibility restoration phase failed (the problem may be infeasible or badly "
              "scaled, or a derivative may be wrong)"};
    case Ipopt::Error_In_Step_Computation:
      return {SolveStatus::NumericalError,
              "the step computation failed (singular or ill-conditioned KKT system)"};
    case Ipopt::Maximum_CpuTime_Exceeded:
      return {SolveStatus::TimeLimit, "the CPU time limit was reached"};
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return {SolveStatus::InvalidProblem,
              "too few degrees of freedom (more equality constraints than free variables)"};
    case Ipopt::Invalid_Problem_Definition:
      return {SolveStatus::InvalidProblem, "the solver rejected the problem definition"};
    case Ipopt::Invalid_Option:
      return {SolveStatus::InvalidOption, "the solver rejected an option"};
    case Ipopt::Invalid_Number_Detected:
      return {SolveStatus::NumericalError, "a NaN or Inf appeared in a function or derivative"};
    case Ipopt::Unrecoverable_Exception:
      return {SolveStatus::InternalError, "the solver raised an unrecoverable exception"};
    case Ipopt::NonIpopt_Exception_Thrown:
      return {SolveStatus::InternalError, "an exception was thrown inside the solver"};
    case Ipopt::Insufficient_Memory:
      return {SolveStatus::InternalError, "out of memory"};
    case Ipopt::Internal_Error:
      return {SolveStatus::InternalError, "internal solver error"};
  }
  return {SolveStatus::InternalError, "unknown solver return code"};
}

/// The bound data of a problem and what fixes IPOPT's internal structure: sizes, sparsity, which
/// bounds are finite, which variables are fixed, which rows are equalities. ReOptimizeTNLP is
/// only valid while all of this stays the same.
struct Layout {
  int n = 0;
  int m = 0;
  VectorXd x_lower, x_upper, g_lower, g_upper;
  bool exact_hessian = false;
  std::vector<unsigned char> signature;
  SparsityPattern jacobian, hessian;

  bool sameStructure(const Layout& other) const {
    return n == other.n && m == other.m && exact_hessian == other.exact_hessian &&
           signature == other.signature && jacobian.rows == other.jacobian.rows &&
           jacobian.cols == other.jacobian.cols && hessian.rows == other.hessian.rows &&
           hessian.cols == other.hessian.cols;
  }
};

void checkBounds(const char* what, const VectorXd& lower, const VectorXd& upper) {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || lower[i] > upper[i]) {
      throw std::invalid_argument(std::string(what) + " " + std::to_string(i) + ": bounds [" +
                                  formatNumber(lower[i]) + ", " + formatNumber(upper[i]) +
                                  "] are NaN or empty");
    }
  }
}

unsigned char boundCode(double lower, double upper) {
  return static_cast<unsigned char>((lower > -kIpoptInfinity / 10 ? 1 : 0) |
                                    (upper < kIpoptInfinity / 10 ? 2 : 0) |
                                    (lower == upper ? 4 : 0));
}

Layout readLayout(const NlpProblem& problem, bool exact_hessian) {
  Layout layout;
  layout.n = problem.numVariables();
  layout.m = problem.numConstraints();
  if (layout.n < 0 || layout.m < 0) {
    throw std::invalid_argument("negative problem size (n = " + std::to_string(layout.n) +
                                ", m = " + std::to_string(layout.m) + ")");
  }
  layout.x_lower.resize(layout.n);
  layout.x_upper.resize(layout.n);
  layout.g_lower.resize(layout.m);
  layout.g_upper.resize(layout.m);
  problem.variableBounds(layout.x_lower, layout.x_upper);
  problem.constraintBounds(layout.g_lower, layout.g_upper);
  checkBounds("variable", layout.x_lower, layout.x_upper);
  checkBounds("constraint", layout.g_lower, layout.g_upper);
  layout.exact_hessian = exact_hessian;
  // Reading the patterns validates them (the problem caches them from now on).
  layout.jacobian = problem.jacobianSparsity();
  if (exact_hessian) layout.hessian = problem.hessianSparsity();
  layout.signature.reserve(layout.n + layout.m);
  for (int i = 0; i < layout.n; ++i) {
    layout.signature.push_back(boundCode(layout.x_lower[i], layout.x_upper[i]));
  }
  for (int i = 0; i < layout.m; ++i) {
    layout.signature.push_back(boundCode(layout.g_lower[i], layout.g_upper[i]));
  }
  return layout;
}

/// Where the solve starts.
struct StartPoint {
  VectorXd x;
  bool with_multipliers = false;
  VectorXd z_lower, z_upper, lambda;  // used if with_multipliers
};

/// IPOPT's view of an NlpProblem. One object lives as long as IPOPT may re-optimize it.
class TnlpAdapter final : public Ipopt::TNLP {
 public:
  explicit TnlpAdapter(NlpProblem& problem) : problem_(problem) {}

  NlpProblem& problem() { return problem_; }

  /// Resets the per-solve state. `layout` must describe the problem's current bounds.
  void beginSolve(Layout layout, StartPoint start, double feasibility_tolerance,
                  double max_wall_time, Clock::time_point start_time) {
    layout_ = std::move(layout);
    start_ = std::move(start);
    feasibility_tolerance_ = feasibility_tolerance;
    max_wall_time_ = max_wall_time;
    start_time_ = start_time;
    callback_error_.clear();
    nonfinite_.clear();
    nonfinite_count_ = 0;
    time_limit_hit_ = false;
    last_iteration_ = -1;
    best_ = Iterate{};
    have_f_ = false;
    have_g_ = false;
    finalized_ = false;
  }

  // --- results of the last solve -----------------------------------------------------------
  const std::string& callbackError() const { return callback_error_; }
  const std::string& firstNonFinite() const { return nonfinite_; }
  int nonFiniteCount() const { return nonfinite_count_; }
  bool timeLimitHit() const { return time_limit_hit_; }
  int lastIteration() const { return last_iteration_; }
  const Iterate& best() const { return best_; }
  bool finalized() const { return finalized_; }
  Ipopt::SolverReturn solverReturn() const { return solver_return_; }
  const VectorXd& finalX() const { return final_x_; }
  const VectorXd& finalZLower() const { return final_z_lower_; }
  const VectorXd& finalZUpper() const { return final_z_upper_; }
  const VectorXd& finalLambda() const { return final_lambda_; }
  const Layout& layout() const { return layout_; }

  /// Offers a point with known objective and constraint values as the best point.
  void considerBest(const Eigen::Ref<const VectorXd>& x, double f, double g_violation) {
    if (!std::isfinite(f) || !std::isfinite(g_violation)) return;
    const double x_violation = boundViolation(x, layout_.x_lower, layout_.x_upper);
    if (!std::isfinite(x_violation)) return;
    const double violation = std::max(g_violation, x_violation);
    bool better = false;
    if (best_.x.size() == 0) {
      better = true;
    } else if (violation <= feasibility_tolerance_ &&
               best_.constraint_violation <= feasibility_tolerance_) {
      better = f < best_.objective;
    } else {
      better = violation < best_.constraint_violation;
    }
    if (better) {
      best_.x = x;
      best_.objective = f;
      best_.constraint_violation = violation;
    }
  }

  // --- Ipopt::TNLP ----------------------------------------------------------------------------
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    return guarded("get_nlp_info", [&] {
      n = layout_.n;
      m = layout_.m;
      nnz_jac_g = problem_.jacobianSparsity().size();
      nnz_h_lag = layout_.exact_hessian ? problem_.hessianSparsity().size() : 0;
      index_style = C_STYLE;
      return true;
    });
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    return guarded("get_bounds_info", [&] {
      for (Index i = 0; i < n; ++i) {
        x_l[i] = std::max(layout_.x_lower[i], -kIpoptInfinity);
        x_u[i] = std::min(layout_.x_upper[i], kIpoptInfinity);
      }
      for (Index i = 0; i < m; ++i) {
        g_l[i] = std::max(layout_.g_lower[i], -kIpoptInfinity);
        g_u[i] = std::min(layout_.g_upper[i], kIpoptInfinity);
      }
      return true;
    });
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    return guarded("get_starting_point", [&] {
      if (init_x) Eigen::Map<VectorXd>(x, n) = start_.x;
      if (init_z) {
        if (start_.with_multipliers) {
          Eigen::Map<VectorXd>(z_L, n) = start_.z_lower;
          Eigen::Map<VectorXd>(z_U, n) = start_.z_upper;
        } else {
          Eigen::Map<VectorXd>(z_L, n).setZero();
          Eigen::Map<VectorXd>(z_U, n).setZero();
        }
      }
      if (init_lambda) {
        if (start_.with_multipliers) {
          Eigen::Map<VectorXd>(lambda, m) = start_.lambda;
        } else {
          Eigen::Map<VectorXd>(lambda, m).setZero();
        }
      }
      return true;
    });
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override {
    notePoint(new_x);
    return guarded("objective", [&] {
      obj_value = problem_.objective(Eigen::Map<const VectorXd>(x, n));
      if (!std::isfinite(obj_value)) {
        noteNonFinite("objective", -1, obj_value);
        return false;
      }
      f_ = obj_value;
      have_f_ = true;
      offerCurrentPoint(x, n);
      return true;
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    notePoint(new_x);
    return guarded("objectiveGradient", [&] {
      Eigen::Map<VectorXd> gradient(grad_f, n);
      problem_.objectiveGradient(Eigen::Map<const VectorXd>(x, n), gradient);
      return checkFinite("objectiveGradient", grad_f, n);
    });
  }

  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override {
    notePoint(new_x);
    return guarded("constraints", [&] {
      Eigen::Map<VectorXd> values(g, m);
      problem_.constraints(Eigen::Map<const VectorXd>(x, n), values);
      if (!checkFinite("constraints", g, m)) return false;
      g_violation_ = boundViolation(values, layout_.g_lower, layout_.g_upper);
      have_g_ = true;
      offerCurrentPoint(x, n);
      return true;
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool new_x, Index /*m*/, Index nele_jac, Index* iRow,
                  Index* jCol, Number* values) override {
    notePoint(new_x);
    return guarded("jacobianValues", [&] {
      if (values == nullptr) {
        const SparsityPattern& pattern = problem_.jacobianSparsity();
        std::copy(pattern.rows.begin(), pattern.rows.end(), iRow);
        std::copy(pattern.cols.begin(), pattern.cols.end(), jCol);
        return true;
      }
      Eigen::Map<VectorXd> jacobian(values, nele_jac);
      problem_.jacobianValues(Eigen::Map<const VectorXd>(x, n), jacobian);
      return checkFinite("jacobianValues", values, nele_jac);
    });
  }

  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
              const Number* lambda, bool /*new_lambda*/, Index nele_hess, Index* iRow, Index* jCol,
              Number* values) override {
    notePoint(new_x);
    return guarded("hessianValues", [&] {
      if (!layout_.exact_hessian) return false;
      if (values == nullptr) {
        const SparsityPattern& pattern = problem_.hessianSparsity();
        std::copy(pattern.rows.begin(), pattern.rows.end(), iRow);
        std::copy(pattern.cols.begin(), pattern.cols.end(), jCol);
        return true;
      }
      Eigen::Map<VectorXd> hessian(values, nele_hess);
      problem_.hessianValues(Eigen::Map<const VectorXd>(x, n), obj_factor,
                             Eigen::Map<const VectorXd>(lambda, m), hessian);
      return checkFinite("hessianValues", values, nele_hess);
    });
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number* /*g*/, const Number* lambda,
                         Number /*obj_value*/, const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    finalized_ = true;
    solver_return_ = status;
    final_x_ = x ? VectorXd(Eigen::Map<const VectorXd>(x, n)) : VectorXd();
    final_z_lower_ = z_L ? VectorXd(Eigen::Map<const VectorXd>(z_L, n)) : VectorXd::Zero(n);
    final_z_upper_ = z_U ? VectorXd(Eigen::Map<const VectorXd>(z_U, n)) : VectorXd::Zero(n);
    final_lambda_ = lambda ? VectorXd(Eigen::Map<const VectorXd>(lambda, m)) : VectorXd::Zero(m);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode /*mode*/, Index iter, Number /*obj_value*/,
                             Number /*inf_pr*/, Number /*inf_du*/, Number /*mu*/, Number /*d_norm*/,
                             Number /*regularization_size*/, Number /*alpha_du*/,
                             Number /*alpha_pr*/, Index /*ls_trials*/,
                             const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    last_iteration_ = iter;
    if (!callback_error_.empty()) return false;
    if (seconds(start_time_) > max_wall_time_) {
      time_limit_hit_ = true;
      return false;
    }
    return true;
  }

 private:
  /// Runs a callback body; turns an exception into a recorded error and a `false` for IPOPT. After
  /// the first exception every callback fails at once, so that IPOPT stops.
  template <class Body>
  bool guarded(const char* name, Body&& body) {
    if (!callback_error_.empty()) return false;
    try {
      return body();
    } catch (const std::exception& e) {
      callback_error_ = std::string(name) + " threw: " + e.what();
    } catch (...) {
      callback_error_ = std::string(name) + " threw an exception of unknown type";
    }
    return false;
  }

  bool checkFinite(const char* name, const Number* values, Index size) {
    const Index i = indexOfNonFinite(values, size);
    if (i < 0) return true;
    noteNonFinite(name, i, values[i]);
    return false;
  }

  void noteNonFinite(const char* name, Index index, double value) {
    if (nonfinite_count_++ == 0) {
      nonfinite_ = std::string(name) + (index >= 0 ? "[" + std::to_string(index) + "]" : "") +
                   " = " + formatNumber(value) + " at iteration " +
                   std::to_string(std::max(last_iteration_ + 1, 0));
    }
  }

  void notePoint(bool new_x) {
    if (new_x) {
      have_f_ = false;
      have_g_ = layout_.m == 0;
      g_violation_ = 0.0;
    }
  }

  void offerCurrentPoint(const Number* x, Index n) {
    if (have_f_ && have_g_) {
      considerBest(Eigen::Map<const VectorXd>(x, n), f_, g_violation_);
      have_f_ = false;  // offer each point once
    }
  }

  NlpProblem& problem_;
  Layout layout_;
  StartPoint start_;
  double feasibility_tolerance_ = 1e-4;
  double max_wall_time_ = std::numeric_limits<double>::infinity();
  Clock::time_point start_time_{};

  std::string callback_error_;
  std::string nonfinite_;
  int nonfinite_count_ = 0;
  bool time_limit_hit_ = false;
  int last_iteration_ = -1;

  Iterate best_;
  bool have_f_ = false;
  bool have_g_ = false;
  double f_ = 0.0;
  double g_violation_ = 0.0;

  bool finalized_ = false;
  Ipopt::SolverReturn solver_return_ = Ipopt::UNASSIGNED;
  VectorXd final_x_, final_z_lower_, final_z_upper_, final_lambda_;
};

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
    set.set("mumps_mem_percent", 200);
    if (!ipopt.linear_solver_scaling) {
      set.set("mumps_permuting_scaling", 0);
      set.set("mumps_scaling", 0);
    }
  }

  /// One solve. `start` is taken from the problem when empty; `warm` selects IPOPT's warm start;
  /// `allow_reoptimize` lets IPOPT reuse its structures from the last solve if they still fit.
  SolveResult run(NlpProblem& problem, std::optional<StartPoint> start, bool warm,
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
    try {
      problem.finalizeSolution(result);
    } catch (const std::exception& e) {
      result.status = SolveStatus::CallbackError;
      result.message += "; finalizeSolution threw: " + std::string(e.what());
    } catch (...) {
      result.status = SolveStatus::CallbackError;
      result.message += "; finalizeSolution threw an exception of unknown type";
    }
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
