// IPOPT end to end on the knot solver (LinearSolver::Knot, served as MA27) against MUMPS: the
// same status and optimum on the paper's task and on example tasks with a design border.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "ma27_entry.hpp"
#include "trajopt/single_leg_task.hpp"

namespace jumpopt {
namespace {

trajopt::JumpSolveOptions withLinearSolver(trajopt::JumpSolveOptions options, LinearSolver solver,
                                           IpoptOptions ipopt = {}) {
  ipopt.linear_solver = solver;
  options.nlp_solver = std::make_shared<const IpoptNlpSolver>(ipopt);
  return options;
}

/// Both solves stop at IPOPT's tol = 1e-8 on the scaled KKT error, at iterates that differ by
/// about that much, so their objectives (heights of order 0.1 to 1 m, energies of a few J) agree
/// to about 1e-8 relative (the warm-start table of bench/README.md shows 1e-9 on the same tasks).
/// 1e-6 leaves room for that and is far below the gap to another local optimum (1e-3 and more).
constexpr double kObjectiveTolerance = 1e-6;

void expectSameOptimum(const trajopt::JumpTask& task, const trajopt::JumpSolveOptions& base,
                       const IpoptOptions& ipopt, const std::string& label) {
  const auto mumps = trajopt::solveJump(task, withLinearSolver(base, LinearSolver::Mumps, ipopt));
  const int before = kkt::lastMa27Statistics().factorizations;
  const auto knot = trajopt::solveJump(task, withLinearSolver(base, LinearSolver::Knot, ipopt));
  ASSERT_TRUE(mumps.success()) << label;
  EXPECT_EQ(knot.result.status, mumps.result.status) << label;
  // The knot solver did the work: it factored, and no fallback to MUMPS was needed.
  EXPECT_GT(kkt::lastMa27Statistics().factorizations, before) << label;
  EXPECT_EQ(knot.result.message.find("solved again with MUMPS"), std::string::npos)
      << label << ": " << knot.result.message;
  const double scale = std::max(1.0, std::abs(mumps.result.objective));
  EXPECT_NEAR(knot.result.objective, mumps.result.objective, kObjectiveTolerance * scale) << label;
  std::printf("%s: MUMPS %d iterations, knot %d iterations\n", label.c_str(),
              mumps.result.iterations, knot.result.iterations);
}

TEST(KktIpopt, PaperTaskGivesTheMumpsOptimum) {
  trajopt::JumpSolveOptions options;
  options.verify = false;
  expectSameOptimum(test::singleLegMaxHeightTask(15, 5), options, {}, "paper N = 15");
  expectSameOptimum(test::singleLegMaxHeightTask(60, 5), options, {}, "paper N = 60");
}

TEST(KktIpopt, DesignAndGaitTasksGiveTheMumpsOptimum) {
  for (const char* name : {"single_leg_design", "two_dof_leg_gait"}) {
    const TaskFile file =
        loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + name + ".yaml");
    trajopt::JumpSolveOptions options = solveOptions(file);
    options.verify = false;
    expectSameOptimum(file.task, options, file.ipopt, name);
  }
}

}  // namespace
}  // namespace jumpopt
