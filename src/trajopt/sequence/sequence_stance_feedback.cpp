#include "sequence_stance_feedback.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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

/// How a stance responds to joint torques at a posture: q̈ changes by N B τ, the constraint
/// forces by G τ (both independent of q̇).
struct StanceResponse {
  RowByActuator force_change;  ///< G = −(J M⁻¹ Jᵀ)⁻¹ J M⁻¹ B
  DofByActuator motion;        ///< N B = M⁻¹ B + M⁻¹ Jᵀ G
};

StanceResponse stanceResponse(const Model& model, const FrameKinematics<double>& kin,
                              const ConstraintSet& constraints) {
  const int n = model.dof(), na = model.actuatorCount();
  const Eigen::LLT<DofMatrix<double>> mass(massMatrix(model, kin));
  const ConstraintMatrix<double> jac = constraintJacobian(model, kin, constraints);
  DofByActuator b = DofByActuator::Zero(n, na);
  for (int k = 0; k < na; ++k) b(model.joints[model.actuatedJoints()[k]].index, k) = 1.0;
  const DofByActuator minv_b = mass.solve(b);
  const DofByRow minv_jt = mass.solve(jac.transpose());
  const Eigen::LLT<RowMatrix> schur(RowMatrix(jac * minv_jt));
  StanceResponse out;
  out.force_change = -schur.solve(jac * minv_b);
  out.motion = minv_b + minv_jt * out.force_change;
  return out;
}

/// The feedback within the cones needs at most 3 margins per stance foot (f_n, μ f_n ∓ f_t) and
/// one torque-limit crossing per actuator and side.
constexpr int kMaxFeet = kMaxConstraints / 2;
constexpr int kMaxMargins = 3 * kMaxFeet;
constexpr int kMaxSegmentEnds = 2 * kMaxDof + 2;

/// Of the robot's weight, the margin the feedback keeps inside each cone (feedbackWithinCone's
/// comment says why).
constexpr double kConeMargin = 1e-4;

/// A cone's margin along a segment of s: value + slope s [N], kept when ≥ 0.
struct Margin {
  double value = 0.0, slope = 0.0;
  double at(double s) const { return value + slope * s; }
};

/// The margins of every coned foot for contact forces forces + s change (constraint rows).
struct Margins {
  std::array<Margin, kMaxMargins> m;
  int count = 0;
  /// The violation at s: how far the worst margin is below zero [N], 0 inside every cone.
  double violation(double s) const {
    double worst = 0.0;
    for (int i = 0; i < count; ++i) worst = std::min(worst, m[i].at(s));
    return -worst;
  }
};

/// The s of the segment [a, b] (where `margins` hold) that makes the violation least, the
/// largest such s: the violation is piecewise linear and convex in s, so its minima are at
/// its breakpoints (a margin's zero, two margins' crossing) or at the segment's ends.
void bestOnSegment(const Margins& margins, double a, double b, double& best_s,
                   double& best_violation, double tie) {
  const auto consider = [&](double s) {
    if (!(s >= a && s <= b)) return;
    const double v = margins.violation(s);
    if (v < best_violation - tie || (v <= best_violation + tie && s > best_s)) {
      best_violation = std::min(best_violation, v);
      best_s = s;
    }
  };
  consider(a);
  consider(b);
  for (int i = 0; i < margins.count; ++i) {
    const Margin& mi = margins.m[i];
    if (mi.slope != 0.0) consider(-mi.value / mi.slope);
    for (int j = i + 1; j < margins.count; ++j) {
      const double slope = mi.slope - margins.m[j].slope;
      if (slope != 0.0) consider((margins.m[j].value - mi.value) / slope);
    }
  }
}

}  // namespace

ActuatorVector<double> withoutInternalForce(const Model& model, const ConstraintSet& constraints,
                                            const DofVector<double>& q,
                                            const ActuatorVector<double>& feedback) {
  const int n = model.dof(), na = model.actuatorCount(), rows = constraints.size();
  if (rows == 0 || na == 0) return feedback;
  const FrameKinematics<double> kin = forwardKinematics(model, q, DofVector<double>::Zero(n));
  const StanceResponse response = stanceResponse(model, kin, constraints);
  const Eigen::JacobiSVD<DofByActuator> svd(response.motion, Eigen::ComputeFullV);
  const auto& sigma = svd.singularValues();
  int rank = 0;
  while (rank < sigma.size() && sigma[rank] > kNullTolerance * sigma[0]) ++rank;
  if (rank == na || sigma[0] == 0.0) return feedback;
  // The null torques Z and their internal forces G Z; the null part of the result is the least
  // squares solution of G (feedback + Z a) = 0.
  const DofByActuator null_torques = svd.matrixV().rightCols(na - rank);
  const RowByActuator internal = response.force_change * null_torques;
  const ConstraintVector<double> change = response.force_change * feedback;
  const ActuatorVector<double> a = internal.colPivHouseholderQr().solve(-change);
  return feedback + null_torques * a;
}

