// The jumping NLP against problems whose optimum is known by hand (issue 4): a point mass on a
// light leg, for which the work–energy theorem gives the minimum energy to reach a height and the
// maximum height a torque-limited motor can give within its joint range.
//
// The robot. A body of mass M whose x and pitch are fixed (only z moves); at the body point an
// actuated hip, a femur of length l, a passive knee, a tibia of length l and the foot at its end,
// on a rail that holds the foot's x under the hip (as the paper's single-DOF leg). In stance
// (foot x = 0 and z = 0) the knee angle is θ2 = π − 2 θ1 and z = 2 l sin θ1: one degree of freedom.
// The femur's mass m sits at the hip (it moves with the body), the tibia's at the foot (at rest in
// stance); both links have a small inertia I about their centres. The stance energy is then
//   E = ½ M' ż² + M' g z + ½ I θ̇1² + ½ I (θ̇1 + θ̇2)² + const,   M' = M + m,
// with θ̇1 + θ̇2 = −θ̇1. Nothing else does work: x is fixed, the foot is at rest, the knee is
// passive, no friction. So dE/dt = τ θ̇1 (τ the hip torque), and the NLP's body apex (eq. 11,
// z + ż² / 2g at take-off) is
//   z_apex = (E(T) − I θ̇1(T)² − const) / (M' g).                                          (1)
// The motor's speed–torque limits are pushed far away (ω_c = 1e5 rad/s), so only |τ| ≤ τ̄ binds.
//
// (A) Minimum energy to reach z_apex = h from rest at z0 (z[1] held). From (1),
//   ∫ |τ θ̇1| dt ≥ ∫ τ θ̇1 dt = E(T) − E(0) = M' g (h − z0) + I θ̇1(T)² ≥ M' g (h − z0) =: E*,
// and any push with τ θ̇1 ≥ 0 whose torque fades to zero at take-off (the light leg needs
// τ(T) ≈ 0 to have zero contact force) reaches E* up to I θ̇1(T)². That term is below
// I (ż / (2 l cos θ1))² ≤ 1e-6 · (2.2 / 0.25)² ≈ 8e-5 J (ż ≤ √(2 g (h − z0)), θ1 ≤ 0.9), 3e-5 of E*.
//
// (B) Maximum apex with θ1 ∈ [θ0, θ_hi] (the hip's range; z[k] ≥ z0 keeps θ1 ≥ θ0 too). At the last
// instant θ̇1 turns positive the leg is at rest at some θb ≥ θ0 (one degree of freedom), so after it
// the motor adds at most τ̄ (θ_hi − θb), and z_apex ≤ z(θb) + τ̄ (θ_hi − θb) / (M' g). Since τ̄
// exceeds the static torque M' g · 2 l cos θ1 everywhere in the range, this is largest at θb = θ0:
//   z_apex ≤ z0 + τ̄ (θ_hi − θ0) / (M' g) =: z*,
// approached by τ = τ̄ over the whole stroke. The light leg's take-off needs τ(T) ≈ 0, so the NLP's
// torque drops from τ̄ to ~0 over the last interval and misses about half the work of that
// interval: its optimum is z* − ½ τ̄ (θ1[N] − θ1[N−1]) / (M' g), a first-order term in Δt that we
// compute from the solution and add back.
//
// Tolerances. Both the defects (trapezoid) and the energy (trapezoid over the knots) are second-
// order rules, the contact's drift off h(q) = p in this transcription (held at the first knot, at
// acceleration level after it) is O(Δt²), and so is the open-loop simulation's difference to them:
// the remaining error is
// c (Δt/T)² with c of order one, (Δt/T)² = 1/225 at N = 16 and 1/900 at N = 31. We allow 2 (Δt/T)²
// relative, and check on the two grids that the error is the discretization's: it falls at
// second order, and Richardson's extrapolation Δt → 0 of the two lands on the exact value (to half
// the N = 31 error; the extrapolation leaves O(Δt³) plus the 3e-5 of I θ̇1² above).
//
// The transcription is the task's default (AccelerationLevel). With Transcription::Consistent the
// minimum energy of (A) comes out below the bound E*, by 0.39 % at N = 16 and 0.19 % at N = 31
// (first order in Δt, with T at its upper bound 0.4 s at N = 31), and the simulation of its torque
// reaches h with 1.5–1.7 % more energy than the NLP reports. The defects' projection slacks, which
// move q and q̇ along Jᵀ without the motor's work, are the likely cause; not asserted here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kBodyMass = 1.0;        // M [kg]
constexpr double kLinkMass = 1e-3;       // m [kg]
constexpr double kLinkInertia = 1e-6;    // I [kg m²]
constexpr double kLength = 0.2;          // l [m]
constexpr double kTorque = 8.0;          // τ̄ [N m]; the static torque is at most 3.4 N m
constexpr double kStartAngle = kPi / 6;  // θ0: z0 = 2 l sin θ0 = 0.2 m
constexpr double kUpperAngle = 0.9;      // θ_hi [rad], away from the stretched leg at π/2
constexpr double kGoal = 0.45;           // h [m], above the stance's reach 2 l sin θ_hi = 0.31 m
constexpr double kGravity = 9.81;
constexpr double kMovingMass = kBodyMass + kLinkMass;  // M'

