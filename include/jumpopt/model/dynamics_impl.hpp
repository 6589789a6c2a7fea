#pragma once
/// @file
/// Template definitions of dynamics.hpp. Include this only to instantiate a new scalar type; the
/// library instantiates double and ADScalar in src/model/dynamics.cpp.

#include <Eigen/Cholesky>
#include <array>
#include <cassert>
#include <type_traits>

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
///
/// L is stored transposed, as the upper triangle U = Lᵀ of a column-major matrix, so that every
/// inner loop below runs down a contiguous column; the reciprocals of the diagonal are kept so
/// that the solves multiply instead of divide.
template <class Scalar, int MaxSize>
class SmallCholesky {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, MaxSize, MaxSize>;

  /// Factors a symmetric matrix (reads its lower triangle). False if it is not positive
  /// definite, or so close to singular (a pivot below 1e-12 of the largest diagonal entry, i.e.
  /// a condition number past ~1e12) that its solution would be noise: dependent constraint
  /// rows must be reported, not turned into huge forces.
  bool factor(const Matrix& a) {
    using std::sqrt;
    n_ = static_cast<int>(a.rows());
    const Scalar* const in = a.data();
    Scalar largest(0.0);
    for (int j = 0; j < n_; ++j)
      if (in[j + j * n_] > largest) largest = in[j + j * n_];
    const Scalar smallest_pivot = 1e-12 * largest;
    for (int j = 0; j < n_; ++j) {
      const Scalar* const uj = column(j);
      Scalar diagonal = in[j + j * n_];
      for (int k = 0; k < j; ++k) diagonal -= uj[k] * uj[k];
      if (!(diagonal > smallest_pivot)) return false;
      const Scalar root = sqrt(diagonal);
      column(j)[j] = root;
      inverse_diagonal_[j] = Scalar(1.0) / root;
      for (int i = j + 1; i < n_; ++i) {  // row j of U, i.e. column j of L
        Scalar* const ui = column(i);
        Scalar value = in[i + j * n_];
        for (int k = 0; k < j; ++k) value -= ui[k] * uj[k];
        ui[j] = value * inverse_diagonal_[j];
      }
    }
    return true;
  }

  /// Overwrites every column of b with L⁻¹ b (forward substitution). Row by row across the
  /// columns rather than column by column: each column's substitution is one long chain of
  /// dependent multiply-subtracts, and interleaving the columns' independent chains lets them
  /// overlap in the pipeline. Each column sees the same operations in the same order as alone.
  template <class Derived>
  void solveLowerInPlace(Eigen::PlainObjectBase<Derived>& b) const {
    const int columns = static_cast<int>(b.cols());
    const Eigen::Index stride = b.rows();
    Scalar* const data = b.data();
    for (int i = 0; i < n_; ++i) {
      const Scalar* const ui = column(i);
      for (int c = 0; c < columns; ++c) {
        Scalar* const x = data + c * stride;
        Scalar value = x[i];
        for (int k = 0; k < i; ++k) value -= ui[k] * x[k];
        x[i] = value * inverse_diagonal_[i];
      }
    }
  }

  /// Overwrites the vector b with L⁻ᵀ b (back substitution, column by column of U).
  template <class Derived>
  void solveUpperInPlace(Eigen::PlainObjectBase<Derived>& b) const {
    Scalar* const x = b.data();
    for (int i = n_ - 1; i >= 0; --i) {
      const Scalar* const ui = column(i);
      const Scalar value = x[i] * inverse_diagonal_[i];
      x[i] = value;
      for (int k = 0; k < i; ++k) x[k] -= ui[k] * value;
    }
  }

  /// Overwrites the vector b with A⁻¹ b.
  template <class Derived>
  void solveInPlace(Eigen::PlainObjectBase<Derived>& b) const {
    forwardSubstitute(b.data());
    solveUpperInPlace(b);
  }

