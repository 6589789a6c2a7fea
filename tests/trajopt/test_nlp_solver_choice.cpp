// The trajectory optimizer solves through the NlpSolver it is given (JumpSolveOptions::nlp_solver,
// SweepPointOptions::nlp_solver), and a task file's `solver:` section becomes SolverOptions plus
// IPOPT's own IpoptOptions.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/solve/nlp_solver.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "jumpopt/trajopt/sweep.hpp"
#include "single_leg_task.hpp"

namespace jumpopt {
namespace {

/// IPOPT behind the interface, counting its solves and the primal warm starts among them.
class CountingSolver final : public NlpSolver {
 public:
  SolveResult solve(NlpProblem& problem, const SolverOptions& options) const override {
    ++solves;
    if (options.primal_warm_start) ++primal_warm_starts;
    return ipopt_.solve(problem, options);
  }
  mutable std::atomic<int> solves{0};
  mutable std::atomic<int> primal_warm_starts{0};

 private:
  IpoptNlpSolver ipopt_;
};

std::string exampleTask(const std::string& name) {
  return std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + name;
}

TEST(NlpSolverChoice, EveryStartSolvesThroughTheChosenSolver) {
  const trajopt::JumpTask task = test::singleLegMaxHeightTask(15, 5);
  trajopt::JumpSolveOptions by_default;
  by_default.starts = 3;
  by_default.verify = false;
  trajopt::JumpSolveOptions chosen = by_default;
  const auto counting = std::make_shared<const CountingSolver>();
  chosen.nlp_solver = counting;
  const trajopt::JumpSolution through_counting = trajopt::solveJump(task, chosen);
  EXPECT_EQ(counting->solves, 3);
  EXPECT_EQ(counting->primal_warm_starts, 0);
  // The default is the same IPOPT with the same options: the same optimum to the last bit.
  const trajopt::JumpSolution through_default = trajopt::solveJump(task, by_default);
  ASSERT_TRUE(through_counting.success()) << through_counting.result.message;
  EXPECT_EQ(through_counting.result.objective, through_default.result.objective);
  EXPECT_EQ(through_counting.result.iterations, through_default.result.iterations);
  EXPECT_EQ(through_counting.best_start, through_default.best_start);
}

TEST(NlpSolverChoice, AWarmStartWithoutMultipliersIsToldToTheSolverForStartZeroOnly) {
  const trajopt::JumpTask task = test::singleLegMaxHeightTask(15, 5);
  trajopt::JumpSolveOptions options;
  options.verify = false;
  const trajopt::JumpSolution cold = trajopt::solveJump(task, options);
  ASSERT_TRUE(cold.success()) << cold.result.message;
  const auto counting = std::make_shared<const CountingSolver>();
  options.nlp_solver = counting;
  options.warm_start = cold.trajectory;
  options.starts = 2;  // start 1 is a perturbed guess, not the previous solution
  trajopt::solveJump(task, options);
  EXPECT_EQ(counting->solves, 2);
  EXPECT_EQ(counting->primal_warm_starts, 1);
}

TEST(NlpSolverChoice, ANullSolverIsAnError) {
  trajopt::JumpSolveOptions options;
  options.nlp_solver = nullptr;
  EXPECT_THROW(trajopt::solveJump(test::singleLegMaxHeightTask(15, 5), options),
               std::invalid_argument);
}

TEST(NlpSolverChoice, ATaskFileIsSolvedWithIpoptAndItsIpoptOptions) {
  const TaskFile file = loadTaskFile(exampleTask("single_leg_max_height.yaml"));
  ASSERT_EQ(file.ipopt.mu_init, 1e-3);  // the file's `solver: {mu_init: 1e-3}`
  const trajopt::JumpSolveOptions options = solveOptions(file);
  const auto* ipopt = dynamic_cast<const IpoptNlpSolver*>(options.nlp_solver.get());
  ASSERT_NE(ipopt, nullptr);
  EXPECT_EQ(ipopt->ipoptOptions().mu_init, 1e-3);
  EXPECT_EQ(options.solver.tolerance, file.solver.tolerance);
  EXPECT_EQ(options.starts, file.starts);
}

TEST(NlpSolverChoice, TheSolverSectionSplitsIntoGenericAndIpoptOptions) {
  const std::string robots = std::string(JUMPOPT_SOURCE_DIR) + "/robots";
  const TaskFile file = parseTaskFile(
      "robot: two_dof_leg.yaml\n"
      "solver: {tolerance: 1e-6, max_iterations: 40, hessian: limited-memory, print_level: 3,\n"
      "         max_wall_time: 9, mu_strategy: adaptive, linear_solver_scaling: true}\n",
      "task.yaml", robots);
  EXPECT_EQ(file.solver.tolerance, 1e-6);
  EXPECT_EQ(file.solver.max_iterations, 40);
  EXPECT_EQ(file.solver.hessian, HessianMode::LimitedMemory);
  EXPECT_EQ(file.solver.print_level, 3);
  EXPECT_EQ(file.solver.max_wall_time, 9.0);
  EXPECT_EQ(file.ipopt.mu_strategy, MuStrategy::Adaptive);
  EXPECT_TRUE(file.ipopt.linear_solver_scaling);
  const TaskFile plain = parseTaskFile("robot: two_dof_leg.yaml\n", "task.yaml", robots);
  EXPECT_EQ(plain.ipopt.mu_strategy, MuStrategy::Monotone);
  EXPECT_FALSE(plain.ipopt.linear_solver_scaling);
}

TEST(NlpSolverChoice, ASweepPointSolvesThroughTheChosenSolver) {
  const TaskFile file = loadTaskFile(exampleTask("single_leg_max_height.yaml"));
  const auto counting = std::make_shared<const CountingSolver>();
  trajopt::SweepPointOptions options;
  options.nlp_solver = counting;
  options.verify = false;
  const trajopt::SweepPointResult point =
      trajopt::solveSweepPoint(file, "guide_friction", 0, 0.0, nullptr, options);
  EXPECT_EQ(point.row.status, "solved") << point.row.message;
  EXPECT_EQ(counting->solves, 1);
}

}  // namespace
}  // namespace jumpopt
