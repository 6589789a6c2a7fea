#pragma once
/// @file
/// The verified solve: what `jumpopt solve` runs, as one library call. The task's NLP solved from
/// one or several starts (trajopt::solveJump), its torque simulated open loop to the apex, and,
/// for a gait, the plan run for 50 cycles closed loop with the body mass at 100 %, 105 % and
/// 95 % and open loop (the paper's Sec. V check). writeSolutionFolder() writes the result files
/// that the CLI, the report and a later warm start read.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/sim/gait.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt::study {

struct VerifiedSolveOptions {
  /// Starts, worker processes, the open-loop verification, a warm start, the solver (see
  /// optionsFor() for the task file's).
  trajopt::JumpSolveOptions solve;
  /// For a gait that solved and was verified: run its plan for `gait_jumps` cycles.
  bool gait_cycles = true;
  int gait_jumps = 50;
};

/// The gait plan run for many cycles with one body mass: closed loop (the plan's joint tracking)
/// and open loop (the planned torque alone).
struct GaitMassRun {
  double body_mass_scale = 1.0;
  sim::GaitSimulationResult closed_loop;
  sim::GaitSimulationResult open_loop;
};

/// The gait's checks: one cycle from the planned post-impact state against the plan
/// (periodicity), then the runs at 100 %, 105 % and 95 % body mass.
struct GaitCheck {
  int jumps = 0;  ///< cycles each run aims at
  sim::CycleError one_cycle;
  std::vector<GaitMassRun> runs;  ///< runs[0] is the nominal mass
  double planned_cost_of_transport = 0.0;
};

/// The task file's solver options and starts, one worker process per core for the starts.
VerifiedSolveOptions optionsFor(const TaskFile& file);

struct VerifiedSolve {
  trajopt::JumpSolution solution;
  /// The robot the plan is for: the task's, with the optimized gear ratios and link lengths.
  Model designed_model;
  bool has_design = false;  ///< the task frees or holds gear ratios or link lengths
  std::optional<GaitCheck> gait;
  /// "solved", "contradicted" (solved, but the open-loop simulation contradicts the plan), or
  /// the solver status's name (SolveStatus).
  std::string statusText() const;
  /// The solver succeeded (whatever the simulation says; see contradicted()).
  bool success() const { return solution.success(); }
  /// The solver succeeded and the simulation contradicts the plan
  /// (trajopt/verification_verdict.hpp): not a result to use.
  bool contradicted() const { return success() && solution.verification.contradicted(); }
};

/// Solves and verifies `file`'s task. Throws InputError for a task the transcription rejects
/// (attributed to the task file, `task_label`, when the error names no file); a failed solve is
/// a value (solution.result.status).
VerifiedSolve solveVerified(const TaskFile& file, const VerifiedSolveOptions& options = {},
                            const std::string& task_label = "");

/// The stance tracking bandwidth ω T of the gait check's closed loop (see the .cpp for why 1).
inline constexpr double kGaitTrackingBandwidth = 1.0;

/// The gait check of a solved gait task, on the designed robot (throws std::invalid_argument
/// for a solution that is not a gait's).
GaitCheck checkGait(const TaskFile& file, const trajopt::JumpSolution& solution, int jumps = 50);

/// Why the gait check contradicts its plan, or "" (the gait's own measure, its cycle): one
/// cycle from the planned post-impact state must reach its touch-down, and the closed loop at
/// the nominal mass must complete every cycle. The ±5 % mass runs measure robustness; they are
/// reported, not judged. solveVerified() makes a non-empty reason the plan's verdict.
std::string gaitContradiction(const GaitCheck& check);

/// Writes a verified solve's result folder `dir` (created if missing): solution.json, knots.csv,
/// midpoints.csv, torque.csv, simulation.{json,csv} (the gait's nominal closed-loop run when it
/// has one, else the open-loop verification; both with the designed robot) and robot.yaml (the
/// designed robot, or a copy of the task's robot file). Each file atomically, with the folder
/// claimed (io/folder_lock.hpp: throws InputError if another run writes it).
void writeSolutionFolder(const std::filesystem::path& dir, const TaskFile& file,
                         const VerifiedSolve& solve);

}  // namespace jumpopt::study
