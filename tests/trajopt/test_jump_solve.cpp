// Solving the paper's single-leg max-height task (Sec. IV-B) and verifying it by simulation:
// the regression of the paper experiment against results the simulator confirmed.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "single_leg_task.hpp"
// The multistart's process pool is internal (src/trajopt/start_processes.hpp); tested here.
#include "../../src/trajopt/start_processes.hpp"

namespace jumpopt {
namespace {

// The grid search of the maximum-torque jump (test_grid_search, `jumpopt search --metric body`):
// eq. (11) optimum 2.069 m at p = 7.70 cm, z[1] = 3 cm, T = 92.3 ms at d_f = 0.
constexpr double kGridOptimum = 2.069;

TEST(JumpSolve, PaperTaskAtThirtyKnotsReachesTheGridOptimumInSimulation) {
  const auto s = trajopt::solveJump(test::singleLegMaxHeightTask(30, 5));
  ASSERT_TRUE(s.success()) << s.result.message;
  const auto& v = s.verification;
  ASSERT_TRUE(v.ran);
  ASSERT_TRUE(v.simulation.ok()) << v.simulation.message;
  // The acceptance criterion: the simulated torque's apex within 0.2 % of the global optimum
  // (the grid's 0.1 mm resolution is 0.005 % of it).
  EXPECT_NEAR(v.simulated_apex, kGridOptimum, 0.002 * kGridOptimum);
  // Trapezoidal collocation at N = 30: the prediction within 1 % (measured 0.79 %; N = 60 gives
  // 0.19 %, see the README's results table).
  EXPECT_NEAR(v.predicted_apex, v.simulated_apex, 0.01 * v.simulated_apex);
  // The optimum starts from the lowest allowed crouch, pushes for about the grid's stance time.
  EXPECT_NEAR(s.trajectory.q(1, 0), 0.03, 1e-6);
  EXPECT_NEAR(s.trajectory.duration, 0.092, 0.003);
  EXPECT_NEAR(s.trajectory.foot_x[0], 0.077, 0.003);
}

TEST(JumpSolve, HermiteSimpsonPredictsTheSimulatedApexMoreCloselyThanTrapezoidal) {
  auto task = test::singleLegMaxHeightTask(15, 5);
  const auto trapezoidal = trajopt::solveJump(task);
  task.scheme = trajopt::Scheme::HermiteSimpson;
  const auto s = trajopt::solveJump(task);
  ASSERT_TRUE(trapezoidal.success()) << trapezoidal.result.message;
  ASSERT_TRUE(s.success()) << s.result.message;
  const auto& v = s.verification;
  ASSERT_TRUE(v.simulation.ok()) << v.simulation.message;
  EXPECT_NEAR(v.simulated_apex, kGridOptimum, 0.002 * kGridOptimum);
  // The 4th-order rule against the 2nd-order one at N = 15 (README table): measured prediction
  // errors −0.030 % against −3.2 %, falling 10x and 15x per doubling of N (trapezoidal: 4x).
  // Asserted: within 0.1 % (3x the measured, for platform and solver differences; trapezoidal
  // misses it by 30x) and at least 10x closer than trapezoidal (measured 106x).
  const double error = std::abs(v.relative_error());
  EXPECT_LT(error, 1e-3);
  EXPECT_LT(10 * error, std::abs(trapezoidal.verification.relative_error()));
  // The midpoints: the Hermite interpolants of the knots (rows held to IPOPT's 1e-8), the motor
  // polyhedron and the unilateral normal force hold there too.
  const auto& t = s.trajectory;
  ASSERT_TRUE(t.midpoints.has_value());
  const auto& mid = *t.midpoints;
  ASSERT_EQ(mid.q.cols(), 14);
  const double h = t.duration / 14;
  const Motor& motor = *task.model.joints[0].motor;
  for (int k = 0; k < 14; ++k) {
    const Eigen::VectorXd hermite =
        (t.q.col(k) + t.q.col(k + 1)) / 2 + h / 8 * (t.qd.col(k) - t.qd.col(k + 1));
    EXPECT_LT((mid.q.col(k) - hermite).cwiseAbs().maxCoeff(), 1e-7) << "midpoint " << k;
    EXPECT_NEAR(mid.time[k], (k + 0.5) * h, 1e-12);
    EXPECT_LE(std::abs(mid.tau(0, k)), motor.maxJointTorqueAt(mid.qd(2, k)) + 1e-6)
        << "midpoint " << k;
    EXPECT_GE(mid.force(1, k), -1e-6) << "midpoint " << k;
  }
  EXPECT_FALSE(trapezoidal.trajectory.midpoints.has_value());
}

// γ free in [5, 100] (γ₀ = 24 inside): the optimum is interior. Cold, the solve from the
// default guess finds it; [10, 60] and [20, 80] end at a degenerate stretched-leg point instead
// (0.37 m), so this bound is part of the test's setting, not a tolerance.
trajopt::JumpTask freeGearTask() {
  auto task = test::singleLegMaxHeightTask(30, 5);
  task.gear_ratio = {{24.0, 5.0, 100.0, true}};
  return task;
}

TEST(JumpSolveDesign, FreeGearRatioJumpsHigherAndTheSimulationConfirmsIt) {
  const auto s = trajopt::solveJump(freeGearTask());
  ASSERT_TRUE(s.success()) << s.result.message;
  const auto& v = s.verification;
  ASSERT_TRUE(v.ran);
  ASSERT_TRUE(v.simulation.ok()) << v.simulation.message;
  ASSERT_EQ(s.trajectory.gear_ratio.size(), 1u);
  const double gear = s.trajectory.gear_ratio[0];
  // The fixed γ = 24 is feasible, so the optimum over γ is at least its optimum (the grid's
  // 2.069 m, reached at N = 30 by the regression above within 0.2 %).
  EXPECT_GE(v.simulated_apex, kGridOptimum * (1 - 0.002));
  EXPECT_GT(gear, 5.0 + 1e-3);
  EXPECT_LT(gear, 100.0 - 1e-3);
  // The simulation runs the optimized robot (γ in its motor): the prediction within the 1 % of
  // trapezoidal collocation at N = 30 that the fixed-γ regression uses.
  EXPECT_NEAR(v.predicted_apex, v.simulated_apex, 0.01 * v.simulated_apex);
  // The torque within the optimized motor's curve at every knot (the Motor rows in γ). IPOPT
  // relaxes every bound by 1e-8 of its magnitude (bound_relax_factor): for the speed rows, divided
  // by γ / γ₀, that is 1e-8 of the joint-side bound c γ ω_max (≈ 250 N m here), 2.5e-6 N m;
  // the fixed-γ test's 1e-6 would be short of it (measured excess up to 2.1e-6 N m).
  Motor motor = *freeGearTask().model.joints[0].motor;
  motor.gear_ratio = gear;
  const double relaxed =
      1e-8 * gear * motor.tau_max / (motor.omega_max - motor.omega_c) * motor.omega_max + 1e-7;
  for (int k = 0; k < s.trajectory.time.size(); ++k)
    EXPECT_LE(std::abs(s.trajectory.tau(0, k)),
              motor.maxJointTorqueAt(s.trajectory.qd(2, k)) + relaxed)
        << k;
}

TEST(JumpSolveDesign, FreeGearRatioIsBestOfAScanAroundIt) {
  // A 1-D scan: γ held at γ* and at γ* (1 ± 10 %), each solved from the free optimum's
  // trajectory (so that each lands in the same basin): none may jump higher than the free γ*.
  // IPOPT's tolerance 1e-8 on the objective (~3.5 m) allows 1e-6 m of slack.
  const auto free = trajopt::solveJump(freeGearTask());
  ASSERT_TRUE(free.success());
  const double gear = free.trajectory.gear_ratio[0];
  trajopt::JumpSolveOptions options;
  options.verify = false;
  options.warm_start = free.trajectory;
  for (double factor : {0.9, 1.0, 1.1}) {
    auto task = freeGearTask();
    task.gear_ratio[0] = {gear * factor, 5.0, 100.0, false};
    const auto held = trajopt::solveJump(task, options);
    ASSERT_TRUE(held.success()) << factor;
    EXPECT_LE(-held.result.objective, -free.result.objective + 1e-6) << "gamma = " << gear * factor;
    // At γ* itself the held problem has the free one's optimum (the first-order condition in
    // γ is the only difference between the two KKT systems).
    if (factor == 1.0) {
      EXPECT_NEAR(held.result.objective, free.result.objective, 1e-5);
    }
  }
}

TEST(JumpSolve, TorqueRespectsTheMotorAtEveryKnot) {
  const auto task = test::singleLegMaxHeightTask(15, 5);
  const auto s = trajopt::solveJump(task);
  ASSERT_TRUE(s.success());
  const Motor& motor = *task.model.joints[0].motor;
  for (int k = 0; k < s.trajectory.time.size(); ++k) {
    const double limit = motor.maxJointTorqueAt(s.trajectory.qd(2, k));
    EXPECT_LE(std::abs(s.trajectory.tau(0, k)), limit + 1e-6) << "knot " << k;
  }
  // Take-off (eq. 21): the foot's normal force is zero at the last knot, positive before.
  const int last = static_cast<int>(s.trajectory.time.size()) - 1;
  EXPECT_NEAR(s.trajectory.force(1, last), 0.0, 1e-9);
  for (int k = 0; k < last; ++k) EXPECT_GE(s.trajectory.force(1, k), -1e-6);
}

TEST(JumpSolve, WarmStartFromItsOwnSolutionFindsTheSameOptimumFaster) {
  const auto task = test::singleLegMaxHeightTask(15, 5);
  const auto cold = trajopt::solveJump(task);
  ASSERT_TRUE(cold.success());
  trajopt::JumpSolveOptions options;
  options.warm_start = cold.trajectory;
  const auto warm = trajopt::solveJump(task, options);
  ASSERT_TRUE(warm.success());
  EXPECT_NEAR(warm.result.objective, cold.result.objective, 1e-6);
  // The warm start passes the primal point only (no multipliers). At the cold start's barrier
  // (mu_init 0.1 here) IPOPT first pushes that point off the bounds it sits on and takes more
  // iterations than cold; at IpoptOptions::primal_warm_start_mu_init (1e-4) it stays. Measured:
  // cold 14, warm 7, warm at 0.1: 35.
  IpoptOptions pushing;
  pushing.primal_warm_start_mu_init = pushing.mu_init;
  options.nlp_solver = std::make_shared<const IpoptNlpSolver>(pushing);
  const auto pushed = trajopt::solveJump(task, options);
  ASSERT_TRUE(pushed.success());
  EXPECT_LT(warm.result.iterations, cold.result.iterations);
  EXPECT_LT(warm.result.iterations, pushed.result.iterations);
}

// The least-energy jump with the calibrated guide friction (9.126 N on the body's z rail against
// a 10.3 N weight), verified. After the body's apex the legs, swinging in flight, change the
// forces on the body: friction cannot hold it at the reversal, but a few ms later it can while
// its speed sits at zero (Coulomb friction's sliding mode, the sign flipping from step to step).
// The simulator must stick the rail there. It used to crawl at 1e-9 m/s into its step limit
// (200 000 steps, 3.6 s, no CoM apex, status step-failure).
TEST(JumpSolve, CalibratedGuideFrictionFlightSticksAtRestInsteadOfCrawling) {
  TaskFile file =
      loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/single_leg_min_energy.yaml");
  file.task.model.body.coordinates[static_cast<int>(BodyAxis::Z)].friction = 9.126;
  trajopt::JumpSolveOptions options;
  options.solver = file.solver;
  const auto s = trajopt::solveJump(file.task, options);
  ASSERT_TRUE(s.success()) << s.result.message;
  ASSERT_TRUE(s.verification.ran);
  const sim::SimulationResult& run = s.verification.simulation;
  ASSERT_TRUE(run.ok()) << run.message;
  EXPECT_TRUE(std::isfinite(run.bodyApex()));
  EXPECT_TRUE(std::isfinite(run.comApex()));
  int sticks = 0;
  for (const sim::Event& e : run.events) sticks += e.kind == sim::EventKind::Stick;
  EXPECT_GE(sticks, 1);
  EXPECT_LT(run.steps, 20000);
}

TEST(JumpSolve, MultistartKeepsTheBestStart) {
  trajopt::JumpSolveOptions options;
  options.starts = 4;
  options.threads = 2;
  options.verify = false;
  const auto s = trajopt::solveJump(test::singleLegMaxHeightTask(15, 5), options);
  ASSERT_EQ(s.starts.size(), 4u);
  for (const auto& start : s.starts) {
    if (start.status == SolveStatus::Success) {
      EXPECT_GE(start.objective, s.result.objective - 1e-9);
    }
  }
}

TEST(JumpSolve, MultistartInChildProcessesEqualsTheSequentialOne) {
  // Each start in its own process (IPOPT side by side) gives what the same start gives in this
  // process: the same deterministic perturbation, IPOPT and arithmetic, so the same iterations
  // and objective to the last bit; the parent rebuilds each start's trajectory from its x.
  trajopt::JumpSolveOptions options;
  options.starts = 3;
  options.verify = false;
  const auto task = test::singleLegMaxHeightTask(15, 5);
  const auto sequential = trajopt::solveJump(task, options);
  options.processes = 2;
  const auto forked = trajopt::solveJump(task, options);
  ASSERT_EQ(forked.starts.size(), sequential.starts.size());
  for (std::size_t k = 0; k < forked.starts.size(); ++k) {
    EXPECT_EQ(forked.starts[k].status, sequential.starts[k].status) << "start " << k;
    EXPECT_EQ(forked.starts[k].iterations, sequential.starts[k].iterations) << "start " << k;
    EXPECT_EQ(forked.starts[k].objective, sequential.starts[k].objective) << "start " << k;
  }
  EXPECT_EQ(forked.best_start, sequential.best_start);
  EXPECT_EQ(forked.trajectory.body_apex, sequential.trajectory.body_apex);
  EXPECT_EQ(forked.result.lambda.size(), sequential.result.lambda.size());  // multipliers came back
}

TEST(JumpSolve, FailureIsReportedWithTheLastIterate) {
  auto task = test::singleLegMaxHeightTask(15, 5);
  trajopt::JumpSolveOptions options;
  options.solver.max_iterations = 2;
  const auto s = trajopt::solveJump(task, options);
  EXPECT_FALSE(s.success());
  EXPECT_EQ(s.result.status, SolveStatus::IterationLimit);
  EXPECT_EQ(s.trajectory.time.size(), 15);
}

/// The biped's example task with the trapezoid at `knots` (the example itself uses
/// Hermite-Simpson at N = 30; the convergence test below measures the trapezoid).
trajopt::JumpTask bipedFlatTrapezoidalTask(int knots) {
  TaskFile file =
      loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/biped_vertical_flat.yaml");
  file.task.knots = knots;
  file.task.scheme = trajopt::Scheme::Trapezoidal;
  return file.task;
}

TEST(JumpSolveMultiLeg, BipedConvergesWithItsBodyStartingLevel) {
  // The floating body pitches (alpha free): held level at the first knot, the NLP converges to
  // the strict tolerance (free, IPOPT drifted along alpha + c, hips - c for thousands of
  // iterations and stopped at the acceptable level at best).
  const auto s = trajopt::solveJump(bipedFlatTrapezoidalTask(15));
  ASSERT_EQ(s.result.status, SolveStatus::Success) << s.result.message;
  EXPECT_LT(s.result.iterations, 500);
  EXPECT_EQ(s.trajectory.q(2, 0), 0.0);
  // Measured 1.3132 m; the trapezoid's confirmed N = 60 optimum is 1.3934 m (simulated
  // 1.3965 m): the N = 15 trapezoid under-predicts by 5.8 %, more than the single leg's 3.2 %
  // (the biped's last interval unloads two feet). 7 % below the N = 60 figure fails a plan that
  // lost the second leg's push.
  EXPECT_NEAR(s.trajectory.com_apex, 1.3934, 0.07 * 1.3934);
}

// Solves of 2-10 s each in Release: the suite's name ends in "Long", which labels it "long"
// (tests/CMakeLists.txt): the sanitized stage skips it.
/// Solves an example (Hermite-Simpson, N = 30) and checks its open-loop simulation.
void expectExampleConfirmedBySimulation(const char* name) {
  TaskFile file =
      loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + name + ".yaml");
  ASSERT_EQ(file.task.scheme, trajopt::Scheme::HermiteSimpson) << name;
  // The task file's solver options (mu_strategy, tolerance, starts), as `jumpopt solve` runs it:
  // with IPOPT's defaults instead the biped and the quadruped reached other optima than the CLI.
  const auto s = trajopt::solveJump(file.task, solveOptions(file));
  ASSERT_EQ(s.result.status, SolveStatus::Success) << name << ": " << s.result.message;
  const auto& v = s.verification;
  ASSERT_TRUE(v.ran) << name;
  ASSERT_TRUE(v.simulation.ok()) << name << ": " << v.simulation.message;
  EXPECT_NEAR(v.predicted_apex, v.simulated_apex, 5e-4 * v.simulated_apex) << name;
  // All feet leave within a millisecond of the planned take-off: the stance is the plan's.
  EXPECT_NEAR(v.simulated_stance, s.trajectory.duration, 1e-3) << name;
}

TEST(JumpSolveMultiLegLong, ExampleTasksAreConfirmedBySimulation) {
  // The shipped multi-foot examples, each simulated open loop. Measured prediction errors are at
  // most 0.001 % (README, "Other robots"); Hermite-Simpson at N = 30 gives 0.003 % on the single
  // leg. 0.05 % separates it from the trapezoid at N = 60 (0.13 to 0.22 % on the same robots),
  // with room for the feet unloading a fraction of a millisecond apart. The quadruped on the
  // slope, not yet confirmed with its knees above the ground (below), is the case the trapezoid
  // does not confirm (its front feet lift 0.05 ms apart and one touches down again outside the
  // cone).
  for (const char* name : {"biped_vertical_flat", "biped_vertical_slope10",
                           "two_dof_leg_vertical_flat", "two_dof_leg_vertical_slope10"})
    expectExampleConfirmedBySimulation(name);
}

TEST(JumpSolveMultiLegLong, DISABLED_QuadrupedExamplesAreConfirmedBySimulation) {
  // Not yet: their plans stand front_b_knee 145 mm (flat) and 186 mm (10°) inside the ground (a
  // knee bends one way, and the b feet stand behind their hips), which the simulator reports at
  // t = 0. With ground.joint_clearance the flat variants tried (the body starting 20 cm up, the b
  // feet under their hips) did not converge in 5-9 min of CPU.
  for (const char* name : {"quadruped_vertical_flat", "quadruped_vertical_slope10"})
    expectExampleConfirmedBySimulation(name);
}

TEST(JumpSolveMultiLegLong, FlatTwoDofPlanNeedsTheMotorsBrakingAndJumpsHigherPlanningWithIt) {
  // The flat two-DOF plan (Hermite-Simpson, N = 30) takes off with its knee braking at 1.3 N m at
  // -78.7 rad/s, 1 % under its no-load speed, on eq. (17)'s mirrored edge. Simulated motors
  // that brake only along that mirrored curve lose the torque as the knee passes the no-load
  // speed just after T: the normal force, zero at T, rises again and the foot slips (7 N normal,
  // -5.6 N tangential). Braking up to the current limit (the default) keeps it, and the foot
  // leaves at T.
  TaskFile file = loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) +
                               "/examples/tasks/two_dof_leg_vertical_flat.yaml");
  trajopt::JumpSolveOptions options;
  options.solver = file.solver;
  const auto paper = trajopt::solveJump(file.task, options);
  ASSERT_EQ(paper.result.status, SolveStatus::Success) << paper.result.message;
  for (const auto& joint : file.task.model.joints) {
    if (joint.motor) {
      ASSERT_EQ(joint.motor->braking, MotorBraking::CurrentLimit);
    }
  }
  ASSERT_TRUE(paper.verification.simulation.ok()) << paper.verification.simulation.message;
  EXPECT_NEAR(paper.verification.simulated_stance, paper.trajectory.duration, 1e-6);

  trajopt::JumpTask mirrored = file.task;
  for (auto& joint : mirrored.model.joints)
    if (joint.motor) joint.motor->braking = MotorBraking::Mirrored;
  const trajopt::Verification v = trajopt::verifyBySimulation(mirrored, paper.trajectory);
  ASSERT_TRUE(v.ran);
  EXPECT_FALSE(v.simulation.ok());
  EXPECT_NE(v.simulation.message.find("friction cone"), std::string::npos) << v.simulation.message;

  // motor_envelope: robot drops eq. (17)'s mirrored rows for motors that brake up to their
  // current limit. The plan then brakes its knee harder at take-off (measured: 2.6965 m against
  // 2.6745 m) and the simulation still confirms it.
  file.task.motor_envelope = trajopt::MotorEnvelope::Robot;
  const auto robot = trajopt::solveJump(file.task, options);
  ASSERT_EQ(robot.result.status, SolveStatus::Success) << robot.result.message;
  // A relaxation: higher, by more than the solver's tolerance.
  EXPECT_GT(robot.verification.predicted_apex, paper.verification.predicted_apex + 1e-3);
  ASSERT_TRUE(robot.verification.simulation.ok()) << robot.verification.simulation.message;
  EXPECT_NEAR(robot.verification.predicted_apex, robot.verification.simulated_apex,
              5e-4 * robot.verification.simulated_apex);
  // It uses what it gained: some knot brakes beyond the mirrored row |τ − γ b θ̇| ≤ b ω_max.
  const Model& model = file.task.model;
  double beyond = -1e9;
  for (int a = 0; a < model.actuatorCount(); ++a) {
    const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
    const Motor& m = *joint.motor;
    const double b = m.jointTorqueLimit() / (m.omega_max - m.omega_c);
    for (int k = 0; k < robot.trajectory.tau.cols(); ++k) {
      const double row =
          robot.trajectory.tau(a, k) - m.gear_ratio * b * robot.trajectory.qd(joint.index, k);
      beyond = std::max(beyond, std::abs(row) - b * m.omega_max);
    }
  }
  EXPECT_GT(beyond, 0.1);  // [N m]
}

