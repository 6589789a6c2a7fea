// Solving the paper's single-leg max-height task (Sec. IV-B) and verifying it by simulation:
// the regression of the paper experiment against results the simulator confirmed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "single_leg_task.hpp"

namespace jumpopt {
namespace {

// The grid search of the maximum-torque jump (test_grid_search, `jumpopt search --metric body`):
// eq. (11) optimum 2.069 m at p = 7.70 cm, z[1] = 3 cm, T = 92.3 ms at d_f = 0.
constexpr double kGridOptimum = 2.069;

TEST(JumpSolve, PaperTaskAtThirtyKnotsReachesTheGridOptimumInSimulation) {
  const auto s = trajopt::solveJump(test::singleLegMaxHeightTask(30, 5));
  ASSERT_TRUE(s.success()) << s.result.message;
  const auto& v = s.verification;
  ASSERT_TRUE(v.ran);
  ASSERT_TRUE(v.simulation.ok()) << v.simulation.message;
  // The acceptance criterion: the simulated torque's apex within 0.2 % of the global optimum
  // (the grid's 0.1 mm resolution is 0.005 % of it).
  EXPECT_NEAR(v.simulated_apex, kGridOptimum, 0.002 * kGridOptimum);
  // Trapezoidal collocation at N = 30: the prediction within 1 % (measured 0.79 %; N = 60 gives
  // 0.19 %, see the README's results table).
  EXPECT_NEAR(v.predicted_apex, v.simulated_apex, 0.01 * v.simulated_apex);
  // The optimum starts from the lowest allowed crouch, pushes for about the grid's stance time.
  EXPECT_NEAR(s.trajectory.q(1, 0), 0.03, 1e-6);
  EXPECT_NEAR(s.trajectory.duration, 0.092, 0.003);
  EXPECT_NEAR(s.trajectory.foot_x[0], 0.077, 0.003);
}

TEST(JumpSolve, TorqueRespectsTheMotorAtEveryKnot) {
  const auto task = test::singleLegMaxHeightTask(15, 5);
  const auto s = trajopt::solveJump(task);
  ASSERT_TRUE(s.success());
  const Motor& motor = *task.model.joints[0].motor;
  for (int k = 0; k < s.trajectory.time.size(); ++k) {
    const double limit = motor.maxJointTorqueAt(s.trajectory.qd(2, k));
    EXPECT_LE(std::abs(s.trajectory.tau(0, k)), limit + 1e-6) << "knot " << k;
  }
  // Take-off (eq. 21): the foot's normal force is zero at the last knot, positive before.
  const int last = static_cast<int>(s.trajectory.time.size()) - 1;
  EXPECT_NEAR(s.trajectory.force(1, last), 0.0, 1e-9);
  for (int k = 0; k < last; ++k) EXPECT_GE(s.trajectory.force(1, k), -1e-6);
}

TEST(JumpSolve, WarmStartFromItsOwnSolutionFindsTheSameOptimum) {
  const auto task = test::singleLegMaxHeightTask(15, 5);
  const auto cold = trajopt::solveJump(task);
  ASSERT_TRUE(cold.success());
  trajopt::JumpSolveOptions options;
  options.warm_start = cold.trajectory;
  const auto warm = trajopt::solveJump(task, options);
  ASSERT_TRUE(warm.success());
  // The warm start passes the primal point only (no multipliers), so IPOPT's barrier restarts
  // from scratch: same optimum, not fewer iterations (measured 33 against 14 cold).
  EXPECT_NEAR(warm.result.objective, cold.result.objective, 1e-6);
}

TEST(JumpSolve, MultistartKeepsTheBestStart) {
  trajopt::JumpSolveOptions options;
  options.starts = 4;
  options.threads = 2;
  options.verify = false;
  const auto s = trajopt::solveJump(test::singleLegMaxHeightTask(15, 5), options);
  ASSERT_EQ(s.starts.size(), 4u);
  for (const auto& start : s.starts) {
    if (start.status == SolveStatus::Success) {
      EXPECT_GE(start.objective, s.result.objective - 1e-9);
    }
  }
}

TEST(JumpSolve, FailureIsReportedWithTheLastIterate) {
  auto task = test::singleLegMaxHeightTask(15, 5);
  trajopt::JumpSolveOptions options;
  options.solver.max_iterations = 2;
  const auto s = trajopt::solveJump(task, options);
  EXPECT_FALSE(s.success());
  EXPECT_EQ(s.result.status, SolveStatus::IterationLimit);
  EXPECT_EQ(s.trajectory.time.size(), 15);
}

trajopt::JumpTask bipedFlatTask(int knots) {
  TaskFile file = loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/biped_vertical_flat.yaml");
  file.task.knots = knots;
  return file.task;
}

TEST(JumpSolveMultiLeg, BipedConvergesWithItsBodyStartingLevel) {
  // The floating body pitches (alpha free): held level at the first knot, the NLP converges to
  // the strict tolerance (free, IPOPT drifted along alpha + c, hips - c for thousands of
  // iterations and stopped at the acceptable level at best).
  const auto s = trajopt::solveJump(bipedFlatTask(15));
  ASSERT_EQ(s.result.status, SolveStatus::Success) << s.result.message;
  EXPECT_LT(s.result.iterations, 500);
  EXPECT_EQ(s.trajectory.q(2, 0), 0.0);
  // Measured 1.9975 m; the confirmed N = 60 optimum is 2.1045 m (simulated 2.1091 m): the N = 15
  // trapezoid under-predicts by 5 %, more than the single leg's 3.2 % (the biped's last interval
  // unloads two feet). 7 % below the N = 60 figure fails a plan that lost the second leg's push.
  EXPECT_NEAR(s.trajectory.com_apex, 2.1045, 0.07 * 2.1045);
}

// A solve of about a minute in Release: the suite's name ends in "Long", which labels it "long"
// (tests/CMakeLists.txt): the sanitized stage skips it.
TEST(JumpSolveMultiLegLong, BipedAtSixtyKnotsIsConfirmedBySimulation) {
  const auto s = trajopt::solveJump(bipedFlatTask(60));
  ASSERT_EQ(s.result.status, SolveStatus::Success) << s.result.message;
  const auto& v = s.verification;
  ASSERT_TRUE(v.ran);
  ASSERT_TRUE(v.simulation.ok()) << v.simulation.message;
  // The single leg's trapezoid error at N = 60 is 0.19 % (README); the biped's was measured at
  // 0.22 % (2.1045 m predicted, 2.1091 m simulated). 0.5 % is the discretization's at N = 60
  // with room for the two feet unloading a fraction of a millisecond apart.
  EXPECT_NEAR(v.predicted_apex, v.simulated_apex, 0.005 * v.simulated_apex);
  // Both feet leave within a millisecond of the planned take-off: the stance is the plan's.
  EXPECT_NEAR(v.simulated_stance, s.trajectory.duration, 1e-3);
}

TEST(JumpSolveCli, WritesTheSolutionAndExitsZero) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "jumpopt_test_solve_cli";
  std::filesystem::remove_all(dir);
  const std::string command = std::string(JUMPOPT_CLI) + " solve " + JUMPOPT_SOURCE_DIR +
                              "/examples/tasks/single_leg_max_height.yaml --no-report -o " + dir.string() +
                              " > " + (dir.string() + ".log") + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  for (const char* f : {"solution.json", "knots.csv", "torque.csv", "simulation.json", "robot.yaml"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream log(dir.string() + ".log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("predicted vs simulated"), std::string::npos) << text;
  const std::string bad = std::string(JUMPOPT_CLI) + " solve /nonexistent.yaml > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 1);
}

}  // namespace
}  // namespace jumpopt
