#pragma once
/// @file
/// When the open-loop simulation contradicts a plan. A solve that IPOPT reports as solved is
/// only a success if the simulator, integrating the plan's torque from its first knot
/// (verifyBySimulation), confirms it. It contradicts the plan when:
///   - the simulation stops with the body or a joint on the ground ("collision"), a foot out of
///     its friction cone ("slip"), or for another failure (a singular contact, a step failure,
///     a time limit, a non-finite state: "simulation");
///   - the stance never ends in a take-off ("no take-off");
///   - the predicted h_max (eq. 10 or 11, the task's metric) and the same formula at the
///     simulated take-off differ by more than kApexTolerance of the simulated value ("apex");
///   - for an energy or cost-of-transport objective on the mechanical energy, the plan's Ẽ
///     (eq. 13 on the knots) and the simulated ∫|τθ̇| dt of the stance differ by more than
///     kEnergyTolerance ("energy"). The electrical energy has no simulated counterpart, and a
///     gait's cycle energy is checked by its own simulation (study::checkGait).
#include <string>

#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt::trajopt {

/// |predicted − simulated| / simulated h_max above which a plan is contradicted. The largest
/// disagreement measured on a plan the simulation otherwise confirms is 3.2 % (the single leg at
/// N = 15, trapezoidal; docs/results.md); the shipped examples agree within 0.22 %. The issue's
/// contradicted plans were 60 % apart and 1.876 m against 0.031 m. 5 % sits above every honest
/// plan and far below a contradicted one.
inline constexpr double kApexTolerance = 0.05;

/// |Ẽ − simulated| / simulated energy above which a plan is contradicted. Measured: within
/// 0.17 % on the shipped sweeps (N = 60), 1.6 % at N = 30 where T presses its bound, and 3–7 %
/// for slow lifts of T = 0.3–0.5 s at N = 30 (docs/results.md). 10 % leaves those coarse but
/// honest plans verified.
inline constexpr double kEnergyTolerance = 0.10;

struct VerificationVerdict {
  VerificationStatus status = VerificationStatus::NotRun;
  std::string reason;  ///< empty unless contradicted
};

/// The verdict on `verification` of `trajectory` (NotRun when it did not run).
VerificationVerdict judgeVerification(const JumpTask& task, const JumpTrajectory& trajectory,
                                      const Verification& verification);

}  // namespace jumpopt::trajopt
