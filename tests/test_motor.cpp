// The motor's speed–torque envelope (paper Fig. 2 and eq. 17 with b = γ τ_max / (ω_max − ω_c)),
// and its braking quadrants in the simulator, checked at their corners by hand-computed values.

#include <gtest/gtest.h>

#include "jumpopt/model/model.hpp"
#include "jumpopt/sim/controllers.hpp"
#include "paper_robots.hpp"

namespace jumpopt {
namespace {

TEST(Motor, EnvelopeCornersOfTableI) {
  const Motor motor = test::paperMotor();  // γ 24, τ_max 0.42 N m, ω_c 1755, ω_max 1910 rad/s
  const double stall = 24 * 0.42;          // 10.08 N m at the joint
  EXPECT_DOUBLE_EQ(motor.jointTorqueLimit(), stall);
  EXPECT_DOUBLE_EQ(motor.jointSpeedLimit(), 1910.0 / 24);
  EXPECT_DOUBLE_EQ(motor.maxJointTorqueAt(0.0), stall);
  EXPECT_DOUBLE_EQ(motor.maxJointTorqueAt(1755.0 / 24), stall);  // the corner at ω_c
  EXPECT_NEAR(motor.maxJointTorqueAt((1755.0 + 1910.0) / 2 / 24), stall / 2, 1e-12);
  EXPECT_DOUBLE_EQ(motor.maxJointTorqueAt(1910.0 / 24), 0.0);
  EXPECT_DOUBLE_EQ(motor.maxJointTorqueAt(100.0), 0.0);  // past the no-load speed
  // The polyhedron is symmetric in the sign of the speed (all four rows of eq. 17).
  EXPECT_DOUBLE_EQ(motor.maxJointTorqueAt(-75.0), motor.maxJointTorqueAt(75.0));
  // The slanted rows: |τ| + γ b |θ̇| ≤ b ω_max with b = γ τ_max / (ω_max − ω_c) > 0.
  const double b = 24 * 0.42 / (1910.0 - 1755.0);
  EXPECT_DOUBLE_EQ(motor.jointTorqueSlope(), 24 * b);
  const double speed = 76.0;  // on the falling part (ω_c/γ = 73.1 < 76 < ω_max/γ = 79.6)
  EXPECT_NEAR(motor.maxJointTorqueAt(speed) + 24 * b * speed, b * 1910.0, 1e-12);
}

TEST(Motor, BrakingTorqueIsBoundedByTheCurrentLimitOrByTheMirroredCurve) {
  Motor motor = test::paperMotor();
  const double stall = 24 * 0.42;
  const double falling = motor.maxJointTorqueAt(76.0);  // between the corner and no-load speed
  ASSERT_GT(falling, 0.0);
  ASSERT_LT(falling, stall);
  // Default: against the speed the motor brakes up to its peak torque, past no-load speed too.
  EXPECT_EQ(motor.braking, MotorBraking::CurrentLimit);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(76.0).lower, -stall);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(76.0).upper, falling);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(-76.0).lower, -falling);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(-76.0).upper, stall);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(100.0).lower, -stall);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(100.0).upper, 0.0);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(0.0).lower, -stall);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(0.0).upper, stall);
  // Mirrored: eq. (17)'s symmetric envelope, nothing past the no-load speed.
  motor.braking = MotorBraking::Mirrored;
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(76.0).lower, -falling);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(-76.0).upper, falling);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(100.0).lower, 0.0);
  EXPECT_DOUBLE_EQ(motor.jointTorqueRangeAt(-100.0).upper, 0.0);
}

TEST(Motor, ClampKeepsRequestsInsideTheEnvelope) {
  const Model model = test::paperLeg(false);  // two actuated joints
  DofVector<double> qd = DofVector<double>::Zero(4);
  qd[2] = 76.0;   // hip on the falling part of the curve
  qd[3] = -10.0;  // knee on the flat part
  ActuatorVector<double> request(2);
  request << 50.0, -50.0;
  const ActuatorVector<double> tau = sim::clampToMotors(model, request, qd);
  const Motor motor = test::paperMotor();
  EXPECT_DOUBLE_EQ(tau[0], motor.maxJointTorqueAt(76.0));
  EXPECT_LT(tau[0], 10.08);
  EXPECT_DOUBLE_EQ(tau[1], -10.08);
  request << 1.0, std::nan("");
  const ActuatorVector<double> small = sim::clampToMotors(model, request, qd);
  EXPECT_DOUBLE_EQ(small[0], 1.0);  // inside: unchanged
  EXPECT_DOUBLE_EQ(small[1], 0.0);  // a NaN request gives no torque
  // Against the speed (braking): up to the peak torque, or the mirrored curve.
  request << -50.0, 50.0;
  const ActuatorVector<double> braking = sim::clampToMotors(model, request, qd);
  EXPECT_DOUBLE_EQ(braking[0], -10.08);
  EXPECT_DOUBLE_EQ(braking[1], 10.08);
  Model mirrored = model;
  for (auto& joint : mirrored.joints)
    if (joint.motor) joint.motor->braking = MotorBraking::Mirrored;
  EXPECT_DOUBLE_EQ(sim::clampToMotors(mirrored, request, qd)[0], -motor.maxJointTorqueAt(76.0));
}

}  // namespace
}  // namespace jumpopt
