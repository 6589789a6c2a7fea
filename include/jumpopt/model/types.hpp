#pragma once
/// @file
/// Scalar and small-matrix types shared by the model, the dynamics and their users.
///
/// Every algorithm is templated on the scalar so that the same code runs in double and in an
/// automatic-differentiation type. Vectors and matrices have a dynamic size bounded by a
/// compile-time maximum: Eigen then stores them inline, so no evaluation allocates memory
/// (needed by the integrator's inner loop and by the NLP callbacks).

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace jumpopt {

/// Largest number of generalized coordinates a model may have (body x, z, alpha plus joints).
inline constexpr int kMaxDof = 16;
/// Largest number of holonomic constraint rows (two per stance foot, one per guide).
inline constexpr int kMaxConstraints = 16;
/// Largest number of frames (the body plus one link per joint).
inline constexpr int kMaxFrames = kMaxDof + 1;

/// Forward-mode automatic differentiation scalar (first derivatives, any number of seeds).
using ADScalar = Eigen::AutoDiffScalar<Eigen::VectorXd>;

template <class Scalar>
using Vec2 = Eigen::Matrix<Scalar, 2, 1>;

/// A vector over the generalized coordinates (q, q̇, q̈, generalized forces).
template <class Scalar>
using DofVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxDof, 1>;

/// Torques of the actuated joints, in the order of ModelTpl::actuatedJoints().
template <class Scalar>
using ActuatorVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxDof, 1>;

/// A square matrix over the generalized coordinates (the mass matrix).
template <class Scalar>
using DofMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;

/// A vector over constraint rows (h(q), the forces d).
template <class Scalar>
using ConstraintVector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxConstraints, 1>;

/// The constraint Jacobian J(q): constraint rows by generalized coordinates.
template <class Scalar>
using ConstraintMatrix =
    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConstraints, kMaxDof>;

/// A 2 x n Jacobian of a point, or of the centre of mass.
template <class Scalar>
using PointJacobian = Eigen::Matrix<Scalar, 2, Eigen::Dynamic, 0, 2, kMaxDof>;

/// Rotates a vector given in a frame of pitch angle phi into the world (x right, z up).
///
/// Angles are rotations about the y axis of a right-handed frame (y into the page), so a positive
/// angle turns the frame's x axis toward -z: R(phi) e_x = (cos phi, -sin phi). This is the
/// convention of the paper's eq. (24), where a positive femur angle points the leg downward.
template <class Scalar>
Vec2<Scalar> rotate(const Scalar& phi, const Vec2<Scalar>& v) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(phi);
  const Scalar s = sin(phi);
  return Vec2<Scalar>(c * v.x() + s * v.y(), -s * v.x() + c * v.y());
}

/// rotate() with the cosine and sine of the angle already known.
template <class Scalar>
Vec2<Scalar> rotateBy(const Scalar& c, const Scalar& s, const Vec2<Scalar>& v) {
  return Vec2<Scalar>(c * v.x() + s * v.y(), -s * v.x() + c * v.y());
}

/// d/dphi of rotate(phi, v) expressed on the rotated vector w = R(phi) v: (w_z, -w_x).
template <class Scalar>
Vec2<Scalar> perpendicular(const Vec2<Scalar>& w) {
  return Vec2<Scalar>(w.y(), -w.x());
}

}  // namespace jumpopt
