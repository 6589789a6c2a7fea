#pragma once
// The terms of a contact sequence's NLP (internal; issue 21, step 2): what JumpProblem's families
// do for one stance, per phase and across the phases' boundaries. docs/method.md, "Contact
// sequences", gives the equations.
#include <memory>
#include <vector>

#include "../terms/assembly.hpp"
#include "../terms/evaluator.hpp"
#include "sequence_layout.hpp"

namespace jumpopt::trajopt::detail {

/// The terms and rows of a sequence, in the order of its rows.
struct SequenceTerms {
  TermList terms;
  RowTable rows;
};

/// Every term and row of the sequence `layout` numbers (task.phases, flat ground).
SequenceTerms sequenceTerms(const JumpTask& task, const SequenceLayout& layout);

/// The nonlinear terms (sequence_terms.cpp), added to `out`.
void addSequenceDynamics(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
void addSequenceDefects(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
void addSequenceContactStarts(const JumpTask& task, const SequenceLayout& layout,
                              SequenceTerms& out);
void addSequenceClearance(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
void addSequenceTorqueRegularization(const JumpTask& task, const SequenceLayout& layout,
                                     SequenceTerms& out);
/// The linear rows (sequence_rows.cpp): continuity, contact forces, motors, the objective.
void addSequenceLinearRows(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);

// seqflip: the flight's CoM rows, the rotation goals and the other objectives.
/// A free flight p's CoM rows in place of its body x and z defects (sequence_flight.cpp).
void addFlightCentreOfMass(const JumpTask& task, const SequenceLayout& layout, int p,
                           SequenceTerms& out);
/// The phases' rotations, the time, height and energy objectives (sequence_goals.cpp).
void addSequenceGoals(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
/// The goals' variable bounds: P⁺, P⁻ ≥ 0.
void boundSequenceGoals(const SequenceLayout& layout, Eigen::VectorXd& lower);

}  // namespace jumpopt::trajopt::detail
