// The jumping NLP: derivatives against finite differences for every shipped robot and
// transcription, the consistency counts of the transcriptions, the task file's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/solve/derivative_check.hpp"
#include "jumpopt/trajopt/jump_problem.hpp"
#include "single_leg_task.hpp"

namespace jumpopt {
namespace {

using trajopt::JumpProblem;
using trajopt::Transcription;

std::string example(const std::string& name) {
  return std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + name + ".yaml";
}

/// The derivative checker's error is |analytic − numeric| / max(1, |values|). Central differences
/// with a relative step of 1e-6 have a truncation error ~1e-12 |f'''| and a rounding error
/// ~1e-16 |f| / 1e-6 = 1e-10 |f|; with forces of ~100 N and accelerations of ~1000 m/s² in the
/// rows, that is ≤ 1e-7. A wrong term (a sign, a missing factor) gives ≥ 1e-3.
constexpr double kDerivativeTolerance = 1e-5;

void expectExactDerivatives(JumpProblem& problem, const std::string& what) {
  Eigen::VectorXd x(problem.numVariables());
  problem.initialPoint(x);
  EXPECT_TRUE(checkDerivatives(problem, x).passes(kDerivativeTolerance))
      << what << " at the initial guess:\n" << checkDerivatives(problem, x).summary();
  // Away from the guess too: the guess has zero slacks and rest at the first knot.
  std::mt19937 random(3);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (int i = 0; i < x.size(); ++i) x[i] += noise(random) * std::max(1.0, std::abs(x[i]));
  const auto report = checkDerivatives(problem, x);
  EXPECT_TRUE(report.passes(kDerivativeTolerance)) << what << " at a perturbed point:\n" << report.summary();
}

TEST(JumpProblemDerivatives, SingleLegEveryTranscription) {
  for (auto transcription : {Transcription::AccelerationLevel, Transcription::Consistent, Transcription::Paper}) {
    for (int order : {3, 6}) {  // order 6 with 7 knots: one torque value per knot
      auto task = test::singleLegMaxHeightTask(7, order);
      task.transcription = transcription;
      task.objective.com_height = 0.5;  // both objectives' Hessians
      task.goal_height = 1.0;
      task.model.body.coordinates[1].friction = 3.0;  // the smoothed guide friction
      JumpProblem problem(task);
      expectExactDerivatives(problem, "transcription " + std::to_string(static_cast<int>(transcription)) +
                                          ", order " + std::to_string(order));
    }
  }
}

TEST(JumpProblemDerivatives, EveryShippedRobotFromItsExampleTask) {
  // The slope changes only the friction cone's linear rows: checked on the two-DOF leg, and the
  // biped and quadruped (24-direction jets, slow under the sanitizers) on flat ground.
  for (const char* name : {"two_dof_leg_gait", "two_dof_leg_vertical_flat", "two_dof_leg_vertical_slope10",
                           "biped_vertical_flat", "quadruped_vertical_flat"}) {
    TaskFile file = loadTaskFile(example(name));
    file.task.knots = 4;
    file.task.order = 2;
    JumpProblem problem(file.task);
    expectExactDerivatives(problem, name);
  }
}

TEST(JumpProblemDerivatives, GaitWithElectricalEnergy) {
  TaskFile file = loadTaskFile(example("two_dof_leg_gait"));
  file.task.knots = 5;
  file.task.order = 3;
  file.task.energy_model = trajopt::EnergyModel::Electrical;
  for (auto& joint : file.task.model.joints) {
    joint.motor->torque_constant = 0.03;
    joint.motor->resistance = 0.5;
  }
  JumpProblem problem(file.task);
  expectExactDerivatives(problem, "gait, electrical");
}

TEST(JumpProblemCounts, PaperTranscriptionIsOverDeterminedOthersAreNot) {
  // NOTES.md counts the paper's single-leg NLP (N = 15, S = 5): more equations than unknowns.
  const auto count = [](Transcription t) {
    auto task = test::singleLegMaxHeightTask(15, 5);
    task.transcription = t;
    return JumpProblem(task).counts();
  };
  const auto paper = count(Transcription::Paper);
  EXPECT_GT(paper.equalities, paper.variables - paper.fixed_variables);
  for (auto t : {Transcription::AccelerationLevel, Transcription::Consistent}) {
    const auto c = count(t);
    // Free variables minus equalities: the design freedom (τ's 6 coefficients, p, T, z[1] and
    // the DOF's state at the start less the static start) must be positive.
    EXPECT_GT(c.variables - c.fixed_variables - c.equalities, 0) << static_cast<int>(t);
  }
}

TEST(TaskFile, ExampleLoads) {
  const TaskFile file = loadTaskFile(example("single_leg_max_height"));
  EXPECT_EQ(file.task.knots, 15);
  EXPECT_EQ(file.task.order, 5);
  ASSERT_EQ(file.task.foot_x.size(), 1u);
  EXPECT_TRUE(file.task.foot_x[0].free);
  EXPECT_DOUBLE_EQ(file.task.foot_x[0].initial, 0.0775);
  EXPECT_DOUBLE_EQ(file.task.duration.upper, 0.2);
}

std::string errorOf(const std::string& yaml) {
  try {
    parseTaskFile(yaml, "task.yaml", std::string(JUMPOPT_SOURCE_DIR) + "/robots");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TaskFile, ErrorsNameTheFileTheFieldAndWhatWasExpected) {
  const std::string robot = "robot: single_dof_leg.yaml\n";
  EXPECT_NE(errorOf("knots: 15\n").find("robot"), std::string::npos);
  EXPECT_NE(errorOf("robot: nowhere.yaml\n").find("could not be loaded"), std::string::npos);
  const std::string unknown = errorOf(robot + "knotz: 15\n");
  EXPECT_NE(unknown.find("task.yaml"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("knotz"), std::string::npos) << unknown;
  EXPECT_NE(errorOf(robot + "knots: 1\n").find("knots"), std::string::npos);
  EXPECT_NE(errorOf(robot + "knots: 2.5\n").find("whole number"), std::string::npos);
  EXPECT_NE(errorOf(robot + "transcription: magic\n").find("transcription"), std::string::npos);
  EXPECT_NE(errorOf(robot + "stance_feet: [hand]\n").find("no foot named 'hand'"), std::string::npos);
  EXPECT_NE(errorOf(robot + "seed_posture: {elbow: 1}\n").find("no coordinate named 'elbow'"), std::string::npos);
  EXPECT_NE(errorOf(robot + "duration: {initial: 0.5, free: true, bounds: [0.03, 0.2]}\n").find("outside"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "duration: {bounds: [0.3, 0.2]}\n").find("lower <= upper"), std::string::npos);
  EXPECT_NE(errorOf(robot + "ground: {slope: 95 deg}\n").find("slope"), std::string::npos);
  EXPECT_NE(errorOf(robot + "objective: {body_height: 0}\n").find("nothing to optimize"), std::string::npos);
  EXPECT_NE(errorOf(robot + "solver: {hessian: magic}\n").find("hessian"), std::string::npos);
  EXPECT_NE(errorOf(robot + "initial_body_pitch: 0.1\n").find("not a free coordinate"), std::string::npos);
}

TEST(TaskFile, BodyPitchAtTheStartIsHeldAtTheSeedPostureUnlessFreed) {
  const std::string biped = "robot: biped.yaml\nseed_posture: {alpha: 0.1}\n";
  const TaskFile held = parseTaskFile(biped, "task.yaml", std::string(JUMPOPT_SOURCE_DIR) + "/robots");
  EXPECT_FALSE(held.task.initial_body_pitch.free);
  EXPECT_DOUBLE_EQ(held.task.initial_body_pitch.initial, 0.1);
  const TaskFile freed = parseTaskFile(biped + "initial_body_pitch: {initial: 2 deg, free: true, bounds: [-10 deg, 10 deg]}\n",
                                       "task.yaml", std::string(JUMPOPT_SOURCE_DIR) + "/robots");
  EXPECT_TRUE(freed.task.initial_body_pitch.free);
  EXPECT_NEAR(freed.task.initial_body_pitch.initial, 2 * M_PI / 180, 1e-12);
  EXPECT_NEAR(freed.task.initial_body_pitch.upper, 10 * M_PI / 180, 1e-12);
}

}  // namespace
}  // namespace jumpopt
