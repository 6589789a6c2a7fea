#include "jumpopt/study/design_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>

#include "jumpopt/files/result_folder.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/study/task_settings.hpp"
#include "point_chains.hpp"

namespace jumpopt::study {

namespace fs = std::filesystem;
using files::StudyRow;
using files::StudyTable;

namespace {

std::string readResult(const fs::path& path) {
  return io::readTextFile(path.string(), io::kMaxResultFileBytes);
}

void writeTable(const fs::path& dir, const StudyTable& table) {
  io::writeFileAtomically(dir / "study.csv", files::studyCsvText(table));
}

void writeSummary(const fs::path& dir, const StudyTable& table) {
  io::writeFileAtomically(dir / "study_summary.json",
                          files::studySummaryJsonText(table, dir / "study.csv"));
}

/// Everything that decides the points' results, as the sweep's identity has it, with the points.
std::string studyIdentity(const StudySetup& setup, const StudyRequest& request) {
  std::string identity = io::readTextFile(setup.task_path) + "\n--robot--\n" +
                         io::readTextFile(request.file.robot_path);
  identity += fmt::format("\n--knots {} --friction {} --starts {} --cold {} --primal {} "
                          "--no-verify {}\n",
                          std::max(setup.knots.value_or(0), 0),
                          setup.friction ? fmt::format("{}", *setup.friction) : "none",
                          std::max(setup.starts.value_or(0), 0), setup.cold, setup.primal_only,
                          setup.no_verify);
  for (const std::string& set : setup.sets) identity += "--set " + set + "\n";
  if (!setup.motor_envelope.empty()) identity += "--motor-envelope " + setup.motor_envelope + "\n";
  identity += std::string(toString(request.points.kind)) + ":";
  for (const std::string& name : request.points.names) identity += name + ",";
  for (const auto& point : request.points.values)
    for (double v : point) identity += fmt::format("{},", v);
  return identity;
}

StudyTable emptyTable(const StudyRequest& request) {
  StudyTable table;
  table.kind = toString(request.points.kind);
  table.parameters = request.points.names;
  table.task_fingerprint = request.fingerprint;
  table.points = static_cast<int>(request.points.size());
  table.pareto = request.pareto;
  return table;
}

/// What a study run leaves in DIR/points: the folders of the rows of `csv` (by name).
void removeStudyOutputs(const fs::path& dir) {
  if (fs::exists(dir / "study.csv")) {
    try {
      for (const StudyRow& r : files::readStudyCsv(dir / "study.csv").rows)
        removePointFolder(dir / "points" / studyPointFolderName(r));
    } catch (const InputError&) {
      // An unreadable table names no folders: they stay, and the new run writes over them.
    }
  }
  fs::remove(dir / "study.csv");
  fs::remove(dir / "study_summary.json");
  io::removeAbandonedTemporaryFiles(dir);
}

/// The finished rows of a study already in `dir`, as options.existing says.
std::vector<StudyRow> claimFolder(const fs::path& dir, const StudyTable& table,
                                  const StudyRequest& request, const StudyRunOptions& options) {
  const fs::path csv = dir / "study.csv";
  std::vector<StudyRow> rows;
  if (options.existing == ExistingSweep::Overwrite) removeStudyOutputs(dir);
  fs::create_directories(dir / "points");
  if (options.existing == ExistingSweep::Overwrite || !fs::exists(csv)) return rows;
  if (options.existing == ExistingSweep::Refuse)
    throw InputError(csv.string(), "",
                     "exists: pass --resume to continue that study, or --overwrite to start again");
  io::removeAbandonedTemporaryFiles(dir);
  const StudyTable old = files::readStudyCsv(csv);
  if (old.kind != table.kind || old.parameters != table.parameters ||
      old.task_fingerprint != table.task_fingerprint || old.points != table.points)
    throw InputError(csv.string(), "task",
                     fmt::format("holds a different study ({} of {} points, task {}) than this "
                                 "command ({} of {} points, task {}): use another -o, or "
                                 "--overwrite",
                                 old.kind, old.points, old.task_fingerprint, table.kind,
                                 table.points, table.task_fingerprint));
  for (const StudyRow& r : old.rows) {
    if (r.point.index >= table.points || r.values != request.points.values[r.point.index])
      throw InputError(csv.string(), fmt::format("point {}", r.point.index),
                       "does not match this study's points");
    if (r.point.solved() || !options.retry_failed) rows.push_back(r);
  }
  return rows;
}

/// A row from a worker to the parent: the study CSV of that one row.
struct RowWire {
  StudyTable header;
  std::string encode(const StudyRow& row) const {
    StudyTable one = header;
    one.rows = {row};
    return files::studyCsvText(one);
  }
  StudyRow decode(std::string_view text) const {
    const StudyTable one = files::parseStudyCsv(std::string(text), "a study worker's row");
    if (one.rows.size() != 1) throw std::runtime_error("a study worker sent a malformed row");
    return one.rows.front();
  }
};

files::StartSpread spreadOf(const trajopt::JumpSolution& solution) {
  files::StartSpread s;
  s.starts = static_cast<int>(solution.starts.size());
  const double inf = std::numeric_limits<double>::infinity();
  double omin = inf, omax = -inf, amin = inf, amax = -inf;
  for (const trajopt::StartOutcome& start : solution.starts) {
    if (start.status != SolveStatus::Success && start.status != SolveStatus::AcceptableLevel)
      continue;
    ++s.converged;
    omin = std::min(omin, start.objective);
    omax = std::max(omax, start.objective);
    amin = std::min(amin, start.apex);
    amax = std::max(amax, start.apex);
  }
  if (s.converged > 0) {
    s.objective_min = omin;
    s.objective_max = omax;
    s.apex_min = amin;
    s.apex_max = amax;
  }
  return s;
}

bool changesNlpSize(const std::vector<std::string>& names) {
  return std::any_of(names.begin(), names.end(),
                     [](const std::string& n) { return n == "knots" || n == "order"; });
}

}  // namespace

namespace {

/// The state of one run: the table, the finished points, the warm starts of this process.
class StudyRunState {
 public:
  StudyRunState(const StudyRequest& request, const StudyRunOptions& options)
      : request_(request), options_(options), dir_(options.output), distance_(request.points) {
    table_ = emptyTable(request);
    table_.rows = claimFolder(dir_, table_, request, options);
    index();
    mine_ = request.shardPoints();
    for (int k : mine_)
      if (!finished_.count(k)) todo_.push_back(k);
    workers_ = sweepWorkers(options.processes, static_cast<int>(mine_.size()));
    // Blocks cut from the shard's whole run order (not from what is left), as the sweep's are,
    // so that a resumed study warm-starts every point from the same neighbour.
    for (std::size_t i = 0; i < mine_.size(); ++i)
      block_of_[mine_[i]] = static_cast<int>(i * workers_ / mine_.size());
    point_options_ = request.point;
    if (changesNlpSize(request.points.names)) point_options_.multipliers = false;
  }

