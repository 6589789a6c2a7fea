// A contact sequence's NLP (issue 21, step 2): exact derivatives, and the two-DOF leg's forward
// jump (examples/tasks/two_dof_leg_forward_jump.yaml: push, planned flight, landing at rest)
// solved, with the plan checked against the sequence's physics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/solve/derivative_check.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"
#include "jumpopt/trajopt/verification_verdict.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kExample =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/two_dof_leg_forward_jump.yaml";

/// As test_jump_problem's: central differences with a relative step of 1e-6 leave ≤ 1e-7 on rows
/// of forces ~10 N and accelerations ~100 m/s²; a wrong term gives ≥ 1e-3.
constexpr double kDerivativeTolerance = 1e-5;

TEST(SequenceNlp, DerivativesAreExact) {
  TaskFile file = loadTaskFile(kExample);
  // Fewer knots: the check differences every variable, and the terms are the same per knot.
  // With 5 knots and S = 3 the torque stays a polynomial (S < N − 1).
  file.task.order = 3;
  for (ContactPhase& phase : file.task.phases) phase.knots = 5;
  SequenceProblem problem(file.task);
  Eigen::VectorXd x = problem.guess();
  EXPECT_TRUE(checkDerivatives(problem, x).passes(kDerivativeTolerance))
      << checkDerivatives(problem, x).summary();
  // Away from the guess, whose flight is a parabola and stances at rest.
  std::mt19937 random(5);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (int i = 0; i < x.size(); ++i) x[i] += noise(random) * std::max(1.0, std::abs(x[i]));
  const DerivativeCheckReport report = checkDerivatives(problem, x);
  EXPECT_TRUE(report.passes(kDerivativeTolerance)) << report.summary();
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

/// The foot's height at a posture.
double footHeight(const Model& model, const Eigen::VectorXd& q) {
  const DofVector<double> zero = DofVector<double>::Zero(model.dof());
  const auto kin = forwardKinematics(model, DofVector<double>(q), zero);
  return pointPosition(kin, footPoint(model, 0)).y();
}

TEST(SequenceNlpLong, TwoDofLegJumpsForwardLandsAndComesToRest) {
  const TaskFile file = loadTaskFile(kExample);
  SequenceProblem problem(file.task);
  const SolveResult result = solveWithIpopt(problem, file.solver, file.ipopt);
  ASSERT_EQ(result.status, SolveStatus::Success) << result.message;
  const SequencePlan plan = problem.plan(result.x);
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
  // The flight is a flight: the foot leaves the ground at lift-off and is above it in the air.
  const int flight_first = knots.firstKnot(1), flight_last = knots.lastKnot(1);
  for (int k = flight_first + 1; k < flight_last; ++k)
    EXPECT_GT(footHeight(model, plan.q.row(k).transpose()), -kRow) << "knot " << k;
  EXPECT_GT(plan.durations[1], 0.05 - kRow);
  // The flight is ballistic: whatever the legs do, the CoM's horizontal velocity stays in the
  // air. The flight's intervals are written for the CoM, so it holds at the knots to the rows'
  // error, summed over 14 intervals (≤ 1e-5 m/s); the trapezoid rule on the body's coordinates
  // alone let it vary by 25 % here (and rise from 3 to 15 m/s with one torque per knot).
  std::vector<double> com_speed;
  for (int k = flight_first; k <= flight_last; ++k) {
    const DofVector<double> q = plan.q.row(k).transpose(), v = plan.qd.row(k).transpose();
    com_speed.push_back(comVelocity(model, forwardKinematics(model, q, v)).x());
  }
  const auto [slowest, fastest] = std::minmax_element(com_speed.begin(), com_speed.end());
  EXPECT_LT(*fastest - *slowest, 1e-5)
      << "CoM speed in flight from " << *slowest << " to " << *fastest << " m/s";
  // It lands: the foot on the ground at the landing's first knot, q continuous across it.
  const int land = knots.firstKnot(2);
  EXPECT_NEAR(footHeight(model, plan.q.row(land).transpose()), 0.0, kRow);
  EXPECT_LT((plan.q.row(land) - plan.q.row(flight_last)).norm(), kRow);
  // The impact stops the foot: the body's velocity changes across touch-down.
  EXPECT_GT((plan.qd.row(land) - plan.qd.row(flight_last)).norm(), 1e-3);
  // And comes to rest in the final stance.
  EXPECT_LT(plan.qd.row(last).norm(), kRow);
  // The torques within the motors' limits everywhere.
  for (int a = 0; a < model.actuatorCount(); ++a) {
    const Motor& motor = *model.joints[model.actuatedJoints()[a]].motor;
    EXPECT_LE(plan.tau.col(a).cwiseAbs().maxCoeff(), motor.gear_ratio * motor.tau_max + kRow);
  }
  std::printf(
      "forward jump: %.4f m, CoM speed in flight %.4f to %.4f m/s, T = [%.4f, %.4f, %.4f] s, "
      "%d iterations, %.2f s\n",
      plan.q(last, ix), *slowest, *fastest, plan.durations[0], plan.durations[1], plan.durations[2],
      result.iterations, result.wall_time);
  // The simulator's check of the same plan (one solve of the example in the suite: it takes
  // minutes). The verdict is printed, not asserted: docs/method.md, "Verifying a sequence",
  // says why the tracking run contradicts this plan (the push ends on the friction cone's edge).
  const SequenceVerification v = verifySequence(file.task, plan);
  std::printf("%s%s", describe(v.open_loop).c_str(), describe(v.tracking).c_str());
  ASSERT_FALSE(v.open_loop.events.events.empty());
  // Measured 0.0827 s both (1 ms: a few integration steps of the push's end).
  EXPECT_NEAR(v.open_loop.events.events[0].timeError(), 0.0, 1e-3);
  // Measured 0.3581 m against 0.3550 m (0.9 %); 5 % as kApexTolerance for a single stance.
  EXPECT_NEAR(v.open_loop.body_apex, v.open_loop.planned_body_apex,
              kApexTolerance * v.open_loop.planned_body_apex);
  EXPECT_NE(v.status, VerificationStatus::NotRun);
}

}  // namespace
}  // namespace jumpopt::trajopt
