// Parameter sweeps (trajopt/sweep.hpp, `jumpopt sweep`): the grid and its parsing, the named
// parameters, sweep.csv, the η minimum, failed points kept with their reason; through the CLI, a
// sweep killed (SIGKILL) mid-run and resumed gives the rows of an uninterrupted one, and two
// shards merged give the rows of the unsharded sweep.
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using files::SweepRow;
using files::SweepTable;

const std::string kTask =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/single_leg_max_height.yaml";

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// --- the grid --------------------------------------------------------------------------------

TEST(SweepGrid, FloatStepIncludesStop) {
  // 0.75 / 0.025 computes as 29.999999999999996: STOP must still be the 31st value.
  const auto v = trajopt::sweepGrid(0.30, 1.05, 0.025);
  ASSERT_EQ(v.size(), 31u);
  EXPECT_EQ(v.front(), 0.30);
  EXPECT_EQ(v.back(), 1.05);
  EXPECT_EQ(v[12], 0.6);  // no accumulated rounding: the decimal value itself
  EXPECT_EQ(trajopt::sweepGrid(0, 1, 0.1).size(), 11u);
  EXPECT_EQ(trajopt::sweepGrid(0, 1, 0.1)[3], 0.3);
  // STOP off the grid: the last value below it.
  const auto off = trajopt::sweepGrid(0, 1, 0.3);
  ASSERT_EQ(off.size(), 4u);
  EXPECT_EQ(off.back(), 0.9);
  // Descending, and a single value.
  EXPECT_EQ(trajopt::sweepGrid(1, 0, -0.5), (std::vector<double>{1, 0.5, 0}));
  EXPECT_EQ(trajopt::sweepGrid(2, 2, 1), std::vector<double>{2});
}

TEST(SweepGrid, BadRangesAreInputErrors) {
  EXPECT_NE(errorOf([] { trajopt::sweepGrid(0, 1, 0); }).find("zero"), std::string::npos);
  EXPECT_NE(errorOf([] { trajopt::sweepGrid(0, 1, -0.1); }).find("points away"), std::string::npos);
  EXPECT_NE(errorOf([] { trajopt::sweepGrid(0, 1, 1e-7); }).find("100000"), std::string::npos);
}

TEST(SweepSpec, ParsesRangesListsAndShards) {
  auto spec = trajopt::parseSweepSpec("goal_height=0.30:1.05:0.025");
  EXPECT_EQ(spec.parameter, "goal_height");
  EXPECT_EQ(spec.values.size(), 31u);
  spec = trajopt::parseSweepSpec(" mu = 0.5, 0.8,1 ");
  EXPECT_EQ(spec.parameter, "mu");
  EXPECT_EQ(spec.values, (std::vector<double>{0.5, 0.8, 1}));
  for (const char* bad :
       {"goal_height", "=1:2:1", "x=1:2", "x=1:b:1", "x=1,,2", "x=1:2:nan", "x=0x1,0.5"})
    EXPECT_NE(errorOf([&] { trajopt::parseSweepSpec(bad); }).find("--vary"), std::string::npos)
        << bad;

  spec = trajopt::parseSweepSpec("mu=1:5:1");
  trajopt::parseShard("2/2", spec);
  EXPECT_EQ(spec.shardPoints(), (std::vector<int>{1, 3}));
  trajopt::parseShard("1/2", spec);
  EXPECT_EQ(spec.shardPoints(), (std::vector<int>{0, 2, 4}));
  trajopt::parseShard("3/3", spec);
  EXPECT_EQ(spec.shardPoints(), (std::vector<int>{2}));
  for (const char* bad : {"0/2", "3/2", "1/0", "a/b", "1", "1/2/3", "1.5/2"})
    EXPECT_NE(errorOf([&] { trajopt::parseShard(bad, spec); }).find("--shard"), std::string::npos)
        << bad;
}

// --- the parameters --------------------------------------------------------------------------

