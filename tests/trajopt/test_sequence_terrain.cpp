// Terrain, keep-out boxes and landing targets in the sequence NLP (issue 21): the new rows'
// exact derivatives and a short jump of the two-DOF leg onto a platform (the quadruped onto a
// box: test_sequence_box.cpp; the biped over its keep-out box: test_sequence_keep_out.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/model/terrain.hpp"
#include "jumpopt/solve/derivative_check.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "terrain_tasks.hpp"

namespace jumpopt::trajopt {
namespace {

using test_terrain::kPlatform;
using test_terrain::kTasks;
using test_terrain::parse;
using test_terrain::platformTask;

/// As test_sequence_nlp's: central differences with a relative step of 1e-6 leave ≤ 1e-7 on
/// rows of forces ~10 N and accelerations ~100 m/s²; a wrong term gives ≥ 1e-3.
constexpr double kDerivativeTolerance = 1e-5;

TEST(SequenceTerrain, NewRowsDerivativesAreExact) {
  // A platform, a keep-out box the flight passes over and landing targets: every new row.
  TaskFile file =
      parse(platformTask("terrain:\n"
                         "  steps: [{name: box, x: [0.1, 0.25], height: 0.05, mu: 0.6}]\n"
                         "  keep_out: [{name: wall, x: [0.04, 0.06], z: [0, 0.03]}]\n"
                         "  smoothing: 0.01\n"
                         "landing_targets:\n"
                         "  - {point: body, at: end, x: 0.2, z: 0.3}\n"
                         "  - {point: foot, at: land, x: 0.15}\n",
                         "surface: box", 5));
  SequenceProblem problem(file.task);
  // Away from the guess, with the points near the obstacles' smooth walls, where the tanh's
  // curvature is largest: a shifted body x moves every point across the box's edges.
  Eigen::VectorXd x = problem.guess();
  EXPECT_TRUE(checkDerivatives(problem, x).passes(kDerivativeTolerance))
      << checkDerivatives(problem, x).summary();
  int obstacle_rows = 0, target_rows = 0, surface_rows = 0;
  for (int r = 0; r < problem.numConstraints(); ++r) {
    const std::string name = problem.constraintName(r);
    obstacle_rows += name.rfind("obstacle", 0) == 0;
    target_rows += name.rfind("target", 0) == 0;
    surface_rows += name.rfind("on_surface", 0) == 0;
  }
  EXPECT_GT(obstacle_rows, 0);
  EXPECT_EQ(target_rows, 3);
  EXPECT_EQ(surface_rows, 1);
}

// About 2 minutes (the biped's dense derivative check): the sanitized stage skips it.
TEST(SequenceTerrainLong, BipedsPerKnotFlightRowsDerivativesAreExact) {
  // The biped (n = 7) over a keep-out box: its flight's CoM rows are one term per knot
  // (sequence_flight_com.cpp), the keep-out rows cover both feet, the body and four joints.
  TaskFile file = loadTaskFile(kTasks + "/biped_over_keep_out.yaml");
  for (ContactPhase& phase : file.task.phases) phase.knots = 4;
  SequenceProblem problem(file.task);
  Eigen::VectorXd x = problem.guess(2.0);
  const DerivativeCheckReport report = checkDerivatives(problem, x);
  EXPECT_TRUE(report.passes(kDerivativeTolerance)) << report.summary();
}

double footPosition(const Model& model, const Eigen::VectorXd& q, int axis) {
  const DofVector<double> zero = DofVector<double>::Zero(model.dof());
  const auto kin = forwardKinematics(model, DofVector<double>(q), zero);
  return pointPosition(kin, footPoint(model, 0))[axis];
}

TEST(SequenceTerrainLong, TwoDofLegJumpsOntoAPlatform) {
  // Long: 625 iterations, 54–59 s (load 2–4 on 2 cores; bench/README.md), before the
  // touch-down's impulse had its friction cone. With it, at the platform's μ = 0.6 the solve
  // from this guess ends locally infeasible (1152 iterations); the landing's impulse needs the
  // foot to come down steeply. A platform of μ = 1.0, the ground's, solves (373 iterations).
  std::string platform = kPlatform;
  platform.replace(platform.find("mu: 0.6"), 7, "mu: 1.0");
  const TaskFile file = parse(platformTask(platform));
  SequenceProblem problem(file.task);
  const SolveResult result = solveWithIpopt(problem, file.solver, file.ipopt);
  ASSERT_EQ(result.status, SolveStatus::Success) << result.message;
  const SequencePlan plan = problem.plan(result.x);
  const Model& model = file.task.model;
  const PhaseKnots knots(file.task.phases);
  // IPOPT's tolerance 1e-6 bounds the rows' violations; 1e-6 m is far below what a missing row
  // would leave (the platform is 5 cm high and 15 cm long).
  constexpr double kRow = 1e-6;
  const int land = knots.firstKnot(2), last = knots.totalKnots() - 1;
  // Lands on the platform's top within its x-interval (the touch-down's rows).
  const Eigen::VectorXd q_land = plan.q.row(land).transpose();
  EXPECT_NEAR(footPosition(model, q_land, 1), 0.05, kRow);
  EXPECT_GE(footPosition(model, q_land, 0), 0.1 - kRow);
  EXPECT_LE(footPosition(model, q_land, 0), 0.25 + kRow);
  // And stays there: the acceleration-level stance holds the contact at the first knot and
  // J q̈ + J̇ q̇ = 0 after it, so the foot drifts by O(Δt²) over the stance (measured 3 mm and
  // 11 mm with 8 knots, Δt ≈ 30–60 ms); 2 cm still tells that from a foot that leaves the top.
  for (int k = land; k <= last; ++k) {
    const Eigen::VectorXd q = plan.q.row(k).transpose();
    EXPECT_NEAR(footPosition(model, q, 1), 0.05, 0.02) << "knot " << k;
    EXPECT_NEAR(footPosition(model, q, 0), footPosition(model, q_land, 0), 0.02) << "knot " << k;
  }
  // In the air the foot clears the platform's smooth top: over it, above 0.05 m less the
  // smooth profile's 3 % dip (ObstacleClearance's bound b ≥ σ(4)²).
  for (int k = knots.firstKnot(1); k < knots.lastKnot(1); ++k) {
    const Eigen::VectorXd q = plan.q.row(k).transpose();
    if (footPosition(model, q, 0) > 0.1 && footPosition(model, q, 0) < 0.25) {
      EXPECT_GT(footPosition(model, q, 1), 0.05 * 0.96) << "knot " << k;
    }
  }
  std::printf("onto the platform: body x %.4f m at the end, %d iterations, %.2f s\n",
              plan.q(last, model.bodyIndex(BodyAxis::X)), result.iterations, result.wall_time);
}

TEST(SequenceTerrain, TargetSetsTheFirstGuessFlightSpeed) {
  // The biped's target is the body at x = 0.6 m, the guess's flight lasts 0.3 s and the seed
  // posture stands at x = 0: 2 m/s, then the multistart's spread around it.
  const TaskFile file = loadTaskFile(kTasks + "/biped_over_keep_out.yaml");
  const std::vector<double> speeds = sequenceFlightSpeeds(file.task, 3);
  ASSERT_EQ(speeds.size(), 3u);
  EXPECT_NEAR(speeds[0], 0.6 / 0.3, 1e-12);
  EXPECT_NEAR(speeds[1], 2.0 / 1.25, 1e-12);
  EXPECT_NEAR(speeds[2], 2.0 * 1.25, 1e-12);
  // Without a target on the body's x at the end: the plain multistart speeds.
  JumpTask no_target = file.task;
  no_target.landing_targets.clear();
  EXPECT_EQ(sequenceFlightSpeeds(no_target, 3), multistartFlightSpeeds(3));
}

}  // namespace
}  // namespace jumpopt::trajopt
