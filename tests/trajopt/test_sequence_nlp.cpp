// A contact sequence's NLP (issue 21, step 2): exact derivatives, and the two-DOF leg's forward
// jump (examples/tasks/two_dof_leg_forward_jump.yaml: push, planned flight, landing at rest)
// solved, with the plan checked against the sequence's physics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/solve/derivative_check.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"
#include "jumpopt/trajopt/verification_verdict.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kExample =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/two_dof_leg_forward_jump.yaml";

TEST(SequenceNlp, DerivativesAreExact) {
  TaskFile file = loadTaskFile(kExample);
  // Fewer knots: the check differences every variable, and the terms are the same per knot.
  // With 5 knots and S = 3 the torque stays a polynomial (S < N − 1).
  file.task.order = 3;
  for (ContactPhase& phase : file.task.phases) phase.knots = 5;
  SequenceProblem problem(file.task);
  // At the guess and away from it (its flight is a parabola, its stances at rest).
  test::expectExactDerivatives(problem, problem.guess(), 5);
}

TEST(SequenceNlp, RejectsWhatItDoesNotTranscribeByField) {
  const JumpTask task = loadTaskFile(kExample).task;
  JumpTask transport = task;  // the heights, energy and time are a sequence's (test_sequence_goals)
  transport.objective.cost_of_transport = 1.0;
  EXPECT_NE(test::errorOf([&] { SequenceProblem p(transport); }).find("objective"),
            std::string::npos);
  JumpTask single = task;
  single.phases.clear();
  EXPECT_NE(test::errorOf([&] { SequenceProblem p(single); }).find("phases"), std::string::npos);
}

// The cone rows are f_t − μ (1 − m) f_n ≤ 0 (and −f_t): at one x, the lift-off margin raises
// both rows of the last loaded knot before the lift-off by μ (m_lo − m) f_n and leaves every
// other row as it was. Exact up to rounding (1e-9 on rows of ~10 N).
TEST(SequenceNlp, LiftOffMarginNarrowsTheConeOfTheLastLoadedKnotOnly) {
  JumpTask task = loadTaskFile(kExample).task;
  for (ContactPhase& phase : task.phases) phase.knots = 5;
  task.friction_margin = 0.05;
  task.lift_off_friction_margin = 0.0;
  SequenceProblem plain(task);
  task.lift_off_friction_margin = 0.8;
  SequenceProblem narrowed(task);
  ASSERT_EQ(plain.numConstraints(), narrowed.numConstraints());
  const Eigen::VectorXd x = plain.guess();
  const std::map<std::string, double> a = test::rowsByName(plain, x),
                                      b = test::rowsByName(narrowed, x);
  const int last_loaded = PhaseKnots(task.phases).lastKnot(0) - 1;
  const std::string at = "[" + std::to_string(last_loaded) + "].foot";
  const double normal = a.at("normal_force" + at), mu = task.friction_mu;
  ASSERT_GT(normal, 1.0);  // the guess stands on its foot
  for (const auto& [name, value] : a) {
    const bool cone = name == "friction+" + at || name == "friction-" + at;
    const double expected = cone ? value + mu * (0.8 - 0.05) * normal : value;
    EXPECT_NEAR(b.at(name), expected, 1e-9) << name;
  }
}

