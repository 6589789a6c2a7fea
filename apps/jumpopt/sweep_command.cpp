// `jumpopt sweep TASK.yaml --vary NAME=START:STOP:STEP -o OUTDIR`: one task solved at every value
// of a parameter, each point warm-started from its finished neighbour (paper Sec. IV-C, Fig. 8),
// and `jumpopt sweep merge OUT DIR...`, which joins the outputs of shards.
//
// Crash safety. OUTDIR/sweep.csv is the record of finished points: after each point its folder
// OUTDIR/points/<index>_<value>/ is written (each file atomically), and then the whole CSV is
// rewritten atomically (io::writeFileAtomically: temporary file, fsync, rename). Rewriting, not
// appending, because an append that is killed, or a machine that loses power, can leave a torn
// last line, while a rename leaves the old file or the new one; the cost (the CSV of a thousand
// points is 200 kB) is nothing beside one solve. A kill between a point's folder and its row
// loses only that point, which --resume solves again.
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "jumpopt/files/result_folder.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/files/solution_files.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/child_process.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/trajopt/sweep.hpp"
#include "task_overrides.hpp"

namespace jumpopt::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using trajopt::SweepRow;
using trajopt::SweepTable;

constexpr int kExitInterrupted = 130;

struct SweepArgs {
  std::string task;
  std::string vary;
  std::string output = "out/sweep";
  std::string shard;
  int knots = cli::kNotGiven;
  std::optional<double> friction;
  std::vector<std::string> sets;  ///< --set NAME=VALUE, in order
  std::string motor_envelope;     ///< --motor-envelope paper|robot; empty: the task's
  int starts = cli::kNotGiven;
  int print_level = cli::kNotGiven;
  int processes = 0;
  bool resume = false;
  bool retry_failed = false;
  bool overwrite = false;
  bool cold = false;
  bool primal_only = false;
  bool simulation_files = false;
  bool no_verify = false;
  bool no_report = false;
};

struct MergeArgs {
  std::string output;
  std::vector<std::string> inputs;
  bool overwrite = false;
  bool no_report = false;
};

// SIGINT / SIGTERM: the first asks the sweep to stop after the current point; the handler then
// restores the default action, so a second signal ends the process at once (which loses nothing
// either, since every file is written atomically).
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void onStopSignal(int signal) {
  g_stop_signal = signal;
  std::signal(signal, SIG_DFL);
}

std::string readText(const std::string& path) { return io::readTextFile(path, io::kMaxResultFileBytes); }

std::string pointFolderName(int index, double value) { return fmt::format("{:03d}_{}", index, value); }

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("nan"); }


/// Progress on stderr: one redrawn bar on a terminal, one line per point otherwise.
class Progress {
 public:
  Progress(int total, int done) : total_(total), done_(done), tty_(::isatty(STDERR_FILENO) == 1) {}
  void point(const std::string& parameter, const SweepRow& row, double elapsed_s) {
    ++done_;
    const std::string what = fmt::format("{} = {}: {}{}, {} it, {:.0f} ms ({})", parameter, row.value, row.status,
                                         row.solved() && std::isfinite(row.eta) ? ", eta " + num(row.eta) : "",
                                         row.iterations, 1e3 * row.time_s, row.start);
    if (!tty_) {
      std::cerr << fmt::format("[{}/{}] {}", done_, total_, what) << (row.solved() ? "" : ": " + row.message) << "\n";
      return;
    }
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
    const double eta_s = done_ > 0 ? elapsed_s / done_ * (total_ - done_) : 0.0;
    std::cerr << fmt::format("\r\x1b[2K[{}{}] {}/{} {} | ETA {:.1f} s", std::string(filled, '#'),
                             std::string(kWidth - filled, '.'), done_, total_, what, eta_s)
              << std::flush;
  }
  void finish() {
    if (tty_) std::cerr << "\n";
  }

 private:
  int total_, done_;
  bool tty_;
};

