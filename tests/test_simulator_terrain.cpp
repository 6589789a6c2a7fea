// The simulator on terrain (issue 21): a foot lands on a step's top at its height, one that meets
// a riser or a keep-out box is a collision, and a step's own friction is its cone.
#include <gtest/gtest.h>

#include <cmath>

#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/simulator.hpp"
#include "paper_robots.hpp"

namespace jumpopt::sim {
namespace {

using Vector = DofVector<double>;

/// The two-DOF leg with its leg straight down (foot 0.4 m below the hip), the hip at (x, z),
/// moving at (vx, 0): it falls under gravity with no torque.
State fallingLeg(double x, double z, double vx) {
  State s{Vector::Zero(4), Vector::Zero(4)};
  s.q << x, z, M_PI / 2, 0.0;
  s.qd[0] = vx;
  return s;
}

SimulationOptions touchdownOptions(const Terrain& terrain) {
  SimulationOptions options;
  options.stop = StopAt::Touchdowns;
  options.jumps = 1;
  options.ground.terrain = terrain;
  return options;
}

Terrain platform(double x0, double x1, double height, double mu = INFINITY) {
  Terrain terrain;
  terrain.steps.push_back({"box", x0, x1, height, mu});
  return terrain;
}

TEST(SimulatorTerrain, FootLandsOnAPlatformTopAtItsHeight) {
  const Model model = test::paperLeg(false);
  const double height = 0.1, drop = 0.25;
  const State s = fallingLeg(0.0, 0.4 + height + drop, 0.0);
  const ZeroTorque off(model);
  const SimulationResult result =
      simulate(model, s, {}, off, off, touchdownOptions(platform(-0.2, 0.2, height)));
  ASSERT_TRUE(result.ok()) << result.message;
  ASSERT_FALSE(result.events.empty());
  const Event& touchdown = result.events.front();
  EXPECT_EQ(touchdown.kind, EventKind::TouchDown);
  // A free fall of `drop` onto the top, not of drop + height onto the plane; the bound is
  // test_simulator's TouchDownTimeOfAFallMatchesClosedForm's (event tolerance and dense output).
  EXPECT_NEAR(touchdown.time, std::sqrt(2 * drop / model.gravity), 1e-8);
  const PhaseSummary& stance = result.phases.back();
  const auto kin = forwardKinematics(model, stance.start.q, stance.start.qd);
  // On the top to the event's accuracy (1e-10 s at ~2 m/s).
  EXPECT_NEAR(pointPosition(kin, footPoint(model, 0)).y(), height, 1e-8);
}

TEST(SimulatorTerrain, PlaneAloneGivesThePlanesTouchDown) {
  // No steps: the same numbers as the plane's (the event time of the closed-form fall).
  const Model model = test::paperLeg(false);
  const State s = fallingLeg(0.0, 0.65, 0.0);
  const ZeroTorque off(model);
  SimulationOptions plain;
  plain.stop = StopAt::Touchdowns;
  const SimulationResult a = simulate(model, s, {}, off, off, plain);
  Terrain boxes_far_away;
  boxes_far_away.keep_out.push_back({"far", 5.0, 0.0, 6.0, 1.0});
  const SimulationResult b = simulate(model, s, {}, off, off, touchdownOptions(boxes_far_away));
  ASSERT_TRUE(a.ok() && b.ok()) << a.message << b.message;
  EXPECT_EQ(a.events.front().time, b.events.front().time);
  EXPECT_EQ(a.steps, b.steps);
}

TEST(SimulatorTerrain, FootMeetingARiserIsACollision) {
  // Falling while moving toward a 0.3 m platform whose riser it meets before reaching the base
  // ground: the foot starts 0.1 m above the plane, 0.05 m before the riser, at 2 m/s, so it
  // reaches x = 0 after 25 ms, having dropped 3 mm.
  const Model model = test::paperLeg(false);
  const State s = fallingLeg(-0.05, 0.5, 2.0);
  const ZeroTorque off(model);
  const SimulationResult result =
      simulate(model, s, {}, off, off, touchdownOptions(platform(0.0, 1.0, 0.3)));
  EXPECT_EQ(result.status, SimulationStatus::Collided) << result.message;
  EXPECT_NE(result.message.find("riser"), std::string::npos) << result.message;
  EXPECT_NEAR(result.events.back().time, 0.025, 1e-6);
}

TEST(SimulatorTerrain, FootEnteringAKeepOutBoxIsACollision) {
  const Model model = test::paperLeg(false);
  const State s = fallingLeg(0.0, 0.65, 0.0);
  Terrain terrain;
  terrain.keep_out.push_back({"hurdle", -0.1, 0.0, 0.1, 0.1});
  const ZeroTorque off(model);
  const SimulationResult result = simulate(model, s, {}, off, off, touchdownOptions(terrain));
  EXPECT_EQ(result.status, SimulationStatus::Collided) << result.message;
  EXPECT_NE(result.message.find("keep-out box 'hurdle'"), std::string::npos) << result.message;
  // The foot falls 0.25 − 0.1 m to the box's top.
  EXPECT_NEAR(result.events.back().time, std::sqrt(2 * 0.15 / model.gravity), 1e-8);
}

TEST(SimulatorTerrain, JointStartingInsideTheGroundIsACollisionAtTheStart) {
  // The hip 0.15 m up, the leg straight down: the knee starts 5 cm inside the ground. Its watch
  // would arm only above the ground; the run must say so at t = 0, not fall on.
  const Model model = test::paperLeg(false);
  const ZeroTorque off(model);
  const SimulationResult result =
      simulate(model, fallingLeg(0.0, 0.15, 0.0), {}, off, off, touchdownOptions(Terrain{}));
  EXPECT_EQ(result.status, SimulationStatus::Collided) << result.message;
  EXPECT_NE(result.message.find("joint 'knee' starts 50 mm below the ground"), std::string::npos)
      << result.message;
  ASSERT_FALSE(result.events.empty());
  EXPECT_EQ(result.events.back().time, 0.0);
}

TEST(SimulatorTerrain, StanceFootHasTheFrictionOfTheSurfaceItStandsOn) {
  // test_simulator's SlipIsReportedNotHidden on a platform: the foot far in front, pushing at
  // full torque, leaves a cone of μ = 0.05 at once. On a platform of μ = 0.05 it slips whatever
  // the base ground's μ; on a platform without a cone, it does not, whatever the base's.
  const Model model = test::paperLeg(false);
  const double height = 0.1;
  State s{Vector::Zero(4), Vector::Zero(4)};
  s.q << 0.0, 0.25, 0.3, 0.6;
  const auto kin = forwardKinematics(model, s.q, s.qd);
  s.q[1] += height - pointPosition(kin, footPoint(model, 0)).y();  // the foot on the top
  const MaxTorque push(model, pushDirections(model, s, {0}));
  const auto run = [&](double platform_mu, double base_mu) {
    SimulationOptions options;
    options.stop = StopAt::TakeOff;
    options.ground.terrain = platform(-1.0, 1.0, height, platform_mu);
    options.ground.mu = base_mu;
    return simulate(model, s, {0}, push, ZeroTorque(model), options);
  };
  const SimulationResult slippery = run(0.05, INFINITY);
  EXPECT_EQ(slippery.status, SimulationStatus::Slipped) << slippery.message;
  EXPECT_NE(slippery.message.find("friction cone"), std::string::npos) << slippery.message;
  const SimulationResult grippy = run(INFINITY, 0.05);
  EXPECT_NE(grippy.status, SimulationStatus::Slipped) << grippy.message;
}

}  // namespace
}  // namespace jumpopt::sim
