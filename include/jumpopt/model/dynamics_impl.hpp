#pragma once
/// @file
/// Template definitions of dynamics.hpp. Include this only to instantiate a new scalar type; the
/// library instantiates double and ADScalar in src/model/dynamics.cpp.

#include <Eigen/Cholesky>
#include <cassert>

#include "jumpopt/model/dynamics.hpp"

namespace jumpopt {

namespace detail {

template <class Scalar>
Scalar bodyCoordinate(const ModelTpl<Scalar>& model, const DofVector<Scalar>& q, BodyAxis axis) {
  const BodyCoordinate& c = model.body.coordinates[static_cast<int>(axis)];
  return c.index >= 0 ? q[c.index] : Scalar(c.value);
}

template <class Scalar>
Scalar bodyRate(const ModelTpl<Scalar>& model, const DofVector<Scalar>& qd, BodyAxis axis) {
  const int index = model.bodyIndex(axis);
  return index >= 0 ? qd[index] : Scalar(0.0);
}

/// Sign with sign(0) = 0, usable for AD scalars (whose derivative it does not carry).
template <class Scalar>
double signOf(const Scalar& v) {
  return v > Scalar(0.0) ? 1.0 : (v < Scalar(0.0) ? -1.0 : 0.0);
}

}  // namespace detail

template <class Scalar>
FrameKinematics<Scalar> forwardKinematics(const ModelTpl<Scalar>& model,
                                          const std::type_identity_t<DofVector<Scalar>>& q,
                                          const std::type_identity_t<DofVector<Scalar>>& qd) {
  assert(q.size() == model.dof() && qd.size() == model.dof());
  const int frames = model.frameCount();
  FrameKinematics<Scalar> kin;
  kin.origin.resize(2, frames);
  kin.origin_velocity.resize(2, frames);
  kin.angle.resize(frames);
  kin.angular_velocity.resize(frames);
  kin.qd = qd;

  kin.origin.col(0) << detail::bodyCoordinate(model, q, BodyAxis::X),
      detail::bodyCoordinate(model, q, BodyAxis::Z);
  kin.origin_velocity.col(0) << detail::bodyRate(model, qd, BodyAxis::X),
      detail::bodyRate(model, qd, BodyAxis::Z);
  kin.angle[0] = detail::bodyCoordinate(model, q, BodyAxis::Alpha);
  kin.angular_velocity[0] = detail::bodyRate(model, qd, BodyAxis::Alpha);

  // Joints are ordered parents first, so each parent frame is complete when its child is reached.
  for (int f = 1; f < frames; ++f) {
    const Joint<Scalar>& joint = model.joints[f - 1];
    const int parent = joint.parent_frame;
    const Vec2<Scalar> arm = rotate<Scalar>(kin.angle[parent], joint.position);
    kin.origin.col(f) = kin.origin.col(parent) + arm;
    kin.origin_velocity.col(f) =
        kin.origin_velocity.col(parent) + kin.angular_velocity[parent] * perpendicular<Scalar>(arm);
    kin.angle[f] = kin.angle[parent] + q[joint.index];
    kin.angular_velocity[f] = kin.angular_velocity[parent] + qd[joint.index];
  }
  return kin;
}

template <class Scalar>
Vec2<Scalar> pointPosition(const FrameKinematics<Scalar>& kin, const FramePoint<Scalar>& point) {
  return kin.origin.col(point.frame) + rotate<Scalar>(kin.angle[point.frame], point.local);
}

template <class Scalar>
Vec2<Scalar> pointVelocity(const FrameKinematics<Scalar>& kin, const FramePoint<Scalar>& point) {
  const Vec2<Scalar> arm = rotate<Scalar>(kin.angle[point.frame], point.local);
  return kin.origin_velocity.col(point.frame) +
         kin.angular_velocity[point.frame] * perpendicular<Scalar>(arm);
}

template <class Scalar>
PointJacobian<Scalar> pointJacobian(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin,
                                    const FramePoint<Scalar>& point) {
  PointJacobian<Scalar> jac = PointJacobian<Scalar>::Zero(2, model.dof());
  if (const int ix = model.bodyIndex(BodyAxis::X); ix >= 0) jac(0, ix) = Scalar(1.0);
  if (const int iz = model.bodyIndex(BodyAxis::Z); iz >= 0) jac(1, iz) = Scalar(1.0);
  const Vec2<Scalar> p = pointPosition(kin, point);
  for (int f = point.frame; f >= 0; f = model.parentFrame(f)) {
    const int a = model.angleIndex(f);
    if (a >= 0) jac.col(a) = perpendicular<Scalar>(Vec2<Scalar>(p - kin.origin.col(f)));
  }
  return jac;
}

template <class Scalar>
Vec2<Scalar> pointBiasAcceleration(const ModelTpl<Scalar>& model,
                                   const FrameKinematics<Scalar>& kin,
                                   const FramePoint<Scalar>& point) {
  const Vec2<Scalar> v = pointVelocity(kin, point);
  Vec2<Scalar> bias = Vec2<Scalar>::Zero();
  for (int f = point.frame; f >= 0; f = model.parentFrame(f)) {
    const int a = model.angleIndex(f);
    if (a >= 0)
      bias += kin.qd[a] * perpendicular<Scalar>(Vec2<Scalar>(v - kin.origin_velocity.col(f)));
  }
  return bias;
}

template <class Scalar>
Vec2<Scalar> comPosition(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin) {
  Vec2<Scalar> weighted = Vec2<Scalar>::Zero();
  for (int f = 0; f < model.frameCount(); ++f)
    weighted += frameMass(model, f) * pointPosition(kin, centreOfMassPoint(model, f));
  return weighted / model.totalMass();
}

template <class Scalar>
Vec2<Scalar> comVelocity(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin) {
  Vec2<Scalar> weighted = Vec2<Scalar>::Zero();
  for (int f = 0; f < model.frameCount(); ++f)
    weighted += frameMass(model, f) * pointVelocity(kin, centreOfMassPoint(model, f));
  return weighted / model.totalMass();
}

template <class Scalar>
PointJacobian<Scalar> comJacobian(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin) {
  PointJacobian<Scalar> weighted = PointJacobian<Scalar>::Zero(2, model.dof());
  for (int f = 0; f < model.frameCount(); ++f)
    weighted += frameMass(model, f) * pointJacobian(model, kin, centreOfMassPoint(model, f));
  return weighted / model.totalMass();
}

template <class Scalar>
DofMatrix<Scalar> massMatrix(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin) {
  const int n = model.dof();
  DofMatrix<Scalar> mass = DofMatrix<Scalar>::Zero(n, n);
  for (int f = 0; f < model.frameCount(); ++f) {
    const PointJacobian<Scalar> jac = pointJacobian(model, kin, centreOfMassPoint(model, f));
    mass.noalias() += frameMass(model, f) * (jac.transpose() * jac);
    // The link's pitch is the sum of the angles on its chain: J_phi has ones there.
    const Scalar inertia = frameInertia(model, f);
    for (int a = f; a >= 0; a = model.parentFrame(a)) {
      const int ia = model.angleIndex(a);
      if (ia < 0) continue;
      for (int b = f; b >= 0; b = model.parentFrame(b)) {
        const int ib = model.angleIndex(b);
        if (ib >= 0) mass(ia, ib) += inertia;
      }
    }
  }
  return mass;
}

template <class Scalar>
DofVector<Scalar> gravityForces(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin) {
  DofVector<Scalar> forces = DofVector<Scalar>::Zero(model.dof());
  for (int f = 0; f < model.frameCount(); ++f)
    forces += (frameMass(model, f) * model.gravity) *
              pointJacobian(model, kin, centreOfMassPoint(model, f)).row(1).transpose();
  return forces;
}

template <class Scalar>
DofVector<Scalar> nonlinearEffects(const ModelTpl<Scalar>& model,
                                   const FrameKinematics<Scalar>& kin) {
  DofVector<Scalar> forces = DofVector<Scalar>::Zero(model.dof());
  for (int f = 0; f < model.frameCount(); ++f) {
    const FramePoint<Scalar> com = centreOfMassPoint(model, f);
    Vec2<Scalar> acceleration = pointBiasAcceleration(model, kin, com);
    acceleration.y() += model.gravity;
    forces += frameMass(model, f) * (pointJacobian(model, kin, com).transpose() * acceleration);
  }
  return forces;
}

template <class Scalar>
DofVector<Scalar> actuationForces(const ModelTpl<Scalar>& model,
                                  const std::type_identity_t<ActuatorVector<Scalar>>& tau) {
  assert(tau.size() == model.actuatorCount());
  DofVector<Scalar> forces = DofVector<Scalar>::Zero(model.dof());
  for (int k = 0; k < model.actuatorCount(); ++k)
    forces[model.joints[model.actuatedJoints()[k]].index] = tau[k];
  return forces;
}

template <class Scalar>
Scalar kineticEnergy(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin) {
  // Summed body by body (not as q̇ᵀMq̇/2) so that it checks the mass matrix independently.
  Scalar energy(0.0);
  for (int f = 0; f < model.frameCount(); ++f) {
    const Vec2<Scalar> v = pointVelocity(kin, centreOfMassPoint(model, f));
    energy += 0.5 * frameMass(model, f) * v.squaredNorm() +
              0.5 * frameInertia(model, f) * kin.angular_velocity[f] * kin.angular_velocity[f];
  }
  return energy;
}

template <class Scalar>
Scalar potentialEnergy(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin) {
  Scalar energy(0.0);
  for (int f = 0; f < model.frameCount(); ++f)
    energy += frameMass(model, f) * model.gravity * pointPosition(kin, centreOfMassPoint(model, f)).y();
  return energy;
}

// --- constraints ----------------------------------------------------------------------------

template <class Scalar>
ConstraintVector<Scalar> constraintValues(const ModelTpl<Scalar>& model,
                                          const FrameKinematics<Scalar>& kin,
                                          const ConstraintSet& constraints) {
  ConstraintVector<Scalar> values(constraints.size());
  for (int r = 0; r < constraints.size(); ++r) {
    const ConstraintRow& row = constraints.rows()[r];
    const int axis = static_cast<int>(row.axis);
    if (row.kind == ConstraintRow::Kind::BodyGuide)
      values[r] = axis == 2 ? kin.angle[0] : kin.origin(axis, 0);
    else
      values[r] = pointPosition(kin, footPoint(model, row.foot))[axis];
  }
  return values;
}

template <class Scalar>
ConstraintMatrix<Scalar> constraintJacobian(const ModelTpl<Scalar>& model,
                                            const FrameKinematics<Scalar>& kin,
                                            const ConstraintSet& constraints) {
  ConstraintMatrix<Scalar> jac = ConstraintMatrix<Scalar>::Zero(constraints.size(), model.dof());
  for (int r = 0; r < constraints.size(); ++r) {
    const ConstraintRow& row = constraints.rows()[r];
    if (row.kind == ConstraintRow::Kind::BodyGuide)
      jac(r, model.bodyIndex(row.axis)) = Scalar(1.0);
    else
      jac.row(r) = pointJacobian(model, kin, footPoint(model, row.foot)).row(static_cast<int>(row.axis));
  }
  return jac;
}

template <class Scalar>
ConstraintVector<Scalar> constraintVelocities(const ModelTpl<Scalar>& model,
                                              const FrameKinematics<Scalar>& kin,
                                              const ConstraintSet& constraints) {
  ConstraintVector<Scalar> velocities(constraints.size());
  for (int r = 0; r < constraints.size(); ++r) {
    const ConstraintRow& row = constraints.rows()[r];
    const int axis = static_cast<int>(row.axis);
    if (row.kind == ConstraintRow::Kind::BodyGuide)
      velocities[r] = axis == 2 ? kin.angular_velocity[0] : kin.origin_velocity(axis, 0);
    else
      velocities[r] = pointVelocity(kin, footPoint(model, row.foot))[axis];
  }
  return velocities;
}

template <class Scalar>
ConstraintVector<Scalar> constraintBiasAcceleration(const ModelTpl<Scalar>& model,
                                                    const FrameKinematics<Scalar>& kin,
                                                    const ConstraintSet& constraints) {
  ConstraintVector<Scalar> bias = ConstraintVector<Scalar>::Zero(constraints.size());
  for (int r = 0; r < constraints.size(); ++r) {
    const ConstraintRow& row = constraints.rows()[r];
    if (row.kind != ConstraintRow::Kind::BodyGuide)
      bias[r] = pointBiasAcceleration(model, kin, footPoint(model, row.foot))[static_cast<int>(row.axis)];
  }
  return bias;
}

template <class Scalar>
DofVector<Scalar> guideFrictionForces(const ModelTpl<Scalar>& model,
                                      const FrameKinematics<Scalar>& kin,
                                      const ConstraintSet& constraints) {
  DofVector<Scalar> forces = DofVector<Scalar>::Zero(model.dof());
  for (const BodyCoordinate& c : model.body.coordinates)
    if (c.mode == CoordinateMode::Free && c.friction > 0.0)
      forces[c.index] -= c.friction * detail::signOf(kin.qd[c.index]);
  for (int foot = 0; foot < static_cast<int>(model.feet.size()); ++foot) {
    const auto& rail = model.feet[foot].rail;
    if (!rail || rail->friction <= 0.0 || constraints.inStance(foot)) continue;
    const int along = rail->held == BodyAxis::X ? 1 : 0;  // the rail's free direction
    const FramePoint<Scalar> point = footPoint(model, foot);
    const double sign = detail::signOf(pointVelocity(kin, point)[along]);
    forces -= (rail->friction * sign) * pointJacobian(model, kin, point).row(along).transpose();
  }
  return forces;
}

// --- forward dynamics -----------------------------------------------------------------------

template <class Scalar>
Acceleration<Scalar> forwardDynamics(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin,
                                     const std::type_identity_t<ActuatorVector<Scalar>>& tau,
                                     const ConstraintSet& constraints,
                                     const std::type_identity_t<DofVector<Scalar>>& external_force,
                                     const std::type_identity_t<ConstraintVector<Scalar>>&
                                         desired_constraint_acceleration) {
  const int n = model.dof();
  const int m = constraints.size();
  DofVector<Scalar> rhs = actuationForces(model, tau) - nonlinearEffects(model, kin);
  if (external_force.size() > 0) rhs += external_force;

  Acceleration<Scalar> result;
  const Eigen::LLT<DofMatrix<Scalar>> mass_llt(massMatrix(model, kin));
  if (mass_llt.info() != Eigen::Success) {
    result.qdd = DofVector<Scalar>::Zero(n);
    result.force = ConstraintVector<Scalar>::Zero(m);
    return result;
  }
  result.qdd = mass_llt.solve(rhs);
  result.force = ConstraintVector<Scalar>::Zero(m);
  result.ok = true;
  if (m == 0) return result;

  const ConstraintMatrix<Scalar> jac = constraintJacobian(model, kin, constraints);
  // Schur complement J M⁻¹ Jᵀ, positive definite when the rows are independent.
  using SchurMatrix =
      Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConstraints, kMaxConstraints>;
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxConstraints>
      minv_jt = mass_llt.solve(jac.transpose());
  ConstraintVector<Scalar> target = -constraintBiasAcceleration(model, kin, constraints) - jac * result.qdd;
  if (desired_constraint_acceleration.size() > 0) target += desired_constraint_acceleration;
  const Eigen::LLT<SchurMatrix> schur_llt(SchurMatrix(jac * minv_jt));
  if (schur_llt.info() != Eigen::Success) {
    result.ok = false;
    return result;
  }
  result.force = schur_llt.solve(target);
  result.qdd += minv_jt * result.force;
  return result;
}

}  // namespace jumpopt
