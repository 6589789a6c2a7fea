// What the clearance rows ask of a foot on the ground (issue 21): keep-out rows that a foot
// standing on the ground away from the box meets (docs/method.md, "Terrain, keep-out boxes and
// landing targets"); without the floor under the indicator's tail the biped over the keep-out
// box ended locally infeasible.
#include <gtest/gtest.h>

#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kTask =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/biped_over_keep_out.yaml";

int rowIndex(const SequenceProblem& problem, const std::string& name) {
  for (int r = 0; r < problem.numConstraints(); ++r)
    if (problem.constraintName(r) == name) return r;
  return -1;
}

TEST(SequenceClearance, AFootOnTheGroundAwayFromTheBoxMeetsItsKeepOutRow) {
  // The left foot stands at x = 0.05 m, 20 cm before the hurdle (x0 = 0.25 m, top 0.12 m, the
  // smooth wall 2 cm outside it). The row is z_foot − top · b̃(x): at the first knot it must be
  // slack with the foot at z = 0. The indicator's algebraic tail alone gave b = 2e-4 there, so
  // top · b = 2e-5 m above IPOPT's tolerance; with the floor b̃ = (b − 0.01) / 0.99 < 0.
  const TaskFile file = loadTaskFile(kTask);
  SequenceProblem problem(file.task);
  const Eigen::VectorXd x = problem.guess();
  Eigen::VectorXd g(problem.numConstraints());
  problem.constraints(x, g);
  const int row = rowIndex(problem, "obstacle[0].left_foot.hurdle");
  ASSERT_GE(row, 0);
  const Model& model = file.task.model;
  const SequencePlan plan = problem.plan(x);
  const int n = model.dof();
  const auto kin = forwardKinematics(model, DofVector<double>(plan.q.row(0).transpose()),
                                     DofVector<double>(DofVector<double>::Zero(n)));
  const double foot_z = pointPosition(kin, footPoint(model, 0)).y();
  // −top · b̃ = 0.12 · (0.01 − b) / 0.99 ≈ 1.2e-3 m; without the floor it was −2e-5 m.
  EXPECT_GT(g[row] - foot_z, 1e-3);
}

}  // namespace
}  // namespace jumpopt::trajopt
