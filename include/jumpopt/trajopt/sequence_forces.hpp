#pragma once
/// @file
/// The contact forces of a sequence plan (issue 21): what each stance foot pushes on the ground
/// with, from the knots' q, q̇, τ and their phase's contacts by the constrained dynamics (eq. 28,
/// forwardDynamics). At a knot these are the NLP's own forces d (it holds eq. 28 there to its
/// tolerance); between knots, at a state interpolated from the knots, they are what the plan asks
/// of the ground where the NLP checks no cone. sequence_knots.csv writes them per knot.
#include <vector>

#include <Eigen/Core>

#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/simulator.hpp"
#include "jumpopt/trajopt/jump_task.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"

namespace jumpopt::trajopt {

/// The task's ground as the simulator sees it: the base plane's slope and μ, and its steps and
/// keep-out boxes (a foot, the body or a joint that enters a box ends a run as a collision; the
/// NLP's clearance rows hold at the knots only). The checker simulates on it, and footForces
/// gives forces in its frame.
sim::Ground taskGround(const JumpTask& task);

/// The constrained dynamics (eq. 28) at each knot of `plan` with its phase's contacts: q̈ and
/// the constraint forces d (ok false where the stance is singular, a straight leg).
std::vector<Acceleration<double>> knotDynamics(const JumpTask& task, const SequencePlan& plan);

/// Each foot's force on the robot in the frame the simulator judges a slip in (taskGround's:
/// the base plane's normal and its tangent, +x up the slope; a step's top shares the base
/// plane's frame there), one entry per foot of the model: 0 for a foot not in `contacts`, NaN
/// for a stance foot where the dynamics are singular.
struct FootForces {
  std::vector<double> normal;      ///< [N], > 0 pushing the robot up
  std::vector<double> tangential;  ///< [N]
};

/// The feet's forces in `a`, one evaluation of eq. 28 with `contacts`.
FootForces footForces(const JumpTask& task, const ConstraintSet& contacts,
                      const Acceleration<double>& a);

/// The feet's forces at one state with `contacts` (eq. 28 at q, q̇, τ).
FootForces footForcesAt(const JumpTask& task, const ConstraintSet& contacts,
                        const DofVector<double>& q, const DofVector<double>& qd,
                        const ActuatorVector<double>& tau);

/// The feet's forces at each knot of `plan` (knots x feet, in model.feet's order). At a
/// touch-down's first knot they are the forces just after the impact (eq. 28 at q⁺, q̇⁺ and the
/// knot's τ), not the impact's impulse ξ, which the plan does not keep.
struct KnotContactForces {
  Eigen::MatrixXd normal, tangential;  ///< knots x feet [N]
};
KnotContactForces knotContactForces(const JumpTask& task, const SequencePlan& plan);

}  // namespace jumpopt::trajopt
