#pragma once
/// @file
/// Finite-difference check of an NlpProblem's derivatives (no solver needed).
///
/// Central differences with step h_j = step * max(1, |x_j|) for variable j:
/// - gradient: (f(x + h e_j) - f(x - h e_j)) / 2h against objectiveGradient();
/// - Jacobian: (g(x + h e_j) - g(x - h e_j)) / 2h, column by column, against jacobianValues() on
///   the declared pattern; a difference quotient that is not small where the pattern has no entry
///   is reported as an entry outside the pattern;
/// - Hessian of the Lagrangian (if the problem has one): central differences of the analytic
///   gradient of L = sigma_f f + lambda^T g (built from objectiveGradient() and jacobianValues(),
///   so check those first), against hessianValues() on its lower-triangle pattern.
///
/// The error of one entry is |analytic - numeric| / max(1, |analytic|, |numeric|): absolute for
/// small entries, relative for large ones. With the default step, correct derivatives give errors
/// around 1e-8 or less for well-scaled smooth functions; a wrong entry typically gives > 1e-3.

#include <string>

#include <Eigen/Core>

#include "jumpopt/solve/nlp.hpp"

namespace jumpopt {

/// The worst mismatch in one derivative block.
struct DerivativeBlockError {
  bool checked = false;    ///< false when the block does not exist (e.g. no exact Hessian)
  double max_error = 0.0;  ///< worst error over the declared entries (see the file comment)
  int row = -1;            ///< position of that entry (row = -1 for the gradient)
  int col = -1;
  double analytic = 0.0;  ///< the two values at that position
  double numeric = 0.0;
  /// Entries without a declared position whose difference quotient exceeds zero_tolerance.
  int outside_pattern = 0;
  double max_outside = 0.0;  ///< largest |difference quotient| among them
  int outside_row = -1;
  int outside_col = -1;

  /// max_error and the error of the worst entry outside the pattern, whichever is larger.
  double worst() const;
};

struct DerivativeCheckReport {
  DerivativeBlockError gradient;
  DerivativeBlockError jacobian;
  DerivativeBlockError hessian;

  /// Largest worst() over the checked blocks.
  double worst() const;
  /// True if every checked block has worst() <= tolerance.
  bool passes(double tolerance) const { return worst() <= tolerance; }
  /// One line per block, for test failure messages and logs.
  std::string summary() const;
};

struct DerivativeCheckOptions {
  double step = 1e-6;  ///< relative finite-difference step
  /// A difference quotient at a position outside the pattern counts as a missing entry when its
  /// magnitude exceeds this.
  double zero_tolerance = 1e-6;
  double sigma_f = 1.0;  ///< objective factor of the Lagrangian for the Hessian check
  /// Constraint multipliers for the Hessian check; empty = a fixed mix of positive and negative
  /// weights, so that every constraint's Hessian enters with a distinct factor.
  Eigen::VectorXd lambda;
};

/// Checks all derivative blocks at x. Evaluation errors propagate (std::invalid_argument for size
/// mismatches).
DerivativeCheckReport checkDerivatives(NlpProblem& problem,
                                       const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const DerivativeCheckOptions& options);

/// checkDerivatives with the default options and the given relative step.
inline DerivativeCheckReport checkDerivatives(NlpProblem& problem,
                                              const Eigen::Ref<const Eigen::VectorXd>& x,
                                              double step = 1e-6) {
  DerivativeCheckOptions options;
  options.step = step;
  return checkDerivatives(problem, x, options);
}

}  // namespace jumpopt