TEST(JumpSolveCli, WritesTheSolutionAndExitsZero) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "jumpopt_test_solve_cli";
  std::filesystem::remove_all(dir);
  const std::string command = std::string(JUMPOPT_CLI) + " solve " + JUMPOPT_SOURCE_DIR +
                              "/examples/tasks/single_leg_max_height.yaml --no-report -o " +
                              dir.string() + " > " + (dir.string() + ".log") + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  for (const char* f :
       {"solution.json", "knots.csv", "torque.csv", "simulation.json", "robot.yaml"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::ifstream log(dir.string() + ".log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("predicted vs simulated"), std::string::npos) << text;
  {
    // --scheme: the midpoints' file and the scheme recorded in solution.json.
    const std::filesystem::path hs = dir.string() + "_hs";
    std::filesystem::remove_all(hs);
    const std::string run =
        std::string(JUMPOPT_CLI) + " solve " + JUMPOPT_SOURCE_DIR +
        "/examples/tasks/single_leg_max_height.yaml --scheme hermite_simpson --no-verify "
        "--no-report -o " +
        hs.string() + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(run.c_str()), 0);
    EXPECT_TRUE(std::filesystem::exists(hs / "midpoints.csv"));
    std::ifstream json(hs / "solution.json");
    const std::string solution((std::istreambuf_iterator<char>(json)),
                               std::istreambuf_iterator<char>());
    EXPECT_NE(solution.find("\"scheme\": \"hermite_simpson\""), std::string::npos);
    EXPECT_NE(solution.find("\"midpoints\""), std::string::npos);
    const std::string wrong =
        std::string(JUMPOPT_CLI) + " solve " + JUMPOPT_SOURCE_DIR +
        "/examples/tasks/single_leg_max_height.yaml --scheme simpson > /dev/null 2>&1";
    EXPECT_EQ(WEXITSTATUS(std::system(wrong.c_str())), 1);
  }
  const std::string bad = std::string(JUMPOPT_CLI) + " solve /nonexistent.yaml > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 1);
}

TEST(JumpSolveCli, BadOptionsAndTaskErrorsNameTheirSource) {
  // Each was accepted and silently ignored (exit 0), or, for --friction -1, solved a wrong task;
  // --knots 100000 built a 4 GB problem. The ranges are the task file's.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "jumpopt_test_solve_cli_ranges";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--knots 0", "--knots: expected a whole number from 2 to 2000, got 0"},
      {"--knots 100000", "--knots: expected a whole number from 2 to 2000, got 100000"},
      {"--order -1", "--order: expected a whole number from 0 to 2000, got -1"},
      {"--starts 0", "--starts: expected a whole number from 1 to 10000, got 0"},
      {"--print-level 99", "--print-level: expected a whole number from 0 to 12, got 99"},
      {"--processes -1", "--processes: expected a whole number from 0 to 1024, got -1"},
      {"--threads -1 --processes 1", "--threads: expected a whole number from 0 to 1024, got -1"},
      {"--friction -1", "--friction: guide_friction: expected d_f >= 0 [N], got -1"},
      {"--friction nan", "--friction: guide_friction: expected a finite value"},
  };
  for (const auto& [option, message] : cases) {
    const std::filesystem::path log = dir / "log";
    const std::string command = std::string(JUMPOPT_CLI) + " solve " + JUMPOPT_SOURCE_DIR +
                                "/examples/tasks/single_leg_max_height.yaml " + option +
                                " --no-report -o " + (dir / "out").string() + " > " + log.string() +
                                " 2>&1";
    EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 1) << option;
    std::ifstream in(log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find(message), std::string::npos) << option << ": " << text;
    EXPECT_FALSE(std::filesystem::exists(dir / "out" / "solution.json")) << option;
  }
  // A check of the task against its robot names the task file too.
  const std::filesystem::path gait = dir / "gait_on_guides.yaml";
  std::ofstream(gait) << "robot: " << JUMPOPT_SOURCE_DIR
                      << "/robots/single_dof_leg.yaml\ngait: {desired_velocity: -1}\n";
  const std::string command = std::string(JUMPOPT_CLI) + " solve " + gait.string() + " -o " +
                              (dir / "out").string() + " > " + (dir / "log").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 1);
  std::ifstream in(dir / "log");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(gait.string() + ": gait: a gait needs the body's x and z free"),
            std::string::npos)
      << text;
  std::filesystem::remove_all(dir);
}

