#pragma once
/// @file
/// Solving a contact sequence (JumpTask::phases, issue 21) as one library call, as solveJump
/// does for a single stance: the SequenceProblem solved by an NLP solver (IPOPT with the task
/// file's options by default) from one or several guesses, the best start kept, and the figures a
/// user reads off a plan (distance, flight time, apex, energy, the phases' durations).
///
/// A solved plan is then checked by the simulator (verifySequence: open loop and with joint
/// tracking); its verdict is the result's `verification`, and a contradicted plan's status.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/solve/nlp_solver.hpp"
#include "jumpopt/solve/result.hpp"
#include "jumpopt/solve/solver_options.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"

namespace jumpopt::trajopt {

struct SequenceSolveOptions {
  /// The solver-independent options of every start's solve.
  SolverOptions solver;
  /// The NLP solver of every start (IPOPT with default IpoptOptions unless set; a task file's
  /// are sequenceSolveOptions()'s). Must not be null.
  std::shared_ptr<const NlpSolver> nlp_solver = std::make_shared<const IpoptNlpSolver>();
  /// One start per entry: SequenceProblem::guess(flight_speed) [m/s], solved one after the
  /// other (IPOPT with Debian's MUMPS is one solve at a time per process). Must not be empty.
  std::vector<double> flight_speeds{0.5};
  /// A previous plan of this task's phases and knot counts to start from (jumpopt solve
  /// --warm-start: files::readSequenceWarmStart): start 0 is solved from it
  /// (SequenceProblem::initialGuessFrom) instead of its flight speed's guess, with
  /// SolverOptions::primal_warm_start (IPOPT's barrier starts at primal_warm_start_mu_init), so
  /// that a plan solved before stays near where it was; the other starts are unchanged.
  std::optional<SequencePlan> warm_start;
  /// Check a solved plan in the simulator (verifySequence) with these options.
  bool verify = true;
  SequenceVerificationOptions verification;
};

/// The guesses' flight speeds of `starts` starts: 0.5, 1.0, 1.5, ... m/s (the first is
/// SequenceProblem::guess's default, so one start is the plain guess). The two-DOF leg's longest
/// forward jump flies at 1.8 m/s, so a few starts span slow to fast flights.
std::vector<double> multistartFlightSpeeds(int starts);

/// The guesses' flight speeds of `starts` starts for `task`. With a landing target on the body's
/// x at the last knot (`landing_targets: [{point: body, at: end, x: ...}]`): first the speed v
/// that carries the body from its seed x to the target over the flights' initial durations (the
/// guess's flights carry it all the way), then v / 1.25, 1.25 v, v / 1.25², 1.25² v, ...; else
/// multistartFlightSpeeds(starts). The CLI's and the task file's starts use it.
std::vector<double> sequenceFlightSpeeds(const JumpTask& task, int starts);

/// The figures of a plan, computed from its knots.
struct SequenceFigures {
  double distance = 0.0;     ///< the body's x at the last knot minus at the first [m]
  double flight_time = 0.0;  ///< the flight phases' durations summed [s]
  double apex = 0.0;         ///< the body's highest z at the knots [m]
  /// ∫ |τ θ̇| dt by the trapezoid rule on each phase's knots, over the actuators [J]: the
  /// mechanical energy of eq. (13) over the whole sequence.
  double energy = 0.0;
  std::vector<double> durations;  ///< T_p per phase [s] (SequencePlan::durations)
};

/// The figures of a plan of `task` (NaN distance or apex when the body's x or z is no
/// coordinate).
SequenceFigures sequenceFigures(const JumpTask& task, const SequencePlan& plan);

/// One start of a multistart.
struct SequenceStart {
  double flight_speed = 0.0;  ///< its guess's [m/s] (unused when `warm_start`)
  bool warm_start = false;    ///< solved from SequenceSolveOptions::warm_start
  SolveStatus status = SolveStatus::NotSolved;
  int iterations = 0;
  double wall_time = 0.0;  ///< [s]
  double objective = 0.0;
  double constraint_violation = 0.0;
  /// The simulator's verdict on this start's plan (NotRun: not converged, or not verified).
  VerificationStatus verification = VerificationStatus::NotRun;
};

struct SequenceResult {
  SolveResult result;  ///< of the best start (its last iterate in `plan` if every start failed)
  SequencePlan plan;
  SequenceFigures figures;
  int best_start = 0;
  int converged_starts = 0;  ///< starts whose solve succeeded
  int confirmed_starts = 0;  ///< converged starts whose plan the simulator confirms
  std::vector<SequenceStart> starts;
  int variables = 0, constraints = 0;  ///< the NLP's size
  /// The simulator's verdict on the plan (verifySequence's, the tracking run's): NotRun for a
  /// failed solve or without SequenceSolveOptions::verify; Contradicted makes the status
  /// "contradicted" and the CLI exit 3.
  VerificationStatus verification = VerificationStatus::NotRun;
  std::string verification_reason;  ///< why the simulation contradicts the plan; "" otherwise
  /// Both simulated runs (open loop and tracking) when the verification ran.
  std::optional<SequenceVerification> simulation;
  bool success() const { return result.success(); }
  bool contradicted() const {
    return success() && verification == VerificationStatus::Contradicted;
  }
  /// "solved", "contradicted", or the solver status's name (SolveStatus).
  std::string statusText() const;
};

/// Solves a task of two or more phases. With SequenceSolveOptions::verify, every converged
/// start's plan is simulated and the best confirmed one kept (the best converged one when none
/// is): a multistart's lowest objective is often a plan the simulator contradicts. Throws InputError for a task SequenceProblem cannot
/// transcribe (naming the field), std::invalid_argument for options without a solver or a start;
/// a failed solve is a value (result.status), with the best start's last iterate as the plan.
SequenceResult solveSequence(const JumpTask& task, const SequenceSolveOptions& options = {});

}  // namespace jumpopt::trajopt
