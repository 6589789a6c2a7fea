#pragma once
// Joint feedback in a stance that does not squeeze the feet (internal; issue 21).
#include "jumpopt/model/dynamics.hpp"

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

}  // namespace jumpopt::trajopt::detail