TEST(SweepParameter, SetsTheTaskAndTheModel) {
  const TaskFile base = loadTaskFile(kTask);
  TaskFile f = base;
  trajopt::applySweepParameter(f, "guide_friction", 9.126);
  EXPECT_EQ(f.task.model.body.coordinates[1].friction, 9.126);
  trajopt::applySweepParameter(f, "slope", 10);
  EXPECT_NEAR(f.task.slope, 10 * M_PI / 180, 1e-15);
  trajopt::applySweepParameter(f, "mu", 0.8);
  EXPECT_EQ(f.task.friction_mu, 0.8);
  trajopt::applySweepParameter(f, "goal_height", 0.8);
  ASSERT_TRUE(f.task.goal_height.has_value());
  EXPECT_EQ(*f.task.goal_height, 0.8);
  trajopt::applySweepParameter(f, "gear_ratio", 12);
  EXPECT_EQ(f.task.model.joints[0].motor->gear_ratio, 12);
  trajopt::applySweepParameter(f, "gear_ratio.hip", 30);
  EXPECT_EQ(f.task.model.joints[0].motor->gear_ratio, 30);
  trajopt::applySweepParameter(f, "knots", 12);
  EXPECT_EQ(f.task.knots, 12);
  trajopt::applySweepParameter(f, "p", 0.0809);
  EXPECT_EQ(f.task.foot_x[0].initial, 0.0809);
  EXPECT_FALSE(f.task.foot_x[0].free);
  trajopt::applySweepParameter(f, "z1", 0.03);
  EXPECT_FALSE(f.task.initial_body_height.free);
  EXPECT_EQ(f.task.initial_body_height.initial, 0.03);
  trajopt::applySweepParameter(f, "torque_regularization", 1e-6);
  EXPECT_EQ(f.task.torque_regularization, 1e-6);
}

TEST(SweepParameter, LinkLengthScalesTheLinkAndWhatItCarries) {
  const TaskFile base = loadTaskFile(kTask);
  TaskFile f = base;
  trajopt::applySweepParameter(f, "link_length.femur", 0.3);  // s = 1.5
  const auto& femur = f.task.model.joints[0].link;
  EXPECT_DOUBLE_EQ(femur.length, 0.3);
  EXPECT_DOUBLE_EQ(femur.com.x(), 0.15);
  EXPECT_DOUBLE_EQ(femur.inertia, base.task.model.joints[0].link.inertia * 2.25);
  EXPECT_DOUBLE_EQ(femur.mass, base.task.model.joints[0].link.mass);
  EXPECT_DOUBLE_EQ(f.task.model.joints[1].position.x(), 0.3);  // the knee at the femur's end
  EXPECT_DOUBLE_EQ(f.task.model.feet[0].position.x(), 0.2);    // the foot is on the tibia
  trajopt::applySweepParameter(f, "link_length.tibia", 0.25);
  EXPECT_DOUBLE_EQ(f.task.model.feet[0].position.x(), 0.25);
  trajopt::applySweepParameter(f, "link_mass.tibia", 0.17);
  EXPECT_DOUBLE_EQ(f.task.model.joints[1].link.inertia,
                   base.task.model.joints[1].link.inertia * 2 * 1.5625);
}

TEST(SweepParameter, UnknownNamesListTheValidOnesAndBadValuesAreRejected) {
  TaskFile f = loadTaskFile(kTask);
  const std::string unknown = errorOf([&] { trajopt::applySweepParameter(f, "gear", 2); });
  EXPECT_NE(unknown.find("unknown parameter"), std::string::npos) << unknown;
  for (const char* name : {"goal_height", "guide_friction", "slope [deg]", "gear_ratio.hip",
                           "link_length.femur", "link_length.tibia", "body_mass", "knots"})
    EXPECT_NE(unknown.find(name), std::string::npos) << name << " missing from: " << unknown;
  // The knee has no motor; there is no link "shin".
  EXPECT_NE(errorOf([&] { trajopt::applySweepParameter(f, "gear_ratio.knee", 2); }).find("unknown"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              trajopt::applySweepParameter(f, "link_length.shin", 2);
            }).find("unknown"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { trajopt::checkSweepParameter(f, "link_length"); }).find("unknown"),
            std::string::npos);
  EXPECT_EQ(errorOf([&] { trajopt::checkSweepParameter(f, "link_length.femur"); }), "");
  EXPECT_NE(errorOf([&] { trajopt::applySweepParameter(f, "mu", -1); }).find("positive"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { trajopt::applySweepParameter(f, "guide_friction", -1); }).find(">= 0"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { trajopt::applySweepParameter(f, "knots", 2.5); }).find("whole number"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { trajopt::applySweepParameter(f, "slope", 95); }).find("degrees"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              trajopt::applySweepParameter(f, "torque_regularization", -1e-6);
            }).find(">= 0"),
            std::string::npos);
}

// --- sweep.csv, merge, the η minimum ---------------------------------------------------------

