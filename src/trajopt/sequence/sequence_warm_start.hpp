#pragma once
// A contact sequence's NLP point from a previous plan of the same phases (internal;
// SequenceProblem::initialGuessFrom).
#include <Eigen/Core>

#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_layout.hpp"

namespace jumpopt::trajopt::detail {

/// Every variable of the sequence's NLP from `plan`, before the variables' bounds are applied:
/// q, q̇ and the free durations as the plan has them; q̈ and the contact forces from each
/// knot's constrained dynamics under the plan's τ (the NLP's own rows, solved for them); the
/// torque variables fitted to the plan's τ at the knots (exact for the task's own order); each
/// touch-down's impulse from the plan's velocity jump, M (q̇⁺ − q̇⁻) = Jᵀ ξ by least squares;
/// the first phase's free feet where the first knot puts them; the power split from τ θ̇.
/// Throws std::invalid_argument if the plan's knots, phases or columns are not the layout's.
Eigen::VectorXd sequenceWarmStart(const JumpTask& task, const SequenceLayout& layout,
                                  const SequencePlan& plan);

}  // namespace jumpopt::trajopt::detail
