#pragma once
/// @file
/// The sweep runner: what `jumpopt sweep` runs, as library calls. One task solved at every value
/// of a parameter (paper Sec. IV-C, Fig. 8), each point warm-started from its finished
/// neighbour, into an output folder that is the record of the run:
///   DIR/sweep.csv             one row per finished point (trajopt::SweepTable)
///   DIR/sweep_summary.json    counts, failures, the least η
///   DIR/points/<i>_<value>/   each point's solution files (and multipliers.txt)
///
/// Crash safety. After each point its folder is written (each file atomically), then the whole
/// CSV is rewritten atomically (temporary file, fsync, rename). Rewriting, not appending: a
/// killed append, or a machine that loses power, can leave a torn last line, while a rename
/// leaves the old file or the new one; the cost (the CSV of a thousand points is 200 kB) is
/// nothing beside one solve. A kill between a point's folder and its row loses only that point,
/// which a resume solves again.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/io/process_pool.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/solve_summary.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace jumpopt::study {

/// A sweep as a user states it: the task file, the parameter and its values, and the overrides
/// that hold for every point. prepareSweep() turns it into a SweepRequest.
struct SweepSetup {
  std::string task_path;
  std::string vary;   ///< NAME=START:STOP:STEP, NAME=V1,V2,... or NAME=V
  std::string shard;  ///< "i/n", or empty for the whole sweep
  std::optional<int> knots;
  std::optional<int> starts;
  std::optional<int> print_level;
  std::optional<double> friction;  ///< d_f of the body's z rail [N]
  std::vector<std::string> sets;   ///< NAME=VALUE (any sweep parameter), in order
  std::string motor_envelope;      ///< paper | robot; empty: the task's
  bool cold = false;               ///< every point from the default guess
  bool primal_only = false;        ///< warm starts without the neighbour's multipliers
  bool no_verify = false;          ///< skip the open-loop simulations
};

/// What runSweep() needs: the task with the overrides applied, the values, how each point is
/// solved, and a fingerprint of everything that decides the results (a resume is refused for
/// another sweep).
struct SweepRequest {
  TaskFile file;
  trajopt::SweepSpec spec;
  std::string fingerprint;
  trajopt::SweepPointOptions point;
  bool cold = false;
};

/// Loads the task file, applies the overrides (errors name their option: --knots, --friction,
/// --set, --motor-envelope, --vary, --shard, ...) and fingerprints the task and robot files'
/// text with the overrides. Throws InputError.
SweepRequest prepareSweep(const SweepSetup& setup);

/// What to do with a folder that holds a sweep already.
enum class ExistingSweep {
  Refuse,     ///< an error (InputError naming DIR/sweep.csv)
  Resume,     ///< keep its finished points (the same sweep only)
  Overwrite,  ///< discard it
};

/// What runSweep() tells before its first point.
struct SweepPlan {
  int values = 0;        ///< of the whole sweep
  int shard_points = 0;  ///< this shard's
  int finished = 0;      ///< of this shard's, read back on a resume
  int to_run = 0;
  int workers = 1;  ///< processes solving side by side
};

/// One finished point, for a progress display.
struct SweepProgress {
  const trajopt::SweepRow& row;
  int done = 0;   ///< this shard's finished points, this one included
  int total = 0;  ///< this shard's points
  double elapsed_s = 0.0;
};

struct SweepRunOptions {
  std::filesystem::path output;
  ExistingSweep existing = ExistingSweep::Refuse;
  bool retry_failed = false;      ///< with Resume: solve the failed points again
  bool simulation_files = false;  ///< also each point's simulation.{json,csv} (~0.5 MB a point)
  /// Worker processes (0: one per core, at most one per 4 points; 1: in this process). Each
  /// solves a contiguous block of the shard's points as a warm-started chain.
  int processes = 0;
  /// Stops after the current point (every worker's); a later Resume finishes the sweep.
  io::StopToken stop;
  std::function<void(const SweepPlan&)> on_plan;
  std::function<void(const SweepProgress&)> on_point;
  std::function<void(const std::string&)> on_warning;
};

struct SweepRun {
  trajopt::SweepTable table;  ///< every finished point, by index (also in DIR/sweep.csv)
  SweepPlan plan;
  bool interrupted = false;    ///< the stop token stopped it
  int left = 0;                ///< this shard's points not finished
  std::string worker_failure;  ///< a worker that crashed or could not start (its points are left)
  bool anySolved() const;
};

/// Runs the sweep into options.output (created if missing), writes sweep.csv,
/// sweep_summary.json and robot.yaml (a copy of the task's robot) there. Throws InputError for a
/// folder that holds another sweep (or any sweep, with Refuse); failed points are rows.
SweepRun runSweep(const SweepRequest& request, const SweepRunOptions& options);

/// Joins the output folders of shards into `output` (sweep.csv, sweep_summary.json, the point
/// folders copied, robot.yaml). Throws InputError for tables that do not belong together, an
/// output that is an input, or an existing merged sweep without `overwrite`.
trajopt::SweepTable mergeSweepFolders(const std::filesystem::path& output,
                                      const std::vector<std::filesystem::path>& inputs,
                                      bool overwrite = false);

/// Worker processes for `points` points: `requested`, or for 0 one per core but at most one per
/// 4 points (each block's first point starts cold, and a short chain gains little), never more
/// than there are points. Throws InputError naming --processes for a negative request.
int sweepWorkers(int requested, int points);

/// A finished point on one line: "goal_height = 0.5: solved, eta 0.31, 12 it, 40 ms (warm)".
std::string pointText(const std::string& parameter, const trajopt::SweepRow& row);

/// The time the shard's points left will take at the pace so far [s] (0 before the first).
double secondsLeft(const SweepProgress& progress);

/// The run's outcome as labelled lines ("points", one "failed" per failed point, "min eta"), as
/// `jumpopt sweep` prints them.
std::vector<SummaryLine> sweepSummaryLines(const trajopt::SweepTable& table);

/// A point's folder name under DIR/points: "<index, 3 digits>_<value>".
std::string pointFolderName(int index, double value);

/// A point's folder, as the sweep and the design study (design_study.hpp) write it: the solution
/// files (files::writeSolutionFiles, each atomically) and multipliers.txt when the solve has
/// multipliers. Nothing for a point without a solution (an invalid value).
void writePointFolder(const std::filesystem::path& folder, const trajopt::SweepPointResult& point,
                      bool simulation_files);

/// The warm start a point folder holds for the task `neighbour` (the task at that point's
/// parameters): its trajectory from solution.json (τ's coefficients included, so a resumed point
/// starts as the uninterrupted one did) and multipliers.txt if present. Throws what the readers
/// throw.
trajopt::SweepWarmStart readPointWarmStart(const std::filesystem::path& folder,
                                           const TaskFile& neighbour);

/// Removes the files a point folder holds by the names writePointFolder() writes, then the
/// folder if that emptied it (a user's file keeps it).
void removePointFolder(const std::filesystem::path& folder);

}  // namespace jumpopt::study
