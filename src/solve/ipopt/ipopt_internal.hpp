#pragma once
/// @file
/// What the IPOPT adapter's files share: the problem's layout, the TNLP adapter that IPOPT calls
/// back, and the mapping of IPOPT's return codes. Internal: IPOPT headers stay out of include/.

#include <chrono>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <coin/IpTNLP.hpp>

#include "jumpopt/solve/ipopt_options.hpp"
#include "jumpopt/solve/nlp.hpp"
#include "jumpopt/solve/result.hpp"

namespace jumpopt::ipopt_internal {

using Clock = std::chrono::steady_clock;
using Eigen::VectorXd;
using Ipopt::Index;
using Ipopt::Number;

/// Bounds at or beyond IPOPT's nlp_lower/upper_bound_inf (+-1e19) mean "no bound".
constexpr double kIpoptInfinity = 1e20;

/// Seconds of wall time since `since`.
double seconds(Clock::time_point since);

/// `value` with 6 significant digits, for messages.
std::string formatNumber(double value);

/// Largest violation of lower <= value <= upper over all rows (0 if satisfied, NaN if a value is
/// NaN).
double boundViolation(const Eigen::Ref<const VectorXd>& value, const VectorXd& lower,
                      const VectorXd& upper);

/// IPOPT's application return code by its enumerator name.
const char* applicationStatusName(Ipopt::ApplicationReturnStatus status);

/// IPOPT's algorithm outcome (given to finalize_solution) by its enumerator name.
const char* solverReturnName(Ipopt::SolverReturn status);

/// IPOPT's return code as a SolveStatus with a one-line explanation.
std::pair<SolveStatus, const char*> mapStatus(Ipopt::ApplicationReturnStatus status);

/// The linear solver a solve uses: `requested`, unless the environment variable
/// JUMPOPT_LINEAR_SOLVER is "knot" or "mumps" (to run a whole test suite or benchmark on one).
LinearSolver effectiveLinearSolver(LinearSolver requested);

/// Whether JUMPOPT_LINEAR_SOLVER is "knot-only": the knot solver without the fallback to MUMPS,
/// so that a test suite run on it shows the knot solver's own outcomes.
bool knotFallbackDisabled();

/// Hands the knot solver's MA27 entry points (src/solve/kkt/ma27_entry.hpp) to IPOPT's HSL
/// loader, once a process, after which IPOPT's `linear_solver ma27` runs on it.
void serveKnotSolverAsMa27();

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

/// Sizes, bounds and sparsity of `problem`, checked (throws std::invalid_argument if a size is
/// negative or a bound NaN or empty).
Layout readLayout(const NlpProblem& problem, bool exact_hessian);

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
                  double max_wall_time, Clock::time_point start_time);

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
  void considerBest(const Eigen::Ref<const VectorXd>& x, double f, double g_violation);

  // --- Ipopt::TNLP ----------------------------------------------------------------------------
  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override;

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override;

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override;

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override;

  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override;

  bool eval_jac_g(Index n, const Number* x, bool new_x, Index /*m*/, Index nele_jac, Index* iRow,
                  Index* jCol, Number* values) override;

  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
              const Number* lambda, bool /*new_lambda*/, Index nele_hess, Index* iRow, Index* jCol,
              Number* values) override;

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number* /*g*/, const Number* lambda,
                         Number /*obj_value*/, const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override;

  bool intermediate_callback(Ipopt::AlgorithmMode /*mode*/, Index iter, Number /*obj_value*/,
                             Number /*inf_pr*/, Number /*inf_du*/, Number /*mu*/, Number /*d_norm*/,
                             Number /*regularization_size*/, Number /*alpha_du*/,
                             Number /*alpha_pr*/, Index /*ls_trials*/,
                             const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override;

 private:
  /// Runs a callback body; turns an exception into a recorded error and a `false` for IPOPT. After
  /// the first exception every callback fails at once, so that IPOPT stops.
  template <class Body>
  bool guarded(const char* name, Body&& body);

  bool checkFinite(const char* name, const Number* values, Index size);

  void noteNonFinite(const char* name, Index index, double value);

  void notePoint(bool new_x);

  void offerCurrentPoint(const Number* x, Index n);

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

}  // namespace jumpopt::ipopt_internal