 private:
  Scalar* column(int i) { return u_.data() + i * MaxSize; }
  const Scalar* column(int i) const { return u_.data() + i * MaxSize; }

  void forwardSubstitute(Scalar* x) const {
    for (int i = 0; i < n_; ++i) {
      const Scalar* const ui = column(i);
      Scalar value = x[i];
      for (int k = 0; k < i; ++k) value -= ui[k] * x[k];
      x[i] = value * inverse_diagonal_[i];
    }
  }

  int n_ = 0;
  /// U = Lᵀ, column i at u_[i * MaxSize]: fixed storage, only the leading n x n corner is used.
  std::array<Scalar, MaxSize * MaxSize> u_;
  std::array<Scalar, MaxSize> inverse_diagonal_;
};

/// The structurally non-zero columns of a point's Jacobian ∂p/∂q: e_x and e_z for the body's x
/// and z (when they are coordinates), and perp(p - o_a) for each angle a on the chain from the
/// point's frame to the body. A dense 2 × n Jacobian is mostly zeros (a link moves with its
/// ancestors only), and the mass matrix, C and the constraint rows need only these columns.
template <class Scalar>
struct ChainColumns {
  int count = 0;
  std::array<int, kMaxDof> index;      ///< the coordinate of each column
  std::array<bool, kMaxDof> is_angle;  ///< a pitch angle: the body's rotation depends on it
  std::array<Vec2<Scalar>, kMaxDof> column;
  Vec2<Scalar> bias = Vec2<Scalar>::Zero();  ///< J̇ q̇ of the point, if asked for

  void add(int coordinate, bool angle, const Vec2<Scalar>& value) {
    index[count] = coordinate;
    is_angle[count] = angle;
    column[count] = value;
    ++count;
  }
};

/// The chain columns of a point, and with `with_bias` its J̇ q̇ from the same walk up the chain.
template <class Scalar>
void fillChainColumns(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin,
                      const FramePoint<Scalar>& point, bool with_bias,
                      ChainColumns<Scalar>& chain) {
  chain.count = 0;
  chain.bias.setZero();
  if (const int ix = model.bodyIndex(BodyAxis::X); ix >= 0)
    chain.add(ix, false, Vec2<Scalar>(Scalar(1.0), Scalar(0.0)));
  if (const int iz = model.bodyIndex(BodyAxis::Z); iz >= 0)
    chain.add(iz, false, Vec2<Scalar>(Scalar(0.0), Scalar(1.0)));
  const Vec2<Scalar> arm = kin.toWorld(point.frame, point.local);
  const Vec2<Scalar> p = kin.origin.col(point.frame) + arm;
  Vec2<Scalar> v = Vec2<Scalar>::Zero();
  if (with_bias)
    v = kin.origin_velocity.col(point.frame) +
        kin.angular_velocity[point.frame] * perpendicular<Scalar>(arm);
  for (int f = point.frame; f >= 0; f = model.parentFrame(f)) {
    const int a = model.angleIndex(f);
    if (a < 0) continue;
    chain.add(a, true, perpendicular<Scalar>(Vec2<Scalar>(p - kin.origin.col(f))));
    if (with_bias)
      chain.bias += kin.qd[a] * perpendicular<Scalar>(Vec2<Scalar>(v - kin.origin_velocity.col(f)));
  }
}

template <class Scalar>
ChainColumns<Scalar> chainColumns(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin,
                                  const FramePoint<Scalar>& point, bool with_bias) {
  ChainColumns<Scalar> chain;
  fillChainColumns(model, kin, point, with_bias, chain);
  return chain;
}