  SweepPlan plan() const {
    return {table_.points, static_cast<int>(mine_.size()),
            static_cast<int>(mine_.size() - todo_.size()), static_cast<int>(todo_.size()),
            workers_};
  }
  const std::vector<int>& todo() const { return todo_; }
  int blockOf(int k) const { return block_of_.at(k); }
  int workers() const { return workers_; }
  RowWire wire() const { return {emptyTable(request_)}; }

  /// One point: the parameters applied, solved from its warm start, its folder written.
  StudyRow solvePoint(int k) {
    StudyRow row;
    row.point.index = k;  // names the point's folder
    row.values = request_.points.values[k];
    const std::vector<std::string>& names = request_.points.names;
    TaskFile base = request_.file;
    try {
      // All but the last here; solveSweepPoint applies the last (and catches its errors).
      for (std::size_t p = 0; p + 1 < names.size(); ++p)
        trajopt::applySweepParameter(base, names[p], row.values[p]);
    } catch (const InputError& e) {
      row.point.status = "invalid";
      row.point.message = e.what();
      row.point.start = trajopt::toString(trajopt::SweepStart::Cold);
      return row;
    }
    const int from = warmSource(k);
    const trajopt::SweepWarmStart* warm = from >= 0 ? warmStart(from) : nullptr;
    trajopt::SweepPointResult point =
        trajopt::solveSweepPoint(base, names.back(), k, row.values.back(), warm, point_options_);
    writePointFolder(dir_ / "points" / studyPointFolderName(row), point, options_.simulation_files);
    row.point = point.row;
    row.point.value = files::kSweepNaN;
    if (point.solution) {
      row.verification = trajopt::toString(point.solution->verification.status);
      row.spread = spreadOf(*point.solution);
    }
    if (row.point.solved() && !request_.cold) warm_[k] = trajopt::warmStartFrom(*point.solution);
    return row;
  }

