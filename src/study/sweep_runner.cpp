#include "jumpopt/study/sweep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "jumpopt/files/result_folder.hpp"
#include "jumpopt/files/solution_files.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/study/task_settings.hpp"
#include "point_chains.hpp"

namespace jumpopt::study {

namespace fs = std::filesystem;
using trajopt::SweepRow;
using trajopt::SweepTable;

namespace {

constexpr int kPointsPerWorker = 4;

std::string readResult(const fs::path& path) {
  return io::readTextFile(path.string(), io::kMaxResultFileBytes);
}

void writeTable(const fs::path& dir, const SweepTable& table) {
  io::writeFileAtomically(dir / "sweep.csv", files::sweepCsvText(table));
}

void writeSummary(const fs::path& dir, const SweepTable& table) {
  io::writeFileAtomically(dir / "sweep_summary.json",
                          files::sweepSummaryJsonText(
                              files::summarizeSweep(table, dir / "sweep.csv")));
}

/// The identity of a sweep: everything that decides its points' results. Its text must stay
/// as it is (older sweeps' fingerprints are compared on resume).
std::string sweepIdentity(const SweepSetup& setup, const SweepRequest& request) {
  std::string identity = io::readTextFile(setup.task_path) + "\n--robot--\n" +
                         io::readTextFile(request.file.robot_path);
  identity +=
      fmt::format("\n--knots {} --friction {} --starts {} --cold {} --primal {} --no-verify {}\n",
                  // not given: 0, so that sweeps from before the options were checked resume
                  std::max(setup.knots.value_or(0), 0),
                  setup.friction ? fmt::format("{}", *setup.friction) : "none",
                  std::max(setup.starts.value_or(0), 0), setup.cold, setup.primal_only,
                  setup.no_verify);
  for (const std::string& set : setup.sets) identity += "--set " + set + "\n";
  if (!setup.motor_envelope.empty()) identity += "--motor-envelope " + setup.motor_envelope + "\n";
  identity += request.spec.parameter + "=";
  for (double v : request.spec.values) identity += fmt::format("{},", v);
  return identity;
}

/// The files a point's folder holds (files::writeSolutionFiles, multipliers.txt).
constexpr const char* kPointFiles[] = {"solution.json",  "knots.csv",       "midpoints.csv",
                                       "torque.csv",     "simulation.json", "simulation.csv",
                                       "multipliers.txt"};

/// Whether `name` is one pointFolderName() makes: three or more digits, '_', a number.
bool isPointFolderName(const std::string& name) {
  const std::size_t underscore = name.find('_');
  if (underscore == std::string::npos || underscore < 3 || underscore + 1 == name.size())
    return false;
  if (name.find_first_not_of("0123456789") != underscore) return false;
  return io::parseFiniteNumber(name.substr(underscore + 1)).has_value();
}

/// The point folders' files that a sweep writes, and then the folders if that emptied them.
/// Whatever else DIR/points holds (a user's folder, notes) stays.
void removePointFolders(const fs::path& points) {
  std::error_code ec;
  if (!fs::is_directory(points, ec)) return;
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(points, ec))
    if (entry.is_directory(ec) && !entry.is_symlink(ec) &&
        isPointFolderName(entry.path().filename().string()))
      folders.push_back(entry.path());
  for (const fs::path& folder : folders) removePointFolder(folder);
}

/// --overwrite: removes what a sweep run wrote in `dir`, by name, and nothing else. Known
/// names rather than a manifest: a killed run may not have written its manifest, and the
/// names are few and fixed (sweep.csv, sweep_summary.json, points/NNN_VALUE/'s files, the
/// atomic writer's temporary files). robot.yaml and the report are rewritten by the run.
void removeSweepOutputs(const fs::path& dir) {
  fs::remove(dir / "sweep.csv");
  fs::remove(dir / "sweep_summary.json");
  io::removeAbandonedTemporaryFiles(dir);
  removePointFolders(dir / "points");
}

/// The finished rows of an existing sweep in `dir`, as `existing` says; creates DIR/points.
/// The caller holds the folder (FolderLock), so temporary files in it are a killed run's.
std::vector<SweepRow> claimFolder(const fs::path& dir, const SweepTable& table,
                                  const trajopt::SweepSpec& spec, const SweepRunOptions& options) {
  const fs::path csv = dir / "sweep.csv";
  std::vector<SweepRow> rows;
  if (options.existing == ExistingSweep::Overwrite) {
    removeSweepOutputs(dir);
    fs::create_directories(dir / "points");
    return rows;
  }
  if (!fs::exists(csv)) {
    fs::create_directories(dir / "points");
    return rows;
  }
  if (options.existing == ExistingSweep::Refuse)
    throw InputError(csv.string(), "",
                     "exists: pass --resume to continue that sweep, or --overwrite to start again");
  // Resume: a killed run's half-written files (NAME.tmp-XXXXXX) go; its finished files stay.
  io::removeAbandonedTemporaryFiles(dir);
  fs::create_directories(dir / "points");
  const SweepTable old = files::readSweepCsv(csv);
  if (old.parameter != table.parameter || old.task_fingerprint != table.task_fingerprint ||
      old.points != table.points)
    throw InputError(
        csv.string(), "task",
        fmt::format("holds a different sweep ({} over {} points, task {}) than this command "
                    "({} over {} points, task {}): use another -o, or --overwrite",
                    old.parameter, old.points, old.task_fingerprint, table.parameter, table.points,
                    table.task_fingerprint));
  for (const SweepRow& r : old.rows) {
    if (r.index >= table.points || r.value != spec.values[r.index])
      throw InputError(csv.string(), fmt::format("point {}", r.index),
                       "does not match this sweep's values");
    if (r.solved() || !options.retry_failed) rows.push_back(r);
  }
  return rows;
}

/// A row sent from a worker to the parent: the sweep CSV of that one row, the same text the
/// parent then writes, so a row reads back the same whichever process solved it.
struct RowWire {
  std::string parameter, fingerprint;
  int points = 0;
  std::string encode(const SweepRow& row) const {
    SweepTable one{parameter, fingerprint, points, {row}};
    return files::sweepCsvText(one);
  }
  SweepRow decode(std::string_view text) const {
    const SweepTable one = files::parseSweepCsv(std::string(text), "a sweep worker's row");
    if (one.rows.size() != 1) throw std::runtime_error("a sweep worker sent a malformed row");
    return one.rows.front();
  }
};

/// The state of one run: the table, which points are finished, the warm starts.
class SweepRunState {
 public:
  SweepRunState(const SweepRequest& request, const SweepRunOptions& options)
      : request_(request), options_(options), spec_(request.spec), dir_(options.output) {
    table_.parameter = spec_.parameter;
    table_.task_fingerprint = request.fingerprint;
    table_.points = static_cast<int>(spec_.values.size());
    table_.rows = claimFolder(dir_, table_, spec_, options);
    index();
    mine_ = spec_.shardPoints();
    for (int k : mine_)
      if (!finished_.count(k)) todo_.push_back(k);
    workers_ = sweepWorkers(options.processes, static_cast<int>(mine_.size()));
    // Worker processes solve contiguous blocks of this shard's points side by side, each block a
    // warm-started chain of its own (its first point starts cold). The blocks are cut from the
    // shard's whole point list, not from what is left, so a resumed sweep warm-starts every
    // point from the same neighbour as the uninterrupted one.
    for (std::size_t i = 0; i < mine_.size(); ++i)
      block_of_[mine_[i]] = static_cast<int>(i * workers_ / mine_.size());
  }