TEST(JumpSolveCli, DesignTaskWritesTheOptimizedRobotThatSimulateRuns) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "jumpopt_test_solve_design";
  std::filesystem::remove_all(dir);
  const std::string log = dir.string() + ".log";
  const std::string command = std::string(JUMPOPT_CLI) + " solve " + JUMPOPT_SOURCE_DIR +
                              "/examples/tasks/single_leg_design.yaml --no-report -o " +
                              dir.string() + " > " + log + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("gamma       "), std::string::npos) << text;
  EXPECT_NE(text.find("(femur, optimized)"), std::string::npos) << text;
  // The written robot has the optimized design: within the task's bounds, and not the file's
  // (the optimum moves every one of the three, measured: γ and the tibia to their upper bounds).
  const Model robot = loadRobotFile((dir / "robot.yaml").string());
  const double gear = robot.joints[0].motor->gear_ratio;
  EXPECT_GE(gear, 16.8);
  EXPECT_LE(gear, 31.2);
  EXPECT_NE(gear, 24.0);
  for (const auto& joint : robot.joints) {
    EXPECT_GE(joint.link.length, 0.14 - 1e-9);
    EXPECT_LE(joint.link.length, 0.26 + 1e-9);
    EXPECT_NE(joint.link.length, 0.2);
  }
  EXPECT_DOUBLE_EQ(robot.joints[1].position.x(),
                   robot.joints[0].link.length);  // the knee at the femur's end
  EXPECT_DOUBLE_EQ(robot.feet[0].position.x(),
                   robot.joints[1].link.length);  // the foot at the tibia's end
  const std::string simulate = std::string(JUMPOPT_CLI) + " simulate " +
                               (dir / "robot.yaml").string() +
                               " --torque max --until takeoff --no-report -o " +
                               (dir / "sim").string() + " > /dev/null 2>&1";
  EXPECT_EQ(std::system(simulate.c_str()), 0);
}

