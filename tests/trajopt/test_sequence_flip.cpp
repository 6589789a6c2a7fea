// The biped's backflip (issue 21, examples/tasks/biped_backflip.yaml): the held-posture guess
// turns the body through the flight's rotation and lands turned, and the example, solved through
// the library as `jumpopt solve` solves it, is confirmed by the simulator with joint tracking.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kBackflip =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/biped_backflip.yaml";
constexpr double kTurn = 2.0 * std::numbers::pi;

TEST(SequenceFlipGuess, TheHeldGuessTurnsThroughTheFlightAndLandsTurned) {
  const JumpTask task = loadTaskFile(kBackflip).task;
  ASSERT_TRUE(task.phases[1].rotation.has_value());
  SequenceProblem problem(task);
  const SequencePlan plan = problem.plan(problem.guess());
  const PhaseKnots knots(task.phases);
  const int ia = task.model.bodyIndex(BodyAxis::Alpha);
  const double rotation = *task.phases[1].rotation, T = plan.durations[1];
  // The push holds the start's pitch, the flight turns linearly at Δα / T, the landing stance
  // holds the turned pitch: the guess meets the rotation row and the continuity of q at both
  // boundaries (exact to rounding: 1e-12 rad).
  for (int k = knots.firstKnot(0); k <= knots.lastKnot(0); ++k)
    EXPECT_NEAR(plan.q(k, ia), plan.q(0, ia), 1e-12) << "knot " << k;
  for (int k = knots.firstKnot(1); k <= knots.lastKnot(1); ++k) {
    const double s = (plan.t[k] - plan.t[knots.firstKnot(1)]) / T;
    EXPECT_NEAR(plan.q(k, ia) - plan.q(0, ia), rotation * s, 1e-12) << "knot " << k;
    EXPECT_NEAR(plan.qd(k, ia), rotation / T, 1e-12) << "knot " << k;
  }
  for (int k = knots.firstKnot(2); k <= knots.lastKnot(2); ++k)
    EXPECT_NEAR(plan.q(k, ia) - plan.q(0, ia), rotation, 1e-12) << "knot " << k;
}

// Long: one solve of the biped's 3-phase NLP (Hermite–Simpson, 8/10/6 knots: 212 iterations,
// 10.4 s at load 1.2; bench/README.md, "Hermite–Simpson for sequences"), then two simulations.
// The acceptance: the tracking run (the example's `verification:`: the quintic
// reference, the stance feedback within the cones, bandwidth 16) lands each foot within 2 cm and
// 5° of the plan, no slip, and the final stance at rest through the hold. It fails on the plans
// before it: with both feet landing on one point the robot toppled over it in the hold.
TEST(SequenceFlipLong, TheBackflipExampleIsConfirmedWithTracking) {
  const TaskFile file = loadTaskFile(kBackflip);
  // As `jumpopt solve` runs it: the task file's IPOPT options, its starts and its
  // `verification:` keys (the quintic reference).
  const SequenceResult r = solveSequence(file.task, study::sequenceSolveOptions(file));
  ASSERT_TRUE(r.success()) << r.statusText() << ": " << r.result.message;
  ASSERT_TRUE(r.simulation.has_value());
  const SequenceRun& tracking = r.simulation->tracking;
  std::printf("backflip: %d iterations, %.2f s; %s%s", r.result.iterations, r.result.wall_time,
              describe(r.simulation->open_loop).c_str(), describe(tracking).c_str());

  // The plan is a backflip: the body turns by −2π between lift-off and touch-down (the row's
  // tolerance, IPOPT's 1e-6), and stands at the end turned by a whole turn, within the 5° the
  // issue allows at landing (the push and the landing stance may pitch the body a little).
  const JumpTask& task = file.task;
  const PhaseKnots knots(task.phases);
  const int ia = task.model.bodyIndex(BodyAxis::Alpha);
  const int last = knots.totalKnots() - 1;
  EXPECT_NEAR(r.plan.q(knots.lastKnot(1), ia) - r.plan.q(knots.firstKnot(1), ia), -kTurn, 1e-6);
  EXPECT_NEAR(r.plan.q(last, ia) - r.plan.q(0, ia), -kTurn, 5.0 * std::numbers::pi / 180.0);

  // Only feet touch the ground: the body point and every joint above it at every knot (the
  // plan on main holds the right knee 13 cm below it in the push). 1e-6: IPOPT's tolerance.
  for (int k = 0; k <= last; ++k) {
    const auto kin = forwardKinematics(task.model, DofVector<double>(r.plan.q.row(k).transpose()),
                                       DofVector<double>::Zero(task.model.dof()));
    for (int frame = 0; frame < task.model.frameCount(); ++frame)
      EXPECT_GT(kin.origin(1, frame), -1e-6) << "knot " << k << ", frame " << frame;
  }

  // The simulator's verdict with tracking, and the facts behind it.
  EXPECT_EQ(r.verification, VerificationStatus::Verified) << r.verification_reason;
  EXPECT_TRUE(tracking.events.order_matches) << tracking.events.mismatch;
  ASSERT_EQ(tracking.landings.size(), 2u);  // both feet touch down
  for (const LandingCheck& l : tracking.landings) {
    EXPECT_LT(l.error, 0.02) << "foot " << l.foot;              // landing within 2 cm
    EXPECT_LT(l.rotation_error_deg, 5.0) << "foot " << l.foot;  // pitch within 5°
    // The simulated body did turn over: its pitch at touch-down a whole turn from the start's.
    EXPECT_NEAR(l.simulated_pitch - r.plan.q(0, ia), -kTurn, 0.5) << "foot " << l.foot;
  }
  EXPECT_TRUE(tracking.slips.empty());  // no slip
  EXPECT_TRUE(tracking.final_stance.checked);
  EXPECT_TRUE(tracking.final_stance.holds(SequenceTolerances{}.rest_speed))  // at rest
      << "max |q'| " << tracking.final_stance.max_speed;
}

}  // namespace
}  // namespace jumpopt::trajopt