SweepRow row(int index, double value, const std::string& status, double objective) {
  SweepRow r;
  r.index = index;
  r.value = value;
  r.status = status;
  r.objective = objective;
  r.iterations = 4;
  r.time_s = 0.02;
  r.start = "warm";
  return r;
}

TEST(SweepCsv, RoundTripsAndKeepsTheReportHeader) {
  SweepTable t;
  t.parameter = "goal_height";
  t.task_fingerprint = "0123456789abcdef";
  t.points = 3;
  t.rows = {row(2, 0.5, "IterationLimit", -1.0 / 3), row(0, 0.3, "solved", -2.0025)};
  t.rows[0].message = "warm start failed (\"x\", y); then, cold\nnewline";
  t.rows[1].energy = 19.72;
  t.rows[1].eta = 0.97;
  const std::string text = files::sweepCsvText(t);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "# format: jumpopt-sweep, version 1");
  std::getline(lines, line);
  EXPECT_EQ(line, "# parameter: goal_height");
  std::getline(lines, line);
  std::getline(lines, line);
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("value,status,objective,energy,eta,T,iterations,time_s,simulated_apex,", 0),
            0u)
      << line;
  const SweepTable back = files::parseSweepCsv(text, "sweep.csv");
  EXPECT_EQ(back.parameter, t.parameter);
  EXPECT_EQ(back.task_fingerprint, t.task_fingerprint);
  EXPECT_EQ(back.points, 3);
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.rows[0].index, 0);             // sorted by index
  EXPECT_EQ(back.rows[1].objective, -1.0 / 3);  // exact round trip
  EXPECT_EQ(back.rows[0].energy, 19.72);
  EXPECT_TRUE(std::isnan(back.rows[1].energy));
  EXPECT_EQ(back.rows[1].message, "warm start failed (\"x\", y); then, cold newline");
  EXPECT_NE(errorOf([&] {
              files::parseSweepCsv("# parameter: x\nvalue,status\n1,solved\n", "f.csv");
            }).find("f.csv"),
            std::string::npos);
}