  void record(const StudyRow& row) {
    table_.rows.push_back(row);
    writeTable(dir_, table_);
    index();
    if (options_.on_point)
      options_.on_point(
          {table_.rows.back(), static_cast<int>(finishedMine()), static_cast<int>(mine_.size()),
           std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count()});
  }

  StudyRun finish(std::string worker_failure, bool interrupted) {
    std::sort(table_.rows.begin(), table_.rows.end(),
              [](const StudyRow& a, const StudyRow& b) { return a.point.index < b.point.index; });
    files::markPareto(table_, files::parseParetoSpec(request_.pareto, table_));
    writeTable(dir_, table_);
    writeSummary(dir_, table_);
    StudyRun run;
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
    for (const StudyRow& r : table_.rows) finished_[r.point.index] = &r;
  }
  std::size_t finishedMine() const {
    return std::count_if(mine_.begin(), mine_.end(), [&](int k) { return finished_.count(k) > 0; });
  }

  /// The warm start of point k: the solved point nearest to it (scaled distance; ties: the later
  /// one) among this shard's points before it in its block; -1 for none (the block's first
  /// point, a cold study). In a serpentine grid that is the point before it; in a chain, the
  /// nearest solved. The same choice whether the points were solved in this run or read back.
  int warmSource(int k) const {
    if (request_.cold) return -1;
    // The solved points: those read back (finished_) and, in a worker process, whose rows the
    // parent records, those this process solved (warm_).
    std::set<int> solved;
    for (const auto& [j, row] : finished_)
      if (row->point.solved()) solved.insert(j);
    for (const auto& [j, start] : warm_) solved.insert(j);
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int j : solved) {
      if (j >= k || !block_of_.count(j) || block_of_.at(j) != block_of_.at(k)) continue;
      const double d = distance_(request_.points.values[j], request_.points.values[k]);
      if (d <= best_distance) {
        best = j;
        best_distance = d;
      }
    }
    return best;
  }

  /// Point j's warm start: from memory when this process solved it, else from its folder.
  const trajopt::SweepWarmStart* warmStart(int j) {
    if (auto it = warm_.find(j); it != warm_.end()) return &it->second;
    StudyRow named;
    named.point.index = j;
    named.values = request_.points.values[j];
    const fs::path folder = dir_ / "points" / studyPointFolderName(named);
    try {
      TaskFile neighbour = request_.file;
      for (std::size_t p = 0; p < request_.points.names.size(); ++p)
        trajopt::applySweepParameter(neighbour, request_.points.names[p],
                                     request_.points.values[j][p]);
      return &(warm_[j] = readPointWarmStart(folder, neighbour));
    } catch (const std::exception& e) {
      if (options_.on_warning)
        options_.on_warning(
            fmt::format("no warm start from {}: {}; starting cold", folder.string(), e.what()));
    }
    return nullptr;
  }

