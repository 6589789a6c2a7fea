#pragma once
// The bounds of a JumpProblem's variables (internal).
#include <Eigen/Core>

#include "layout.hpp"

namespace jumpopt::trajopt::detail {

struct VariableBounds {
  Eigen::VectorXd lower, upper;
};

/// Joint limits, the body clear of the ground, the held start, the gait's touch-down, the
/// contact forces the flight does not keep, the torque limits, the design values' and T's
/// ranges, the power split's signs; the joint limits and the clearance at the midpoints too.
VariableBounds variableBounds(const JumpTask& task, const ConstraintSet& constraints,
                              const Layout& layout);

}  // namespace jumpopt::trajopt::detail