/// Adds a body's terms to M and, if `nonlinear` is given, to C:
///   M += m J_pᵀ J_p + I J_φᵀ J_φ,   C += m J_pᵀ (J̇_p q̇ + g e_z),
/// where J_p is the Jacobian of the body's centre of mass and J_φ that of its pitch, which is
/// one on every angle of its chain (so I couples every pair of chain angles).
template <class Scalar>
void addBodyDynamics(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin, int frame,
                     DofMatrix<Scalar>& mass, DofVector<Scalar>* nonlinear) {
  const ChainColumns<Scalar> chain =
      chainColumns(model, kin, centreOfMassPoint(model, frame), nonlinear != nullptr);
  const Scalar m = frameMass(model, frame);
  const Scalar inertia = frameInertia(model, frame);
  for (int i = 0; i < chain.count; ++i) {
    const int ci = chain.index[i];
    for (int j = 0; j < i; ++j) {  // off-diagonal pairs, written on both sides
      const int cj = chain.index[j];
      Scalar value = m * chain.column[i].dot(chain.column[j]);
      if (chain.is_angle[i] && chain.is_angle[j]) value += inertia;
      mass(ci, cj) += value;
      mass(cj, ci) += value;
    }
    mass(ci, ci) += m * chain.column[i].squaredNorm();
    if (chain.is_angle[i]) mass(ci, ci) += inertia;
  }
  if (nonlinear == nullptr) return;
  Vec2<Scalar> acceleration = chain.bias;
  acceleration.y() += model.gravity;
  for (int i = 0; i < chain.count; ++i)
    (*nonlinear)[chain.index[i]] += m * chain.column[i].dot(acceleration);
}