json summaryJson(const SweepTable& table, const fs::path& dir) {
  json j;
  j["format"] = "jumpopt-sweep-summary";
  j["version"] = 1;
  j["parameter"] = table.parameter;
  j["task"] = table.task_fingerprint;
  j["points"] = table.points;
  int solved = 0;
  json failed = json::array();
  std::vector<const SweepRow*> by_value;
  double worst_energy_mismatch = 0.0;
  for (const SweepRow& r : table.rows) {
    if (r.solved()) {
      ++solved;
      by_value.push_back(&r);
      if (std::isfinite(r.energy) && std::isfinite(r.simulated_energy) && r.energy != 0)
        worst_energy_mismatch = std::max(worst_energy_mismatch, std::abs(r.simulated_energy - r.energy) / std::abs(r.energy));
    } else {
      failed.push_back({{"index", r.index}, {"value", r.value}, {"status", r.status}, {"message", r.message}});
    }
  }
  std::sort(by_value.begin(), by_value.end(), [](const SweepRow* a, const SweepRow* b) { return a->value < b->value; });
  bool have_energy = !by_value.empty();
  bool monotone = true;
  for (std::size_t i = 0; i < by_value.size(); ++i) {
    if (!std::isfinite(by_value[i]->energy)) have_energy = false;
    if (i > 0 && by_value[i]->energy < by_value[i - 1]->energy) monotone = false;
  }
  j["finished"] = table.rows.size();
  j["solved"] = solved;
  j["missing"] = std::max<int>(0, table.points - static_cast<int>(table.rows.size()));
  j["failed"] = failed;
  j["energy_increasing_in_value"] = have_energy ? json(monotone) : json(nullptr);
  j["energy_vs_simulation_max_relative_difference"] = have_energy ? json(worst_energy_mismatch) : json(nullptr);
  const trajopt::SweepMinimum m = trajopt::findMinimumEta(table.rows);
  if (m.found) {
    j["min_eta"] = {{"grid", {{"index", m.index}, {"value", m.value}, {"eta", m.eta}}},
                    {"refined", {{"value", m.refined_value}, {"eta", m.refined_eta}, {"refined", m.refined}}},
                    {"method", m.note}};
  } else {
    j["min_eta"] = nullptr;
    j["min_eta_note"] = m.note;
  }
  j["csv"] = (dir / "sweep.csv").string();
  return j;
}

void printSummary(const SweepTable& table) {
  int solved = 0;
  for (const auto& r : table.rows) solved += r.solved() ? 1 : 0;
  std::cout << fmt::format("points      {} of {} finished, {} solved, {} failed\n", table.rows.size(), table.points,
                           solved, table.rows.size() - solved);
  for (const auto& r : table.rows)
    if (!r.solved()) std::cout << fmt::format("failed      {} = {}: {}: {}\n", table.parameter, r.value, r.status, r.message);
  const trajopt::SweepMinimum m = trajopt::findMinimumEta(table.rows);
  if (m.found) {
    std::cout << fmt::format("min eta     {:.5g} at {} = {} (grid)", m.eta, table.parameter, m.value);
    if (m.refined) std::cout << fmt::format("; refined {:.5g} at {:.5g} (parabola)", m.refined_eta, m.refined_value);
    else std::cout << " (" << m.note << ")";
    std::cout << "\n";
  } else {
    std::cout << "min eta     none (" << m.note << ")\n";
  }
}

void writeTable(const fs::path& dir, const SweepTable& table) {
  io::writeFileAtomically(dir / "sweep.csv", trajopt::sweepCsvText(table));
}

void writeSummary(const fs::path& dir, const SweepTable& table) {
  io::writeFileAtomically(dir / "sweep_summary.json", summaryJson(table, dir).dump(2) + "\n");
}

/// The task file with the command line's overrides, and a fingerprint of everything that decides
/// the points' results: the task and robot files' text, the overrides, the parameter and values.
struct PreparedSweep {
  TaskFile file;
  trajopt::SweepSpec spec;
  std::string fingerprint;
};

