// Hermite–Simpson for a contact sequence (issue 21, branch hs7): exact derivatives of the
// midpoints' rows, the interval's rows exact on a cubic where the trapezoid's are not, and the
// path rows at the midpoints (τ_m the mean of its knots').
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kExample =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/two_dof_leg_forward_jump.yaml";

/// The forward jump with 4 knots a phase (S = 3 < N − 1 stays a polynomial in a 5-knot phase:
/// the landing gets 5) and Hermite–Simpson.
JumpTask smallJump(Scheme scheme) {
  JumpTask task = loadTaskFile(kExample).task;
  task.order = 3;
  for (ContactPhase& phase : task.phases) phase.knots = 4;
  task.phases.back().knots = 5;
  task.scheme = scheme;
  return task;
}

// Fails when a midpoint term's derivative is wrong (a sign in the Hermite rows with a free T,
// the midpoint's torque combination, the energy's Simpson weights times T).
TEST(SequenceHermiteSimpson, DerivativesAreExact) {
  JumpTask task = smallJump(Scheme::HermiteSimpson);
  SequenceProblem problem(task);
  test::expectExactDerivatives(problem, problem.guess(), 11);
  task.objective.energy = 0.3;  // the power split at the midpoints and Simpson's quadrature
  SequenceProblem energy(task);
  test::expectExactDerivatives(energy, energy.guess(), 12);
}

// Per interval of every phase: n midpoint dynamics rows, n Hermite rows for q_m and q̇_m each, and
// Simpson's defects where the trapezoid had its own (the free flight's body x and z: CoM rows).
// Fails when a midpoint or an interval's row is missing or doubled.
TEST(SequenceHermiteSimpson, AddsTheMidpointsRowsAndVariables) {
  const JumpTask trapezoid = smallJump(Scheme::Trapezoidal);
  const JumpTask hs = smallJump(Scheme::HermiteSimpson);
  SequenceProblem a(trapezoid), b(hs);
  const int n = trapezoid.model.dof();  // x, z, hip, knee
  const int m = 2;                      // the foot's x and z rows in a stance
  const int intervals = 3 + 3 + 4;
  const int stance_intervals = 3 + 4;
  EXPECT_EQ(b.numVariables() - a.numVariables(), intervals * 3 * n + stance_intervals * m);
  // Rows added per interval: dynamics (n, + m in a stance) and 2 n Hermite rows; the Simpson
  // rows replace the trapezoid's one for one. At the midpoints: the motors' speed rows (not
  // |τ| ≤ peak, which the knots' imply), the stance cone (normal, ±friction), the flight's foot
  // clearance and the joint clearance.
  const std::map<std::string, double> rows = test::rowsByName(b, b.guess());
  for (const char* name :
       {"dynamics[0.5].x", "acceleration[0.5].foot.z", "hermite_q[0].hip", "hermite_qd[0].x",
        "simpson_q[0].x", "simpson_qd[0].knee", "normal_force[0.5].foot", "friction+[0.5].foot",
        "motor_speed+[0.5].hip", "motor_speed+[0.5].knee", "clearance[4.5].foot",
        "dynamics[4.5].hip", "hermite_q[4].x", "simpson_q[4].hip"})
    EXPECT_EQ(rows.count(name), 1u) << name;
  // The flight (knots 4–7) integrates its body x and z by the CoM rows, as the trapezoid does.
  EXPECT_EQ(rows.count("simpson_q[4].x"), 0u);
  EXPECT_EQ(rows.count("acceleration[4.5].foot.z"), 0u);
  EXPECT_EQ(rows.count("dynamics[3.5].x"), 0u);  // a phase's last knot starts no interval
}

