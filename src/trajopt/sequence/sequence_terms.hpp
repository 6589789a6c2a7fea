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

/// The kinematics of a knot's positions, q = u[0, n), at zero velocity: the clearance terms read
/// points only, and their jets then carry no velocity directions.
template <class S>
FrameKinematics<S> knotPositionKinematics(const ModelTpl<S>& model, const S* u) {
  const int n = model.dof();
  return forwardKinematics(model, segment(u, 0, n), DofVector<S>(DofVector<S>::Zero(n)));
}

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
/// The coordinates phase p's defects integrate: all, but in a free flight its body x and z,
/// whose CoM rows stand in for them (addFlightCentreOfMass).
std::vector<int> defectCoordinates(const JumpTask& task, const SequenceLayout& layout, int p);
/// Hermite–Simpson's rows of interval k → k + 1 of phase p in place of the trapezoid's: the
/// midpoint's q, q̇ on the Hermite cubic and Simpson's defects (sequence_midpoints.cpp).
void addHermiteSimpsonInterval(const JumpTask& task, const SequenceLayout& layout, int p, int k,
                               SequenceTerms& out);
/// With Hermite–Simpson, each midpoint's variables in `x` from its interval's knots: q, q̇ on the
/// Hermite cubic, q̈ and d their knots' means (sequence_midpoints.cpp). Nothing without.
void fillMidpoints(const JumpTask& task, const SequenceLayout& layout, Eigen::VectorXd& x);
void addSequenceContactStarts(const JumpTask& task, const SequenceLayout& layout,
                              SequenceTerms& out);
void addSequenceClearance(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
void addSequenceTorqueRegularization(const JumpTask& task, const SequenceLayout& layout,
                                     SequenceTerms& out);
/// Each landing foot's approach speed along its surface's normal, at least
/// JumpTask::touch_down_speed (sequence_touch_down.cpp; none when it is 0).
void addTouchDownSpeeds(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
/// The body point and the joints at least JumpTask::joint_clearance above the base ground's
/// plane at every knot (sequence_joint_clearance.cpp; none when it is empty).
void addJointClearance(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
/// The final stance's support ends: its feet with the least and the greatest start x (task.foot_x
/// for a foot of the first stance, the seed posture's for another), ties in the model's foot
/// order (sequence_support.cpp).
struct SupportEnds {
  int back = -1, front = -1;
};
SupportEnds finalSupportEnds(const JumpTask& task);
/// The CoM's x at least JumpTask::final_support_margin inside [x_back, x_front] of the final
/// stance's feet at each of its knots but the first (none when the margin is 0).
void addFinalSupport(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
/// The linear rows (sequence_rows.cpp): continuity, contact forces, motors, the objective.
void addSequenceLinearRows(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);

// Terrain, keep-out boxes and landing targets (sequence_terrain.cpp, issue 21).
/// Throws InputError for a surface index or a landing target out of range, or a bad terrain.
void checkSequenceTerrain(const JumpTask& task);
/// The clearance over the steps and keep-out boxes, the touch-downs' x-intervals on their step,
/// and the landing targets.
void addSequenceTerrain(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
/// The surface a stance foot of `phase` stands on: that of the phase it touched down in (the
/// first phase's for a foot down from the start).
int footSurface(const JumpTask& task, int phase, int foot);
/// Its height (flat ground: 0) [m] and its friction coefficient μ.
double footSurfaceHeight(const JumpTask& task, int phase, int foot);
double footFriction(const JumpTask& task, int phase, int foot);
/// The inclination β of the surface the foot stands on: the task's slope on the base ground (the
/// plane z = x tan β), 0 on a step's flat top [rad].
double footSurfaceSlope(const JumpTask& task, int phase, int foot);
/// How far the guess raises the robot's posture in `phase` at s = t / T ∈ [0, 1]: the highest
/// surface its feet stand on, in a flight from the one before to the one after [m].
double guessLift(const JumpTask& task, int phase, double s);

// seqflip: the flight's CoM rows, the rotation goals and the other objectives.
/// A free flight p's CoM rows in place of its body x and z defects (sequence_flight.cpp).
void addFlightCentreOfMass(const JumpTask& task, const SequenceLayout& layout, int p,
                           SequenceTerms& out);
/// The phases' rotations, the time, height and energy objectives (sequence_goals.cpp).
void addSequenceGoals(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out);
/// The goals' variable bounds: P⁺, P⁻ ≥ 0.
void boundSequenceGoals(const SequenceLayout& layout, Eigen::VectorXd& lower);
/// How far the guess turns the body's pitch in `phase` at s = t / T ∈ [0, 1]: the rotations of
/// the phases before it, and its own spread linearly over it [rad] (sequence_goals.cpp).
double guessPitch(const JumpTask& task, int phase, double s);

}  // namespace jumpopt::trajopt::detail