PreparedSweep prepare(const SweepArgs& args) {
  PreparedSweep p;
  p.file = loadTaskFile(args.task);
  if (args.knots != cli::kNotGiven) p.file.task.knots = cli::wholeNumberOption("--knots", args.knots, 2, 2000);
  if (args.starts != cli::kNotGiven) cli::wholeNumberOption("--starts", args.starts, 1, 10000);
  if (args.print_level != cli::kNotGiven) cli::wholeNumberOption("--print-level", args.print_level, 0, 12);
  if (args.friction) cli::applyFriction(p.file, *args.friction);
  cli::applySettings(p.file, args.sets);
  cli::applyMotorEnvelope(p.file.task, args.motor_envelope);
  if (args.vary.empty()) throw InputError("--vary", "", "expected NAME=START:STOP:STEP (see --help)");
  p.spec = trajopt::parseSweepSpec(args.vary);
  if (!args.shard.empty()) trajopt::parseShard(args.shard, p.spec);
  trajopt::checkSweepParameter(p.file, p.spec.parameter);
  std::string identity = readText(args.task) + "\n--robot--\n" + readText(p.file.robot_path);
  identity += fmt::format("\n--knots {} --friction {} --starts {} --cold {} --primal {} --no-verify {}\n",
                          // not given: 0, as before kNotGiven, so that older sweeps still resume
                          std::max(args.knots, 0), args.friction ? fmt::format("{}", *args.friction) : "none",
                          std::max(args.starts, 0),
                          args.cold, args.primal_only, args.no_verify);
  for (const std::string& set : args.sets) identity += "--set " + set + "\n";
  if (!args.motor_envelope.empty()) identity += "--motor-envelope " + args.motor_envelope + "\n";
  identity += p.spec.parameter + "=";
  for (double v : p.spec.values) identity += fmt::format("{},", v);
  p.fingerprint = trajopt::fingerprint(identity);
  return p;
}

/// Worker processes for `points` points: `requested`, or for 0 one per core but at most one per
/// kPointsPerWorker points (each block's first point starts cold, and a short chain gains
/// little), never more than there are points.
constexpr int kPointsPerWorker = 4;
int sweepWorkers(int requested, int points) {
  if (requested < 0) throw InputError("--processes", "", "expected 0 (one per core) or a positive number of processes");
  int n = requested;
  if (n == 0) {
    n = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    n = std::min(n, std::max(1, points / kPointsPerWorker));
  }
  return std::max(1, std::min(n, points));
}

/// A row sent from a worker to the parent: the sweep CSV of that one row (the same text the
/// parent then writes, so a row reads back the same whichever process solved it).
struct SweepRowWire {
  std::string parameter, fingerprint;
  int points = 0;
  std::string encode(const SweepRow& row) const {
    SweepTable one;
    one.parameter = parameter;
    one.task_fingerprint = fingerprint;
    one.points = points;
    one.rows = {row};
    return trajopt::sweepCsvText(one);
  }
  SweepRow decode(const std::string& text) const {
    const SweepTable one = trajopt::parseSweepCsv(text, "a sweep worker's row");
    if (one.rows.size() != 1) throw std::runtime_error("a sweep worker sent a malformed row");
    return one.rows.front();
  }
};