TEST(SequenceNlp, ContinuousTorqueHoldsTheTorqueAcrossEachBoundary) {
  JumpTask task = loadTaskFile(kExample).task;
  for (ContactPhase& phase : task.phases) phase.knots = 5;
  task.continuous_torque = false;
  SequenceProblem free_torque(task);
  task.continuous_torque = true;
  SequenceProblem continuous(task);
  // One row per boundary and actuator: 2 boundaries (lift-off, touch-down) x 2 motors.
  EXPECT_EQ(continuous.numConstraints(), free_torque.numConstraints() + 4);
  const Eigen::VectorXd x = continuous.guess();
  const SequencePlan plan = continuous.plan(x);
  const std::map<std::string, double> rows = test::rowsByName(continuous, x);
  const PhaseKnots knots(task.phases);
  const Model& model = task.model;
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < model.actuatorCount(); ++a) {
      const std::string name = "torque_continuity[" + std::to_string(b) + "]." +
                               model.joints[model.actuatedJoints()[a]].name;
      ASSERT_TRUE(rows.count(name)) << name;
      // The row is τ after − τ before, the plan's knot torques (to rounding).
      EXPECT_NEAR(rows.at(name),
                  plan.tau(knots.firstKnot(b + 1), a) - plan.tau(knots.lastKnot(b), a), 1e-9);
    }
  // The touch-down's impulse has its cone rows (with or without the key), ξ_t − μ' ξ_n ≤ 0 and
  // −ξ_t − μ' ξ_n ≤ 0: their sum is −2 μ' ξ_n, at most 0 for the guess's pushing impulse.
  ASSERT_TRUE(rows.count("impact_friction+[1].foot") && rows.count("impact_friction-[1].foot"));
  EXPECT_LE(rows.at("impact_friction+[1].foot") + rows.at("impact_friction-[1].foot"), 1e-12);
  EXPECT_EQ(test::rowsByName(free_torque, x).count("impact_friction+[1].foot"), 1u);
  // The keys, and their errors naming the field (a single stance has no boundary).
  const std::string robot =
      "robot: " + std::string(JUMPOPT_SOURCE_DIR) + "/robots/two_dof_leg.yaml\n";
  const std::string phases = "phases:\n  - {contacts: [foot], duration: 0.1, knots: 5}\n"
                             "  - {contacts: [], duration: 0.2, knots: 5}\n"
                             "objective: {distance: 1}\n";
  const TaskFile file =
      parseTaskFile(robot + phases +
                        "continuous_torque: true\nground: {mu: 1, lift_off_friction_margin: 0.8}\n",
                    "task.yaml", ".");
  EXPECT_TRUE(file.task.continuous_torque);
  EXPECT_EQ(file.task.lift_off_friction_margin, 0.8);
  const auto error = [&](const std::string& text) {
    return test::errorOf([&] { parseTaskFile(text, "task.yaml", "."); });
  };
  const std::string range =
      error(robot + phases + "ground: {mu: 1, lift_off_friction_margin: 1}\n");
  EXPECT_NE(range.find("task.yaml: ground.lift_off_friction_margin"), std::string::npos) << range;
  EXPECT_NE(range.find("[0, 1)"), std::string::npos) << range;
  const std::string single = error(robot + "ground: {mu: 1, lift_off_friction_margin: 0.5}\n");
  EXPECT_NE(single.find("lift_off_friction_margin"), std::string::npos) << single;
  EXPECT_NE(single.find("two or more phases"), std::string::npos) << single;
  const std::string stance = error(robot + "continuous_torque: true\n");
  EXPECT_NE(stance.find("task.yaml: continuous_torque"), std::string::npos) << stance;
}

/// The foot's height at a posture.
double footHeight(const Model& model, const Eigen::VectorXd& q) {
  const DofVector<double> zero = DofVector<double>::Zero(model.dof());
  const auto kin = forwardKinematics(model, DofVector<double>(q), zero);
  return pointPosition(kin, footPoint(model, 0)).y();
}

/// The lowest of the body point and the joints above the flat ground at a posture (frame 0 is
/// the body, 1 the hip on it, 2 the knee).
double lowestJointHeight(const Model& model, const Eigen::VectorXd& q) {
  const DofVector<double> zero = DofVector<double>::Zero(model.dof());
  const auto kin = forwardKinematics(model, DofVector<double>(q), zero);
  return kin.origin.row(1).minCoeff();
}