  SweepPlan plan() const {
    return {table_.points, static_cast<int>(mine_.size()),
            static_cast<int>(mine_.size() - todo_.size()), static_cast<int>(todo_.size()),
            workers_};
  }
  const std::vector<int>& todo() const { return todo_; }
  int blockOf(int k) const { return block_of_.at(k); }
  int workers() const { return workers_; }
  RowWire wire() const { return {table_.parameter, table_.task_fingerprint, table_.points}; }

  /// One point: solved, its folder written, the warm start moved on.
  SweepRow solvePoint(int k) {
    // The warm start comes from the last point of this run when it was the neighbour; else from
    // the files (first point after a resume, or after a gap).
    if (previous_ < 0 || previous_ != k - spec_.shard_count ||
        block_of_.at(previous_) != block_of_.at(k))
      loadWarm(k);
    const double value = spec_.values[k];
    trajopt::SweepPointResult point =
        trajopt::solveSweepPoint(request_.file, spec_.parameter, k, value,
                                 warm_ ? &*warm_ : nullptr, request_.point);
    writePointFolder(dir_ / "points" / pointFolderName(k, value), point, options_.simulation_files);
    if (point.row.solved() && !request_.cold) warm_ = trajopt::warmStartFrom(*point.solution);
    previous_ = k;
    return point.row;
  }

  /// A finished point: its row recorded (the CSV rewritten whole) and shown.
  void record(const SweepRow& row) {
    table_.rows.push_back(row);
    writeTable(dir_, table_);
    index();
    if (options_.on_point)
      options_.on_point(
          {table_.rows.back(), static_cast<int>(finishedMine()), static_cast<int>(mine_.size()),
           std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count()});
  }