/// Runs solve(k) for the points of each block in a forked worker (one per non-empty block; IPOPT
/// with Debian's MUMPS solves one problem at a time per process), and record(row) in this
/// process for every row as it arrives, so the CSV stays the one record of finished points.
/// solve returns no row to stop the worker (a stop signal). A SIGINT or SIGTERM here is passed
/// on to the workers, which stop after their current point; the workers die with this process
/// (io::forkWithPipe). Returns what went wrong with a worker, or empty.
std::string runInWorkers(const std::vector<std::vector<int>>& blocks,
                         const std::function<std::optional<SweepRow>(int)>& solve, const SweepRowWire& wire,
                         const std::function<void(const SweepRow&)>& record) {
  struct Worker {
    pid_t pid;
    int fd;
    std::string what;
    std::string buffer;
    bool open = true;
  };
  std::vector<Worker> workers;
  std::string failure;
  // In a worker: each point's row, framed as "<length>\n<row CSV>"; exit code 4 if the parent
  // stopped reading.
  const auto solveBlock = [&](const std::vector<int>& block, int fd) {
    for (int k : block) {
      const std::optional<SweepRow> row = solve(k);
      if (!row) break;
      const std::string text = wire.encode(*row);
      if (!io::writeAll(fd, std::to_string(text.size()) + "\n" + text)) return 4;
    }
    return 0;
  };
  for (const std::vector<int>& block : blocks) {
    if (block.empty()) continue;
    try {
      const io::ChildPipe child = io::forkWithPipe([&](int fd) { return solveBlock(block, fd); });
      workers.push_back({child.pid, child.fd, fmt::format("points {} to {}", block.front(), block.back()), std::string(), true});
    } catch (const std::runtime_error& e) {  // pipe or fork failed
      failure = std::string("cannot start a sweep worker: ") + e.what();
      break;
    }
  }
  bool passed_on = false;
  const auto anyOpen = [&]() {
    return std::any_of(workers.begin(), workers.end(), [](const Worker& w) { return w.open; });
  };
  while (anyOpen()) {
    if (g_stop_signal != 0 && !passed_on) {
      for (const Worker& w : workers) ::kill(w.pid, SIGTERM);
      passed_on = true;
    }
    std::vector<pollfd> polls;
    std::vector<Worker*> polled;
    for (Worker& w : workers) {
      if (!w.open) continue;
      polls.push_back({w.fd, POLLIN, 0});
      polled.push_back(&w);
    }
    if (::poll(polls.data(), polls.size(), 200) < 0) {
      if (errno == EINTR) continue;  // a signal: check it, poll again
      // Anything else would fail again at once: stop the workers rather than spin.
      if (!failure.empty()) failure += "; ";
      failure += std::string("polling the sweep workers failed: ") + std::strerror(errno);
      for (Worker& w : workers) {
        if (!w.open) continue;
        ::kill(w.pid, SIGTERM);
        ::close(w.fd);
        w.open = false;
      }
      break;
    }
    for (std::size_t i = 0; i < polls.size(); ++i) {
      if ((polls[i].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      Worker& w = *polled[i];
      char chunk[65536];
      const ssize_t n = ::read(w.fd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        ::close(w.fd);
        w.open = false;
        continue;
      }
      w.buffer.append(chunk, static_cast<std::size_t>(n));
      for (;;) {  // every complete frame: "<length>\n<row CSV>"
        const std::size_t newline = w.buffer.find('\n');
        if (newline == std::string::npos) break;
        const std::size_t length = std::stoul(w.buffer.substr(0, newline));
        if (w.buffer.size() < newline + 1 + length) break;
        record(wire.decode(w.buffer.substr(newline + 1, length)));
        w.buffer.erase(0, newline + 1 + length);
      }
    }
  }
  for (const Worker& w : workers) {
    const int status = io::waitForExit(w.pid);
    if (io::exitedCleanly(status)) continue;
    if (!failure.empty()) failure += "; ";
    failure += "the worker for " + w.what + " " + io::describeExit(status);
  }
  return failure;
}

int runSweep(const SweepArgs& args) {
  PreparedSweep p = prepare(args);
  const trajopt::SweepSpec& spec = p.spec;
  const fs::path dir(args.output);
  fs::create_directories(dir / "points");

  SweepTable table;
  table.parameter = spec.parameter;
  table.task_fingerprint = p.fingerprint;
  table.points = static_cast<int>(spec.values.size());
  const fs::path csv = dir / "sweep.csv";
  if (fs::exists(csv)) {
    if (args.resume) {
      SweepTable old = trajopt::readSweepCsv(csv);
      if (old.parameter != table.parameter || old.task_fingerprint != table.task_fingerprint || old.points != table.points)
        throw InputError(csv.string(), "task",
                         fmt::format("holds a different sweep ({} over {} points, task {}) than this command "
                                     "({} over {} points, task {}): use another -o, or --overwrite",
                                     old.parameter, old.points, old.task_fingerprint, table.parameter, table.points,
                                     table.task_fingerprint));
      for (const SweepRow& r : old.rows) {
        if (r.index >= table.points || r.value != spec.values[r.index])
          throw InputError(csv.string(), fmt::format("point {}", r.index), "does not match this sweep's values");
        if (r.solved() || !args.retry_failed) table.rows.push_back(r);
      }
    } else if (args.overwrite) {
      fs::remove(csv);
      fs::remove(dir / "sweep_summary.json");
      fs::remove_all(dir / "points");
      fs::create_directories(dir / "points");
    } else {
      throw InputError(csv.string(), "", "exists: pass --resume to continue that sweep, or --overwrite to start again");
    }
  } else if (args.overwrite) {
    fs::remove_all(dir / "points");
    fs::create_directories(dir / "points");
  }
  std::map<int, const SweepRow*> finished;
  for (const SweepRow& r : table.rows) finished[r.index] = &r;

  const std::vector<int> mine = spec.shardPoints();
  std::vector<int> todo;
  for (int k : mine)
    if (!finished.count(k)) todo.push_back(k);
  if (args.resume && !table.rows.empty())
    std::cerr << fmt::format("resuming: {} of this shard's {} points already finished\n", mine.size() - todo.size(),
                             mine.size());

  trajopt::SweepPointOptions options;
  options.solver = p.file.solver;
  if (args.print_level != cli::kNotGiven) options.solver->print_level = args.print_level;
  if (args.starts != cli::kNotGiven) options.starts = args.starts;
  options.verify = !args.no_verify;
  options.multipliers = !args.primal_only;

  // Worker processes solve contiguous blocks of this shard's points side by side, each block a
  // warm-started chain of its own (its first point starts cold). The blocks are cut from the
  // shard's whole point list, not from what is left, so a resumed sweep warm-starts every point
  // from the same neighbour as the uninterrupted one.
  const int workers = sweepWorkers(args.processes, static_cast<int>(mine.size()));
  std::map<int, int> block_of;  // point index -> block
  for (std::size_t i = 0; i < mine.size(); ++i)
    block_of[mine[i]] = static_cast<int>(i * workers / mine.size());

  // The warm start of a point: the trajectory of the last solved point before it in its block.
  // On resume it is read back from that point's solution.json (τ's coefficients included, so the
  // resumed points equal the uninterrupted ones).
  std::optional<trajopt::SweepWarmStart> warm;
  const auto loadWarm = [&](int k) {
    warm.reset();
    if (args.cold) return;
    for (int j = k - 1; j >= 0; --j) {
      auto it = finished.find(j);
      if (it == finished.end() || j % spec.shard_count != spec.shard_index - 1) continue;
      if (block_of.at(j) != block_of.at(k)) return;  // the block starts cold
      if (!it->second->solved()) continue;
      const fs::path solution = dir / "points" / pointFolderName(j, spec.values[j]) / "solution.json";
      try {
        TaskFile neighbour = p.file;
        trajopt::applySweepParameter(neighbour, spec.parameter, spec.values[j]);
        trajopt::SweepWarmStart start;
        start.trajectory = files::readWarmStart(solution.string(), neighbour.task);
        const fs::path multipliers = solution.parent_path() / "multipliers.txt";
        if (fs::exists(multipliers)) trajopt::parseMultipliers(readText(multipliers.string()), multipliers.string(), start);
        warm = std::move(start);
      } catch (const std::exception& e) {
        std::cerr << "warning: no warm start for point " << k << " from " << solution.string() << ": " << e.what()
                  << "; starting cold\n";
      }
      return;
    }
  };

  // One point: solved, its folder written, the warm start moved on.
  bool have_previous = false;
  int previous = -1;
  const auto solvePoint = [&](int k) {
    // The warm start comes from the last point of this run when it was the neighbour; else from
    // the files (first point after a resume, or after a gap).
    if (!have_previous || previous != k - spec.shard_count || block_of.at(previous) != block_of.at(k)) loadWarm(k);
    const double value = spec.values[k];
    trajopt::SweepPointResult point =
        trajopt::solveSweepPoint(p.file, spec.parameter, k, value, warm ? &*warm : nullptr, options);
    if (point.solution) {
      const fs::path folder = dir / "points" / pointFolderName(k, value);
      fs::create_directories(folder);
      files::writeSolutionFiles(folder, *point.file, *point.solution, args.simulation_files);
      if (point.solution->result.lambda.size() > 0)
        io::writeFileAtomically(folder / "multipliers.txt",
                                trajopt::multipliersText(trajopt::warmStartFrom(*point.solution)));
    }
    if (point.row.solved() && !args.cold) warm = trajopt::warmStartFrom(*point.solution);
    have_previous = true;
    previous = k;
    return point.row;
  };

  g_stop_signal = 0;
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  struct RestoreSignals {
    ~RestoreSignals() {
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
    }
  } restore_signals;

  std::cout << fmt::format("sweep       {} over {} values ({} to {}), shard {}/{}: {} points to run{}\n", spec.parameter,
                           spec.values.size(), spec.values.front(), spec.values.back(), spec.shard_index,
                           spec.shard_count, todo.size(),
                           workers > 1 ? fmt::format(" in {} processes", workers) : std::string());
  Progress progress(static_cast<int>(mine.size()), static_cast<int>(mine.size() - todo.size()));
  const auto started = std::chrono::steady_clock::now();
  // A finished point: its row recorded (the CSV rewritten whole) and shown.
  const auto record = [&](const SweepRow& row) {
    table.rows.push_back(row);
    writeTable(dir, table);
    progress.point(spec.parameter, table.rows.back(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    finished.clear();  // push_back may have moved the rows
    for (const SweepRow& r : table.rows) finished[r.index] = &r;
  };
  std::string worker_failure;
  if (workers == 1) {
    for (int k : todo) {
      if (g_stop_signal != 0) break;
      record(solvePoint(k));
    }
  } else {
    std::vector<std::vector<int>> blocks(workers);
    for (int k : todo) blocks[block_of.at(k)].push_back(k);
    SweepRowWire wire{table.parameter, table.task_fingerprint, table.points};
    worker_failure = runInWorkers(
        blocks,
        [&](int k) {
          return g_stop_signal != 0 ? std::optional<SweepRow>() : std::optional<SweepRow>(solvePoint(k));
        },
        wire, record);
  }
  progress.finish();
  std::sort(table.rows.begin(), table.rows.end(), [](const SweepRow& a, const SweepRow& b) { return a.index < b.index; });
  writeTable(dir, table);
  writeSummary(dir, table);
  printSummary(table);
  std::cout << "results     " << (dir / "sweep.csv").string() << "\n";
  if (!worker_failure.empty()) {
    std::cerr << "jumpopt: " << worker_failure << "; run the same command with --resume to solve its points\n";
    return 1;
  }
  if (g_stop_signal != 0) {
    std::size_t left = 0;
    for (int k : mine) left += finished.count(k) ? 0 : 1;
    std::cerr << fmt::format("jumpopt: sweep interrupted by signal {}: {} of this shard's {} points left; run the same "
                             "command with --resume to continue\n",
                             static_cast<int>(g_stop_signal), left, mine.size());
    return kExitInterrupted;
  }
  files::copyRobotFile(p.file.robot_path, dir);
  if (!args.no_report) writeReportFor(dir.string(), "");
  // Failed points are results (their rows say why), but a sweep without one solved point is a
  // failure for a script that runs it: every value invalid, or the task infeasible throughout.
  const bool any_solved =
      std::any_of(table.rows.begin(), table.rows.end(), [](const SweepRow& r) { return r.solved(); });
  if (!table.rows.empty() && !any_solved) {
    std::cerr << "jumpopt: no point of the sweep was solved (see the failed rows above)\n";
    return 1;
  }
  return 0;
}

int runMerge(const MergeArgs& args) {
  if (args.inputs.empty()) throw InputError("sweep merge", "", "expected OUT and at least one DIR to merge");
  std::vector<SweepTable> tables;
  for (const auto& in : args.inputs) tables.push_back(trajopt::readSweepCsv(fs::path(in) / "sweep.csv"));
  std::vector<std::string> labels;
  for (const auto& in : args.inputs) labels.push_back((fs::path(in) / "sweep.csv").string());
  const SweepTable merged = trajopt::mergeSweepTables(tables, labels);
  const fs::path out(args.output);
  for (const auto& in : args.inputs)
    if (fs::exists(out) && fs::exists(in) && fs::equivalent(out, in))
      throw InputError(args.output, "", "the output is one of the inputs: merge into a new folder");
  if (fs::exists(out / "sweep.csv") && !args.overwrite)
    throw InputError((out / "sweep.csv").string(), "", "exists: pass --overwrite to replace it");
  fs::create_directories(out / "points");
  // Each row's point folder from the input that holds it (copies, so the inputs can go).
  for (std::size_t t = 0; t < tables.size(); ++t) {
    for (const SweepRow& r : tables[t].rows) {
      const fs::path from = fs::path(args.inputs[t]) / "points" / pointFolderName(r.index, r.value);
      if (!fs::is_directory(from)) continue;  // an invalid point has no folder
      const fs::path to = out / "points" / pointFolderName(r.index, r.value);
      fs::create_directories(to);
      for (const auto& entry : fs::directory_iterator(from))
        if (entry.is_regular_file()) io::writeFileAtomically(to / entry.path().filename(), readText(entry.path().string()));
    }
    if (fs::exists(fs::path(args.inputs[t]) / "robot.yaml") && !fs::exists(out / "robot.yaml"))
      io::writeFileAtomically(out / "robot.yaml", readText((fs::path(args.inputs[t]) / "robot.yaml").string()));
  }
  writeTable(out, merged);
  writeSummary(out, merged);
  printSummary(merged);
  std::cout << "results     " << (out / "sweep.csv").string() << "\n";
  if (!args.no_report) writeReportFor(out.string(), "");
  return 0;
}

}  // namespace

void addSweepCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SweepArgs>();
  auto merge = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Solve a task at every value of a parameter, warm-starting each point from its neighbour (Fig. 8)");
  cmd->add_option("task", args->task, "Task file (YAML)");
  cmd->add_option("--vary", args->vary,
                  "NAME=START:STOP:STEP (STOP included when on the grid, else the last value before it) or NAME=V1,V2,...; NAME is goal_height [m], guide_friction "
                  "[N], slope [deg], mu, gear_ratio[.JOINT], link_length.LINK [m], body_mass [kg], "
                  "link_mass.LINK [kg], knots, order, p [m], foot_x.FOOT [m], z1 [m], duration [s], gravity, "
                  "min_takeoff_velocity");
  cmd->add_option("-o,--output", args->output, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--shard", args->shard, "i/n: run every n-th point starting at the i-th (1 <= i <= n)");
  cmd->add_flag("--resume", args->resume, "Continue the sweep in OUTDIR: skip its finished points");
  cmd->add_flag("--retry-failed", args->retry_failed, "With --resume: solve the failed points again");
  cmd->add_flag("--overwrite", args->overwrite, "Discard an existing sweep in OUTDIR");
  cmd->add_option("--knots", args->knots, "Override the task's N");
  cmd->add_option("--set", args->sets,
                  "NAME=VALUE: hold a task parameter at a value (any NAME of --vary; repeatable)");
  cmd->add_option("--motor-envelope", args->motor_envelope,
                  "paper (eq. 17: braking limited like driving) or robot (each motor's braking, as simulated)");
  cmd->add_option("--friction", args->friction, "Guide friction d_f on the body's z rail [N]");
  cmd->add_option("--starts", args->starts, "Multistart per point (default: the task file's)");
  cmd->add_option("--print-level", args->print_level, "IPOPT output level (0-12)");
  cmd->add_option("--processes", args->processes,
                  "Worker processes, each solving a contiguous block of the points as a warm-started chain "
                  "(0: one per core, at most one per 4 points; 1: in this process)");
  cmd->add_flag("--cold", args->cold, "Start every point from the default guess (no warm start)");
  cmd->add_flag("--primal-warm-start", args->primal_only,
                "Warm-start from the neighbour's trajectory only, not its multipliers");
  cmd->add_flag("--no-verify", args->no_verify, "Skip the open-loop simulations");
  cmd->add_flag("--simulation-files", args->simulation_files,
                "Also write each point's simulation.{json,csv} (about 0.5 MB a point)");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html");
  cmd->require_subcommand(0, 1);

  CLI::App* merge_cmd = cmd->add_subcommand("merge", "Join the output folders of shards into one sweep");
  merge_cmd->add_option("out", merge->output, "Output directory of the merged sweep")->required();
  merge_cmd->add_option("dirs", merge->inputs, "Shard output directories")->required();
  merge_cmd->add_flag("--overwrite", merge->overwrite, "Replace an existing merged sweep in OUT");
  merge_cmd->add_flag("--no-report", merge->no_report, "Do not write report.html");
  merge_cmd->callback([merge, &action]() { action = [merge]() { return runMerge(*merge); }; });

  cmd->callback([args, merge_cmd, &action]() {
    if (merge_cmd->parsed()) return;
    if (args->task.empty()) throw CLI::RequiredError("task");
    action = [args]() { return runSweep(*args); };
  });
}

}  // namespace jumpopt::cli
