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

/// Cholesky factorization A = L Lᵀ for the small matrices of this library, in plain loops:
/// Eigen's general LLT costs several times more at a dozen rows (its overhead is sized for
/// large matrices), and these factorizations run at every stage of every integration step.
template <class Scalar, int MaxSize>
class SmallCholesky {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, MaxSize, MaxSize>;

  /// Factors a symmetric matrix (reads its lower triangle). False if not positive definite.
  template <class Derived>
  bool factor(const Eigen::MatrixBase<Derived>& a) {
    using std::sqrt;
    const int n = static_cast<int>(a.rows());
    l_.resize(n, n);
    for (int j = 0; j < n; ++j) {
      Scalar diagonal = a(j, j);
      for (int k = 0; k < j; ++k) diagonal -= l_(j, k) * l_(j, k);
      if (!(diagonal > Scalar(0.0))) return false;
      l_(j, j) = sqrt(diagonal);
      for (int i = j + 1; i < n; ++i) {
        Scalar value = a(i, j);
        for (int k = 0; k < j; ++k) value -= l_(i, k) * l_(j, k);
        l_(i, j) = value / l_(j, j);
      }
    }
    return true;
  }

  /// Overwrites b with A⁻¹ b.
  template <class Derived>
  void solveInPlace(Eigen::MatrixBase<Derived>& b) const {
    const int n = static_cast<int>(l_.rows());
    for (int i = 0; i < n; ++i) {  // L y = b
      Scalar value = b[i];
      for (int k = 0; k < i; ++k) value -= l_(i, k) * b[k];
      b[i] = value / l_(i, i);
    }
    for (int i = n - 1; i >= 0; --i) {  // Lᵀ x = y
      Scalar value = b[i];
      for (int k = i + 1; k < n; ++k) value -= l_(k, i) * b[k];
      b[i] = value / l_(i, i);
    }
  }

 private:
  Matrix l_;
};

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
  kin.cos_sin.resize(2, frames);
  kin.qd = qd;
  using std::cos;
  using std::sin;

  kin.origin.col(0) << detail::bodyCoordinate(model, q, BodyAxis::X),
      detail::bodyCoordinate(model, q, BodyAxis::Z);
  kin.origin_velocity.col(0) << detail::bodyRate(model, qd, BodyAxis::X),
      detail::bodyRate(model, qd, BodyAxis::Z);
  kin.angle[0] = detail::bodyCoordinate(model, q, BodyAxis::Alpha);
  kin.angular_velocity[0] = detail::bodyRate(model, qd, BodyAxis::Alpha);
  kin.cos_sin.col(0) << cos(kin.angle[0]), sin(kin.angle[0]);

  // Joints are ordered parents first, so each parent frame is complete when its child is reached.
  for (int f = 1; f < frames; ++f) {
    const Joint<Scalar>& joint = model.joints[f - 1];
    const int parent = joint.parent_frame;
    const Vec2<Scalar> arm = kin.toWorld(parent, joint.position);
    kin.origin.col(f) = kin.origin.col(parent) + arm;
    kin.origin_velocity.col(f) =
        kin.origin_velocity.col(parent) + kin.angular_velocity[parent] * perpendicular<Scalar>(arm);
    kin.angle[f] = kin.angle[parent] + q[joint.index];
    kin.angular_velocity[f] = kin.angular_velocity[parent] + qd[joint.index];
    kin.cos_sin.col(f) << cos(kin.angle[f]), sin(kin.angle[f]);
  }
  return kin;
}

template <class Scalar>
Vec2<Scalar> pointPosition(const FrameKinematics<Scalar>& kin, const FramePoint<Scalar>& point) {
  return kin.origin.col(point.frame) + kin.toWorld(point.frame, point.local);
}

