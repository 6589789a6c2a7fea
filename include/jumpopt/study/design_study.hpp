#pragma once
/// @file
/// Design studies (issue 23): one task solved at every point of a list of points in a space of
/// named parameters (study/design_points.hpp: a serpentine grid, a seeded sample, a CSV), each
/// point warm-started from the nearest point already solved before it, into a folder that is the
/// record of the run:
///   DIR/study.csv            one row per finished point (files/study_files.hpp)
///   DIR/study_summary.json   counts, the best design, the Pareto front
///   DIR/points/NNNN_V1_V2/   each point's solution files, as a sweep writes them
/// The crash safety, resume, shards (`--shard i/n`: every n-th point of the run order), worker
/// processes and merge are the sweep runner's (study/sweep_runner.hpp), whose point-folder
/// helpers this runner calls: a point's folder is written (each file atomically), then the
/// whole CSV is rewritten atomically.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/files/study_files.hpp"
#include "jumpopt/io/process_pool.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/design_points.hpp"
#include "jumpopt/study/sweep_runner.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace jumpopt::study {

/// A study as a user states it. Exactly one of `varies`, `sample` or `points_file` says where
/// the points are.
struct StudySetup {
  std::string task_path;
  std::vector<std::string> varies;  ///< NAME=START:STOP:STEP or NAME=V1,V2,... (a grid axis each)
  int sample = 0;                   ///< > 0: a sample of `box` of this many points
  std::vector<std::string> box;     ///< NAME=LO:HI
  std::uint64_t seed = 1;
  std::string method = "lhs";  ///< lhs | sobol
  std::string points_file;     ///< a CSV of points
  std::string shard;           ///< "i/n", or empty for the whole study
  std::string pareto;          ///< COL:max|min,COL:max|min, or empty
  std::optional<int> knots;
  std::optional<int> starts;
  std::optional<int> print_level;
  std::optional<double> friction;
  std::vector<std::string> sets;  ///< NAME=VALUE for every point, in order
  std::string motor_envelope;
  bool cold = false;
  bool primal_only = false;
  bool no_verify = false;
};

/// What runStudy() needs (prepareStudy() makes it).
struct StudyRequest {
  TaskFile file;
  StudyPoints points;
  int shard_index = 1, shard_count = 1;
  std::string fingerprint;  ///< of the task, robot, overrides and points (not of --pareto)
  std::string pareto;       ///< checked against study.csv's columns
  trajopt::SweepPointOptions point;
  bool cold = false;
  /// This shard's point indices, ascending.
  std::vector<int> shardPoints() const;
};

/// Loads the task, applies the overrides, makes the points and checks every parameter name
/// against the task. Throws InputError naming the option (--vary, --sample, --box, --points,
/// --shard, --pareto, ...).
StudyRequest prepareStudy(const StudySetup& setup);

/// One finished point, for a progress display.
struct StudyProgress {
  const files::StudyRow& row;
  int done = 0, total = 0;  ///< this shard's
  double elapsed_s = 0.0;
};

struct StudyRunOptions {
  std::filesystem::path output;
  ExistingSweep existing = ExistingSweep::Refuse;
  bool retry_failed = false;
  bool simulation_files = false;
  /// As SweepRunOptions::processes: each worker solves a contiguous block of the shard's run
  /// order as a warm-started chain.
  int processes = 0;
  io::StopToken stop;
  std::function<void(const SweepPlan&)> on_plan;
  std::function<void(const StudyProgress&)> on_point;
  std::function<void(const std::string&)> on_warning;
};

struct StudyRun {
  files::StudyTable table;
  SweepPlan plan;
  bool interrupted = false;
  int left = 0;
  std::string worker_failure;
  bool anySolved() const;
};

/// Runs the study into options.output: study.csv, study_summary.json, robot.yaml and the point
/// folders. Throws InputError for a folder holding another study (or any, with Refuse).
StudyRun runStudy(const StudyRequest& request, const StudyRunOptions& options);

/// Joins shard folders into `output` (study.csv with the Pareto front marked over all rows,
/// study_summary.json, the point folders copied, robot.yaml). `pareto` empty: the shards'.
files::StudyTable mergeStudyFolders(const std::filesystem::path& output,
                                    const std::vector<std::filesystem::path>& inputs,
                                    bool overwrite = false, const std::string& pareto = "");

/// A point's folder name under DIR/points: "<index, 4 digits>_<value>_<value>...".
std::string studyPointFolderName(const files::StudyRow& row);

/// "gear_ratio = 24, link_length.tibia = 0.2: solved, eta 0.31, 12 it, 40 ms (warm)".
std::string studyPointText(const files::StudyTable& table, const files::StudyRow& row);

/// The time the shard's points left will take at the pace so far [s].
double secondsLeft(const StudyProgress& progress);

/// The progress text of a finished point. `terminal`: one line to redraw in place ("\r", the
/// count, the point and the time left, no newline); otherwise a whole line ("[done/total] the
/// point", the message of a failed point) for a pipe or a log.
std::string progressText(const files::StudyTable& table, const StudyProgress& progress,
                         bool terminal);

/// The run's outcome as labelled lines: points, failed, best, highest apex, Pareto front.
std::vector<SummaryLine> studySummaryLines(const files::StudyTable& table);

}  // namespace jumpopt::study