// The example as shipped (its knee held above the ground, its last knot static, the tracking's
// stance feedback within the foot's cone at bandwidth 8): solved and confirmed (bench/README.md,
// "Tracking within the friction cone"). Without `feedback_within_cone` the tracked foot slips
// 35 ms into the landing, so the verdict check below fails.
TEST(SequenceNlpLong, TwoDofLegJumpsForwardLandsAndComesToRest) {
  // The shipped example as `jumpopt solve` solves it: solveSequence with the file's options,
  // then the simulator's check, whose verdict is the tracking run's.
  const TaskFile file = loadTaskFile(kExample);
  const SequenceResult r = solveSequence(file.task, study::sequenceSolveOptions(file));
  ASSERT_TRUE(r.success()) << r.statusText() << ": " << r.result.message;
  const SequencePlan& plan = r.plan;
  const Model& model = file.task.model;
  const PhaseKnots knots(file.task.phases);
  const int ix = model.bodyIndex(BodyAxis::X);
  const int last = knots.totalKnots() - 1;
  // IPOPT stops at the file's tolerance 1e-6 on its scaled optimality error, with the rows'
  // violations below that at this optimum; the checks allow 1e-6 in m, m/s and s, far below
  // what a missing row would leave (cm, dm/s).
  constexpr double kRow = 1e-6;
  // It jumps forward: a stance-only solution would end where it started.
  EXPECT_GT(plan.q(last, ix), 0.1) << "distance " << plan.q(last, ix) << " m";
  // Only the foot touches the ground: the body and the knee are at least the task's clearance
  // above it at every knot (the plan once started with its knee 122 mm below the ground).
  ASSERT_TRUE(file.task.joint_clearance.has_value());
  for (int k = 0; k <= last; ++k)
    EXPECT_GT(lowestJointHeight(model, plan.q.row(k).transpose()),
              *file.task.joint_clearance - kRow)
        << "knot " << k;
  // The flight is a flight: the foot leaves the ground at lift-off and is above it in the air.
  const int flight_first = knots.firstKnot(1), flight_last = knots.lastKnot(1);
  for (int k = flight_first + 1; k < flight_last; ++k)
    EXPECT_GT(footHeight(model, plan.q.row(k).transpose()), -kRow) << "knot " << k;
  EXPECT_GT(plan.durations[1], 0.05 - kRow);
  // The flight is ballistic: whatever the legs do, the CoM's horizontal velocity stays in the
  // air. The flight's intervals are written for the CoM, so it holds at the knots to the rows'
  // error summed over the intervals (≤ 1e-5 m/s).
  std::vector<double> com_speed;
  for (int k = flight_first; k <= flight_last; ++k) {
    const DofVector<double> q = plan.q.row(k).transpose(), v = plan.qd.row(k).transpose();
    com_speed.push_back(comVelocity(model, forwardKinematics(model, q, v)).x());
  }
  const auto [slowest, fastest] = std::minmax_element(com_speed.begin(), com_speed.end());
  EXPECT_LT(*fastest - *slowest, 1e-5)
      << "CoM speed in flight from " << *slowest << " to " << *fastest << " m/s";
  // It lands: the foot on the ground at the landing's first knot, q continuous across it, the
  // impact stops the foot, and the final stance is at rest.
  const int land = knots.firstKnot(2);
  EXPECT_NEAR(footHeight(model, plan.q.row(land).transpose()), 0.0, kRow);
  EXPECT_LT((plan.q.row(land) - plan.q.row(flight_last)).norm(), kRow);
  EXPECT_GT((plan.qd.row(land) - plan.qd.row(flight_last)).norm(), 1e-3);
  EXPECT_LT(plan.qd.row(last).norm(), kRow);
  for (int a = 0; a < model.actuatorCount(); ++a) {
    const Motor& motor = *model.joints[model.actuatedJoints()[a]].motor;
    EXPECT_LE(plan.tau.col(a).cwiseAbs().maxCoeff(), motor.gear_ratio * motor.tau_max + kRow);
  }
  // The simulator's check with tracking, the acceptance: the contact order is the
  // plan's, lift-off and touch-down within 1 ms of the plan's times (measured within 0.1 ms),
  // the landing within 2 cm of the plan's point (measured 4.3 mm), no slip, and the final
  // stance at rest through the hold after the plan's end (max |q'| 1.8e-2, below the
  // verification's rest speed 0.05).
  ASSERT_TRUE(r.simulation.has_value());
  const SequenceVerification& v = *r.simulation;
  std::printf("%s%s", describe(v.open_loop).c_str(), describe(v.tracking).c_str());
  EXPECT_EQ(r.verification, VerificationStatus::Verified) << r.verification_reason;
  EXPECT_TRUE(v.tracking.events.order_matches) << v.tracking.events.mismatch;
  ASSERT_GE(v.tracking.events.events.size(), 2u);
  for (const MatchedEvent& e : v.tracking.events.events) {
    EXPECT_LT(std::abs(e.timeError()), 1e-3) << "boundary " << e.boundary;
  }
  ASSERT_EQ(v.tracking.landings.size(), 1u);
  EXPECT_LT(v.tracking.landings[0].error, 0.02);
  EXPECT_TRUE(v.tracking.slips.empty());
  EXPECT_TRUE(v.tracking.final_stance.checked);
  EXPECT_TRUE(v.tracking.final_stance.holds(SequenceTolerances{}.rest_speed))
      << "max |q'| " << v.tracking.final_stance.max_speed;
  // The open loop is reported alongside (its verdict is not the plan's).
  EXPECT_NE(v.open_loop.verdict.status, VerificationStatus::NotRun);
  std::printf(
      "forward jump: %.4f m, CoM speed in flight %.4f to %.4f m/s, T = [%.4f, %.4f, %.4f] s, "
      "%d iterations, %.2f s, landing %.4f m from the plan (tracking)\n",
      r.figures.distance, *slowest, *fastest, plan.durations[0], plan.durations[1],
      plan.durations[2], r.result.iterations, r.result.wall_time, v.tracking.landings[0].error);
}

}  // namespace
}  // namespace jumpopt::trajopt