  SweepRun finish(std::string worker_failure, bool interrupted) {
    std::sort(table_.rows.begin(), table_.rows.end(),
              [](const SweepRow& a, const SweepRow& b) { return a.index < b.index; });
    writeTable(dir_, table_);
    writeSummary(dir_, table_);
    SweepRun run;
    run.plan = plan();
    index();
    run.left = static_cast<int>(mine_.size() - finishedMine());
    run.table = table_;
    run.interrupted = interrupted;
    run.worker_failure = std::move(worker_failure);
    if (run.worker_failure.empty() && !interrupted)
      files::copyRobotFile(request_.file.robot_path, dir_);
    return run;
  }

 private:
  void index() {
    finished_.clear();
    for (const SweepRow& r : table_.rows) finished_[r.index] = &r;
  }
  std::size_t finishedMine() const {
    return std::count_if(mine_.begin(), mine_.end(), [&](int k) { return finished_.count(k) > 0; });
  }

  /// The warm start of point k: the trajectory of the last solved point before it in its block,
  /// read back from that point's solution.json (τ's coefficients included, so the resumed points
  /// equal the uninterrupted ones) and multipliers.txt.
  void loadWarm(int k) {
    warm_.reset();
    if (request_.cold) return;
    for (int j = k - 1; j >= 0; --j) {
      auto it = finished_.find(j);
      if (it == finished_.end() || j % spec_.shard_count != spec_.shard_index - 1) continue;
      if (block_of_.at(j) != block_of_.at(k)) return;  // the block starts cold
      if (!it->second->solved()) continue;
      const fs::path solution =
          dir_ / "points" / pointFolderName(j, spec_.values[j]) / "solution.json";
      try {
        TaskFile neighbour = request_.file;
        trajopt::applySweepParameter(neighbour, spec_.parameter, spec_.values[j]);
        warm_ = readPointWarmStart(solution.parent_path(), neighbour);
      } catch (const std::exception& e) {
        if (options_.on_warning)
          options_.on_warning(fmt::format("no warm start for point {} from {}: {}; starting cold",
                                          k, solution.string(), e.what()));
      }
      return;
    }
  }

