// A sequence's most downward touch-down speed (`ground.max_touch_down_speed`): each landing
// foot's velocity along its surface's normal at the flight's last knot at least −v_max, the
// lower bound of the touch-down speed's row (sequence_touch_down.cpp), and the reader's errors.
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

/// The forward jump at 5 knots a phase (a second's solve), its touch-down speeds as given.
TaskFile smallForwardJump(double least, double most) {
  TaskFile file = loadTaskFile(kExample);
  file.task.order = 3;
  for (ContactPhase& phase : file.task.phases) phase.knots = 5;
  file.task.touch_down_speed = least;
  file.task.max_touch_down_speed = most;
  return file;
}

// The key alone makes the normal row, bounded by [−v_max, −0]; with the least speed as well,
// [−v_max, −v_n]. The row's value is the foot's normal velocity (rounding only: 1e-12 on ~1 m/s).
TEST(SequenceMaxTouchDownSpeed, BoundsTheNormalRowFromBelow) {
  for (const double beta : {0.0, 10.0 * M_PI / 180.0}) {
    TaskFile file = smallForwardJump(0.0, 0.8);
    file.task.slope = beta;
    SequenceProblem problem(file.task);
    const Eigen::VectorXd x = problem.guess();
    const std::map<std::string, double> rows = test::rowsByName(problem, x);
    ASSERT_EQ(rows.count(kNormalRow), 1u);
    const int before = PhaseKnots(file.task.phases).lastKnot(1);
    EXPECT_NEAR(rows.at(kNormalRow),
                test::footSpeeds(file.task.model, problem.plan(x), before, beta)[0], 1e-12);
    EXPECT_EQ(test::rowBounds(problem, kNormalRow), Vec2<double>(-0.8, 0.0));
  }
  SequenceProblem both(smallForwardJump(0.2, 0.8).task);
  EXPECT_EQ(test::rowBounds(both, kNormalRow), Vec2<double>(-0.8, -0.2));
}

TEST(SequenceMaxTouchDownSpeed, DerivativesAreExact) {
  SequenceProblem problem(smallForwardJump(0.2, 0.8).task);
  test::expectExactDerivatives(problem, problem.guess(), 13);
}

// Solved twice (5 knots a phase: 185 iterations each, 13 s for both at load 4). Without the bound the plan's foot
// arrives faster than 0.8 m/s into the ground (checked: the bound below is active, so this
// fails if the row ignores it); with it, at most 0.8 m/s to IPOPT's constraint tolerance
// (1e-8 here; 1e-6 is the margin on speeds of ~1 m/s).
TEST(SequenceMaxTouchDownSpeed, ThePlanLandsNoFasterThanTheBound) {
  constexpr double kMost = 0.8;  // [m/s]
  for (const bool bounded : {false, true}) {
    const TaskFile file = smallForwardJump(0.05, bounded ? kMost : kInfinity);
    SequenceProblem problem(file.task);
    const SolveResult result = solveWithIpopt(problem, file.solver, file.ipopt);
    ASSERT_EQ(result.status, SolveStatus::Success) << result.message;
    const int before = PhaseKnots(file.task.phases).lastKnot(1);
    const double speed = test::footSpeeds(file.task.model, problem.plan(result.x), before, 0.0)[0];
    std::printf("%s: the foot arrives at %.3f m/s, %d iterations\n", bounded ? "bounded" : "free",
                speed, result.iterations);
    if (bounded)
      EXPECT_GE(speed, -kMost - 1e-6);
    else
      EXPECT_LT(speed, -kMost);
  }
}

TEST(SequenceMaxTouchDownSpeed, FromTheTaskFileWithItsErrors) {
  const std::string robot = test::legRobotLine();
  const std::string phases = test::kLegJumpPhases;
  const TaskFile file =
      parseTaskFile(robot + phases + "ground: {touch_down_speed: 0.1, max_touch_down_speed: 1.5}\n",
                    "task.yaml", ".");
  EXPECT_EQ(file.task.max_touch_down_speed, 1.5);
  EXPECT_TRUE(
      std::isinf(parseTaskFile(robot + phases, "task.yaml", ".").task.max_touch_down_speed));
  const auto error = [&](const std::string& text) {
    return test::errorOf([&] { parseTaskFile(text, "task.yaml", "."); });
  };
  const std::string negative = error(robot + phases + "ground: {max_touch_down_speed: -1}\n");
  EXPECT_NE(negative.find("task.yaml: ground.max_touch_down_speed"), std::string::npos) << negative;
  const std::string below =
      error(robot + phases + "ground: {touch_down_speed: 0.5, max_touch_down_speed: 0.2}\n");
  EXPECT_NE(below.find("task.yaml: ground.max_touch_down_speed"), std::string::npos) << below;
  EXPECT_NE(below.find(">= ground.touch_down_speed"), std::string::npos) << below;
  const std::string single = error(robot + "ground: {max_touch_down_speed: 1}\n");
  EXPECT_NE(single.find("max_touch_down_speed"), std::string::npos) << single;
  EXPECT_NE(single.find("two or more phases"), std::string::npos) << single;
}

}  // namespace
}  // namespace jumpopt::trajopt