/// Stores cos and sin of a frame's pitch. Computed next to each other into locals so that the
/// compiler fuses them into one sincos call (it did not through the comma initializer).
template <class Scalar>
void setCosSin(FrameKinematics<Scalar>& kin, int frame) {
  using std::cos;
  using std::sin;
  if constexpr (std::is_same_v<Scalar, double>) {
    // An angle of exactly zero (the body's pitch when it is not a coordinate, the usual case)
    // needs no trigonometry: cos 0 = 1 and sin 0 = 0 exactly, as sincos returns them.
    if (kin.angle[frame] == 0.0) {
      kin.cos_sin(0, frame) = 1.0;
      kin.cos_sin(1, frame) = 0.0;
      return;
    }
  }
  const Scalar c = cos(kin.angle[frame]);
  const Scalar s = sin(kin.angle[frame]);
  kin.cos_sin(0, frame) = c;
  kin.cos_sin(1, frame) = s;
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
  detail::setCosSin(kin, 0);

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
    detail::setCosSin(kin, f);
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
PointJacobian<Scalar> pointJacobian(const ModelTpl<Scalar>& model,
                                    const FrameKinematics<Scalar>& kin,
                                    const FramePoint<Scalar>& point) {
  PointJacobian<Scalar> jac = PointJacobian<Scalar>::Zero(2, model.dof());
  const detail::ChainColumns<Scalar> chain = detail::chainColumns(model, kin, point, false);
  for (int i = 0; i < chain.count; ++i) jac.col(chain.index[i]) = chain.column[i];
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
PointJacobian<Scalar> comJacobian(const ModelTpl<Scalar>& model,
                                  const FrameKinematics<Scalar>& kin) {
  PointJacobian<Scalar> weighted = PointJacobian<Scalar>::Zero(2, model.dof());
  for (int f = 0; f < model.frameCount(); ++f)
    weighted += frameMass(model, f) * pointJacobian(model, kin, centreOfMassPoint(model, f));
  return weighted / model.totalMass();
}

template <class Scalar>
DofMatrix<Scalar> massMatrix(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin) {
  DofMatrix<Scalar> mass = DofMatrix<Scalar>::Zero(model.dof(), model.dof());
  for (int f = 0; f < model.frameCount(); ++f)
    detail::addBodyDynamics(model, kin, f, mass, static_cast<DofVector<Scalar>*>(nullptr));
  return mass;
}

template <class Scalar>
void massMatrixAndNonlinearEffects(const ModelTpl<Scalar>& model,
                                   const FrameKinematics<Scalar>& kin, DofMatrix<Scalar>& mass,
                                   DofVector<Scalar>& nonlinear) {
  const int n = model.dof();
  mass.setZero(n, n);
  nonlinear.setZero(n);
  for (int f = 0; f < model.frameCount(); ++f)
    detail::addBodyDynamics(model, kin, f, mass, &nonlinear);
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
    const detail::ChainColumns<Scalar> chain = detail::chainColumns(model, kin, com, true);
    Vec2<Scalar> acceleration = chain.bias;
    acceleration.y() += model.gravity;
    for (int i = 0; i < chain.count; ++i)
      forces[chain.index[i]] += frameMass(model, f) * chain.column[i].dot(acceleration);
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
    energy +=
        frameMass(model, f) * model.gravity * pointPosition(kin, centreOfMassPoint(model, f)).y();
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
    if (row.kind == ConstraintRow::Kind::BodyGuide) {
      jac(r, model.bodyIndex(row.axis)) = Scalar(1.0);
      continue;
    }
    const detail::ChainColumns<Scalar> chain =
        detail::chainColumns(model, kin, footPoint(model, row.foot), false);
    const int axis = static_cast<int>(row.axis);
    for (int i = 0; i < chain.count; ++i) jac(r, chain.index[i]) = chain.column[i][axis];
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
      bias[r] =
          pointBiasAcceleration(model, kin, footPoint(model, row.foot))[static_cast<int>(row.axis)];
  }
  return bias;
}

template <class Scalar>
DofVector<Scalar> guideFrictionForces(const ModelTpl<Scalar>& model,
                                      const FrameKinematics<Scalar>& kin,
                                      const ConstraintSet& constraints) {
  DofVector<Scalar> forces = DofVector<Scalar>::Zero(model.dof());
  // A rail held by a row of the set (stuck by static friction) does not slide: its friction is
  // part of that row's reaction.
  for (int a = 0; a < 3; ++a) {
    const BodyCoordinate& c = model.body.coordinates[a];
    if (c.mode == CoordinateMode::Free && c.friction > 0.0 &&
        !constraints.holds(ConstraintRow::Kind::BodyGuide, -1, static_cast<BodyAxis>(a)))
      forces[c.index] -= c.friction * detail::signOf(kin.qd[c.index]);
  }
  for (int foot = 0; foot < static_cast<int>(model.feet.size()); ++foot) {
    const auto& rail = model.feet[foot].rail;
    if (!rail || rail->friction <= 0.0 || constraints.inStance(foot)) continue;
    const int along = rail->held == BodyAxis::X ? 1 : 0;  // the rail's free direction
    if (constraints.holds(ConstraintRow::Kind::FootRail, foot, static_cast<BodyAxis>(along)))
      continue;
    const FramePoint<Scalar> point = footPoint(model, foot);
    const double sign = detail::signOf(pointVelocity(kin, point)[along]);
    forces -= (rail->friction * sign) * pointJacobian(model, kin, point).row(along).transpose();
  }
  return forces;
}

// --- forward dynamics -----------------------------------------------------------------------

namespace detail {

/// Fills the first m columns of `work` with Jᵀ (one column per constraint row) and `bias` with
/// J̇ q̇, walking each foot's chain once for both of its rows.
template <class Scalar, class Work>
void constraintTransposeAndBias(const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin,
                                const ConstraintSet& constraints, Work& work,
                                ConstraintVector<Scalar>& bias) {
  const int m = constraints.size();
  work.leftCols(m).setZero();
  bias.setZero(m);
  ChainColumns<Scalar> chain;
  int chain_foot = -1;  // the foot `chain` belongs to (a contact's x and z rows are adjacent)
  for (int r = 0; r < m; ++r) {
    const ConstraintRow& row = constraints.rows()[r];
    if (row.kind == ConstraintRow::Kind::BodyGuide) {
      work(model.bodyIndex(row.axis), r) = Scalar(1.0);
      continue;
    }
    if (row.foot != chain_foot) {
      fillChainColumns(model, kin, footPoint(model, row.foot), true, chain);
      chain_foot = row.foot;
    }
    const int axis = static_cast<int>(row.axis);
    for (int i = 0; i < chain.count; ++i) work(chain.index[i], r) = chain.column[i][axis];
    bias[r] = chain.bias[axis];
  }
}

/// The lower triangle of Yᵀ Y for the first m columns Y of `work` (the upper one is left unset).
template <class Scalar, int MaxSize, class Work>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, MaxSize, MaxSize> lowerGram(
    const Work& work, int m) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, MaxSize, MaxSize> gram(m, m);
  const int n = static_cast<int>(work.rows());
  for (int s = 0; s < m; ++s) {
    const Scalar* const ys = work.data() + s * n;
    for (int r = s; r < m; ++r) {
      const Scalar* const yr = work.data() + r * n;
      Scalar value = ys[0] * yr[0];
      for (int i = 1; i < n; ++i) value += ys[i] * yr[i];
      gram(r, s) = value;
    }
  }
  return gram;
}

}  // namespace detail

