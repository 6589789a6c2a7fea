#pragma once
/// @file
/// Kinematics and rigid-body dynamics of a planar robot, generic over its description and
/// templated on the scalar:
///
///   M(q) q̈ + C(q, q̇) = B τ + Q_ext + J(q)ᵀ d,        h(q) = p for the active constraint rows,
///
/// where C holds the Coriolis, centrifugal and gravity terms, and the rows of h are the world
/// coordinates of the stance feet and the guided coordinates (paper eqs. 1, 4, 5, 24, 30).
///
/// Method. Every frame (body, links) has an origin o_k and a pitch phi_k that is a sum of
/// coordinates, so for a point p carried by frame f
///   ∂p/∂q_x = e_x,  ∂p/∂q_z = e_z,  ∂p/∂q_a = perp(p - o_a) for each angle a on f's chain,
///   J̇ q̇ = Σ_a q̇_a perp(v_p - v_{o_a}),
/// with perp(w) = (w_z, -w_x) (see rotate() for the sign). Then M = Σ_b m_b J_bᵀ J_b + I_b J_φbᵀ J_φb
/// and C = Σ_b m_b J_bᵀ (J̇_b q̇ + g e_z); planar rotation has no gyroscopic term. This costs
/// O(frames × n²) for M, which for a dozen coordinates beats recursive algorithms on overhead.
///
/// Double and ADScalar are instantiated in the library; include dynamics_impl.hpp to instantiate
/// another scalar type.

#include <string>
#include <type_traits>
#include <vector>

#include "jumpopt/model/model.hpp"

namespace jumpopt {

/// Positions and velocities of every frame (the body and each link), the result of
/// forwardKinematics(). Every other function reads from it, so kinematics runs once per state.
template <class Scalar>
struct FrameKinematics {
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic, 0, 2, kMaxFrames> origin;            ///< [m]
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic, 0, 2, kMaxFrames> origin_velocity;   ///< [m/s]
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxFrames, 1> angle;             ///< pitch [rad]
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxFrames, 1> angular_velocity;  ///< [rad/s]
  /// cos and sin of each frame's pitch, computed once (trigonometry dominated the cost).
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic, 0, 2, kMaxFrames> cos_sin;
  DofVector<Scalar> qd;  ///< the generalized velocity the velocities were computed from

