#pragma once
/// @file
/// Parameter sweeps (paper Sec. IV-C, Fig. 8): one task solved at every value of one numeric
/// parameter, each point warm-started from its finished neighbour. This header holds the parts
/// that need no files: the sweep's values and shards, the named parameters a sweep can vary, one
/// point's solve with its warm/cold fallback, the rows of sweep.csv (written, read, merged) and
/// the cost-of-transport minimum. The sweep runner (study/sweep_runner.hpp) adds the output
/// folder, resume, shards and worker processes; sweep.csv itself is files/sweep_files.hpp.
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt::trajopt {

using files::findMinimumEta;
using files::kSweepNaN;
using files::SweepMinimum;
using files::SweepRow;
using files::SweepTable;

/// What to sweep: a parameter name, its values in run order, and which share of them this
/// process runs.
struct SweepSpec {
  std::string parameter;
  std::vector<double> values;
  /// Shard `shard_index` of `shard_count` (1-based, as `--shard i/n` writes it) runs the points
  /// whose 0-based index k has k % n == i − 1.
  int shard_index = 1;
  int shard_count = 1;

  /// The 0-based point indices this shard runs, ascending.
  std::vector<int> shardPoints() const;
};

/// START:STOP:STEP with STOP included when it lies on the grid to within 1e-9 of a step (so
/// 0.30:1.05:0.025 gives 31 values whatever the rounding of 0.025); each value is computed as
/// START + k STEP (no accumulated rounding), and the last one is snapped to STOP. STEP may be
/// negative for a descending sweep. Throws InputError (field `what`) for a zero step, a step
/// pointing away from STOP, or more than 100000 values.
std::vector<double> sweepGrid(double start, double stop, double step,
                              const std::string& what = "--vary");

/// "NAME=START:STOP:STEP", "NAME=V1,V2,..." or "NAME=V". The name is checked later, against a
/// task (applySweepParameter). Throws InputError naming `--vary`.
SweepSpec parseSweepSpec(const std::string& vary);

/// "i/n" with 1 <= i <= n. Throws InputError naming `--shard`.
void parseShard(const std::string& text, SweepSpec& spec);

/// The parameter names a sweep can vary for this task, with their units, e.g.
/// "gear_ratio.hip [-]", "link_length.femur [m]".
std::vector<std::string> sweepParameterNames(const TaskFile& file);

/// Throws the InputError of an unknown name (listing the valid ones) unless `name` is one.
void checkSweepParameter(const TaskFile& file, const std::string& name);

/// Sets a named parameter of a task file to `value`. Units and meanings:
///  - goal_height [m]: h_max = goal (adds the goal-height constraint);
///  - guide_friction [N]: d_f of the body's z rail;
///  - slope [deg]: ground slope β (degrees, |β| < 90);
///  - mu [-]: friction-cone coefficient (> 0);
///  - gravity [m/s²];
///  - min_takeoff_velocity [m/s] (eq. 22);
///  - gear_ratio [-] (every motor) or gear_ratio.JOINT: γ; the motor-side limits stay, so the
///    joint's peak torque scales with γ and its speeds with 1/γ;
///  - link_length.LINK [m]: the link's length; its centre of mass, the positions of the joints
///    it carries and of the feet on it scale by the same ratio s. The mass stays and the inertia
///    about the CoM scales by s² (a link of the same cross-section and mass distribution, e.g. a
///    rod: J = m l² / 12). Foot positions, bounds and the seed posture of the task stay;
///  - body_mass [kg]; link_mass.LINK [kg] (inertia scaled with the mass: same shape);
///  - knots [-], order [-]: N and S (whole numbers);
///  - p [m] (or foot_x.FOOT): the stance foot's x, held at the value (not free);
///  - z1 [m]: the first knot's body height, held at the value;
///  - duration [s]: T, held at the value;
///  - torque_regularization [-]: ε of the torque tie-break (JumpTask, >= 0).
/// Throws InputError (field `--vary NAME`) for an unknown name, listing the valid ones, and for a
/// value out of its range.
void applySweepParameter(TaskFile& file, const std::string& name, double value);

/// How a point was started.
enum class SweepStart {
  Cold,          ///< the task's default guess (first point, or no solved neighbour)
  Warm,          ///< from the neighbour's trajectory
  ColdFallback,  ///< the warm solve failed and a cold solve was run instead
};
const char* toString(SweepStart start);

/// Where a point starts from: a finished neighbour's trajectory and, when the NLP has the same
/// size (every parameter but knots and order), its multipliers, so that IPOPT starts near the
/// neighbour's optimum with a small barrier parameter (SolverOptions::warm_start) instead of
/// restarting the barrier from the primal point alone.
struct SweepWarmStart {
  JumpTrajectory trajectory;
  Eigen::VectorXd lambda, z_lower, z_upper;  ///< empty: the primal point only
  bool hasMultipliers() const { return lambda.size() > 0; }
};
SweepWarmStart warmStartFrom(const JumpSolution& solution);
/// The multipliers as text (one line per vector, shortest round-trip numbers) and back: a
/// resumed sweep then starts its first point exactly as the uninterrupted one did. Parsing
/// throws InputError naming `file_label`.
std::string multipliersText(const SweepWarmStart& warm);
void parseMultipliers(const std::string& text, const std::string& file_label, SweepWarmStart& warm);

/// What one point's solve produced.
struct SweepPointResult {
  SweepRow row;
  std::optional<JumpSolution> solution;  ///< absent when the task was invalid
  std::optional<TaskFile> file;          ///< the task with the parameter applied
};

/// Options of one point's solve: the task file's solver and starts unless set.
struct SweepPointOptions {
  std::optional<SolverOptions> solver;
  /// The NLP solver; null: IPOPT with the task file's IpoptOptions (solveOptions()).
  std::shared_ptr<const NlpSolver> nlp_solver;
  std::optional<int> starts;
  bool verify = true;
  /// Pass the neighbour's multipliers (when it has them); false: its primal point only.
  bool multipliers = true;
};

/// Applies the parameter and solves, from `warm` when given (with its multipliers unless the
/// parameter is knots or order, which change the NLP's size); if that solve fails, solves again
/// cold (row.start = "cold-fallback", and the message says what the warm solve did). Never
/// throws for a bad value: it becomes status "invalid" with the error in the message.
SweepPointResult solveSweepPoint(const TaskFile& base, const std::string& parameter, int index,
                                 double value, const SweepWarmStart* warm,
                                 const SweepPointOptions& options = {});

/// η of eq. (29): Ẽ / (M_total g (h − z[1])), h the task's goal height or else the predicted
/// apex, z[1] the first knot's body height. NaN without energy or without a body z.
double costOfTransport(const JumpTask& task, const JumpTrajectory& trajectory, double energy);

/// The energy of a solution (JumpTrajectory::energy, eq. 13 on the knots) and of its open-loop
/// simulation (Verification::simulated_energy; NaN when the verification did not run).
double solutionEnergy(const JumpSolution& solution);
double simulatedEnergy(const JumpSolution& solution);

/// Joins shard tables: the parameter and the task fingerprint must match (InputError otherwise,
/// naming `labels[i]`), and the point counts; rows sorted by index; a duplicate index with the same value and status
/// is kept once, with a different value or status it is an InputError.
SweepTable mergeSweepTables(const std::vector<SweepTable>& tables,
                            const std::vector<std::string>& labels);

/// A stable 64-bit FNV-1a fingerprint (hex) of a text: the task file and its overrides.
std::string fingerprint(const std::string& text);

}  // namespace jumpopt::trajopt