// The process pool of the multistart: every start's result comes back, and a start whose process
// throws or dies is a failed start with the reason, not a lost or hung multistart.
SolveResult solvedAt(int start) {
  SolveResult r;
  r.status = SolveStatus::Success;
  r.iterations = 10 + start;
  r.message = "start " + std::to_string(start);
  r.x = Eigen::VectorXd::Constant(3, 0.5 + start);
  r.lambda = Eigen::VectorXd::LinSpaced(4, 0.0, 1.0 * start);
  r.objective = -2.0 - start;
  return r;
}

TEST(StartProcesses, EveryStartComesBackWhateverItsProcessDid) {
  // Two at a time over five starts: start 1 aborts (SIGABRT), start 3 throws.
  const auto results =
      jumpopt::trajopt::detail::solveInChildProcesses(5, 2, [](int start) -> SolveResult {
        if (start == 1) std::abort();
        if (start == 3) throw std::runtime_error("the guess was not finite");
        return solvedAt(start);
      });
  ASSERT_EQ(results.size(), 5u);
  for (int start : {0, 2, 4}) {
    const SolveResult expected = solvedAt(start);
    EXPECT_EQ(results[start].status, SolveStatus::Success) << start;
    EXPECT_EQ(results[start].iterations, expected.iterations);
    EXPECT_EQ(results[start].message, expected.message);
    EXPECT_EQ(results[start].x, expected.x);  // bit for bit through the pipe
    EXPECT_EQ(results[start].lambda, expected.lambda);
    EXPECT_EQ(results[start].objective, expected.objective);
  }
  EXPECT_EQ(results[1].status, SolveStatus::InternalError);
  EXPECT_NE(results[1].message.find("signal 6"), std::string::npos) << results[1].message;
  EXPECT_EQ(results[3].status, SolveStatus::InternalError);
  EXPECT_NE(results[3].message.find("the guess was not finite"), std::string::npos)
      << results[3].message;
}

