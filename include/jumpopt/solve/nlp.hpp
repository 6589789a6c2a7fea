#pragma once
/// @file
/// A solver-independent sparse nonlinear program
///
///     minimize    f(x)
///     subject to  g_l <= g(x) <= g_u     (a row with g_l == g_u is an equality)
///                 x_l <=  x   <= x_u     (use +-infinity for no bound)
///
/// with first derivatives in triplet form and, optionally, the Hessian of the Lagrangian
/// L = sigma_f f(x) + lambda^T g(x). No solver headers here: solvers live in their own targets
/// (jumpopt::ipopt) and only delegate to this interface.
///
/// Non-virtual interface: the public functions check sizes (std::invalid_argument on mismatch)
/// and call the protected virtual Do... functions, which a problem implements. The sparsity
/// patterns are declared once: they are read on first use, validated, and cached; they must not
/// change afterwards. Entries given more than once are summed.
///
/// Evaluation functions are not const so that an implementation may keep workspaces. A solver
/// calls them in no guaranteed order and possibly at the same x more than once; an
/// implementation that wants to share work between g(x) and its Jacobian can compare x with the
/// last point it saw. Problems are not thread-safe unless an implementation says otherwise.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "jumpopt/solve/result.hpp"

namespace jumpopt {

/// Positions of the nonzeros of a sparse matrix, one (row, col) pair per entry, zero-based.
struct SparsityPattern {
  std::vector<int> rows;
  std::vector<int> cols;

  int size() const { return static_cast<int>(rows.size()); }
  void add(int row, int col) {
    rows.push_back(row);
    cols.push_back(col);
  }
};

class NlpProblem {
 public:
  using Vector = Eigen::VectorXd;
  using ConstRef = Eigen::Ref<const Eigen::VectorXd>;
  using Ref = Eigen::Ref<Eigen::VectorXd>;

  virtual ~NlpProblem() = default;

  /// Number of variables n.
  int numVariables() const { return DoNumVariables(); }
  /// Number of constraint rows m.
  int numConstraints() const { return DoNumConstraints(); }

  /// Bounds x_l, x_u (size n); +-infinity for none.
  void variableBounds(Ref lower, Ref upper) const {
    checkSize("variableBounds", "lower", lower.size(), numVariables());
    checkSize("variableBounds", "upper", upper.size(), numVariables());
    DoVariableBounds(lower, upper);
  }
  /// Bounds g_l, g_u (size m); +-infinity for none, g_l == g_u for an equality.
  void constraintBounds(Ref lower, Ref upper) const {
    checkSize("constraintBounds", "lower", lower.size(), numConstraints());
    checkSize("constraintBounds", "upper", upper.size(), numConstraints());
    DoConstraintBounds(lower, upper);
  }
  /// Starting point (size n).
  void initialPoint(Ref x) const {
    checkSize("initialPoint", "x", x.size(), numVariables());
    DoInitialPoint(x);
  }

  /// f(x).
  double objective(const ConstRef& x) {
    checkSize("objective", "x", x.size(), numVariables());
    return DoObjective(x);
  }
  /// grad f(x) (dense, size n).
  void objectiveGradient(const ConstRef& x, Ref gradient) {
    checkSize("objectiveGradient", "x", x.size(), numVariables());
    checkSize("objectiveGradient", "gradient", gradient.size(), numVariables());
    DoObjectiveGradient(x, gradient);
  }
  /// g(x) (size m).
  void constraints(const ConstRef& x, Ref g) {
    checkSize("constraints", "x", x.size(), numVariables());
    checkSize("constraints", "g", g.size(), numConstraints());
    DoConstraints(x, g);
  }

  /// Positions of the nonzeros of the m x n Jacobian dg/dx.
  const SparsityPattern& jacobianSparsity() const {
    if (!jacobian_pattern_) {
      SparsityPattern pattern = DoJacobianSparsity();
      validatePattern("jacobianSparsity", pattern, numConstraints(), numVariables(), false);
      jacobian_pattern_ = std::move(pattern);
    }
    return *jacobian_pattern_;
  }
  /// Jacobian values, in the order of jacobianSparsity().
  void jacobianValues(const ConstRef& x, Ref values) {
    checkSize("jacobianValues", "x", x.size(), numVariables());
    checkSize("jacobianValues", "values", values.size(), jacobianSparsity().size());
    DoJacobianValues(x, values);
  }