// q = c t³ is a cubic: Hermite's midpoint and Simpson's rule are exact for it (and for its
// q̇ = 3 c t², q̈ = 6 c t), the trapezoid's q defect of the first interval is −c h³ / 2. Fails on
// a wrong coefficient or sign in the interval's rows, or a wrong h (T / (N − 1)).
TEST(SequenceHermiteSimpson, IntervalRowsAreExactOnACubic) {
  const double c = 40.0;
  for (const Scheme scheme : {Scheme::HermiteSimpson, Scheme::Trapezoidal}) {
    const JumpTask task = smallJump(scheme);
    SequenceProblem problem(task);
    const test::LayoutOf of(task);
    const detail::SequenceLayout& layout = of.layout;
    ASSERT_EQ(layout.variables(), problem.numVariables());
    Eigen::VectorXd x = problem.guess();
    const int hip = 2;  // x, z, hip, knee
    ASSERT_EQ(task.model.coordinateNames()[hip], "hip");
    const int knots = task.phases[0].knots;
    const double h = problem.plan(x).durations[0] / (knots - 1);
    for (const detail::SequencePoint p : layout.points()) {
      if (layout.phaseOf(p) != 0) continue;
      const double t = (p.k + (p.midpoint ? 0.5 : 0.0)) * h;
      x[layout.qAt(p, hip)] = c * t * t * t;
      x[layout.qdAt(p, hip)] = 3.0 * c * t * t;
      x[layout.qddAt(p, hip)] = 6.0 * c * t;
    }
    const std::map<std::string, double> rows = test::rowsByName(problem, x);
    if (scheme == Scheme::Trapezoidal) {
      EXPECT_NEAR(rows.at("defect_q[0].hip"), -0.5 * c * h * h * h, 1e-12);
      continue;
    }
    for (int k = 0; k + 1 < knots; ++k)
      for (const char* block : {"hermite_q[", "hermite_qd[", "simpson_q[", "simpson_qd["}) {
        const std::string name = block + std::to_string(k) + "].hip";
        ASSERT_EQ(rows.count(name), 1u) << name;
        EXPECT_NEAR(rows.at(name), 0.0, 1e-12) << name;
      }
    // A midpoint off its cubic by δ: its Hermite row says δ.
    x[layout.qAt({1, true}, hip)] += 1e-3;
    EXPECT_NEAR(test::rowsByName(problem, x).at("hermite_q[1].hip"), 1e-3, 1e-12);
  }
}

// The guess puts each midpoint on its interval's Hermite cubic, and τ_m is the mean of its two
// knots' τ at any x (the linear interpolation the verification replays). Fails when the guess
// leaves the midpoints at 0 or τ_m is the polynomial's value at the midpoint's time.
TEST(SequenceHermiteSimpson, GuessOnTheCubicAndMidpointTorqueTheKnotsMean) {
  const JumpTask task = smallJump(Scheme::HermiteSimpson);
  SequenceProblem problem(task);
  Eigen::VectorXd x = problem.guess();
  std::map<std::string, double> rows = test::rowsByName(problem, x);
  int hermite = 0;
  for (const auto& [name, value] : rows)
    if (name.rfind("hermite_", 0) == 0) {
      ++hermite;
      EXPECT_NEAR(value, 0.0, 1e-9) << name;
    }
  EXPECT_EQ(hermite, 2 * 4 * (3 + 3 + 4));
  for (int i = 0; i < x.size(); ++i) x[i] += 0.01 * std::sin(7.0 * i) * (1.0 + std::abs(x[i]));
  // The joints still (at knots and midpoints): each motor_speed+ row is then its point's τ.
  const test::LayoutOf of(task);
  for (const detail::SequencePoint p : of.layout.points())
    for (const int joint : {2, 3}) x[of.layout.qdAt(p, joint)] = 0.0;
  rows = test::rowsByName(problem, x);
  // |τ_m| ≤ peak follows from the knots' rows: none at a midpoint.
  EXPECT_EQ(rows.count("motor_torque[0.5].hip"), 0u);
  for (const char* joint : {"hip", "knee"})
    for (const int k : {0, 2, 4, 8, 10}) {  // push, flight, landing (the last of 5 knots: 12)
      const auto tau = [&](const std::string& at) {
        return rows.at("motor_speed+[" + at + "]." + joint);
      };
      EXPECT_NEAR(tau(std::to_string(k)),
                  rows.at("motor_torque[" + std::to_string(k) + "]." + joint), 1e-12);
      EXPECT_NEAR(tau(std::to_string(k) + ".5"),
                  0.5 * (tau(std::to_string(k)) + tau(std::to_string(k + 1))), 1e-9)
          << joint << " " << k;
    }
}

// The keep-out boxes "with Hermite–Simpson, at the midpoints" too: every point's
// obstacle rows (feet, body and joints against each box), at the 13 knots and 10 midpoints, and
// the midpoints' clearance rows exact in their derivatives. Fails when a midpoint's obstacle
// rows are missing.
TEST(SequenceHermiteSimpson, KeepOutBoxesHoldAtTheMidpoints) {
  int rows_of[2] = {0, 0};
  for (const Scheme scheme : {Scheme::Trapezoidal, Scheme::HermiteSimpson}) {
    JumpTask task = smallJump(scheme);
    TerrainBox box;
    box.name = "wall";
    box.x0 = 0.3;
    box.x1 = 0.35;
    box.z1 = 0.05;
    task.terrain.keep_out.push_back(box);
    SequenceProblem problem(task);
    for (int r = 0; r < problem.numConstraints(); ++r)
      rows_of[scheme == Scheme::HermiteSimpson] +=
          problem.constraintName(r).rfind("obstacle", 0) == 0;
    if (scheme == Scheme::HermiteSimpson) {
      EXPECT_EQ(test::rowsByName(problem, problem.guess()).count("obstacle[4.5].foot.wall"), 1u);
      test::expectExactDerivatives(problem, problem.guess(), 13);
    }
  }
  ASSERT_GT(rows_of[0], 0);
  EXPECT_EQ(rows_of[1] * 13, rows_of[0] * (13 + 10));
}

