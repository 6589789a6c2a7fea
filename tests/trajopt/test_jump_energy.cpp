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
  const auto s =
      trajopt::solveJump(minimumEnergyTask(0.8, trajopt::EnergyModel::Mechanical), looseOptions());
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

// The tie-break ε Σ c² (JumpTask::torque_regularization) at the shipped N = 60: the objective is
// the energy plus ε Σ c², the energy stays within 0.1 % of the untied minimum (over the shipped
// sweep it moved by −0.005 % to +0.065 %: the valley is flat), the coefficients shrink, and the
// simulator still confirms the energy within 1 %.
TEST(JumpEnergy, TorqueRegularizationIsATieBreakThatCostsAlmostNoEnergy) {
  auto task = minimumEnergyTask(0.8, trajopt::EnergyModel::Mechanical);
  task.knots = 60;
  const auto untied = trajopt::solveJump(task, looseOptions());
  task.torque_regularization = 1e-6;
  const auto tied = trajopt::solveJump(task, looseOptions());
  ASSERT_TRUE(untied.success()) << untied.result.message;
  ASSERT_TRUE(tied.success()) << tied.result.message;
  const double norm = tied.trajectory.tau_coefficients.squaredNorm();
  // The objective's smooth energy (Σ P⁺ + P⁻) exceeds eq. (13) by up to 1e-5 of it at this
  // tolerance (the first test), the rest is ε Σ c².
  EXPECT_NEAR(tied.result.objective - tied.trajectory.energy, 1e-6 * norm,
              1e-5 * tied.trajectory.energy);
  EXPECT_NEAR(tied.trajectory.energy, untied.trajectory.energy, 1e-3 * untied.trajectory.energy);
  EXPECT_LT(norm, untied.trajectory.tau_coefficients.squaredNorm());
  ASSERT_TRUE(tied.verification.ran);
  EXPECT_NEAR(tied.verification.simulated_energy, tied.trajectory.energy,
              0.01 * tied.trajectory.energy);
}

TEST(JumpEnergy, PapersNonSmoothFormReachesTheSameMinimum) {
  const auto smooth =
      trajopt::solveJump(minimumEnergyTask(0.8, trajopt::EnergyModel::Mechanical), looseOptions());
  // The non-smooth form is why the smooth one is the default: IPOPT only gets through its kinks
  // with MUMPS's own scaling of the KKT matrices (off by default; with it off this solve hits
  // the iteration limit at 6.901 J).
  trajopt::JumpSolveOptions paper_options = looseOptions();
  IpoptOptions scaled;
  scaled.linear_solver_scaling = true;
  paper_options.nlp_solver = std::make_shared<const IpoptNlpSolver>(scaled);
  const auto paper =
      trajopt::solveJump(minimumEnergyTask(0.8, trajopt::EnergyModel::MechanicalPaper),
                         paper_options);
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
    const auto s = trajopt::solveJump(minimumEnergyTask(goal, trajopt::EnergyModel::Mechanical),
                                      looseOptions());
    ASSERT_TRUE(s.success()) << goal;
    EXPECT_GT(s.trajectory.energy, previous) << goal;
    previous = s.trajectory.energy;
  }
}

TEST(JumpEnergy, CostOfTransportObjectiveFindsTheMostEfficientHeight) {
  // Eq. (29) minimized directly, h_max free, with the calibrated guide friction (where η has an
  // interior minimum, about 0.5 m): its optimum must be no worse than the least-energy jumps to
  // the heights around it, each of which is a feasible point of the η problem, and its height must
  // lie between them. Tolerance: both are IPOPT optima at tol 1e-6 on a flat valley (η differs by
  // 0.2 % over ±5 cm), so 1e-4 relative.
  auto task = minimumEnergyTask(0.5, trajopt::EnergyModel::Mechanical);
  task.goal_height.reset();
  task.objective = {0.0, 0.0, 0.0, 1.0};
  task.model.body.coordinates[1].friction = 9.126;
  const auto best = trajopt::solveJump(task, looseOptions());
  ASSERT_TRUE(best.success()) << best.result.message;
  const double total_weight = task.model.totalMass() * task.model.gravity;
  const double z1 = best.trajectory.q(task.model.bodyIndex(BodyAxis::Z), 0);
  const double eta = best.trajectory.energy / (total_weight * (best.trajectory.body_apex - z1));
  // The objective is eq. (29) of the result, up to P⁺ + P⁻ = |τ θ̇| and h = h_max holding to the
  // solver's tolerance (1e-6), as in SmoothEnergyIsThePapersAtTheSolution.
  EXPECT_NEAR(best.result.objective, eta, 1e-5 * eta);
  EXPECT_GT(best.trajectory.body_apex, 0.40);
  EXPECT_LT(best.trajectory.body_apex, 0.60);
  for (double h : {best.trajectory.body_apex - 0.05, best.trajectory.body_apex + 0.05}) {
    auto fixed = minimumEnergyTask(h, trajopt::EnergyModel::Mechanical);
    fixed.model.body.coordinates[1].friction = 9.126;
    trajopt::JumpSolveOptions options = looseOptions();
    options.warm_start = best.trajectory;
    options.verify = false;
    const auto s = trajopt::solveJump(fixed, options);
    ASSERT_TRUE(s.success()) << "h = " << h << ": " << s.result.message;
    const double eta_h = s.trajectory.energy / (total_weight * (h - z1));
    EXPECT_LE(eta, eta_h * (1 + 1e-4)) << "h = " << h;
  }
  // The simulator confirms the energy and the height, as for the fixed-height jumps.
  ASSERT_TRUE(best.verification.ran);
  EXPECT_NEAR(best.verification.simulated_energy, best.trajectory.energy,
              0.01 * best.trajectory.energy);
  EXPECT_NEAR(best.verification.simulated_apex, best.trajectory.body_apex,
              0.005 * best.trajectory.body_apex);
}

}  // namespace
}  // namespace jumpopt