  const SweepRequest& request_;
  const SweepRunOptions& options_;
  const trajopt::SweepSpec& spec_;
  fs::path dir_;
  SweepTable table_;
  std::map<int, const SweepRow*> finished_;
  std::vector<int> mine_, todo_;
  int workers_ = 1;
  std::map<int, int> block_of_;
  std::optional<trajopt::SweepWarmStart> warm_;
  int previous_ = -1;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace

bool SweepRun::anySolved() const {
  return std::any_of(table.rows.begin(), table.rows.end(),
                     [](const SweepRow& r) { return r.solved(); });
}

std::string pointText(const std::string& parameter, const SweepRow& row) {
  const auto num = [](double v) {
    return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("nan");
  };
  return fmt::format("{} = {}: {}{}, {} it, {:.0f} ms ({})", parameter, row.value, row.status,
                     row.solved() && std::isfinite(row.eta) ? ", eta " + num(row.eta) : "",
                     row.iterations, 1e3 * row.time_s, row.start);
}

double secondsLeft(const SweepProgress& p) {
  return p.done > 0 ? p.elapsed_s / p.done * (p.total - p.done) : 0.0;
}

std::vector<SummaryLine> sweepSummaryLines(const SweepTable& table) {
  const files::SweepSummary s = files::summarizeSweep(table, "");
  std::vector<SummaryLine> out;
  out.push_back({"points", fmt::format("{} of {} finished, {} solved, {} failed", s.finished,
                                       s.points, s.solved, s.finished - s.solved)});
  for (const auto& f : s.failed)
    out.push_back(
        {"failed", fmt::format("{} = {}: {}: {}", table.parameter, f.value, f.status, f.message)});
  if (!s.has_min_eta) {
    out.push_back({"min eta", "none (" + s.min_eta_note + ")"});
    return out;
  }
  std::string text =
      fmt::format("{:.5g} at {} = {} (grid)", s.min_eta, table.parameter, s.min_eta_value);
  if (s.min_eta_refined)
    text += fmt::format("; refined {:.5g} at {:.5g} (parabola)", s.min_eta_refined_eta,
                        s.min_eta_refined_value);
  else
    text += " (" + s.min_eta_note + ")";
  out.push_back({"min eta", text});
  return out;
}

void writePointFolder(const fs::path& folder, const trajopt::SweepPointResult& point,
                      bool simulation_files) {
  if (!point.solution) return;
  fs::create_directories(folder);
  files::writeSolutionFiles(folder, *point.file, *point.solution, simulation_files);
  if (point.solution->result.lambda.size() > 0)
    io::writeFileAtomically(folder / "multipliers.txt",
                            trajopt::multipliersText(trajopt::warmStartFrom(*point.solution)));
}

trajopt::SweepWarmStart readPointWarmStart(const fs::path& folder, const TaskFile& neighbour) {
  trajopt::SweepWarmStart start;
  start.trajectory = files::readWarmStart((folder / "solution.json").string(), neighbour.task);
  const fs::path multipliers = folder / "multipliers.txt";
  if (fs::exists(multipliers))
    trajopt::parseMultipliers(readResult(multipliers), multipliers.string(), start);
  return start;
}

void removePointFolder(const fs::path& folder) {
  std::error_code ec;
  for (const char* name : kPointFiles) fs::remove(folder / name, ec);
  fs::remove(folder, ec);  // only if empty: a file of the user's keeps it
}

std::string pointFolderName(int index, double value) {
  return fmt::format("{:03d}_{}", index, value);
}

int sweepWorkers(int requested, int points) {
  if (requested < 0)
    throw InputError("--processes", "",
                     "expected 0 (one per core) or a positive number of processes");
  int n = requested;
  if (n == 0) {
    n = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    n = std::min(n, std::max(1, points / kPointsPerWorker));
  }
  return std::max(1, std::min(n, points));
}

SweepRequest prepareSweep(const SweepSetup& setup) {
  SweepRequest request;
  request.file = loadTaskFile(setup.task_path);
  TaskFile& file = request.file;
  detail::applyRunOverrides(file, setup);
  if (setup.vary.empty())
    throw InputError("--vary", "", "expected NAME=START:STOP:STEP (see --help)");
  request.spec = trajopt::parseSweepSpec(setup.vary);
  if (!setup.shard.empty()) trajopt::parseShard(setup.shard, request.spec);
  trajopt::checkSweepParameter(file, request.spec.parameter);
  request.fingerprint = trajopt::fingerprint(sweepIdentity(setup, request));
  request.point = detail::runPointOptions(file, setup);
  request.cold = setup.cold;
  return request;
}

SweepRun runSweep(const SweepRequest& request, const SweepRunOptions& options) {
  const io::FolderLock claim = io::FolderLock::claim(options.output);
  SweepRunState state(request, options);
  if (options.on_plan) options.on_plan(state.plan());
  std::string worker_failure = detail::solveShardPoints(state, options.stop);
  return state.finish(std::move(worker_failure), options.stop.requested());
}

SweepTable mergeSweepFolders(const fs::path& output, const std::vector<fs::path>& inputs,
                             bool overwrite) {
  if (inputs.empty())
    throw InputError("sweep merge", "", "expected OUT and at least one DIR to merge");
  std::vector<SweepTable> tables;
  std::vector<std::string> labels;
  for (const fs::path& in : inputs) {
    tables.push_back(files::readSweepCsv(in / "sweep.csv"));
    labels.push_back((in / "sweep.csv").string());
  }
  const SweepTable merged = trajopt::mergeSweepTables(tables, labels);
  for (const fs::path& in : inputs)
    if (fs::exists(output) && fs::exists(in) && fs::equivalent(output, in))
      throw InputError(output.string(), "",
                       "the output is one of the inputs: merge into a new folder");
  const io::FolderLock claim = io::FolderLock::claim(output);
  if (fs::exists(output / "sweep.csv") && !overwrite)
    throw InputError((output / "sweep.csv").string(), "", "exists: pass --overwrite to replace it");
  fs::create_directories(output / "points");
  // Each row's point folder from the input that holds it (copies, so the inputs can go).
  for (std::size_t t = 0; t < tables.size(); ++t) {
    for (const SweepRow& r : tables[t].rows) {
      const fs::path from = inputs[t] / "points" / pointFolderName(r.index, r.value);
      if (!fs::is_directory(from)) continue;  // an invalid point has no folder
      const fs::path to = output / "points" / pointFolderName(r.index, r.value);
      fs::create_directories(to);
      for (const auto& entry : fs::directory_iterator(from))
        if (entry.is_regular_file())
          io::writeFileAtomically(to / entry.path().filename(), readResult(entry.path()));
    }
    if (fs::exists(inputs[t] / "robot.yaml") && !fs::exists(output / "robot.yaml"))
      io::writeFileAtomically(output / "robot.yaml", readResult(inputs[t] / "robot.yaml"));
  }
  writeTable(output, merged);
  writeSummary(output, merged);
  return merged;
}

}  // namespace jumpopt::study
