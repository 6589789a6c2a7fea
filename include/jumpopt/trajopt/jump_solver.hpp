#pragma once
/// @file
/// Solving a jumping task: an NLP solver (IPOPT by default) on the JumpProblem from one or
/// several starts, then the optimized torque simulated open-loop to confirm the predicted height
/// (the cycle Drake's examples run: transcribe, solve, reconstruct, simulate, compare).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/sim/gait.hpp"
#include "jumpopt/sim/simulator.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/solve/nlp_solver.hpp"
#include "jumpopt/solve/result.hpp"
#include "jumpopt/solve/solver_options.hpp"
#include "jumpopt/trajopt/jump_problem.hpp"

namespace jumpopt::trajopt {

struct JumpSolveOptions {
  /// The solver-independent options of every start's solve.
  SolverOptions solver;
  /// The NLP solver of every start, with its own options: IPOPT with default IpoptOptions
  /// unless set (a task file's are TaskFile::ipopt; solveOptions() in io/task_file.hpp uses
  /// them). Shared and immutable: copies of these options, the threads and the forked
  /// processes of a multistart all solve through the one object. Must not be null.
  std::shared_ptr<const NlpSolver> nlp_solver = std::make_shared<const IpoptNlpSolver>();
  /// Number of starts. Start 0 is the default guess (or the warm start); each other start draws
  /// the free design values (T, foot x, z[1], γ, link lengths) uniformly within ±`perturbation` of their range
  /// around the default and builds its guess from a simulated push there.
  int starts = 1;
  double perturbation = 0.25;
  unsigned seed = 1;
  /// Worker threads for the starts (0: all cores). The guesses (simulations) run in parallel,
  /// the IPOPT solves one at a time: Debian's MUMPS is not thread-safe (see ipopt_solver.cpp).
  int threads = 1;
  /// Worker processes for the starts (> 1: each start is solved in a forked child, so IPOPT
  /// solves run side by side; overrides `threads`). Call solveJump from a single-threaded state.
  int processes = 1;
  bool verify = true;  ///< simulate the optimized torque to the apex
  /// A previous result to start from (start 0). Without multipliers (solver.warm_start unset)
  /// start 0 is solved with SolverOptions::primal_warm_start (IPOPT: its barrier starts at
  /// IpoptOptions::primal_warm_start_mu_init instead of mu_init).
  std::optional<JumpTrajectory> warm_start;
};

/// One start of a multistart.
struct StartOutcome {
  SolveStatus status = SolveStatus::NotSolved;
  int iterations = 0;
  double wall_time = 0.0;
  double objective = 0.0;
  double constraint_violation = 0.0;
  double apex = 0.0;  ///< predicted h_max of the task's height metric [m]
};

/// What the open-loop simulation says of a plan (trajopt/verification_verdict.hpp decides).
enum class VerificationStatus {
  NotRun,       ///< the verification was skipped (JumpSolveOptions::verify false)
  Verified,     ///< the simulation confirms the plan within the documented tolerances
  Contradicted  ///< a collision, a slip, no take-off, or a prediction off by more than its tolerance
};
/// "not run", "verified", "contradicted" (the words of solution.json and the summary line).
const char* toString(VerificationStatus status);

/// The optimized torque simulated open-loop from the first knot's state.
struct Verification {
  bool ran = false;
  VerificationStatus status = VerificationStatus::NotRun;
  /// Why the simulation contradicts the plan ("collision: ...", "apex: ..."); empty otherwise.
  std::string reason;
  bool contradicted() const { return status == VerificationStatus::Contradicted; }
  sim::SimulationResult simulation;
  double predicted_apex = 0.0;  ///< from the NLP's last knot (eq. 10 or 11) [m]
  /// The same formula (eq. 10 or 11) at the simulated take-off state: what the NLP predicts, so
  /// the two agree when the transcription reproduces the stance dynamics [m].
  double simulated_apex = 0.0;
  /// The highest point the simulated body (or CoM) reaches in flight. For the body this is lower
  /// than eq. (11) says, since the legs' inertia brakes the body after take-off [m].
  double simulated_flight_apex = 0.0;
  double simulated_stance = 0.0;  ///< simulated stance duration [s]
  /// ∫ |τ θ̇| dt over the simulated stance, summed over the actuators [J].
  double simulated_energy = 0.0;
  /// (predicted − simulated) / simulated.
  double relative_error() const { return (predicted_apex - simulated_apex) / simulated_apex; }
};

struct JumpSolution {
  SolveResult result;         ///< of the best start
  JumpTrajectory trajectory;  ///< of the best start (its last iterate if it failed)
  int best_start = 0;
  std::vector<StartOutcome> starts;
  TranscriptionCounts counts;
  /// Largest |h(q[k]) − p| over the knots: how far the transcription let the contact drift [m].
  double max_constraint_drift = 0.0;
  /// The NLP's h_max (eq. 10 or 11, the task's height metric, at the last knot) [m]: known with
  /// or without the verification.
  double predicted_apex = 0.0;
  Verification verification;
  /// What a reader should know about the result, e.g. a degenerate gait (no real flight).
  std::vector<std::string> warnings;
  bool success() const { return result.success(); }
};

/// Throws InputError for a task the transcription rejects. Solver failures are values
/// (JumpSolution::result.status), with the best iterate in the trajectory.
JumpSolution solveJump(const JumpTask& task, const JumpSolveOptions& options = {});

/// The task's robot with the trajectory's design (its gear ratios and link lengths; the task's
/// initial values where the trajectory has none): the robot the trajectory was optimized for.
Model designedModel(const JumpTask& task, const JumpTrajectory& trajectory);

/// The open-loop simulation of a trajectory's torque from its first knot, to the first apex, on
/// designedModel(). from its first knot, to the first apex.
Verification verifyBySimulation(const JumpTask& task, const JumpTrajectory& trajectory);

/// Warnings about a solution: for gaits, a degenerate hop (flight under 20 ms or the foot
/// clearing the ground by under 5 mm at the apex: shuffling on a locked leg, which drives the
/// cost of transport toward zero without a hop).
std::vector<std::string> solutionWarnings(const JumpTask& task, const JumpTrajectory& trajectory);

/// The gait simulator's plan (sim/gait.hpp) of a gait task's solution. Throws
/// std::invalid_argument if the trajectory is not a gait's.
sim::GaitPlan gaitPlan(const JumpTask& task, const JumpTrajectory& trajectory);

/// The predicted apex of the task's height metric.
double predictedApex(const JumpTask& task, const JumpTrajectory& trajectory);

}  // namespace jumpopt::trajopt