  /// A vector given in `frame` expressed in the world.
  Vec2<Scalar> toWorld(int frame, const Vec2<Scalar>& v) const {
    return rotateBy<Scalar>(cos_sin(0, frame), cos_sin(1, frame), v);
  }
};

template <class Scalar>
FrameKinematics<Scalar> forwardKinematics(const ModelTpl<Scalar>& model,
                                          const std::type_identity_t<DofVector<Scalar>>& q,
                                          const std::type_identity_t<DofVector<Scalar>>& qd);

/// A point fixed in a frame (a foot, a centre of mass, a joint).
template <class Scalar>
struct FramePoint {
  int frame = 0;
  Vec2<Scalar> local = Vec2<Scalar>::Zero();  ///< position in the frame [m]
};

template <class Scalar>
Vec2<Scalar> pointPosition(const FrameKinematics<Scalar>& kin, const FramePoint<Scalar>& point);
template <class Scalar>
Vec2<Scalar> pointVelocity(const FrameKinematics<Scalar>& kin, const FramePoint<Scalar>& point);
/// ∂p/∂q, 2 x n.
template <class Scalar>
PointJacobian<Scalar> pointJacobian(const ModelTpl<Scalar>& model,
                                    const FrameKinematics<Scalar>& kin,
                                    const FramePoint<Scalar>& point);
/// J̇(q, q̇) q̇ of the point: its acceleration when q̈ = 0.
template <class Scalar>
Vec2<Scalar> pointBiasAcceleration(const ModelTpl<Scalar>& model,
                                   const FrameKinematics<Scalar>& kin,
                                   const FramePoint<Scalar>& point);

template <class Scalar>
FramePoint<Scalar> footPoint(const ModelTpl<Scalar>& model, int foot) {
  return {model.feet[foot].frame, model.feet[foot].position};
}
/// The centre of mass of a frame's rigid body (the body or a link).
template <class Scalar>
FramePoint<Scalar> centreOfMassPoint(const ModelTpl<Scalar>& model, int frame) {
  return {frame, frame == 0 ? model.body.com : model.joints[frame - 1].link.com};
}
template <class Scalar>
Scalar frameMass(const ModelTpl<Scalar>& model, int frame) {
  return frame == 0 ? model.body.mass : model.joints[frame - 1].link.mass;
}
template <class Scalar>
Scalar frameInertia(const ModelTpl<Scalar>& model, int frame) {
  return frame == 0 ? model.body.inertia : model.joints[frame - 1].link.inertia;
}

/// Centre of mass of the whole robot.
template <class Scalar>
Vec2<Scalar> comPosition(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin);
template <class Scalar>
Vec2<Scalar> comVelocity(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin);
template <class Scalar>
PointJacobian<Scalar> comJacobian(const ModelTpl<Scalar>& model,
                                  const FrameKinematics<Scalar>& kin);

/// M(q), symmetric positive definite for a valid model.
template <class Scalar>
DofMatrix<Scalar> massMatrix(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin);
/// C(q, q̇): Coriolis, centrifugal and gravity forces (left-hand side of eq. 1).
template <class Scalar>
DofVector<Scalar> nonlinearEffects(const ModelTpl<Scalar>& model,
                                   const FrameKinematics<Scalar>& kin);
/// M(q) and C(q, q̇) together, sharing the bodies' Jacobians (what forward dynamics needs).
template <class Scalar>
void massMatrixAndNonlinearEffects(const ModelTpl<Scalar>& model,
                                   const FrameKinematics<Scalar>& kin, DofMatrix<Scalar>& mass,
                                   DofVector<Scalar>& nonlinear);
/// The gravity part of C alone, ∂V/∂q.
template <class Scalar>
DofVector<Scalar> gravityForces(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin);
/// B: n x (number of actuators), mapping the actuated joints' torques to generalized forces.
Eigen::MatrixXd actuationMatrix(const Model& model);
/// B τ without forming B.
template <class Scalar>
DofVector<Scalar> actuationForces(const ModelTpl<Scalar>& model,
                                  const std::type_identity_t<ActuatorVector<Scalar>>& tau);

template <class Scalar>
Scalar kineticEnergy(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin);
/// Gravitational potential energy, zero at z = 0.
template <class Scalar>
Scalar potentialEnergy(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin);

// --- holonomic constraints ------------------------------------------------------------------

/// One row of the stacked constraint h(q): a world coordinate of a foot, or a guided body
/// coordinate, or the held coordinate of a foot rail.
struct ConstraintRow {
  enum class Kind { FootContact, BodyGuide, FootRail };
  Kind kind = Kind::FootContact;
  int foot = -1;                ///< the foot (FootContact, FootRail)
  BodyAxis axis = BodyAxis::X;  ///< which coordinate the row holds
  /// "foot.x", "body.x", "foot.rail.x": used in reports and error messages.
  std::string label(const Model& model) const;
};

/// The active constraint rows for a set of feet in stance: two rows per stance foot (x, z), in
/// the order given, then one row per guided body coordinate, then one per rail of a foot in
/// flight. A rail on a stance foot adds nothing: the contact already holds that coordinate.
/// For the single-DOF leg in stance this is the paper's eq. (24): [foot x, foot z, body x].
class ConstraintSet {
 public:
  /// No constraint at all: the free robot, guides released too.
  ConstraintSet() = default;
  /// Throws std::invalid_argument on an unknown or repeated foot, or too many rows.
  /// `extra_rows` are appended last: a simulator holds a rail stuck by its static friction
  /// with a BodyGuide row on a free coordinate, or a FootRail row along a rail's free direction.
  ConstraintSet(const Model& model, const std::vector<int>& stance_feet,
                const std::vector<ConstraintRow>& extra_rows = {});
  /// Feet given by name; throws std::invalid_argument naming an unknown foot.
  static ConstraintSet forFeet(const Model& model, const std::vector<std::string>& stance_feet);
  /// Every foot of the model in stance.
  static ConstraintSet allFeet(const Model& model);
  /// No foot in stance: only the guides act (flight).
  static ConstraintSet flight(const Model& model) { return ConstraintSet(model, {}); }

