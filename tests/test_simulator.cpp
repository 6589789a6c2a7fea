// The simulator against physics it must obey: energy balances, the plastic impact map, event
// times with closed forms, ballistic flight and convergence in the tolerance.

#include <gtest/gtest.h>

#include <cmath>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/simulator.hpp"
#include "paper_robots.hpp"

namespace jumpopt::sim {
namespace {

using Vector = DofVector<double>;

/// The single-DOF leg crouched at the paper's grid optimum, static, foot on the ground.
State crouchedSingleLeg(const Model& model, double p = 0.0775, double z1 = 0.03) {
  State s{Vector::Zero(4), Vector::Zero(4)};
  s.q << 0.0, z1, -1.0, 2.7;  // knee-up branch
  EXPECT_TRUE(solveStancePosture(model, {0}, {Vec2<double>(p, 0.0)}, s.q));
  return s;
}

double mechanicalEnergy(const Model& model, const State& s) {
  const auto kin = forwardKinematics(model, s.q, s.qd);
  return kineticEnergy(model, kin) + potentialEnergy(model, kin);
}

/// Options stopping at `stop` with tolerances tight enough (1e-10 relative) for balances to 1e-6.
SimulationOptions tightOptions(StopAt stop) {
  SimulationOptions options;
  options.stop = stop;
  options.relative_tolerance = 1e-10;
  options.absolute_tolerance = 1e-12;
  return options;
}

SimulationResult maxTorqueJump(const Model& model, const SimulationOptions& options) {
  const State start = crouchedSingleLeg(model);
  const MaxTorque push(model, pushDirections(model, start, {0}));
  const ZeroTorque off(model);
  return simulate(model, start, {0}, push, off, options);
}

TEST(Simulator, MaxTorqueStanceEndsInTakeOffWithPositiveWork) {
  const Model model = test::paperLeg(true);
  SimulationOptions options;
  options.stop = StopAt::TakeOff;
  const SimulationResult result = maxTorqueJump(model, options);
  ASSERT_TRUE(result.ok()) << result.message;
  ASSERT_EQ(result.phases.size(), 1u);
  ASSERT_FALSE(result.events.empty());
  EXPECT_EQ(result.events.back().kind, EventKind::TakeOff);
  const PhaseSummary& stance = result.phases.front();
  // The paper's maximum-torque stance lasts about 94 ms (Sec. IV-B); anything far from that
  // means a wrong model, motor curve or take-off condition.
  EXPECT_GT(stance.duration(), 0.07);
  EXPECT_LT(stance.duration(), 0.12);
  EXPECT_GT(stance.end.qd[1], 1.0);  // the body leaves upward
  EXPECT_GT(stance.motor_net_work[0], 0.0);
}

TEST(Simulator, StanceMotorWorkEqualsMechanicalEnergyGain) {
  // Without friction the only non-conservative force is the motor: ΔE = ∫ τ θ̇ dt. Both sides are
  // integrated to a relative tolerance of 1e-10 of ~20 J; 1e-6 J leaves room for the Baumgarte
  // term, which works only against the drift (≲ 1e-10 m).
  const Model model = test::paperLeg(true);
  const SimulationOptions options = tightOptions(StopAt::TakeOff);
  const SimulationResult result = maxTorqueJump(model, options);
  ASSERT_TRUE(result.ok()) << result.message;
  const PhaseSummary& stance = result.phases.front();
  const double gain = mechanicalEnergy(model, stance.end) - mechanicalEnergy(model, stance.start);
  EXPECT_NEAR(gain, stance.motor_net_work[0], 1e-6);
  EXPECT_GT(gain, 5.0);
  EXPECT_DOUBLE_EQ(stance.friction_work, 0.0);
  // The motor only pushes in this jump, so |τθ̇| and τθ̇ integrate to the same work.
  EXPECT_NEAR(stance.motor_energy[0], stance.motor_net_work[0], 1e-9);
}

TEST(Simulator, GuideFrictionLossIsForceTimesDistance) {
  Model model = test::paperLeg(true);
  const double friction = 2.0;  // [N]
  model.body.coordinates[static_cast<int>(BodyAxis::Z)].friction = friction;
  const SimulationOptions options = tightOptions(StopAt::TakeOff);
  const SimulationResult result = maxTorqueJump(model, options);
  ASSERT_TRUE(result.ok()) << result.message;
  const PhaseSummary& stance = result.phases.front();
  const double rise = stance.end.q[1] - stance.start.q[1];  // the body only rises in stance
  EXPECT_NEAR(stance.friction_work, -friction * rise, 1e-8);
  const double gain = mechanicalEnergy(model, stance.end) - mechanicalEnergy(model, stance.start);
  EXPECT_NEAR(gain, stance.motor_net_work[0] + stance.friction_work, 1e-6);
}

TEST(Simulator, UnactuatedFlightConservesEnergyWithGuides) {
  // The leg on its rails in flight: rails do no work without friction, so T + V is constant.
  const Model model = test::paperLeg(true);
  State s = crouchedSingleLeg(model);
  s.q[1] = 0.5;
  s.qd << 0.0, 3.0, 4.0, -2.0;  // the projection at the start makes it consistent with the rails
  SimulationOptions options;
  options.stop = StopAt::Time;
  options.end_time = 0.3;
  options.relative_tolerance = 1e-10;
  options.absolute_tolerance = 1e-12;
  const ZeroTorque off(model);
  const SimulationResult result = simulate(model, s, {}, off, off, options);
  ASSERT_TRUE(result.ok()) << result.message;
  ASSERT_FALSE(result.history.empty());
  const double e0 = result.history.front().kinetic_energy + result.history.front().potential_energy;
  double drift = 0.0;
  for (const Sample& sample : result.history)
    drift = std::max(drift, std::abs(sample.kinetic_energy + sample.potential_energy - e0));
  EXPECT_LT(drift, 1e-7);
}

TEST(Simulator, ConstraintDriftStaysBounded) {
  // Baumgarte keeps the stance foot and the guide where they are: over the whole stance the
  // foot moves less than 1e-9 m and its speed stays below 1e-7 m/s: the relative tolerance
  // (1e-8) times the leg's size (0.4 m) and times the body's speed scale (up to 6 m/s here).
  const Model model = test::paperLeg(true);
  SimulationOptions options;
  options.stop = StopAt::TakeOff;
  const SimulationResult result = maxTorqueJump(model, options);
  ASSERT_TRUE(result.ok());
  double worst = 0.0, worst_speed = 0.0;
  const Vec2<double> foot0 =
      pointPosition(forwardKinematics(model, result.history.front().q, result.history.front().qd),
                    footPoint(model, 0));
  for (const Sample& sample : result.history) {
    const auto kin = forwardKinematics(model, sample.q, sample.qd);
    worst = std::max(worst, (pointPosition(kin, footPoint(model, 0)) - foot0).norm());
    worst = std::max(worst, std::abs(sample.q[0]));
    worst_speed = std::max(worst_speed, pointVelocity(kin, footPoint(model, 0)).norm());
    worst_speed = std::max(worst_speed, std::abs(sample.qd[0]));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_speed, 1e-7);
}

TEST(Simulator, TouchDownTimeOfAFallMatchesClosedForm) {
  // The two-DOF leg dropped with its joints locked by nothing but zero velocity and no torque
  // falls freely: the foot reaches the ground at t = sqrt(2 h / g).
  const Model model = test::paperLeg(false);
  State s{Vector::Zero(4), Vector::Zero(4)};
  s.q << 0.0, 0.0, M_PI / 2, 0.0;  // leg straight down: foot 0.4 m below the hip
  const double drop = 0.25;
  s.q[1] = 0.4 + drop;
  SimulationOptions options;
  options.stop = StopAt::Touchdowns;
  options.jumps = 1;
  const ZeroTorque off(model);
  const SimulationResult result = simulate(model, s, {}, off, off, options);
  ASSERT_FALSE(result.events.empty());
  const Event& touchdown = result.events.front();
  EXPECT_EQ(touchdown.kind, EventKind::TouchDown);
  // Stated accuracy: event_time_tolerance (1e-10 s) plus the dense output's error, of the order
  // of the step tolerance; 1e-8 s is 100x above the former and still exposes a lost step.
  EXPECT_NEAR(touchdown.time, std::sqrt(2 * drop / model.gravity), 1e-8);
}

TEST(Simulator, TakeOffTimeConvergesToTheTightReference) {
  // The 1-DOF stance integrated at 1e-13 is the reference (its error is below 1e-11 s); the
  // default run at 1e-8 must locate take-off within 1e-6 s of it (error ∝ tolerance × T).
  const Model model = test::paperLeg(true);
  SimulationOptions tight;
  tight.stop = StopAt::TakeOff;
  tight.relative_tolerance = 1e-13;
  tight.absolute_tolerance = 1e-15;
  tight.event_time_tolerance = 1e-13;
  tight.record_history = false;
  SimulationOptions loose = tight;
  loose.relative_tolerance = 1e-8;
  loose.absolute_tolerance = 1e-10;
  loose.event_time_tolerance = 1e-10;
  const SimulationResult reference = maxTorqueJump(model, tight);
  const SimulationResult result = maxTorqueJump(model, loose);
  ASSERT_TRUE(reference.ok() && result.ok());
  EXPECT_NEAR(result.phases.front().end_time, reference.phases.front().end_time, 1e-6);
  EXPECT_GT(reference.steps, result.steps);
}

TEST(Simulator, ApexOfHalvedToleranceAgrees) {
  // Dormand–Prince's global error scales like the tolerance: halving 1e-8 must move the apex by
  // no more than a few times 1e-8 of the travelled height (~1.7 m).
  const Model model = test::paperLeg(true);
  SimulationOptions a;
  a.stop = StopAt::Apex;
  a.record_history = false;
  SimulationOptions b = a;
  b.relative_tolerance = a.relative_tolerance / 2;
  b.absolute_tolerance = a.absolute_tolerance / 2;
  const SimulationResult ra = maxTorqueJump(model, a);
  const SimulationResult rb = maxTorqueJump(model, b);
  ASSERT_TRUE(ra.ok() && rb.ok()) << ra.message << rb.message;
  EXPECT_NEAR(ra.bodyApex(), rb.bodyApex(), 1e-7);
  EXPECT_NEAR(ra.comApex(), rb.comApex(), 1e-7);
}

TEST(Simulator, CentreOfMassFlightIsBallistic) {
  // Rails push only horizontally and there is no friction: the CoM apex equals the ballistic
  // prediction from the take-off state to the integration accuracy.
  const Model model = test::paperLeg(true);
  const SimulationOptions options = tightOptions(StopAt::Apex);
  const SimulationResult result = maxTorqueJump(model, options);
  ASSERT_TRUE(result.ok()) << result.message;
  const PhaseSummary* stance = result.firstStance();
  ASSERT_NE(stance, nullptr);
  EXPECT_NEAR(result.comApex(), ballisticComApex(model, stance->end), 1e-8);
}

TEST(Simulator, BodyFlightIsBallisticWithMasslessLegs) {
  // Legs of 1 µg cannot slow the body: its apex is z + ż²/2g (eq. 11) to ~1e-6 relative.
  test::LegParameters light;
  light.link_mass = 1e-9;
  light.link_inertia = 1e-13;
  const Model model = test::paperLeg(false, light);
  State s{Vector::Zero(4), Vector::Zero(4)};
  s.q << 0.0, 0.5, 1.2, -0.8;
  s.qd << 0.3, 2.5, 1.0, -1.0;
  SimulationOptions options;
  options.stop = StopAt::Apex;
  const ZeroTorque off(model);
  const SimulationResult result = simulate(model, s, {}, off, off, options);
  ASSERT_TRUE(result.ok()) << result.message;
  const double expected = 0.5 + 2.5 * 2.5 / (2 * model.gravity);
  EXPECT_NEAR(result.bodyApex(), expected, 1e-6);
  EXPECT_NEAR(ballisticBodyApex(model, s), expected, 1e-15);
}

TEST(Simulator, NeverAppliesMoreTorqueThanTheMotorGives) {
  const Model model = test::paperLeg(true);
  const State start = crouchedSingleLeg(model);
  // A PD with absurd gains asks for far more than 10 N m.
  const JointPd greedy(model, Eigen::VectorXd::Constant(1, 1.5), 1e4, 10.0);
  SimulationOptions options;
  options.stop = StopAt::Time;
  options.end_time = 0.05;
  const SimulationResult result = simulate(model, start, {0}, greedy, greedy, options);
  const Motor& motor = *model.joints[0].motor;
  ASSERT_FALSE(result.history.empty());
  for (const Sample& sample : result.history)
    EXPECT_LE(std::abs(sample.tau[0]), motor.maxJointTorqueAt(sample.qd[2]) + 1e-12);
}

TEST(Simulator, ModestRailFrictionStillReachesBothApexes) {
  // 3 N on the body rail (a third of the weight): after the body apex the swinging leg reverses
  // the body's sliding; friction may hold it briefly (stick) until the leg pulls harder
  // (release). The run must reach both apexes, not end at the first reversal.
  Model model = test::paperLeg(true);
  model.body.coordinates[static_cast<int>(BodyAxis::Z)].friction = 3.0;
  SimulationOptions options;
  options.stop = StopAt::Apex;
  const SimulationResult result = maxTorqueJump(model, options);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_TRUE(std::isfinite(result.bodyApex()));
  EXPECT_TRUE(std::isfinite(result.comApex()));
  int sticks = 0, releases = 0;
  for (const Event& e : result.events) {
    sticks += e.kind == EventKind::Stick;
    releases += e.kind == EventKind::Release;
  }
  EXPECT_GE(sticks, releases);
  EXPECT_LE(sticks - releases, 1);
}

TEST(Simulator, StaticRailFrictionHoldsTheBodyAtRest) {
  // 20 N of rail friction against a 10.3 N weight: the body released at rest in the air must
  // stay where it is (it sticks at once), not creep or chatter.
  Model model = test::paperLeg(true);
  model.body.coordinates[static_cast<int>(BodyAxis::Z)].friction = 20.0;
  State s = crouchedSingleLeg(model);
  s.q[1] = 0.5;  // lift the whole leg 47 cm: its foot is in the air, on its rail
  SimulationOptions options;
  options.stop = StopAt::Time;
  options.end_time = 0.2;
  const ZeroTorque off(model);
  const SimulationResult result = simulate(model, s, {}, off, off, options);
  ASSERT_TRUE(result.ok()) << result.message;
  ASSERT_FALSE(result.events.empty());
  EXPECT_EQ(result.events.front().kind, EventKind::FrictionReversal);
  bool stuck = false;
  for (const Event& e : result.events) stuck = stuck || e.kind == EventKind::Stick;
  EXPECT_TRUE(stuck);
  EXPECT_NEAR(result.phases.back().end.q[1], 0.5, 1e-9);
  EXPECT_LT(result.steps, 1000);
}

TEST(Simulator, FrictionOnAFreeHorizontalCoordinateStopsTheSlide) {
  // A body x friction of 5 N decelerates a 1.05 kg robot sliding at 0.5 m/s in flight: the slide
  // stops after ~0.1 s and then sticks, without chattering into the step limit.
  Model model = test::paperLeg(false);
  model.body.coordinates[static_cast<int>(BodyAxis::X)].friction = 5.0;
  State s{Vector::Zero(4), Vector::Zero(4)};
  s.q << 0.0, 2.0, 1.2, 0.6;
  s.qd << 0.5, 0.0, 0.0, 0.0;
  SimulationOptions options;
  options.stop = StopAt::Time;
  options.end_time = 0.3;
  const ZeroTorque off(model);
  const SimulationResult result = simulate(model, s, {}, off, off, options);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_LT(result.steps, 5000);
  EXPECT_NEAR(result.phases.back().end.qd[0], 0.0, 1e-9);
}

TEST(Simulator, SymmetricBipedLandsOnBothFeetAtOnce) {
  Model model = loadRobotFile(std::string(JUMPOPT_SOURCE_DIR) + "/robots/biped.yaml");
  State s{Vector::Zero(model.dof()), Vector::Zero(model.dof())};
  s.q << 0.0, 0.5, 0.0, 1.2, 0.6, 1.2, 0.6;  // both legs alike: the feet reach the ground together
  SimulationOptions options;
  options.stop = StopAt::Touchdowns;
  const ZeroTorque off(model);
  const SimulationResult result = simulate(model, s, {}, off, off, options);
  ASSERT_TRUE(result.ok()) << result.message;
  int touchdowns = 0;
  for (const Event& e : result.events) touchdowns += e.kind == EventKind::TouchDown;
  EXPECT_EQ(touchdowns, 2);
  EXPECT_EQ(result.phases.back().stance_feet.size(), 2u);
  const auto kin =
      forwardKinematics(model, result.phases.back().end.q, result.phases.back().end.qd);
  for (int foot = 0; foot < 2; ++foot) {
    EXPECT_GT(pointPosition(kin, footPoint(model, foot)).y(), -1e-9);
    EXPECT_LT(pointVelocity(kin, footPoint(model, foot)).norm(), 1e-9);  // plastic: at rest
  }
}

TEST(Simulator, RejectsOptionsOutOfRange) {
  const Model model = test::paperLeg(true);
  const ZeroTorque off(model);
  const State s = crouchedSingleLeg(model);
  SimulationOptions options;
  options.event_time_tolerance = 0.0;
  EXPECT_THROW(simulate(model, s, {0}, off, off, options), std::invalid_argument);
  options = {};
  options.jumps = 0;
  EXPECT_THROW(simulate(model, s, {0}, off, off, options), std::invalid_argument);
  const ZeroTorque wrong(test::paperLeg(false));  // two torques for a one-motor robot
  EXPECT_THROW(simulate(model, s, {0}, wrong, off, {}), std::invalid_argument);
}

TEST(ImpactMap, PlasticImpactStopsTheFootAndLosesEnergy) {
  const Model model = test::paperLeg(false);
  Vector q(4), qd(4);
  q << 0.1, 0.3, 1.0, 0.6;
  qd << -1.0, -2.0, 0.5, 0.3;
  const ConstraintSet stance = ConstraintSet::allFeet(model);
  const ImpactResult impact = plasticImpact(model, q, qd, stance);
  ASSERT_TRUE(impact.ok);
  const auto kin_minus = forwardKinematics(model, q, qd);
  const auto kin_plus = forwardKinematics(model, q, impact.qd_plus);
  // The foot is at rest after the impact.
  EXPECT_LT(pointVelocity(kin_plus, footPoint(model, 0)).norm(), 1e-12);
  // Kinetic energy does not increase (plastic: it drops by ½ (q̇⁻−q̇⁺)ᵀM(q̇⁻−q̇⁺) > 0).
  EXPECT_LT(kineticEnergy(model, kin_plus), kineticEnergy(model, kin_minus));
  // Momentum balance of eq. (35): M (q̇⁺ − q̇⁻) = Jᵀ ξ.
  const DofMatrix<double> mass = massMatrix(model, kin_minus);
  const auto jac = constraintJacobian(model, kin_minus, stance);
  const Vector residual = mass * (impact.qd_plus - qd) - jac.transpose() * impact.impulse;
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-12);
  // The ground pushes up on a foot that was moving down.
  EXPECT_GT(impact.impulse[1], 0.0);
}

TEST(Simulator, SlipIsReportedNotHidden) {
  // The two-DOF leg standing with its foot far in front and almost no friction: pushing makes
  // the tangential force exceed μ × normal at once; the run must stop with Slipped.
  const Model model = test::paperLeg(false);
  State s{Vector::Zero(4), Vector::Zero(4)};
  s.q << 0.0, 0.25, 0.3, 0.6;
  const auto kin = forwardKinematics(model, s.q, s.qd);
  s.q[1] -= pointPosition(kin, footPoint(model, 0)).y();  // put the foot on the ground
  SimulationOptions options;
  options.ground.mu = 0.05;
  options.stop = StopAt::TakeOff;
  const MaxTorque push(model, pushDirections(model, s, {0}));
  const SimulationResult result = simulate(model, s, {0}, push, ZeroTorque(model), options);
  EXPECT_EQ(result.status, SimulationStatus::Slipped) << toString(result.status);
  ASSERT_FALSE(result.events.empty());
  EXPECT_EQ(result.events.back().kind, EventKind::Slip);
  EXPECT_NE(result.message.find("friction cone"), std::string::npos) << result.message;
}

}  // namespace
}  // namespace jumpopt::sim