template <class Scalar>
Vec2<Scalar> pointVelocity(const FrameKinematics<Scalar>& kin, const FramePoint<Scalar>& point) {
  const Vec2<Scalar> arm = kin.toWorld(point.frame, point.local);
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

namespace detail {

/// Adds a body's rotational inertia: its pitch is the sum of the angles on its chain, so J_φ
/// has ones there and I J_φᵀ J_φ adds I to every pair of chain angles.
template <class Scalar>
void addRotationalInertia(const ModelTpl<Scalar>& model, int frame, const Scalar& inertia,
                          DofMatrix<Scalar>& mass) {
  for (int a = frame; a >= 0; a = model.parentFrame(a)) {
    const int ia = model.angleIndex(a);
    if (ia < 0) continue;
    for (int b = frame; b >= 0; b = model.parentFrame(b)) {
      const int ib = model.angleIndex(b);
      if (ib >= 0) mass(ia, ib) += inertia;
    }
  }
}

}  // namespace detail

template <class Scalar>
DofMatrix<Scalar> massMatrix(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin) {
  const int n = model.dof();
  DofMatrix<Scalar> mass = DofMatrix<Scalar>::Zero(n, n);
  for (int f = 0; f < model.frameCount(); ++f) {
    const PointJacobian<Scalar> jac = pointJacobian(model, kin, centreOfMassPoint(model, f));
    // Coefficient-wise (lazy) products: for a dozen coordinates they beat Eigen's blocked GEMM.
    mass.noalias() += frameMass(model, f) * jac.transpose().lazyProduct(jac);
    detail::addRotationalInertia(model, f, frameInertia(model, f), mass);
  }
  return mass;
}

template <class Scalar>
void massMatrixAndNonlinearEffects(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin,
                                   DofMatrix<Scalar>& mass, DofVector<Scalar>& nonlinear) {
  const int n = model.dof();
  mass.setZero(n, n);
  nonlinear.setZero(n);
  for (int f = 0; f < model.frameCount(); ++f) {
    const FramePoint<Scalar> com = centreOfMassPoint(model, f);
    const PointJacobian<Scalar> jac = pointJacobian(model, kin, com);
    const Scalar m = frameMass(model, f);
    mass.noalias() += m * jac.transpose().lazyProduct(jac);
    detail::addRotationalInertia(model, f, frameInertia(model, f), mass);
    Vec2<Scalar> acceleration = pointBiasAcceleration(model, kin, com);
    acceleration.y() += model.gravity;
    nonlinear.noalias() += m * jac.transpose().lazyProduct(acceleration);
  }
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
    forces.noalias() += frameMass(model, f) * pointJacobian(model, kin, com).transpose().lazyProduct(acceleration);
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
  const int m = constraints.size();
  DofMatrix<Scalar> mass;
  DofVector<Scalar> rhs;
  massMatrixAndNonlinearEffects(model, kin, mass, rhs);
  rhs = actuationForces(model, tau) - rhs;
  if (external_force.size() > 0) rhs += external_force;

  Acceleration<Scalar> result;
  result.force = ConstraintVector<Scalar>::Zero(m);
  result.qdd = rhs;
  detail::SmallCholesky<Scalar, kMaxDof> mass_cholesky;
  if (!mass_cholesky.factor(mass)) {
    result.qdd.setZero();
    return result;
  }
  mass_cholesky.solveInPlace(result.qdd);
  result.ok = true;
  if (m == 0) return result;

  const ConstraintMatrix<Scalar> jac = constraintJacobian(model, kin, constraints);
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxConstraints> minv_jt =
      jac.transpose();
  for (int r = 0; r < m; ++r) {
    auto column = minv_jt.col(r);
    mass_cholesky.solveInPlace(column);
  }
  // Schur complement J M⁻¹ Jᵀ, positive definite when the rows are independent.
  ConstraintVector<Scalar> target = -constraintBiasAcceleration(model, kin, constraints);
  target.noalias() -= jac.lazyProduct(result.qdd);
  if (desired_constraint_acceleration.size() > 0) target += desired_constraint_acceleration;
  detail::SmallCholesky<Scalar, kMaxConstraints> schur_cholesky;
  if (!schur_cholesky.factor(jac.lazyProduct(minv_jt))) {
    result.ok = false;
    return result;
  }
  result.force = target;
  schur_cholesky.solveInPlace(result.force);
  result.qdd.noalias() += minv_jt.lazyProduct(result.force);
  return result;
}

}  // namespace jumpopt