TEST(SweepCsv, MergeJoinsShardsAndRejectsConflicts) {
  SweepTable a, b;
  a.parameter = b.parameter = "mu";
  a.task_fingerprint = b.task_fingerprint = "f";
  a.points = b.points = 4;
  a.rows = {row(0, 0.5, "solved", -1), row(2, 0.7, "solved", -3)};
  b.rows = {row(1, 0.6, "solved", -2), row(3, 0.8, "Infeasible", 0), row(2, 0.7, "solved", -3)};
  const SweepTable m = trajopt::mergeSweepTables({a, b}, {"a", "b"});
  ASSERT_EQ(m.rows.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(m.rows[i].index, i);
  SweepTable c = b;
  c.rows[2].status = "IterationLimit";
  EXPECT_NE(errorOf([&] {
              trajopt::mergeSweepTables({a, c}, {"a", "c"});
            }).find("conflicts"),
            std::string::npos);
  c = b;
  c.parameter = "slope";
  EXPECT_NE(errorOf([&] {
              trajopt::mergeSweepTables({a, c}, {"a", "c"});
            }).find("sweeps 'slope'"),
            std::string::npos);
  c = b;
  c.task_fingerprint = "g";
  EXPECT_NE(errorOf([&] {
              trajopt::mergeSweepTables({a, c}, {"a", "c"});
            }).find("different task"),
            std::string::npos);
}

TEST(SweepMinimum, ParabolaFindsTheVertexBetweenGridPoints) {
  std::vector<SweepRow> rows;
  const auto grid = trajopt::sweepGrid(0.3, 1.05, 0.025);
  for (int k = 0; k < static_cast<int>(grid.size()); ++k) {
    rows.push_back(row(k, grid[k], "solved", 0));
    rows.back().eta = 2.0 * (grid[k] - 0.6137) * (grid[k] - 0.6137) + 0.5;
  }
  rows[20].status = "Infeasible";  // failed points do not count
  rows[20].eta = -5;
  auto m = trajopt::findMinimumEta(rows);
  ASSERT_TRUE(m.found);
  EXPECT_EQ(m.value, 0.625);
  ASSERT_TRUE(m.refined);
  EXPECT_NEAR(m.refined_value, 0.6137, 1e-12);  // exact for a parabola
  EXPECT_NEAR(m.refined_eta, 0.5, 1e-12);
  // At the end of the range: no refinement.
  for (auto& r : rows) r.eta = r.value;
  m = trajopt::findMinimumEta(rows);
  EXPECT_EQ(m.value, 0.3);
  EXPECT_FALSE(m.refined);
}

// --- failed points ---------------------------------------------------------------------------

TEST(SweepPoint, FailuresAreRecordedWithTheirReason) {
  TaskFile f = loadTaskFile(kTask);
  f.task.knots = 10;
  trajopt::SweepPointOptions options;
  options.verify = false;
  options.solver = f.solver;
  options.solver->max_iterations = 1;
  const auto failed = trajopt::solveSweepPoint(f, "guide_friction", 3, 2.0, nullptr, options);
  EXPECT_EQ(failed.row.status, "IterationLimit");
  EXPECT_FALSE(failed.row.message.empty());
  EXPECT_EQ(failed.row.index, 3);
  EXPECT_EQ(failed.row.value, 2.0);
  ASSERT_TRUE(failed.solution.has_value());  // the last iterate is kept

  const auto invalid = trajopt::solveSweepPoint(f, "mu", 0, -1.0, nullptr, options);
  EXPECT_EQ(invalid.row.status, "invalid");
  EXPECT_NE(invalid.row.message.find("positive"), std::string::npos) << invalid.row.message;
  EXPECT_FALSE(invalid.solution.has_value());

  // A warm start whose solve fails falls back to a cold solve, and says so.
  options.solver->max_iterations = 3000;
  const auto good = trajopt::solveSweepPoint(f, "guide_friction", 0, 0.0, nullptr, options);
  ASSERT_TRUE(good.row.solved()) << good.row.message;
  const auto warm = trajopt::warmStartFrom(*good.solution);
  const auto next = trajopt::solveSweepPoint(f, "guide_friction", 1, 1.0, &warm, options);
  ASSERT_TRUE(next.row.solved()) << next.row.message;
  EXPECT_EQ(next.row.start, "warm");
  options.solver->max_iterations = 1;
  const auto fallback = trajopt::solveSweepPoint(f, "guide_friction", 1, 1.0, &warm, options);
  EXPECT_EQ(fallback.row.start, "cold-fallback");
  EXPECT_NE(fallback.row.message.find("warm start failed"), std::string::npos)
      << fallback.row.message;
}

TEST(SweepPoint, MultipliersRoundTripExactly) {
  trajopt::SweepWarmStart w;
  w.lambda = Eigen::VectorXd::LinSpaced(7, -1.0 / 3, 2.0 / 7);
  w.z_lower = Eigen::VectorXd::Constant(3, 1e-300);
  w.z_upper = Eigen::VectorXd::Zero(3);
  trajopt::SweepWarmStart back;
  trajopt::parseMultipliers(trajopt::multipliersText(w), "m.txt", back);
  EXPECT_EQ(back.lambda, w.lambda);
  EXPECT_EQ(back.z_lower, w.z_lower);
  EXPECT_EQ(back.z_upper, w.z_upper);
  EXPECT_NE(errorOf([&] {
              trajopt::parseMultipliers("lambda 2 1\n", "m.txt", back);
            }).find("m.txt"),
            std::string::npos);
}

// --- the CLI: kill and resume, shards and merge ----------------------------------------------

/// Starts the CLI with `args`; stdout and stderr go to `log`.
pid_t startCli(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    static const std::string cli = JUMPOPT_CLI;
    argv.push_back(const_cast<char*>(cli.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(cli.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int runCli(const std::vector<std::string>& args, const fs::path& log) {
  int status = 0;
  ::waitpid(startCli(args, log), &status, 0);
  EXPECT_TRUE(WIFEXITED(status)) << readFile(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("jumpopt_test_sweep_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> sweepArgs(const std::string& vary, const fs::path& out,
                                   const std::string& knots = "10") {
  return {"sweep", kTask, "--vary",     vary,          "--knots",
          knots,   "-o",  out.string(), "--no-verify", "--no-report"};
}

void expectSameRows(const SweepTable& a, const SweepTable& b, double objective_tolerance) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].index, b.rows[i].index);
    EXPECT_EQ(a.rows[i].value, b.rows[i].value);
    EXPECT_EQ(a.rows[i].status, b.rows[i].status) << "point " << i;
    if (std::isnan(b.rows[i].objective)) {
      EXPECT_TRUE(std::isnan(a.rows[i].objective)) << "point " << i;
    } else {
      EXPECT_NEAR(a.rows[i].objective, b.rows[i].objective,
                  objective_tolerance * std::abs(b.rows[i].objective))
          << "point " << i;
    }
  }
}

std::vector<std::string> withArgs(std::vector<std::string> args,
                                  const std::vector<std::string>& extra) {
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

/// Runs `args` and expects exit code 1 with `message` in the output (written to `log`).
void expectCliError(const std::vector<std::string>& args, const fs::path& log,
                    const std::string& message) {
  EXPECT_EQ(runCli(args, log), 1) << message;
  EXPECT_NE(readFile(log).find(message), std::string::npos) << readFile(log);
}

/// Kills the sweep (`signal`) once a few rows are written, checks the rows, resumes it and
/// compares with the uninterrupted sweep. `extra`: the sweep's options (its processes).
void interruptAndResume(int signal, const std::vector<std::string>& extra,
                        const std::string& name) {
  const fs::path dir = scratch(name);
  const std::string vary = "guide_friction=0:4.6:0.2";  // 24 points of about 20 ms
  ASSERT_EQ(runCli(withArgs(sweepArgs(vary, dir / "whole"), extra), dir / "whole.log"), 0)
      << readFile(dir / "whole.log");
  const SweepTable whole = files::readSweepCsv(dir / "whole" / "sweep.csv");
  ASSERT_EQ(whole.rows.size(), 24u);

  // Interrupted once some points are written: every finished point must be a valid row.
  const fs::path out = dir / "killed";
  const pid_t pid = startCli(withArgs(sweepArgs(vary, out), extra), dir / "killed.log");
  std::size_t rows_before_kill = 0;
  for (int wait = 0; wait < 20000; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (!fs::exists(out / "sweep.csv")) continue;
    rows_before_kill = files::readSweepCsv(out / "sweep.csv").rows.size();  // always readable
    if (rows_before_kill >= 3) break;
  }
  ::kill(pid, signal);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (signal == SIGKILL) {
    ASSERT_TRUE(WIFSIGNALED(status))
        << "the sweep ended before it could be killed: " << readFile(dir / "killed.log");
  } else {  // asked to stop: the points under way finish and are recorded, then exit 130
    ASSERT_TRUE(WIFEXITED(status)) << readFile(dir / "killed.log");
    EXPECT_EQ(WEXITSTATUS(status), 130) << readFile(dir / "killed.log");
    EXPECT_NE(readFile(dir / "killed.log").find("--resume"), std::string::npos)
        << readFile(dir / "killed.log");
  }
  const SweepTable partial = files::readSweepCsv(out / "sweep.csv");
  ASSERT_GE(partial.rows.size(), 3u);
  ASSERT_LT(partial.rows.size(), 24u);

  // Without --resume the folder is not silently overwritten.
  EXPECT_EQ(runCli(withArgs(sweepArgs(vary, out), extra), dir / "refused.log"), 1);
  EXPECT_NE(readFile(dir / "refused.log").find("--resume"), std::string::npos);

  auto resume = withArgs(sweepArgs(vary, out), extra);
  resume.push_back("--resume");
  ASSERT_EQ(runCli(resume, dir / "resumed.log"), 0) << readFile(dir / "resumed.log");
  EXPECT_NE(readFile(dir / "resumed.log").find("already finished"), std::string::npos);
  const SweepTable resumed = files::readSweepCsv(out / "sweep.csv");
  // The resumed points start from the same neighbour, multipliers included, read back exactly.
  expectSameRows(resumed, whole, 1e-12);
  // The points finished before the interruption are kept as they were (workers record them in
  // the order they finish).
  for (const SweepRow& before : partial.rows) {
    ASSERT_LT(static_cast<std::size_t>(before.index), resumed.rows.size());
    EXPECT_EQ(resumed.rows[before.index].time_s, before.time_s) << "point " << before.index;
  }
  // A different sweep in the same folder is refused.
  auto other = sweepArgs("guide_friction=0:1:0.5", out);
  other.push_back("--resume");
  EXPECT_EQ(runCli(other, dir / "other.log"), 1);
  EXPECT_NE(readFile(dir / "other.log").find("different sweep"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SweepCli, KilledMidRunAndResumedLosesNothing) {
  interruptAndResume(SIGKILL, {"--processes", "1"}, "resume");
}

// Two workers, each a block of 12 points: the parent records their rows; killed, the workers die
// with it (PR_SET_PDEATHSIG) and the resumed blocks start from the same neighbours. Long (11 s
// under the sanitizers): the SIGTERM test below takes the workers' code under them.
TEST(SweepCliLong, KilledWithWorkerProcessesAndResumedLosesNothing) {
  interruptAndResume(SIGKILL, {"--processes", "2"}, "resume_workers");
}

// SIGTERM to the parent is passed on: each worker finishes its point, which is recorded.
TEST(SweepCli, TerminatedWorkersFinishTheirPointsAndResume) {
  interruptAndResume(SIGTERM, {"--processes", "2"}, "terminate_workers");
}

/// The processes whose parent is `parent` (from /proc/PID/stat: "pid (comm) state ppid ...").
std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = readFile(entry.path() / "stat");
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    char state = 0;
    pid_t ppid = 0;
    if (rest >> state >> ppid && ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

// A worker that dies (here SIGKILL, as the OOM killer would) is reported with its points and a
// non-zero exit; the other worker's block and every row already received are kept, and --resume
// solves the dead worker's remaining points.
TEST(SweepCli, AWorkerThatDiesIsReportedAndItsPointsResume) {
  const fs::path dir = scratch("dead_worker");
  const std::string vary = "guide_friction=0:4.6:0.2";  // 24 points: blocks 0-11 and 12-23
  const fs::path out = dir / "sweep";
  const auto args = withArgs(sweepArgs(vary, out), {"--processes", "2"});
  const pid_t pid = startCli(args, dir / "killed.log");
  std::vector<pid_t> workers;
  for (int wait = 0; wait < 20000 && workers.size() < 2; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (fs::exists(out / "sweep.csv") && files::readSweepCsv(out / "sweep.csv").rows.size() >= 2)
      workers = childrenOf(pid);
  }
  ASSERT_EQ(workers.size(), 2u) << readFile(dir / "killed.log");
  ::kill(workers.front(), SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string log = readFile(dir / "killed.log");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 1) << log;
  EXPECT_NE(log.find("was killed by signal 9"), std::string::npos) << log;
  EXPECT_NE(log.find("--resume"), std::string::npos) << log;

  // One block is whole (the surviving worker's), the other is cut short.
  const SweepTable partial = files::readSweepCsv(out / "sweep.csv");
  ASSERT_LT(partial.rows.size(), 24u) << log;
  int first_block = 0, second_block = 0;
  for (const SweepRow& r : partial.rows) {
    EXPECT_TRUE(r.solved()) << "point " << r.index;
    (r.index < 12 ? first_block : second_block) += 1;
  }
  EXPECT_TRUE(first_block == 12 || second_block == 12)
      << first_block << " and " << second_block << " rows";

  auto resume = args;
  resume.push_back("--resume");
  ASSERT_EQ(runCli(resume, dir / "resumed.log"), 0) << readFile(dir / "resumed.log");
  const SweepTable resumed = files::readSweepCsv(out / "sweep.csv");
  ASSERT_EQ(resumed.rows.size(), 24u);
  for (const SweepRow& r : resumed.rows) EXPECT_TRUE(r.solved()) << "point " << r.index;
  for (const SweepRow& before : partial.rows)
    EXPECT_EQ(resumed.rows[before.index].time_s, before.time_s) << "point " << before.index;
  fs::remove_all(dir);
}

TEST(SweepCli, WorkerProcessesGiveTheRowsOfOneProcess) {
  // Blocks [0..4] and [5..9]: point 5 starts cold instead of from point 4, the other points from
  // the same neighbours. The same optima to the solver's tolerance (as for shards), the failed
  // point kept with its reason.
  const fs::path dir = scratch("workers");
  const std::string vary = "guide_friction=0,1,-1,2,3,4,5,6,7,8";
  ASSERT_EQ(runCli(withArgs(sweepArgs(vary, dir / "one"), {"--processes", "1"}), dir / "one.log"),
            0)
      << readFile(dir / "one.log");
  ASSERT_EQ(runCli(withArgs(sweepArgs(vary, dir / "two"), {"--processes", "2"}), dir / "two.log"),
            0)
      << readFile(dir / "two.log");
  EXPECT_NE(readFile(dir / "two.log").find("in 2 processes"), std::string::npos)
      << readFile(dir / "two.log");
  const SweepTable one = files::readSweepCsv(dir / "one" / "sweep.csv");
  const SweepTable two = files::readSweepCsv(dir / "two" / "sweep.csv");
  ASSERT_EQ(two.rows.size(), 10u);
  expectSameRows(two, one, 1e-7);
  EXPECT_EQ(two.rows[2].status, "invalid");
  EXPECT_EQ(two.rows[5].start, "cold");
  EXPECT_EQ(two.rows[6].start, "warm");
  for (const SweepRow& r : two.rows) {
    if (r.solved()) {
      EXPECT_TRUE(fs::exists(dir / "two" / "points" / fmt::format("{:03d}_{}", r.index, r.value) /
                             "solution.json"));
    }
  }
  // Bad counts are input errors.
  EXPECT_EQ(runCli(withArgs(sweepArgs(vary, dir / "bad"), {"--processes", "-1"}), dir / "bad.log"),
            1);
  EXPECT_NE(readFile(dir / "bad.log").find("--processes"), std::string::npos)
      << readFile(dir / "bad.log");
  fs::remove_all(dir);
}

TEST(SweepCli, TwoShardsMergedEqualTheUnshardedSweep) {
  const fs::path dir = scratch("shards");
  // -1 is not a friction: a failed point, kept with its reason in every output.
  const std::string vary = "guide_friction=0,1,-1,2,3,4,5";
  ASSERT_EQ(runCli(sweepArgs(vary, dir / "all"), dir / "all.log"), 0) << readFile(dir / "all.log");
  for (const char* shard : {"1/2", "2/2"}) {
    auto args = sweepArgs(vary, dir / (std::string("shard") + shard[0]));
    args.insert(args.end(), {"--shard", shard});
    ASSERT_EQ(runCli(args, dir / "shard.log"), 0) << readFile(dir / "shard.log");
  }
  ASSERT_EQ(runCli({"sweep", "merge", (dir / "merged").string(), (dir / "shard1").string(),
                    (dir / "shard2").string(), "--no-report"},
                   dir / "merge.log"),
            0)
      << readFile(dir / "merge.log");
  const SweepTable all = files::readSweepCsv(dir / "all" / "sweep.csv");
  const SweepTable merged = files::readSweepCsv(dir / "merged" / "sweep.csv");
  ASSERT_EQ(all.rows.size(), 7u);
  EXPECT_EQ(files::readSweepCsv(dir / "shard1" / "sweep.csv").rows.size(), 4u);
  // The shards warm-start from points two steps away: the same optima to the solver's tolerance.
  expectSameRows(merged, all, 1e-7);
  EXPECT_EQ(all.rows[2].status, "invalid");
  EXPECT_NE(all.rows[2].message.find(">= 0"), std::string::npos) << all.rows[2].message;
  for (const auto& r : merged.rows)
    if (r.solved()) {
      const fs::path folder =
          dir / "merged" / "points" / fmt::format("{:03d}_{}", r.index, r.value);
      EXPECT_TRUE(fs::exists(folder / "solution.json")) << folder;
    }
  EXPECT_TRUE(fs::exists(dir / "merged" / "sweep_summary.json"));
  // Merging a shard twice with itself is fine (same rows); with a different sweep, not.
  ASSERT_EQ(runCli({"sweep", "merge", (dir / "other").string(), (dir / "shard1").string(),
                    (dir / "all").string(), "--no-report"},
                   dir / "merge2.log"),
            0)
      << readFile(dir / "merge2.log");
  auto args = sweepArgs("guide_friction=0,1", dir / "small");
  ASSERT_EQ(runCli(args, dir / "small.log"), 0);
  EXPECT_EQ(runCli({"sweep", "merge", (dir / "bad").string(), (dir / "all").string(),
                    (dir / "small").string(), "--no-report"},
                   dir / "merge3.log"),
            1);
  EXPECT_NE(readFile(dir / "merge3.log").find("different task"), std::string::npos)
      << readFile(dir / "merge3.log");
  fs::remove_all(dir);
}

TEST(SweepCli, SetHoldsATaskParameterAndTellsSweepsApart) {
  // --set torque_regularization=1e-3 adds ε Σ c² > 0 to the max-height objective −h: every
  // point's objective is then above the plain sweep's −h_max (h itself can only be lower).
  const fs::path dir = scratch("set");
  std::vector<std::string> plain = sweepArgs("guide_friction=0,3", dir / "plain");
  std::vector<std::string> tied = sweepArgs("guide_friction=0,3", dir / "tied");
  tied.insert(tied.end(), {"--set", "torque_regularization=1e-3", "--processes", "1"});
  plain.insert(plain.end(), {"--processes", "1"});
  ASSERT_EQ(runCli(plain, dir / "plain.log"), 0) << readFile(dir / "plain.log");
  ASSERT_EQ(runCli(tied, dir / "tied.log"), 0) << readFile(dir / "tied.log");
  const SweepTable a = files::readSweepCsv(dir / "plain" / "sweep.csv");
  const SweepTable b = files::readSweepCsv(dir / "tied" / "sweep.csv");
  ASSERT_EQ(a.rows.size(), 2u);
  ASSERT_EQ(b.rows.size(), 2u);
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    ASSERT_TRUE(a.rows[i].solved() && b.rows[i].solved()) << i;
    EXPECT_GT(b.rows[i].objective, a.rows[i].objective + 1e-3) << i;
  }
  // The override is part of the sweep's identity: resuming the tied folder without it is refused.
  expectCliError(withArgs(sweepArgs("guide_friction=0,3", dir / "tied"), {"--resume"}),
                 dir / "resume.log", "holds a different sweep");
  // A bad setting is named.
  expectCliError(withArgs(sweepArgs("guide_friction=0,3", dir / "bad"),
                          {"--set", "torque_regularization=-1"}),
                 dir / "bad.log", "--set: torque_regularization: expected a value >= 0");
  fs::remove_all(dir);
}

TEST(SweepCli, MotorEnvelopeHoldsForEveryPointAndTellsSweepsApart) {
  const fs::path dir = scratch("envelope");
  std::vector<std::string> robot = sweepArgs("guide_friction=0,3", dir / "robot");
  robot.insert(robot.end(), {"--motor-envelope", "robot", "--processes", "1"});
  ASSERT_EQ(runCli(robot, dir / "robot.log"), 0) << readFile(dir / "robot.log");
  const SweepTable table = files::readSweepCsv(dir / "robot" / "sweep.csv");
  ASSERT_EQ(table.rows.size(), 2u);
  for (const auto& r : table.rows) {
    ASSERT_TRUE(r.solved()) << r.index;
    const fs::path file =
        dir / "robot" / "points" / fmt::format("{:03d}_{}", r.index, r.value) / "solution.json";
    EXPECT_EQ(nlohmann::json::parse(readFile(file))["motor_envelope"], "robot") << file;
  }
  // Resuming without the override is refused: the envelope is part of the sweep's identity.
  expectCliError(withArgs(sweepArgs("guide_friction=0,3", dir / "robot"), {"--resume"}),
                 dir / "resume.log", "holds a different sweep");
  expectCliError(withArgs(sweepArgs("guide_friction=0,3", dir / "bad"),
                          {"--motor-envelope", "mirror"}),
                 dir / "bad.log", "--motor-envelope: expected paper or robot");
  fs::remove_all(dir);
}

TEST(SweepCli, OutOfRangeOptionsAreErrorsBeforeAnyWork) {
  const fs::path dir = scratch("ranges");
  const std::string vary = "guide_friction=0,3";
  const fs::path out = dir / "out";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {sweepArgs(vary, out, "1"), "--knots: expected a whole number from 2 to 2000, got 1"},
      {withArgs(sweepArgs(vary, out), {"--starts", "0"}),
       "--starts: expected a whole number from 1 to 10000, got 0"},
      {withArgs(sweepArgs(vary, out), {"--print-level", "-5"}),
       "--print-level: expected a whole number from 0 to 12, got -5"},
      // (Not with --vary guide_friction, which --friction would contradict: a usage error.)
      {withArgs(sweepArgs("slope=0,5", out), {"--friction", "nan"}),
       "--friction: guide_friction: expected a finite value"},
  };
  for (const auto& [args, message] : cases) {
    expectCliError(args, dir / "log", message);
    EXPECT_FALSE(fs::exists(out / "sweep.csv")) << message;
  }
  fs::remove_all(dir);
}

TEST(SweepCli, ASweepWithoutASolvedPointExitsOneAndKeepsItsRows) {
  const fs::path dir = scratch("none_solved");
  expectCliError(sweepArgs("body_mass=-1,-2", dir / "out"), dir / "log",
                 "no point of the sweep was solved");
  const SweepTable table = files::readSweepCsv(dir / "out" / "sweep.csv");
  ASSERT_EQ(table.rows.size(), 2u);
  for (const auto& r : table.rows) EXPECT_EQ(r.status, "invalid") << r.value;
  fs::remove_all(dir);
}

TEST(SweepCli, UnknownParameterIsAnErrorBeforeAnyWork) {
  const fs::path dir = scratch("unknown");
  EXPECT_EQ(runCli(sweepArgs("gear=1:2:1", dir / "out"), dir / "log"), 1);
  const std::string log = readFile(dir / "log");
  EXPECT_NE(log.find("unknown parameter"), std::string::npos) << log;
  EXPECT_NE(log.find("gear_ratio.hip"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir / "out" / "sweep.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace jumpopt
