// Minimum-energy jumps (paper Sec. IV-C): the smooth energy equals the paper's eq. (13) at the
// solution, the paper's non-smooth form reaches the same minimum, the simulator confirms it.
#include <gtest/gtest.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "single_leg_task.hpp"

namespace jumpopt {
namespace {

/// The paper's Sec. IV-C task at one goal height: p = 8.09 cm and z[1] = 3.00 cm held, T free.
trajopt::JumpTask minimumEnergyTask(double goal, trajopt::EnergyModel model) {
  auto task = test::singleLegMaxHeightTask(30, 5);
  task.objective = {0.0, 0.0, 1.0};
  task.energy_model = model;
  task.goal_height = goal;
  task.foot_x = {{0.0809, 0.0, 0.0, false}};
  task.initial_body_height = {0.03, 0.03, 0.03, false};
  task.duration = {0.1, 0.03, 0.4, true};
  return task;
}

trajopt::JumpSolveOptions looseOptions() {
  // The energy's valley is flat: at tol 1e-8 IPOPT creeps for 300 iterations to gain 0.02 %.
  trajopt::JumpSolveOptions options;
  options.solver.tolerance = 1e-6;
  return options;
}

TEST(JumpEnergy, SmoothEnergyIsThePapersAtTheSolutionAndTheSimulatorAgrees) {
  const auto s = trajopt::solveJump(minimumEnergyTask(0.8, trajopt::EnergyModel::Mechanical), looseOptions());
  ASSERT_TRUE(s.success()) << s.result.message;
  // The objective is Σ w Δt (P⁺ + P⁻); eq. (13) is Σ w Δt |τ θ̇| from the same knots. At a minimum
  // one of P⁺, P⁻ is zero at each knot, so the two agree to the solver's tolerance.
  EXPECT_NEAR(s.result.objective, s.trajectory.energy, 1e-5 * s.trajectory.energy);
  EXPECT_NEAR(s.trajectory.body_apex, 0.8, 1e-6);
  ASSERT_TRUE(s.verification.ran);
  ASSERT_TRUE(s.verification.simulation.ok()) << s.verification.simulation.message;
  // Issue 5's acceptance: each point's energy confirmed by simulating its torque within 1 %.
  EXPECT_NEAR(s.verification.simulated_energy, s.trajectory.energy, 0.01 * s.trajectory.energy);
  EXPECT_NEAR(s.verification.simulated_apex, 0.8, 0.005 * 0.8);
}

TEST(JumpEnergy, PapersNonSmoothFormReachesTheSameMinimum) {
  const auto smooth = trajopt::solveJump(minimumEnergyTask(0.8, trajopt::EnergyModel::Mechanical), looseOptions());
  // The non-smooth form is why the smooth one is the default: IPOPT only gets through its kinks
  // with MUMPS's own scaling of the KKT matrices (off by default; with it off this solve hits
  // the iteration limit at 6.901 J).
  trajopt::JumpSolveOptions paper_options = looseOptions();
  paper_options.solver.linear_solver_scaling = true;
  const auto paper = trajopt::solveJump(minimumEnergyTask(0.8, trajopt::EnergyModel::MechanicalPaper), paper_options);
  ASSERT_TRUE(smooth.success());
  ASSERT_TRUE(paper.success());
  EXPECT_NEAR(paper.trajectory.energy, smooth.trajectory.energy, 0.002 * smooth.trajectory.energy);
}

TEST(JumpEnergy, ElectricalEnergyAddsTheCopperLoss) {
  auto task = minimumEnergyTask(0.8, trajopt::EnergyModel::Electrical);
  EXPECT_THROW(trajopt::JumpProblem{task}, InputError);  // the shipped motor has no constants
  // An assumed motor: k_t = 0.03 N m/A, R = 0.5 ohm (about the paper's stall torque at 14 A).
  task.model.joints[0].motor->torque_constant = 0.03;
  task.model.joints[0].motor->resistance = 0.5;
  const auto s = trajopt::solveJump(task, looseOptions());
  ASSERT_TRUE(s.success()) << s.result.message;
  EXPECT_NEAR(s.result.objective, s.trajectory.electrical_energy, 1e-4 * s.result.objective);
  EXPECT_GT(s.trajectory.electrical_energy, s.trajectory.energy);
}

TEST(JumpEnergy, MoreHeightCostsMoreEnergy) {
  double previous = 0.0;
  for (double goal : {0.4, 0.6, 0.8}) {
    const auto s = trajopt::solveJump(minimumEnergyTask(goal, trajopt::EnergyModel::Mechanical), looseOptions());
    ASSERT_TRUE(s.success()) << goal;
    EXPECT_GT(s.trajectory.energy, previous) << goal;
    previous = s.trajectory.energy;
  }
}

}  // namespace
}  // namespace jumpopt