// The energy objective is Simpson's rule on knots and midpoints, h/6 (P_k + 4 P_m + P_k+1) per
// interval: with P⁺ = 1 at every midpoint alone it is (2/3) Σ_p T_p per actuator, at every knot
// alone (1/3) Σ_p T_p (the trapezoid's weights would give Σ_p T_p). Fails when the midpoints'
// power is left out or the knots keep the trapezoid's weights.
TEST(SequenceHermiteSimpson, EnergyIsSimpsonsRuleOnKnotsAndMidpoints) {
  JumpTask task = smallJump(Scheme::HermiteSimpson);
  task.objective.distance = 0.0;
  task.objective.energy = 1.0;
  task.torque_regularization = 0.0;
  SequenceProblem problem(task);
  const test::LayoutOf of(task);
  const detail::SequenceLayout& layout = of.layout;
  Eigen::VectorXd x = problem.guess();
  double total = 0.0;
  for (const double T : problem.plan(x).durations) total += T;
  const int actuators = layout.actuators();
  for (const bool at_midpoints : {true, false}) {
    for (const detail::SequencePoint p : layout.points())
      for (int a = 0; a < actuators; ++a) {
        x[layout.powerAt(p, a, false)] = p.midpoint == at_midpoints ? 1.0 : 0.0;
        x[layout.powerAt(p, a, true)] = 0.0;
      }
    const double expected = (at_midpoints ? 2.0 / 3.0 : 1.0 / 3.0) * total * actuators;
    EXPECT_NEAR(problem.objective(x), expected, 1e-12) << at_midpoints;
  }
}

// About 30–50 s (1696 iterations): the acceptance for the forward jump with HS at
// 6/10/6 knots (bench/README.md, "Hermite–Simpson for sequences"): solved and confirmed by the
// tracking run at bandwidth 2 (measured: landing 0.3 mm from the plan, the hold at max |q̇|
// 3.2e-3), and longer than the trapezoid's 1.01 m at 20/20/10 (measured 1.66 m). Fails if a
// midpoint row the plan needs is missing (the open loop and the tracking leave the plan) or the
// scheme loses its accuracy (the trapezoid at these knots under-resolves the flight).
TEST(SequenceHermiteSimpsonLong, ForwardJumpAtHalfTheKnotsIsConfirmed) {
  TaskFile file = loadTaskFile(kExample);
  file.task.scheme = Scheme::HermiteSimpson;
  const int knots[] = {6, 10, 6};
  for (int p = 0; p < 3; ++p) file.task.phases[p].knots = knots[p];
  file.verification.tracking_bandwidth = 2.0;
  const SequenceResult r = solveSequence(file.task, study::sequenceSolveOptions(file));
  ASSERT_TRUE(r.success()) << r.statusText() << ": " << r.result.message;
  EXPECT_GT(r.figures.distance, 1.2);
  // test::expectConfirmedByTracking without the rotation (the leg has no pitch: NaN).
  ASSERT_TRUE(r.simulation.has_value());
  const SequenceRun& tracking = r.simulation->tracking;
  std::printf("%s", describe(tracking).c_str());
  EXPECT_EQ(r.verification, VerificationStatus::Verified) << r.verification_reason;
  EXPECT_TRUE(tracking.events.order_matches) << tracking.events.mismatch;
  ASSERT_EQ(tracking.landings.size(), 1u);
  EXPECT_LT(tracking.landings[0].error, 0.02);
  EXPECT_TRUE(tracking.slips.empty());
  EXPECT_TRUE(tracking.final_stance.holds(SequenceTolerances{}.rest_speed))
      << tracking.final_stance.max_speed;
  std::printf("HS forward jump: %.4f m, %d iterations, %.2f s\n", r.figures.distance,
              r.result.iterations, r.result.wall_time);
}

}  // namespace
}  // namespace jumpopt::trajopt