double startHeight() { return 2 * kLength * std::sin(kStartAngle); }

Model pointMassLeg() {
  Model model;
  model.name = "point_mass_leg";
  model.gravity = kGravity;
  model.body.mass = kBodyMass;
  model.body.inertia = 1e-3;
  model.body.coordinates[0] = {CoordinateMode::Fixed, 0.0, 0.0};
  model.body.coordinates[1] = {CoordinateMode::Free, 0.0, 0.0};
  model.body.coordinates[2] = {CoordinateMode::Fixed, 0.0, 0.0};
  Joint<double> hip;
  hip.name = "hip";
  hip.motor = Motor{1.0, kTorque, 1e5, 2e5};
  hip.lower_limit = 0.2;
  hip.upper_limit = kUpperAngle;
  hip.link = {"femur", kLinkMass, kLength, Vec2<double>(0.0, 0.0), kLinkInertia};
  Joint<double> knee;
  knee.name = "knee";
  knee.parent_frame = 1;
  knee.position = Vec2<double>(kLength, 0.0);
  knee.link = {"tibia", kLinkMass, kLength, Vec2<double>(kLength, 0.0), kLinkInertia};
  model.joints = {hip, knee};
  Foot<double> foot;
  foot.name = "foot";
  foot.frame = 2;
  foot.position = Vec2<double>(kLength, 0.0);
  foot.rail = FootRail{BodyAxis::X, 0.0};
  model.feet = {foot};
  model.finalize();
  return model;
}

constexpr int kCoarse = 16;
constexpr int kFine = 31;

/// One torque value per knot (S = N − 1), so the NLP can shape the push freely.
trajopt::JumpTask pointMassTask(int knots) {
  trajopt::JumpTask task;
  task.name = "point_mass_leg";
  task.model = pointMassLeg();
  task.stance_feet = {0};
  task.knots = knots;
  task.order = knots - 1;
  task.foot_x = {{0.0, 0.0, 0.0, false}};
  const double z0 = startHeight();
  task.initial_body_height = {z0, z0, z0, false};
  task.seed_posture = DofVector<double>::Zero(3);
  task.seed_posture << z0, kStartAngle, kPi - 2 * kStartAngle;
  task.duration = {0.15, 0.05, 0.4, true};
  return task;
}

/// Solutions are shared by the tests (the four solves take about 2 s together).
const trajopt::JumpSolution& minimumEnergy(int knots) {
  static std::map<int, trajopt::JumpSolution> cache;
  if (auto it = cache.find(knots); it != cache.end()) return it->second;
  auto task = pointMassTask(knots);
  task.objective = {0.0, 0.0, 1.0};
  task.goal_height = kGoal;
  trajopt::JumpSolveOptions options;
  // From the default guess the fine grid takes 430 iterations, from the coarse solution 26 (to
  // the same optimum: the energy agrees to 1e-8).
  if (knots > kCoarse) options.warm_start = minimumEnergy(kCoarse).trajectory;
  return cache.emplace(knots, trajopt::solveJump(task, options)).first->second;
}

const trajopt::JumpSolution& maximumHeight(int knots) {
  static std::map<int, trajopt::JumpSolution> cache;
  if (auto it = cache.find(knots); it != cache.end()) return it->second;
  auto task = pointMassTask(knots);
  task.objective = {1.0, 0.0, 0.0};
  trajopt::JumpSolveOptions options;
  // The default guess is a simulated push at full torque, which straightens the leg past θ_hi into
  // the rail's singular posture; the minimum-energy solution is a push inside the range.
  options.warm_start = minimumEnergy(knots).trajectory;
  return cache.emplace(knots, trajopt::solveJump(task, options)).first->second;
}

double step(const trajopt::JumpSolution& s) {
  return s.trajectory.duration / (s.trajectory.time.size() - 1);
}

/// Richardson's extrapolation to Δt → 0 of a quantity with error c Δt², from two grids.
double extrapolate(double coarse, double coarse_step, double fine, double fine_step) {
  const double r2 = (coarse_step / fine_step) * (coarse_step / fine_step);
  return (r2 * fine - coarse) / (r2 - 1.0);
}

double allowed(int knots) { return 2.0 / ((knots - 1.0) * (knots - 1.0)); }

