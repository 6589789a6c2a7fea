#include "sequence_stance_feedback.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace jumpopt::trajopt::detail {

namespace {

/// Coordinates by actuators (N B, M⁻¹ B) and constraint rows by actuators (G).
using DofByActuator = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
using RowByActuator =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConstraints, kMaxDof>;
using DofByRow = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxConstraints>;
using RowMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConstraints, kMaxConstraints>;

/// A singular value of N B below this fraction of its largest is a torque direction that moves
/// nothing. Structurally the closed chain's are ~1e-16 of the largest; a leg's near-singular
/// posture (knee almost straight) is ~1e-3 and must keep its direction.
constexpr double kNullTolerance = 1e-9;

}  // namespace

ActuatorVector<double> withoutInternalForce(const Model& model, const ConstraintSet& constraints,
                                            const DofVector<double>& q,
                                            const ActuatorVector<double>& feedback) {
  const int n = model.dof(), na = model.actuatorCount(), rows = constraints.size();
  if (rows == 0 || na == 0) return feedback;
  const FrameKinematics<double> kin = forwardKinematics(model, q, DofVector<double>::Zero(n));
  const Eigen::LLT<DofMatrix<double>> mass(massMatrix(model, kin));
  const ConstraintMatrix<double> jac = constraintJacobian(model, kin, constraints);
  DofByActuator b = DofByActuator::Zero(n, na);
  for (int k = 0; k < na; ++k) b(model.joints[model.actuatedJoints()[k]].index, k) = 1.0;
  const DofByActuator minv_b = mass.solve(b);
  const DofByRow minv_jt = mass.solve(jac.transpose());
  const Eigen::LLT<RowMatrix> schur(RowMatrix(jac * minv_jt));
  const RowByActuator force_change = -schur.solve(jac * minv_b);  // G
  const DofByActuator motion = minv_b + minv_jt * force_change;   // N B
  const Eigen::JacobiSVD<DofByActuator> svd(motion, Eigen::ComputeFullV);
  const auto& sigma = svd.singularValues();
  int rank = 0;
  while (rank < sigma.size() && sigma[rank] > kNullTolerance * sigma[0]) ++rank;
  if (rank == na || sigma[0] == 0.0) return feedback;
  // The null torques Z and their internal forces G Z; the null part of the result is the least
  // squares solution of G (feedback + Z a) = 0.
  const DofByActuator null_torques = svd.matrixV().rightCols(na - rank);
  const RowByActuator internal = force_change * null_torques;
  const ConstraintVector<double> change = force_change * feedback;
  const ActuatorVector<double> a = internal.colPivHouseholderQr().solve(-change);
  return feedback + null_torques * a;
}

}  // namespace jumpopt::trajopt::detail
