#pragma once
// Joint feedback in a stance that does not squeeze the feet, and feedback kept within the
// feet's friction cones (internal; issue 21).
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/controllers.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::trajopt::detail {

/// `feedback` (joint torques added to a plan's feed-forward) without the part that only presses
/// the stance feet against each other. In a stance the accelerations change by N B τ and the
/// contact forces by G τ, with N = M⁻¹ − M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹ J M⁻¹ and G = −(J M⁻¹ Jᵀ)⁻¹ J M⁻¹ B.
/// When the stance closes a chain (the biped on both feet: 4 joints drive a 3-DOF chain), torques
/// in null(N B) move nothing and only change the internal forces G null(N B): joint PD on every
/// joint can fight itself as the state drifts, loading one foot and unloading the other. The
/// result has the same N B τ as `feedback` and, of all such torques, the contact-force change
/// G τ of least norm: it has no component along the internal forces. Without a null space (one
/// foot down) it is `feedback`. Its matrices have fixed largest sizes, as the dynamics' do (a
/// controller must not allocate). On the backflip it did not help (docs/method.md, "Stance
/// tracking"): the early lift-off there came from the reference's lag, not from a squeeze.
ActuatorVector<double> withoutInternalForce(const Model& model, const ConstraintSet& constraints,
                                            const DofVector<double>& q,
                                            const ActuatorVector<double>& feedback);

/// A feed-forward torque plus a fraction of its feedback.
struct ScaledFeedback {
  ActuatorVector<double> torque;  ///< feedforward + scale · feedback, as requested (not clamped)
  double scale = 1.0;             ///< s in [0, 1]
};

/// `feedforward + s feedback` with the largest s in [0, 1] for which the stance feet's contact
/// forces stay in their friction cones, as the simulator judges them (sim::Ground: f_n ≥ 0 and
/// |f_t| ≤ μ f_n at the μ under each foot), by a margin of 1e-4 of the robot's weight; if no s
/// does, the largest s that makes the worst foot's violation least. The forces are those of the
/// constrained dynamics at `state` (q and q̇: Coriolis and J̇ q̇ included, the guides' friction
/// too), with the torque clamped to the motors as the simulator clamps it: affine in s between
/// the s where an actuator reaches its limit, d(τ) = d(τ₀) + G (τ − τ₀), so the worst margin is
/// piecewise linear in s and its best s lies at one of its breakpoints, all of which are checked.
/// Feet on a rail and a ground without a cone (μ infinite) bound nothing. The rows are those of
/// `constraints` (the feet down and the guides): a rail the simulator holds stuck by its static
/// friction adds a row the controller does not know of. Allocates nothing.
///
/// The margin is what the controller cannot know of the simulator's forces: its drift
/// stabilization (Baumgarte, ~1e-6 m/s² of constraint acceleration at its tolerances, ~1e-6 N
/// here) and its integrator's states between two evaluations. 1e-4 of the weight (2 mN on the
/// biped) is a hundred times that, and no physical change of the cone.
ScaledFeedback feedbackWithinCone(const Model& model, const ConstraintSet& constraints,
                                  const sim::Ground& ground, const sim::State& state,
                                  const ActuatorVector<double>& feedforward,
                                  const ActuatorVector<double>& feedback);

}  // namespace jumpopt::trajopt::detail
