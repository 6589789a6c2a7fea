#pragma once
// Joint feedback in a stance that does not squeeze the feet (internal; issue 21).
#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::trajopt::detail {

/// `feedback` (joint torques added to a plan's feed-forward) without the part that only presses
/// the stance feet against each other. In a stance the accelerations change by N B τ and the
/// contact forces by G τ, with N = M⁻¹ − M⁻¹ Jᵀ (J M⁻¹ Jᵀ)⁻¹ J M⁻¹ and G = −(J M⁻¹ Jᵀ)⁻¹ J M⁻¹ B.
/// When the stance closes a chain (the biped on both feet: 4 joints drive a 3-DOF chain), torques
/// in null(N B) move nothing and only change the internal forces G null(N B). Joint PD on every
/// joint then fights itself as the state drifts, and its internal force unloads one foot (the
/// backflip's right foot left the ground 21 ms early). The result has the same N B τ as
/// `feedback` and, of all such torques, the contact-force change G τ of least norm: it has no
/// component along the internal forces. Without a null space (one foot down) it is `feedback`.
/// Allocates nothing (a controller's rule).
ActuatorVector<double> withoutInternalForce(const Model& model, const ConstraintSet& constraints,
                                            const DofVector<double>& q,
                                            const ActuatorVector<double>& feedback);

}  // namespace jumpopt::trajopt::detail