  /// Whether hessianSparsity() and hessianValues() are implemented.
  bool hasExactHessian() const { return DoHasExactHessian(); }
  /// Positions of the nonzeros of the lower triangle (row >= col) of the n x n Hessian of the
  /// Lagrangian. Empty when there is no exact Hessian.
  const SparsityPattern& hessianSparsity() const {
    if (!hessian_pattern_) {
      SparsityPattern pattern = hasExactHessian() ? DoHessianSparsity() : SparsityPattern{};
      validatePattern("hessianSparsity", pattern, numVariables(), numVariables(), true);
      hessian_pattern_ = std::move(pattern);
    }
    return *hessian_pattern_;
  }
  /// Values of sigma_f * hess f(x) + sum_i lambda_i * hess g_i(x), in the order of
  /// hessianSparsity().
  void hessianValues(const ConstRef& x, double sigma_f, const ConstRef& lambda, Ref values) {
    if (!hasExactHessian()) {
      throw std::logic_error("NlpProblem::hessianValues: the problem has no exact Hessian");
    }
    checkSize("hessianValues", "x", x.size(), numVariables());
    checkSize("hessianValues", "lambda", lambda.size(), numConstraints());
    checkSize("hessianValues", "values", values.size(), hessianSparsity().size());
    DoHessianValues(x, sigma_f, lambda, values);
  }

  /// Called by the solver once at the end of every solve, successful or not.
  void finalizeSolution(const SolveResult& result) { DoFinalizeSolution(result); }

 protected:
  virtual int DoNumVariables() const = 0;
  virtual int DoNumConstraints() const = 0;
  virtual void DoVariableBounds(Ref lower, Ref upper) const = 0;
  virtual void DoConstraintBounds(Ref lower, Ref upper) const = 0;
  virtual void DoInitialPoint(Ref x) const = 0;
  virtual double DoObjective(const ConstRef& x) = 0;
  virtual void DoObjectiveGradient(const ConstRef& x, Ref gradient) = 0;
  virtual void DoConstraints(const ConstRef& x, Ref g) = 0;
  virtual SparsityPattern DoJacobianSparsity() const = 0;
  virtual void DoJacobianValues(const ConstRef& x, Ref values) = 0;
  virtual bool DoHasExactHessian() const { return false; }
  virtual SparsityPattern DoHessianSparsity() const { return {}; }
  virtual void DoHessianValues(const ConstRef& /*x*/, double /*sigma_f*/,
                               const ConstRef& /*lambda*/, Ref /*values*/) {
    throw std::logic_error(
        "NlpProblem: DoHasExactHessian() is true but DoHessianValues() is missing");
  }
  virtual void DoFinalizeSolution(const SolveResult& /*result*/) {}

 private:
  static void checkSize(const char* function, const char* argument, Eigen::Index actual,
                        Eigen::Index expected) {
    if (actual != expected) {
      throw std::invalid_argument(std::string("NlpProblem::") + function + ": " + argument +
                                  " has size " + std::to_string(actual) + ", expected " +
                                  std::to_string(expected));
    }
  }

  static void validatePattern(const char* function, const SparsityPattern& pattern, int num_rows,
                              int num_cols, bool lower_triangle) {
    const std::string where = std::string("NlpProblem::") + function + ": ";
    if (pattern.rows.size() != pattern.cols.size()) {
      throw std::invalid_argument(where + "rows and cols differ in length (" +
                                  std::to_string(pattern.rows.size()) + " vs " +
                                  std::to_string(pattern.cols.size()) + ")");
    }
    for (int k = 0; k < pattern.size(); ++k) {
      const int r = pattern.rows[k];
      const int c = pattern.cols[k];
      if (r < 0 || r >= num_rows || c < 0 || c >= num_cols) {
        throw std::invalid_argument(where + "entry " + std::to_string(k) + " (" +
                                    std::to_string(r) + ", " + std::to_string(c) +
                                    ") is outside the " + std::to_string(num_rows) + " x " +
                                    std::to_string(num_cols) + " matrix");
      }
      if (lower_triangle && r < c) {
        throw std::invalid_argument(where + "entry " + std::to_string(k) + " (" +
                                    std::to_string(r) + ", " + std::to_string(c) +
                                    ") is above the diagonal; give the lower triangle only");
      }
    }
  }

  mutable std::optional<SparsityPattern> jacobian_pattern_;
  mutable std::optional<SparsityPattern> hessian_pattern_;
};

}  // namespace jumpopt