TEST(StartProcesses, TheWireCarriesEveryDoubleExactly) {
  // The pool's message for a SolveResult is JSON: the shortest text of each double reads back to
  // it bit for bit, and the numbers JSON has no text for (NaN, infinities) come back too.
  SolveResult r = solvedAt(2);
  r.x = Eigen::VectorXd(5);
  r.x << 1.0 / 3, -0.0, 5e-324, 1.7976931348623157e308, 0.1 + 0.2;
  r.objective = std::numeric_limits<double>::quiet_NaN();
  r.constraint_violation = std::numeric_limits<double>::infinity();
  r.best.objective = -std::numeric_limits<double>::infinity();
  r.message = "quotes \" and a newline\n";
  const SolveResult back =
      jumpopt::trajopt::detail::decodeSolveResult(jumpopt::trajopt::detail::encodeSolveResult(r));
  ASSERT_EQ(back.x.size(), 5);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(std::memcmp(&back.x[i], &r.x[i], sizeof(double)), 0) << i;
  EXPECT_TRUE(std::isnan(back.objective));
  EXPECT_EQ(back.constraint_violation, std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.best.objective, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.message, r.message);
  EXPECT_EQ(back.lambda, r.lambda);
  EXPECT_EQ(back.status, r.status);
}

}  // namespace
}  // namespace jumpopt
