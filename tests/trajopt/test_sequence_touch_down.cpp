// A sequence's touch-down speeds (`ground.touch_down_speed`, `touch_down_tangential_speed`):
// each landing foot's velocity at the flight's last knot, along its surface's normal at most −v_n
// and along its tangent within ±v_t.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kExample =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/two_dof_leg_forward_jump.yaml";
// Boundary 1: flight → land.
constexpr const char* kNormalRow = "touch_down_speed[1].foot";
constexpr const char* kTangentRow = "touch_down_tangential_speed[1].foot";

JumpTask smallForwardJump(double normal, double tangential) {
  JumpTask task = loadTaskFile(kExample).task;
  task.order = 3;
  for (ContactPhase& phase : task.phases) phase.knots = 5;
  task.touch_down_speed = normal;
  task.touch_down_tangential_speed = tangential;
  return task;
}

// The rows are the landing foot's velocity before the impact, on flat ground and on the slope's
// plane (its frame tilted by β), bounded by (−∞, −v_n] and [−v_t, v_t]; absent without the keys.
// Rounding only: 1e-12 on speeds of ~1 m/s.
TEST(SequenceTouchDownSpeed, RowsAreTheLandingFootsVelocity) {
  for (const double beta : {0.0, 10.0 * M_PI / 180.0}) {
    JumpTask task = smallForwardJump(0.2, 0.1);
    task.slope = beta;
    SequenceProblem problem(task);
    const Eigen::VectorXd x = problem.guess();
    const std::map<std::string, double> rows = test::rowsByName(problem, x);
    ASSERT_EQ(rows.count(kNormalRow), 1u);
    ASSERT_EQ(rows.count(kTangentRow), 1u);
    const int before = PhaseKnots(task.phases).lastKnot(1);
    const Vec2<double> speeds = test::footSpeeds(task.model, problem.plan(x), before, beta);
    EXPECT_NEAR(rows.at(kNormalRow), speeds[0], 1e-12);
    EXPECT_NEAR(rows.at(kTangentRow), speeds[1], 1e-12);
    EXPECT_TRUE(std::isinf(test::rowBounds(problem, kNormalRow)[0]));
    EXPECT_EQ(test::rowBounds(problem, kNormalRow)[1], -0.2);
    EXPECT_EQ(test::rowBounds(problem, kTangentRow), Vec2<double>(-0.1, 0.1));
  }
  SequenceProblem without(smallForwardJump(0.0, kInfinity));
  const std::map<std::string, double> rows = test::rowsByName(without, without.guess());
  EXPECT_EQ(rows.count(kNormalRow) + rows.count(kTangentRow), 0u);
}

TEST(SequenceTouchDownSpeed, DerivativesAreExact) {
  SequenceProblem problem(smallForwardJump(0.2, 0.1));
  test::expectExactDerivatives(problem, problem.guess(), 11);
}

// Solved (5 knots a phase, about a second): the plan's foot arrives at least 0.2 m/s into the
// ground and slides at most 0.1 m/s, to IPOPT's constraint tolerance (1e-8 here; 1e-6 is the
// margin on speeds of 0.1 m/s).
TEST(SequenceTouchDownSpeed, ThePlanLandsTheFootAsBounded) {
  TaskFile file = loadTaskFile(kExample);
  file.task = smallForwardJump(0.2, 0.1);
  SequenceProblem problem(file.task);
  const SolveResult result = solveWithIpopt(problem, file.solver, file.ipopt);
  ASSERT_EQ(result.status, SolveStatus::Success) << result.message;
  const int before = PhaseKnots(file.task.phases).lastKnot(1);
  const Vec2<double> speeds =
      test::footSpeeds(file.task.model, problem.plan(result.x), before, 0.0);
  EXPECT_LE(speeds[0], -0.2 + 1e-6);
  EXPECT_LE(std::abs(speeds[1]), 0.1 + 1e-6);
}

TEST(SequenceTouchDownSpeed, FromTheTaskFileWithItsErrors) {
  const std::string robot = test::legRobotLine();
  const std::string phases = test::kLegJumpPhases;
  const TaskFile file = parseTaskFile(
      robot + phases + "ground: {mu: 1, touch_down_speed: 0.3, touch_down_tangential_speed: 0.1}\n",
      "task.yaml", ".");
  EXPECT_EQ(file.task.touch_down_speed, 0.3);
  EXPECT_EQ(file.task.touch_down_tangential_speed, 0.1);
  const auto error = [&](const std::string& text) {
    return test::errorOf([&] { parseTaskFile(text, "task.yaml", "."); });
  };
  const std::string negative = error(robot + phases + "ground: {touch_down_speed: -0.1}\n");
  EXPECT_NE(negative.find("task.yaml: ground.touch_down_speed"), std::string::npos) << negative;
  const std::string slide = error(robot + phases + "ground: {touch_down_tangential_speed: -1}\n");
  EXPECT_NE(slide.find("task.yaml: ground.touch_down_tangential_speed"), std::string::npos)
      << slide;
  for (const char* key : {"touch_down_speed", "touch_down_tangential_speed"}) {
    const std::string single = error(robot + "ground: {" + key + ": 0.1}\n");
    EXPECT_NE(single.find(key), std::string::npos) << single;
    EXPECT_NE(single.find("two or more phases"), std::string::npos) << single;
  }
}

}  // namespace
}  // namespace jumpopt::trajopt
