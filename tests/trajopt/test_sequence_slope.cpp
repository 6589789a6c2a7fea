// A contact sequence on a slope (issue 21: "ground height as flat, slope or a list of steps"):
// the base ground is the plane z = x tan β, the stance feet's cones are in its frame, the first
// and the touch-down feet lie on it and a foot in the air stays above it. The two-DOF leg's
// forward jump, up a 10° slope, at 5 knots a phase.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

constexpr double kSlope = 10.0 * 3.14159265358979323846 / 180.0;

/// The forward jump up the slope, small: 5 knots a phase and S = 3 (the terms are the same per
/// knot, so the derivative check and the physics do not need more).
JumpTask slopedForwardJump() {
  TaskFile file = loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) +
                               "/examples/tasks/two_dof_leg_forward_jump.yaml");
  file.task.order = 3;
  for (ContactPhase& phase : file.task.phases) phase.knots = 5;
  file.task.slope = kSlope;
  return file.task;
}

Vec2<double> footAt(const Model& model, const Eigen::VectorXd& q) {
  const DofVector<double> zero = DofVector<double>::Zero(model.dof());
  return pointPosition(forwardKinematics(model, DofVector<double>(q), zero), footPoint(model, 0));
}

TEST(SequenceSlope, DerivativesAreExact) {
  SequenceProblem problem(slopedForwardJump());
  test::expectExactDerivatives(problem, problem.guess());
}

TEST(SequenceSlope, TheGuessIsRaisedOntoThePlane) {
  // The held posture's guess on the slope is the flat one with the body raised by x tan β at
  // every knot (its own x: the foot is within a leg's reach of it).
  const JumpTask sloped = slopedForwardJump();
  JumpTask flat = sloped;
  flat.slope = 0.0;
  const SequencePlan on_slope = SequenceProblem(sloped).plan(SequenceProblem(sloped).guess());
  const SequencePlan on_flat = SequenceProblem(flat).plan(SequenceProblem(flat).guess());
  const int ix = sloped.model.bodyIndex(BodyAxis::X), iz = sloped.model.bodyIndex(BodyAxis::Z);
  for (int k = 0; k < on_slope.q.rows(); ++k) {
    EXPECT_DOUBLE_EQ(on_slope.q(k, ix), on_flat.q(k, ix)) << "knot " << k;
    EXPECT_NEAR(on_slope.q(k, iz) - on_flat.q(k, iz), on_slope.q(k, ix) * std::tan(kSlope), 1e-12)
        << "knot " << k;
  }
}

TEST(SequenceSlopeLong, TheLegJumpsUpTheSlopeAndLandsOnIt) {
  const JumpTask task = slopedForwardJump();
  SequenceProblem problem(task);
  SolverOptions solver;
  solver.tolerance = 1e-6;
  solver.max_iterations = 3000;
  const SolveResult result = solveWithIpopt(problem, solver);
  ASSERT_EQ(result.status, SolveStatus::Success) << result.message;
  const SequencePlan plan = problem.plan(result.x);
  const Model& model = task.model;
  const PhaseKnots knots(task.phases);
  const double tan_b = std::tan(kSlope);
  // Rows to IPOPT's tolerance 1e-6 (m, N); a missing row would leave cm, or N.
  constexpr double kRow = 1e-6;
  // The foot on the plane at the start and at the touch-down (rows), and at the end: the stance
  // holds it by acceleration-level rows, J q̈ + J̇ q̇ = 0, which the trapezoid integrates with an
  // O(h²) drift (1.3 mm here, at 5 knots); 5 mm tells it from a foot left
  // off the plane (the flat rows would leave it 22 cm under the landing).
  for (int k : {0, knots.firstKnot(2)}) {
    const Vec2<double> foot = footAt(model, plan.q.row(k).transpose());
    EXPECT_NEAR(foot.y(), foot.x() * tan_b, kRow) << "knot " << k;
  }
  const Vec2<double> end = footAt(model, plan.q.row(knots.totalKnots() - 1).transpose());
  EXPECT_NEAR(end.y(), end.x() * tan_b, 5e-3);
  for (int k = knots.firstKnot(1) + 1; k < knots.lastKnot(1); ++k) {
    const Vec2<double> foot = footAt(model, plan.q.row(k).transpose());
    EXPECT_GT(foot.y() - foot.x() * tan_b, -kRow) << "knot " << k;
  }
  // It lands up the slope: higher than it started (a flat plane's rows would land it at z = 0).
  const Vec2<double> start = footAt(model, plan.q.row(0).transpose());
  const Vec2<double> landing = footAt(model, plan.q.row(knots.firstKnot(2)).transpose());
  EXPECT_GT(landing.x(), start.x() + 0.1);
  EXPECT_GT(landing.y(), start.y() + 0.1 * tan_b);
  // The cone in the slope's frame at every stance knot: n ≥ 0 and |t| ≤ μ (1 − margin) n.
  const double mu = task.friction_mu * (1.0 - task.friction_margin);
  const double sb = std::sin(kSlope), cb = std::cos(kSlope);
  // The forces from the plan's q, q̇, τ by the contact's forward dynamics (eq. 28), not the
  // NLP's own variables: they agree where the plan's dynamics and acceleration rows hold.
  const ConstraintSet stance(model, {0});
  for (int k = 0; k < knots.totalKnots(); ++k) {
    if (task.phases[knots.phaseOf(k)].isFlight()) continue;
    const auto a = forwardDynamics(model, DofVector<double>(plan.q.row(k).transpose()),
                                   DofVector<double>(plan.qd.row(k).transpose()),
                                   ActuatorVector<double>(plan.tau.row(k).transpose()), stance);
    ASSERT_TRUE(a.ok) << "knot " << k;
    double dx = 0.0, dz = 0.0;
    for (int r = 0; r < stance.size(); ++r)
      (stance.rows()[r].axis == BodyAxis::X ? dx : dz) = a.force[r];
    const double normal = -dx * sb + dz * cb, tangent = dx * cb + dz * sb;
    // The forces come through M and J from rows met to 1e-6: 1e-4 N on forces of ~10 N.
    EXPECT_GE(normal, -1e-4) << "knot " << k;
    EXPECT_LE(std::abs(tangent), mu * normal + 1e-4) << "knot " << k;
  }
  std::printf("up a 10 deg slope: landing at (%.4f, %.4f) m, %d iterations, %.2f s\n", landing.x(),
              landing.y(), result.iterations, result.wall_time);
}

}  // namespace
}  // namespace jumpopt::trajopt
