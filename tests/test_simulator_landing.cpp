// Touch-downs of several feet (src/sim/simulator_phases.cpp, Run::touchDown): feet that reach the
// ground within the same-impact window (0.1 ms) of each other land in one plastic impact, moved
// onto the ground, and feet further apart land one after the other.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::sim {
namespace {

using Vector = DofVector<double>;

/// The biped falling from rest with both legs alike, its left foot `gap` above its right one
/// (the left leg's joints moved by solveStancePosture, the body where it is).
struct Fall {
  Model model = loadRobotFile(std::string(JUMPOPT_SOURCE_DIR) + "/robots/biped.yaml");
  State start{Vector::Zero(7), Vector::Zero(7)};
  double right_height = 0.0;  ///< the right foot's height at the start [m]

  explicit Fall(double gap) {
    start.q << 0.0, 0.5, 0.0, 1.2, 0.6, 1.2, 0.6;
    const auto kin = forwardKinematics(model, start.q, start.qd);
    const Vec2<double> right = pointPosition(kin, footPoint(model, 1));
    right_height = right.y();
    const Vec2<double> left = right + Vec2<double>(0.0, gap);
    EXPECT_TRUE(solveStancePosture(model, {0, 1}, {left, right}, start.q));
  }

  /// Free fall without torque to the first touch-down after the flight (`after` < 0; the
  /// impact's stance is the last phase), or to `after` seconds past the first foot's arrival.
  SimulationResult run(double after) const {
    SimulationOptions options;
    options.stop = after < 0 ? StopAt::Touchdowns : StopAt::Time;
    if (after >= 0) options.end_time = std::sqrt(2.0 * right_height / model.gravity) + after;
    const ZeroTorque off(model);
    return simulate(model, start, {}, off, off, options);
  }
};

std::vector<Event> touchDowns(const SimulationResult& result) {
  std::vector<Event> out;
  for (const Event& e : result.events)
    if (e.kind == EventKind::TouchDown) out.push_back(e);
  return out;
}

TEST(SimulatorLanding, FeetMicrosecondsApartLandInOneImpactOnTheGround) {
  // The right foot falls 0.119 m (1.53 m/s at the ground); 20 µm higher, the left one would
  // arrive 13 µs later, inside the window. Without it the right foot lands alone and the run
  // stops at that one-foot touch-down.
  const Fall fall(20e-6);
  const SimulationResult result = fall.run(-1.0);
  ASSERT_TRUE(result.ok()) << result.message;
  const std::vector<Event> downs = touchDowns(result);
  ASSERT_EQ(downs.size(), 2u);
  EXPECT_EQ(downs[0].foot, 1);
  EXPECT_EQ(downs[1].foot, 0);
  EXPECT_EQ(downs[0].time, downs[1].time);
  EXPECT_NE(downs[1].detail.find("together"), std::string::npos) << downs[1].detail;
  ASSERT_EQ(result.phases.size(), 2u);
  const PhaseSummary& stance = result.phases[1];
  EXPECT_EQ(stance.stance_feet.size(), 2u);
  // Both feet on the ground after the impact, the left one moved 20 µm onto it (the posture's
  // Newton stops at a residual of 1e-12 m; 1e-9 m is the event location's reach), and at rest:
  // the impact is plastic.
  const auto kin = forwardKinematics(fall.model, stance.start.q, stance.start.qd);
  for (int foot = 0; foot < 2; ++foot) {
    EXPECT_NEAR(pointPosition(kin, footPoint(fall.model, foot)).y(), 0.0, 1e-9) << foot;
    EXPECT_LT(pointVelocity(kin, footPoint(fall.model, foot)).norm(), 1e-9) << foot;
  }
}

TEST(SimulatorLanding, FeetFurtherApartLandOneAfterTheOther) {
  // 2 mm apart the left foot arrives about 1.3 ms after the right one (13 windows): two
  // impacts, the right foot's stance first.
  const Fall fall(2e-3);
  const SimulationResult result = fall.run(3e-3);
  ASSERT_TRUE(result.ok()) << result.message;
  const std::vector<Event> downs = touchDowns(result);
  ASSERT_EQ(downs.size(), 2u);
  EXPECT_EQ(downs[0].foot, 1);
  EXPECT_EQ(downs[1].foot, 0);
  EXPECT_GT(downs[1].time - downs[0].time, 5e-4);
  EXPECT_EQ(downs[1].detail.find("together"), std::string::npos) << downs[1].detail;
  ASSERT_GE(result.phases.size(), 3u);
  EXPECT_EQ(result.phases[1].stance_feet, std::vector<int>{1});
}

}  // namespace
}  // namespace jumpopt::sim