template <class Scalar>
Acceleration<Scalar> forwardDynamics(
    const ModelTpl<Scalar>& model, const FrameKinematics<Scalar>& kin,
    const std::type_identity_t<ActuatorVector<Scalar>>& tau, const ConstraintSet& constraints,
    const std::type_identity_t<DofVector<Scalar>>& external_force,
    const std::type_identity_t<ConstraintVector<Scalar>>& desired_constraint_acceleration) {
  // With M = L Lᵀ, Y = L⁻¹ Jᵀ and u = L⁻¹ f (f = B τ + Q_ext - C), eq. (28) becomes
  //   (Yᵀ Y) d = ḧ_desired - J̇ q̇ - Yᵀ u,   q̈ = L⁻ᵀ (u + Y d):
  // one forward substitution for the m + 1 columns [Jᵀ f] and one back substitution, instead of
  // a full solve per column.
  const int n = model.dof();
  const int m = constraints.size();
  DofMatrix<Scalar> mass;
  DofVector<Scalar> nonlinear;
  massMatrixAndNonlinearEffects(model, kin, mass, nonlinear);

  Acceleration<Scalar> result;
  result.force = ConstraintVector<Scalar>::Zero(m);
  detail::SmallCholesky<Scalar, kMaxDof> mass_cholesky;
  if (!mass_cholesky.factor(mass)) {
    result.qdd = DofVector<Scalar>::Zero(n);
    return result;
  }
  result.ok = true;

  // work = [Jᵀ f], then [Y u].
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxConstraints + 1> work(
      n, m + 1);
  ConstraintVector<Scalar> target;  // J̇ q̇ for now
  detail::constraintTransposeAndBias(model, kin, constraints, work, target);
  auto f = work.col(m);
  f = actuationForces(model, tau) - nonlinear;
  if (external_force.size() > 0) f += external_force;
  mass_cholesky.solveLowerInPlace(work);

  result.qdd = work.col(m);  // u
  if (m > 0) {
    const auto y = work.leftCols(m);
    target = -target;
    target.noalias() -= y.transpose().lazyProduct(result.qdd);  // J M⁻¹ f = Yᵀ u
    if (desired_constraint_acceleration.size() > 0) target += desired_constraint_acceleration;
    // The Schur complement J M⁻¹ Jᵀ = Yᵀ Y, positive definite when the rows are independent.
    detail::SmallCholesky<Scalar, kMaxConstraints> schur_cholesky;
    if (schur_cholesky.factor(detail::lowerGram<Scalar, kMaxConstraints>(work, m))) {
      result.force = target;
      schur_cholesky.solveInPlace(result.force);
      result.qdd.noalias() += y.lazyProduct(result.force);
    } else {
      result.ok = false;  // q̈ stays the unconstrained M⁻¹ f
    }
  }
  mass_cholesky.solveUpperInPlace(result.qdd);
  return result;
}

}  // namespace jumpopt