TEST(KnownOptimum, MinimumEnergyToReachAHeightIsTheWorkAgainstGravity) {
  const double exact = kMovingMass * kGravity * (kGoal - startHeight());  // E* = 2.4550 J
  for (int knots : {kCoarse, kFine}) {
    const auto& s = minimumEnergy(knots);
    ASSERT_TRUE(s.success()) << knots << ": " << s.result.message;
    const auto& t = s.trajectory;
    EXPECT_NEAR(t.body_apex, kGoal, 1e-7) << knots;
    // No negative work before take-off (P⁻ = 0 to the solver's tolerance, against a peak power of
    // 37 W). At take-off the knee must hold the foot's 1 g off the ground: τ(T) = −2.4e-3 N m, a
    // negative power at the last knot whose share of the energy is ½ Δt |τ θ̇| ≈ 7e-5 J.
    for (int k = 0; k + 1 < knots; ++k)
      EXPECT_GT(t.tau(0, k) * t.qd(1, k), -1e-5) << knots << " knot " << k;
    EXPECT_NEAR(t.energy, exact, allowed(knots) * exact) << knots;
    // The knot torques, simulated open-loop, lift the body to h with that energy.
    ASSERT_TRUE(s.verification.ran && s.verification.simulation.ok())
        << s.verification.simulation.message;
    EXPECT_NEAR(s.verification.simulated_apex, kGoal, allowed(knots) * kGoal) << knots;
    EXPECT_NEAR(s.verification.simulated_energy, t.energy, allowed(knots) * exact) << knots;
  }
  const auto& coarse = minimumEnergy(kCoarse);
  const auto& fine = minimumEnergy(kFine);
  const double coarse_error = coarse.trajectory.energy - exact;
  const double fine_error = fine.trajectory.energy - exact;
  // Second order: halving Δt cuts the error by about 4 (at least 2.5 asked).
  EXPECT_LT(std::abs(fine_error), std::abs(coarse_error) / 2.5);
  const double limit =
      extrapolate(coarse.trajectory.energy, step(coarse), fine.trajectory.energy, step(fine));
  EXPECT_NEAR(limit, exact, std::abs(fine_error) / 2.0);
  std::printf(
      "minimum energy: E* %.6f J, relative error %.2e (N = %d), %.2e (N = %d), extrapolated %.2e\n",
      exact, coarse_error / exact, kCoarse, fine_error / exact, kFine, limit / exact - 1.0);
}

TEST(KnownOptimum, MaximumHeightIsTheMotorsWorkOverTheJointRange) {
  const double z0 = startHeight();
  const double bound =
      z0 + kTorque * (kUpperAngle - kStartAngle) / (kMovingMass * kGravity);  // z* = 0.5066 m
  std::map<int, double> residual;
  for (int knots : {kCoarse, kFine}) {
    const auto& s = maximumHeight(knots);
    ASSERT_TRUE(s.success()) << knots << ": " << s.result.message;
    const auto& t = s.trajectory;
    const int last = knots - 1;
    // Full torque over the stroke, which ends at the joint limit; the NLP cannot beat physics.
    for (int k = 0; k < last; ++k)
      EXPECT_NEAR(t.tau(0, k), kTorque, 1e-3 * kTorque) << knots << " knot " << k;
    EXPECT_NEAR(t.q(1, last), kUpperAngle, 1e-6) << knots;
    EXPECT_LT(t.body_apex, bound) << knots;
    // The last interval's torque ramp to τ(T) ≈ 0 misses half its work (first order in Δt).
    const double ramp_loss =
        0.5 * kTorque * (t.q(1, last) - t.q(1, last - 1)) / (kMovingMass * kGravity);
    residual[knots] = t.body_apex + ramp_loss - bound;
    EXPECT_NEAR(t.body_apex + ramp_loss, bound, allowed(knots) * bound) << knots;
    ASSERT_TRUE(s.verification.ran && s.verification.simulation.ok())
        << s.verification.simulation.message;
    EXPECT_NEAR(s.verification.simulated_apex, t.body_apex, allowed(knots) * t.body_apex) << knots;
  }
  EXPECT_LT(std::abs(residual[kFine]), std::abs(residual[kCoarse]) / 2.5);
  const double limit = extrapolate(residual[kCoarse], step(maximumHeight(kCoarse)), residual[kFine],
                                   step(maximumHeight(kFine)));
  EXPECT_NEAR(limit, 0.0, std::abs(residual[kFine]) / 2.0);
  std::printf("maximum height: z* %.6f m, apex %.6f (N = %d), %.6f (N = %d); residual after the "
              "ramp loss %.2e, %.2e, "
              "extrapolated %.2e m\n",
              bound, maximumHeight(kCoarse).trajectory.body_apex, kCoarse,
              maximumHeight(kFine).trajectory.body_apex, kFine, residual[kCoarse], residual[kFine],
              limit);
}

}  // namespace
}  // namespace jumpopt