  int size() const { return static_cast<int>(rows_.size()); }
  const std::vector<ConstraintRow>& rows() const { return rows_; }
  const std::vector<int>& stanceFeet() const { return stance_feet_; }
  bool inStance(int foot) const;
  /// Whether a row of this kind, foot and axis is in the set.
  bool holds(ConstraintRow::Kind kind, int foot, BodyAxis axis) const;

 private:
  std::vector<ConstraintRow> rows_;
  std::vector<int> stance_feet_;
};

/// h(q) for the rows of the set (world positions of stance feet, guided coordinates).
template <class Scalar>
ConstraintVector<Scalar> constraintValues(const ModelTpl<Scalar>& model,
                                          const FrameKinematics<Scalar>& kin,
                                          const ConstraintSet& constraints);
/// J(q) = ∂h/∂q.
template <class Scalar>
ConstraintMatrix<Scalar> constraintJacobian(const ModelTpl<Scalar>& model,
                                            const FrameKinematics<Scalar>& kin,
                                            const ConstraintSet& constraints);
/// J(q) q̇, the velocities of the rows, without forming J.
template <class Scalar>
ConstraintVector<Scalar> constraintVelocities(const ModelTpl<Scalar>& model,
                                              const FrameKinematics<Scalar>& kin,
                                              const ConstraintSet& constraints);
/// J̇(q, q̇) q̇.
template <class Scalar>
ConstraintVector<Scalar> constraintBiasAcceleration(const ModelTpl<Scalar>& model,
                                                    const FrameKinematics<Scalar>& kin,
                                                    const ConstraintSet& constraints);

/// Generalized force of the guides' Coulomb friction: each rail with friction f pushes with -f
/// sign(v) along its free direction, v being the sliding speed (zero force at zero speed: whether
/// a rail sticks is the simulator's decision). Rails of stance feet do not slide.
template <class Scalar>
DofVector<Scalar> guideFrictionForces(const ModelTpl<Scalar>& model,
                                      const FrameKinematics<Scalar>& kin,
                                      const ConstraintSet& constraints);

// --- forward dynamics -----------------------------------------------------------------------

template <class Scalar>
struct Acceleration {
  DofVector<Scalar> qdd;           ///< q̈
  ConstraintVector<Scalar> force;  ///< d, one per constraint row [N] (the reactions Jᵀd)
  bool ok = false;                 ///< false if M or J M⁻¹ Jᵀ is not positive definite
};

/// Solves the paper's eq. (28),
///   [ M  -Jᵀ ] [ q̈ ]   [ B τ + Q_ext - C   ]
///   [ J   0  ] [ d ] = [ -J̇ q̇ + ḧ_desired ],
/// by the Schur complement (Cholesky of M and of J M⁻¹ Jᵀ). `desired_constraint_acceleration`
/// (ḧ of the rows, default zero) lets a simulator add drift stabilization. With an empty
/// constraint set this is the free forward dynamics q̈ = M⁻¹ (B τ + Q_ext - C).
template <class Scalar>
Acceleration<Scalar> forwardDynamics(
    const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin,
    const std::type_identity_t<ActuatorVector<Scalar>>& tau, const ConstraintSet& constraints,
    const std::type_identity_t<DofVector<Scalar>>& external_force = {},
    const std::type_identity_t<ConstraintVector<Scalar>>& desired_constraint_acceleration = {});

/// Convenience overload computing the kinematics first.
template <class Scalar>
Acceleration<Scalar> forwardDynamics(const ModelTpl<Scalar>& model,
                                     const std::type_identity_t<DofVector<Scalar>>& q,
                                     const std::type_identity_t<DofVector<Scalar>>& qd,
                                     const std::type_identity_t<ActuatorVector<Scalar>>& tau,
                                     const ConstraintSet& constraints) {
  return forwardDynamics(model, forwardKinematics(model, q, qd), tau, constraints);
}

/// Throws InputError if the mass matrix is singular at q = 0: a coordinate that moves no mass
/// and no inertia (for example a joint whose subtree has zero mass and zero inertia). The field
/// names the coordinate's joint or body coordinate.
void checkMassMatrix(const Model& model);

}  // namespace jumpopt

#include "jumpopt/model/dynamics_extern.hpp"