ScaledFeedback feedbackWithinCone(const Model& model, const ConstraintSet& constraints,
                                  const sim::Ground& ground, const sim::State& state,
                                  const ActuatorVector<double>& feedforward,
                                  const ActuatorVector<double>& feedback) {
  const int na = model.actuatorCount();
  const std::vector<int>& feet = constraints.stanceFeet();
  const auto coned = [&](const Vec2<double>& point, int foot) {
    return !model.feet[foot].rail && std::isfinite(ground.muAt(point.x()));
  };
  const FrameKinematics<double> kin = forwardKinematics(model, state.q, state.qd);
  int cones = 0;
  for (const int foot : feet) cones += coned(pointPosition(kin, footPoint(model, foot)), foot);
  if (cones == 0 || na == 0 || feedback.isZero(0.0)) return {feedforward + feedback, 1.0};

  // The s where an actuator's request reaches its motor's limit: between two of them the
  // applied torque is affine in s.
  std::array<double, kMaxSegmentEnds> ends{};
  int end_count = 0;
  ends[end_count++] = 0.0;
  ends[end_count++] = 1.0;
  for (int k = 0; k < na; ++k) {
    const Joint<double>& joint = model.joints[model.actuatedJoints()[k]];
    const TorqueRange range = joint.motor->jointTorqueRangeAt(state.qd[joint.index]);
    if (feedback[k] == 0.0) continue;
    for (const double limit : {range.lower, range.upper}) {
      const double s = (limit - feedforward[k]) / feedback[k];
      if (s > 0.0 && s < 1.0) ends[end_count++] = s;
    }
  }
  std::sort(ends.begin(), ends.begin() + end_count);

  // d(τ) = d(τ₀) + G (τ − τ₀) about the clamped feed-forward τ₀.
  const ActuatorVector<double> tau0 = sim::clampToMotors(model, feedforward, state.qd);
  const Acceleration<double> at0 =
      forwardDynamics(model, kin, tau0, constraints, guideFrictionForces(model, kin, constraints));
  if (!at0.ok) return {feedforward + feedback, 1.0};
  const StanceResponse response = stanceResponse(model, kin, constraints);
  const double margin = kConeMargin * model.totalMass() * model.gravity;
  const double tie = 1e-9 * model.totalMass() * model.gravity;

  double best_s = 0.0, best_violation = std::numeric_limits<double>::infinity();
  for (int e = 0; e + 1 < end_count; ++e) {
    const double a = ends[e], b = ends[e + 1];
    if (!(b > a)) continue;  // two limits reached at one s
    // On [a, b] the applied torque is τ_mid + (s − mid) direction, the clamped actuators fixed.
    const double mid = 0.5 * (a + b);
    const ActuatorVector<double> request = feedforward + mid * feedback;
    const ActuatorVector<double> applied = sim::clampToMotors(model, request, state.qd);
    ActuatorVector<double> direction = feedback;
    for (int k = 0; k < na; ++k)
      if (applied[k] != request[k]) direction[k] = 0.0;
    const ConstraintVector<double> force_mid = at0.force + response.force_change * (applied - tau0);
    const ConstraintVector<double> force_slope = response.force_change * direction;
    Margins margins;
    for (std::size_t i = 0; i < feet.size(); ++i) {
      const int row = 2 * static_cast<int>(i);
      const Vec2<double> point = pointPosition(kin, footPoint(model, feet[i]));
      if (!coned(point, feet[i])) continue;
      const Vec2<double> f = ground.groundComponents({force_mid[row], force_mid[row + 1]});
      const Vec2<double> df = ground.groundComponents({force_slope[row], force_slope[row + 1]});
      const double mu = ground.muAt(point.x());
      // Each margin as value + slope s: its value at mid, less its slope times mid.
      const auto add = [&](double value, double slope) {
        margins.m[margins.count++] = {value - margin - slope * mid, slope};
      };
      add(f.y(), df.y());                             // f_n ≥ 0
      add(mu * f.y() - f.x(), mu * df.y() - df.x());  // f_t ≤ μ f_n
      add(mu * f.y() + f.x(), mu * df.y() + df.x());  // −f_t ≤ μ f_n
    }
    bestOnSegment(margins, a, b, best_s, best_violation, tie);
  }
  return {feedforward + best_s * feedback, best_s};
}

}  // namespace jumpopt::trajopt::detail
