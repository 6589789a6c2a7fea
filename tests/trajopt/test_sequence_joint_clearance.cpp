// A sequence's joint clearance (`ground.joint_clearance`): the body point and every joint at
// least a margin above the base ground's plane at every knot, stances included.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kBackflip =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/biped_backflip.yaml";
const std::string kForwardJump =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/two_dof_leg_forward_jump.yaml";

/// The backflip at 4 knots a phase: small enough for the derivative check. With the trapezoid
/// (the example's scheme is Hermite–Simpson): the rows under test are the knots'.
JumpTask smallBackflip(std::optional<double> clearance) {
  JumpTask task = loadTaskFile(kBackflip).task;
  task.scheme = Scheme::Trapezoidal;
  task.order = 3;
  for (ContactPhase& phase : task.phases) phase.knots = 4;
  task.joint_clearance = clearance;
  return task;
}

/// Every row whose name starts with `prefix`, by name.
std::map<std::string, double> rowsStartingWith(const std::map<std::string, double>& rows,
                                               const std::string& prefix) {
  std::map<std::string, double> out;
  for (const auto& [name, value] : rows)
    if (name.rfind(prefix, 0) == 0) out[name] = value;
  return out;
}

// The rows are the body point's and the knees' signed distance to the plane z = x tan β at
// every knot, on flat ground and on a 10° slope; the biped's hips sit on the body point, so
// they share its row (three rows a knot, not five), and a phase's first knot after a boundary
// shares the q of the knot before it (none there). Bounded below by the margin. Rounding only:
// 1e-12 on heights of ~0.1 m.
TEST(SequenceJointClearance, RowsAreTheJointsHeightsAboveTheGroundAtEveryKnot) {
  for (const double beta : {0.0, 10.0 * M_PI / 180.0}) {
    JumpTask task = smallBackflip(0.03);
    task.slope = beta;
    SequenceProblem problem(task);
    const Eigen::VectorXd x = problem.guess();
    const std::map<std::string, double> rows =
        rowsStartingWith(test::rowsByName(problem, x), "joint_clearance[");
    const PhaseKnots phase_knots(task.phases);
    const int knots = phase_knots.totalKnots();
    const int boundaries = static_cast<int>(task.phases.size()) - 1;
    ASSERT_EQ(rows.size(), 3u * (knots - boundaries));
    const SequencePlan plan = problem.plan(x);
    const Model& model = task.model;
    const Vec2<double> normal(-std::sin(beta), std::cos(beta));
    for (int k = 0; k < knots; ++k) {
      const int phase = phase_knots.phaseOf(k);
      if (phase > 0 && k == phase_knots.firstKnot(phase)) {
        EXPECT_EQ(rows.count("joint_clearance[" + std::to_string(k) + "].body"), 0u) << k;
        continue;
      }
      const auto kin = forwardKinematics(model, DofVector<double>(plan.q.row(k).transpose()),
                                         DofVector<double>::Zero(model.dof()));
      const std::string at = "joint_clearance[" + std::to_string(k) + "].";
      EXPECT_NEAR(rows.at(at + "body"), normal.dot(kin.origin.col(0)), 1e-12) << k;
      EXPECT_NEAR(rows.at(at + "left_knee"), normal.dot(kin.origin.col(2)), 1e-12) << k;
      EXPECT_NEAR(rows.at(at + "right_knee"), normal.dot(kin.origin.col(4)), 1e-12) << k;
    }
    Eigen::VectorXd lower(problem.numConstraints()), upper(problem.numConstraints());
    problem.constraintBounds(lower, upper);
    for (int r = 0; r < problem.numConstraints(); ++r) {
      if (problem.constraintName(r).rfind("joint_clearance[", 0) != 0) continue;
      EXPECT_EQ(lower[r], 0.03) << problem.constraintName(r);
      EXPECT_TRUE(std::isinf(upper[r])) << problem.constraintName(r);
    }
  }
  // Opt-in: no rows without the key.
  SequenceProblem without(smallBackflip(std::nullopt));
  EXPECT_TRUE(
      rowsStartingWith(test::rowsByName(without, without.guess()), "joint_clearance[").empty());
}

// On the two-DOF leg's forward jump at 5 knots a phase (the biped's NLP takes half a minute to
// check): its body point and its knee.
TEST(SequenceJointClearance, DerivativesAreExact) {
  JumpTask task = loadTaskFile(kForwardJump).task;
  task.order = 3;
  for (ContactPhase& phase : task.phases) phase.knots = 5;
  task.joint_clearance = 0.03;
  SequenceProblem problem(task);
  ASSERT_FALSE(
      rowsStartingWith(test::rowsByName(problem, problem.guess()), "joint_clearance[").empty());
  test::expectExactDerivatives(problem, problem.guess(), 13);
}

TEST(SequenceJointClearance, FromTheTaskFileWithItsErrors) {
  const std::string robot = test::legRobotLine();
  const std::string phases = test::kLegJumpPhases;
  const TaskFile file =
      parseTaskFile(robot + phases + "ground: {joint_clearance: 0.03}\n", "task.yaml", ".");
  ASSERT_TRUE(file.task.joint_clearance.has_value());
  EXPECT_EQ(*file.task.joint_clearance, 0.03);
  EXPECT_FALSE(parseTaskFile(robot + phases, "task.yaml", ".").task.joint_clearance.has_value());
  const auto error = [&](const std::string& text) {
    return test::errorOf([&] { parseTaskFile(text, "task.yaml", "."); });
  };
  const std::string negative = error(robot + phases + "ground: {joint_clearance: -0.01}\n");
  EXPECT_NE(negative.find("task.yaml: ground.joint_clearance"), std::string::npos) << negative;
  EXPECT_NE(negative.find(">= 0"), std::string::npos) << negative;
  // A single stance has the rows too (terms/joint_clearance.cpp).
  EXPECT_EQ(parseTaskFile(robot + "ground: {joint_clearance: 0.03}\n", "task.yaml", ".")
                .task.joint_clearance,
            0.03);
}

}  // namespace
}  // namespace jumpopt::trajopt
