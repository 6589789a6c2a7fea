#pragma once
// The values and exact derivatives of a JumpProblem from its terms (internal).
//
// Every term is evaluated in double for values, and in second-order jets seeded on its nonlinear
// inputs u for derivatives: the Jacobian is ∂f/∂u + Σ ∂G/∂u w and G, the Hessian of the
// Lagrangian gets Σ λ (∂²f/∂u² + Σ ∂²G/∂u² w) and the cross terms λ ∂G/∂u. The sparsity is found
// once, by evaluating every term at two generic points: structural zeros stay exact zeros in jet
// arithmetic.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "jumpopt/solve/nlp.hpp"
#include "term.hpp"

namespace jumpopt::trajopt::detail {

using TermList = std::vector<std::unique_ptr<Term>>;

/// A structurally nonzero Jacobian entry of a term.
struct JacobianEntry {
  int slot;  ///< index into the Jacobian values, or the variable for the objective row
  int local_row;
  int input;  ///< < K: a nonlinear direction; otherwise linear input input - K
};

/// A structurally nonzero coefficient of a term's Hessian.
struct HessianEntry {
  int slot;
  int local_row;
  int a, b;       ///< nonlinear directions (a >= b), or (direction a, linear input b)
  bool cross;     ///< false: ∂²/∂u_a∂u_b; true: ∂/∂u_a of G's column b
  double factor;  ///< 2 when both inputs are the same variable (a diagonal cross term)
};

/// Where a term's derivatives go.
struct TermEntries {
  std::vector<JacobianEntry> jacobian;
  std::vector<HessianEntry> hessian;
  int hessian_offset = 0;  ///< position of the term's coefficients among all of them
  /// A term without nonlinear inputs (the linear rows) is constant: its f per row and the value
  /// of each Jacobian entry, found once by the analysis; both empty for the other terms.
  bool constant = false;
  std::vector<double> constant_rows, constant_jacobian;
};

/// Buffers of the value evaluation, kept by the caller so that warm calls allocate nothing.
struct ValueWorkspace {
  std::vector<double> inputs, rows, coefficients;
};

/// The jet type's part of TermEvaluator (evaluator.cpp).
class DerivativeEngine;

class TermEvaluator {
 public:
  /// Finds the sparsity of `terms` (kept by reference: they must outlive the evaluator) over
  /// `variables` variables. `model` is the task's at the reference design, `free_links` the
  /// scalings of the free link lengths in the order of their variables. Throws InputError if a
  /// term has more nonlinear inputs than the largest jet has directions.
  TermEvaluator(const TermList& terms, const Model& model, const ConstraintSet& constraints,
                std::vector<LinkScaling> free_links, int variables);
  ~TermEvaluator();
  TermEvaluator(TermEvaluator&&) noexcept;

  const SparsityPattern& jacobianPattern() const { return jacobian_pattern_; }
  const SparsityPattern& hessianPattern() const { return hessian_pattern_; }

  /// The objective f and the rows g (of size `rows`) at x.
  void values(const Eigen::VectorXd& x, ValueWorkspace& workspace, int rows, double& f,
              Eigen::VectorXd& g) const;
  /// The Jacobian values, the objective's gradient and every term's Hessian coefficients at x
  /// (`hessian` sized by hessianCoefficients()).
  void derivatives(const Eigen::VectorXd& x, Eigen::VectorXd& jacobian, Eigen::VectorXd& gradient,
                   std::vector<double>& hessian) const;
  int hessianCoefficients() const { return static_cast<int>(hessian_slot_.size()); }
  /// The Hessian of the Lagrangian σ f + λᵀ g from the coefficients of derivatives().
  void hessianValues(const std::vector<double>& coefficients, double sigma_f,
                     const Eigen::Ref<const Eigen::VectorXd>& lambda,
                     Eigen::Ref<Eigen::VectorXd> values) const;

 private:
  void assignSlots();
  static void addConstantValues(const Term& term, const TermEntries& entries,
                                const Eigen::VectorXd& x, ValueWorkspace& workspace, double& f,
                                Eigen::VectorXd& g);

  const TermList* terms_;
  const Model* model_;
  const ConstraintSet* constraints_;
  std::vector<LinkScaling> free_links_;
  std::unique_ptr<DerivativeEngine> engine_;
  std::vector<TermEntries> entries_;  ///< per term
  SparsityPattern jacobian_pattern_, hessian_pattern_;
  std::vector<int> hessian_slot_;  ///< per Hessian coefficient: its slot
  std::vector<int> hessian_row_;   ///< per Hessian coefficient: its global row
};

}  // namespace jumpopt::trajopt::detail
