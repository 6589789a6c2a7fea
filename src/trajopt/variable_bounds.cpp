#include "variable_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace jumpopt::trajopt::detail {

namespace {

/// Limits stored as ±1e9 in the model mean "none".
double boundOrInfinity(double value) {
  return std::abs(value) >= 1e8 ? std::copysign(kInfinity, value) : value;
}

/// The knots' states: joint limits, the body's height and pitch, a static start.
void boundStates(const JumpTask& task, const Layout& layout, VariableBounds& b) {
  const Model& model = task.model;
  for (int k = 0; k < layout.knots(); ++k)
    for (const auto& joint : model.joints) {
      b.lower[layout.q(k, joint.index)] = boundOrInfinity(joint.lower_limit);
      b.upper[layout.q(k, joint.index)] = boundOrInfinity(joint.upper_limit);
    }
  if (const int iz = model.bodyIndex(BodyAxis::Z); iz >= 0) {
    const DesignValue& z1 = task.initial_body_height;
    // The paper's z[1] >= 3 cm keeps the body clear of the ground; it must stay clear at every
    // knot, or the optimizer crouches below the start (and below the ground) to push longer.
    for (int k = 1; k < layout.knots(); ++k) b.lower[layout.q(k, iz)] = z1.lower;
    b.lower[layout.q(0, iz)] = z1.free ? z1.lower : z1.initial;
    b.upper[layout.q(0, iz)] = z1.free ? z1.upper : z1.initial;
  }
  const int ia = model.bodyIndex(BodyAxis::Alpha);
  if (ia >= 0 &&
      model.body.coordinates[static_cast<int>(BodyAxis::Alpha)].mode == CoordinateMode::Free) {
    const DesignValue& a1 = task.initial_body_pitch;
    b.lower[layout.q(0, ia)] = a1.free ? boundOrInfinity(a1.lower) : a1.initial;
    b.upper[layout.q(0, ia)] = a1.free ? boundOrInfinity(a1.upper) : a1.initial;
  }
  if (task.static_start && !task.gait.enabled)
    for (int i = 0; i < layout.dof(); ++i)
      b.lower[layout.qd(0, i)] = b.upper[layout.qd(0, i)] = 0.0;
}

void boundGait(const JumpTask& task, const Layout& layout, VariableBounds& b) {
  if (!task.gait.enabled) return;
  const Model& model = task.model;
  b.upper[layout.touchdownVelocity()] = 0.0;  // falling at touch-down
  b.lower[layout.stepLength()] = 1e-3;        // a step forward (η's denominator)
  b.lower[layout.cycleEnergy()] = 0.0;
  const auto& joint_bounds = task.gait.touchdown_joint_bounds;
  for (std::size_t j = 0; j < joint_bounds.size() && j < model.joints.size(); ++j) {
    const auto [lo, hi] = joint_bounds[j];
    const int var = layout.q(0, model.joints[j].index);
    if (!std::isnan(lo)) b.lower[var] = std::max(b.lower[var], lo);
    if (!std::isnan(hi)) b.upper[var] = std::min(b.upper[var], hi);
  }
}

/// Per-knot forces and torques: zero contact force at take-off (eq. 21, the rows a rail keeps
/// aside), the torque limits.
void boundForcesAndTorques(const JumpTask& task, const ConstraintSet& constraints,
                           const Layout& layout, VariableBounds& b) {
  const Model& model = task.model;
  if (layout.forcePerKnot()) {
    const int last = layout.knots() - 1;
    const auto& rows = constraints.rows();
    for (int r = 0; r < layout.rows(); ++r) {
      if (rows[r].kind != ConstraintRow::Kind::FootContact) continue;
      const auto& rail = model.feet[rows[r].foot].rail;
      if (rail && rail->held == rows[r].axis) continue;
      b.lower[layout.force(last, r)] = b.upper[layout.force(last, r)] = 0.0;
    }
  }
  if (!layout.torquePerKnot()) return;
  for (int k = 0; k < layout.knots(); ++k)
    for (int a = 0; a < layout.actuators(); ++a) {
      const Motor& motor = *model.joints[model.actuatedJoints()[a]].motor;
      // With γ free, its upper bound; the motor rows hold the limit of the optimized γ.
      const double gear = layout.gearRatio(a) >= 0 ? task.gear_ratio[a].upper : motor.gear_ratio;
      b.lower[layout.torqueAtKnot(k, a)] = -gear * motor.tau_max;
      b.upper[layout.torqueAtKnot(k, a)] = gear * motor.tau_max;
    }
}

/// The design values, T and the stance feet's x in their ranges; P⁺, P⁻ >= 0 at the knots.
void boundDesignAndDuration(const JumpTask& task, const Layout& layout, VariableBounds& b) {
  const auto range = [&b](int var, double lower, double upper) {
    if (var < 0) return;
    b.lower[var] = lower;
    b.upper[var] = upper;
  };
  for (int a = 0; a < layout.actuators(); ++a)  // task.gear_ratio is empty when all are held
    if (layout.gearRatio(a) >= 0)
      range(layout.gearRatio(a), task.gear_ratio[a].lower, task.gear_ratio[a].upper);
  for (std::size_t i = 0; i < task.link_lengths.size(); ++i) {
    const DesignValue& length = task.link_lengths[i].length;
    range(layout.linkLength(static_cast<int>(i)), length.lower, length.upper);
  }
  range(layout.duration(), task.duration.lower, task.duration.upper);
  for (std::size_t s = 0; s < task.foot_x.size(); ++s)
    range(layout.footX(static_cast<int>(s)), task.foot_x[s].lower, task.foot_x[s].upper);
  if (layout.hasPowerSplit())
    for (int k = 0; k < layout.knots(); ++k)
      for (int a = 0; a < layout.actuators(); ++a) {
        b.lower[layout.powerPlus(k, a)] = 0.0;
        b.lower[layout.powerMinus(k, a)] = 0.0;
      }
}

/// The knots' bounds at the midpoints: joint limits, the body clear of the ground.
void boundMidpoints(const JumpTask& task, const Layout& layout, VariableBounds& b) {
  if (!layout.hasMidpoints()) return;
  const Model& model = task.model;
  const int iz = model.bodyIndex(BodyAxis::Z);
  for (int k = 0; k + 1 < layout.knots(); ++k) {
    for (const auto& joint : model.joints) {
      b.lower[layout.midQ(k, joint.index)] = boundOrInfinity(joint.lower_limit);
      b.upper[layout.midQ(k, joint.index)] = boundOrInfinity(joint.upper_limit);
    }
    if (iz >= 0) b.lower[layout.midQ(k, iz)] = task.initial_body_height.lower;
  }
}

}  // namespace

VariableBounds variableBounds(const JumpTask& task, const ConstraintSet& constraints,
                              const Layout& layout) {
  VariableBounds b;
  b.lower = Eigen::VectorXd::Constant(layout.variables(), -kInfinity);
  b.upper = Eigen::VectorXd::Constant(layout.variables(), kInfinity);
  boundStates(task, layout, b);
  boundGait(task, layout, b);
  boundForcesAndTorques(task, constraints, layout, b);
  boundDesignAndDuration(task, layout, b);
  boundMidpoints(task, layout, b);
  return b;
}

}  // namespace jumpopt::trajopt::detail