  const StudyRequest& request_;
  const StudyRunOptions& options_;
  fs::path dir_;
  ScaledDistance distance_;
  trajopt::SweepPointOptions point_options_;
  StudyTable table_;
  std::map<int, const StudyRow*> finished_;
  std::vector<int> mine_, todo_;
  int workers_ = 1;
  std::map<int, int> block_of_;
  std::map<int, trajopt::SweepWarmStart> warm_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

StudyPoints makePoints(const StudySetup& setup) {
  const int ways = (setup.varies.empty() ? 0 : 1) + (setup.sample > 0 ? 1 : 0) +
                   (setup.points_file.empty() ? 0 : 1);
  if (ways != 1)
    throw InputError("--vary", "",
                     "expected the points from exactly one of --vary (a grid), --sample N --box "
                     "(a sample) or --points FILE.csv");
  if (!setup.varies.empty()) return gridStudy(setup.varies);
  if (!setup.points_file.empty()) return readStudyPoints(setup.points_file);
  std::vector<BoxSide> box;
  for (const std::string& side : setup.box) box.push_back(parseBoxSide(side));
  return sampleStudy(setup.sample, box, setup.seed, parseSampleMethod(setup.method));
}

}  // namespace

std::vector<int> StudyRequest::shardPoints() const {
  std::vector<int> out;
  for (int k = 0; k < static_cast<int>(points.size()); ++k)
    if (k % shard_count == shard_index - 1) out.push_back(k);
  return out;
}

bool StudyRun::anySolved() const {
  return std::any_of(table.rows.begin(), table.rows.end(),
                     [](const StudyRow& r) { return r.point.solved(); });
}

StudyRequest prepareStudy(const StudySetup& setup) {
  StudyRequest request;
  request.file = loadTaskFile(setup.task_path);
  TaskFile& file = request.file;
  detail::applyRunOverrides(file, setup);
  request.points = makePoints(setup);
  for (const std::string& name : request.points.names) trajopt::checkSweepParameter(file, name);
  if (!setup.shard.empty()) {
    trajopt::SweepSpec shard;
    trajopt::parseShard(setup.shard, shard);
    request.shard_index = shard.shard_index;
    request.shard_count = shard.shard_count;
  }
  // --pareto checked now, against the columns study.csv will have.
  files::StudyTable columns;
  columns.parameters = request.points.names;
  request.pareto = files::parseParetoSpec(setup.pareto, columns).text();
  request.fingerprint = trajopt::fingerprint(studyIdentity(setup, request));
  request.point = detail::runPointOptions(file, setup);
  request.cold = setup.cold;
  return request;
}

StudyRun runStudy(const StudyRequest& request, const StudyRunOptions& options) {
  const io::FolderLock claim = io::FolderLock::claim(options.output);
  StudyRunState state(request, options);
  if (options.on_plan) options.on_plan(state.plan());
  std::string worker_failure = detail::solveShardPoints(state, options.stop);
  return state.finish(std::move(worker_failure), options.stop.requested());
}

StudyTable mergeStudyFolders(const fs::path& output, const std::vector<fs::path>& inputs,
                             bool overwrite, const std::string& pareto) {
  if (inputs.empty())
    throw InputError("study merge", "", "expected OUT and at least one DIR to merge");
  std::vector<StudyTable> tables;
  std::vector<std::string> labels;
  for (const fs::path& in : inputs) {
    tables.push_back(files::readStudyCsv(in / "study.csv"));
    labels.push_back((in / "study.csv").string());
  }
  StudyTable merged = files::mergeStudyTables(tables, labels);
  for (const fs::path& in : inputs)
    if (fs::exists(output) && fs::exists(in) && fs::equivalent(output, in))
      throw InputError(output.string(), "",
                       "the output is one of the inputs: merge into a new folder");
  const io::FolderLock claim = io::FolderLock::claim(output);
  if (fs::exists(output / "study.csv") && !overwrite)
    throw InputError((output / "study.csv").string(), "", "exists: pass --overwrite to replace it");
  fs::create_directories(output / "points");
  for (std::size_t t = 0; t < tables.size(); ++t) {
    for (const StudyRow& r : tables[t].rows) {
      const fs::path from = inputs[t] / "points" / studyPointFolderName(r);
      if (!fs::is_directory(from)) continue;  // an invalid point has no folder
      const fs::path to = output / "points" / studyPointFolderName(r);
      fs::create_directories(to);
      for (const auto& entry : fs::directory_iterator(from))
        if (entry.is_regular_file())
          io::writeFileAtomically(to / entry.path().filename(), readResult(entry.path()));
    }
    if (fs::exists(inputs[t] / "robot.yaml") && !fs::exists(output / "robot.yaml"))
      io::writeFileAtomically(output / "robot.yaml", readResult(inputs[t] / "robot.yaml"));
  }
  // The front of the whole study: a shard's front is only its own points'.
  files::markPareto(merged,
                    files::parseParetoSpec(pareto.empty() ? merged.pareto : pareto, merged));
  writeTable(output, merged);
  writeSummary(output, merged);
  return merged;
}

std::string studyPointFolderName(const StudyRow& row) {
  std::string name = fmt::format("{:04d}", row.point.index);
  for (double v : row.values) name += fmt::format("_{}", v);
  return name;
}

std::string studyPointText(const StudyTable& table, const StudyRow& row) {
  std::string where;
  for (std::size_t p = 0; p < table.parameters.size(); ++p)
    where += fmt::format("{}{} = {}", p ? ", " : "", table.parameters[p], row.values[p]);
  const auto& r = row.point;
  std::string text = fmt::format("{}: {}", where, r.status);
  if (r.solved() && std::isfinite(r.eta)) text += fmt::format(", eta {:.6g}", r.eta);
  if (std::isfinite(r.simulated_apex)) text += fmt::format(", apex {:.4g} m", r.simulated_apex);
  return text + fmt::format(", {} it, {:.0f} ms ({})", r.iterations, 1e3 * r.time_s, r.start);
}

double secondsLeft(const StudyProgress& p) {
  return secondsLeft(SweepProgress{p.row.point, p.done, p.total, p.elapsed_s});
}

std::string progressText(const StudyTable& table, const StudyProgress& p, bool terminal) {
  const std::string what = studyPointText(table, p.row);
  if (!terminal)
    return fmt::format("[{}/{}] {}{}\n", p.done, p.total, what,
                       p.row.point.solved() ? "" : ": " + p.row.point.message);
  return fmt::format("\r\x1b[2K{}/{} done, {:.0f} s left | {}", p.done, p.total, secondsLeft(p),
                     what);
}

std::vector<SummaryLine> studySummaryLines(const StudyTable& table) {
  int solved = 0, front = 0;
  std::vector<SummaryLine> out;
  for (const StudyRow& r : table.rows) {
    solved += r.point.solved() ? 1 : 0;
    front += r.pareto ? 1 : 0;
  }
  out.push_back(
      {"points", fmt::format("{} of {} finished, {} solved, {} failed", table.rows.size(),
                             table.points, solved, static_cast<int>(table.rows.size()) - solved)});
  for (const StudyRow& r : table.rows)
    if (!r.point.solved())
      out.push_back({"failed", studyPointText(table, r) + ": " + r.point.message});
  const int best = files::bestStudyRow(table);
  out.push_back(
      {"best", best < 0 ? std::string("none (no solved point)")
                        : fmt::format("objective {:.6g} at {}", table.rows[best].point.objective,
                                      studyPointText(table, table.rows[best]))});
  if (!table.pareto.empty())
    out.push_back({"pareto", fmt::format("{} points on the front of {}", front, table.pareto)});
  return out;
}

}  // namespace jumpopt::study
