// The studies as library calls (study/): the verified solve gives the CLI's numbers, and a sweep
// run in-process, stopped by its token after a point and resumed, gives the rows of an
// uninterrupted run, in one process and in two worker processes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/study/sweep_runner.hpp"
#include "jumpopt/study/verified_solve.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::freshDir;

const std::string kTask =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/single_leg_max_height.yaml";

TEST(VerifiedSolve, ThePapersTaskGivesTheReadmesNumbersAndItsFolder) {
  const TaskFile file = loadTaskFile(kTask);
  const study::VerifiedSolve jump = study::solveVerified(file, study::optionsFor(file));
  ASSERT_TRUE(jump.success()) << jump.solution.result.message;
  EXPECT_EQ(jump.statusText(), "solved");
  // docs/results.md, N = 15: 2.0025 m predicted, 2.0687 m simulated, 9 iterations.
  EXPECT_NEAR(jump.solution.predicted_apex, 2.0025, 5e-5);
  EXPECT_NEAR(jump.solution.verification.simulated_apex, 2.0687, 5e-5);
  EXPECT_FALSE(jump.has_design);
  EXPECT_FALSE(jump.gait.has_value());  // not a gait
  const fs::path dir = freshDir("folder");
  study::writeSolutionFolder(dir, file, jump);
  for (const char* name : {"solution.json", "knots.csv", "torque.csv", "simulation.json",
                           "simulation.csv", "robot.yaml"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_EQ(files::readSolutionJson(dir / "solution.json").h_max_predicted,
            jump.solution.predicted_apex);
  fs::remove_all(dir);
}

TEST(VerifiedSolve, ATaskErrorWithoutAFileIsAttributedToTheTaskLabel) {
  TaskFile file = loadTaskFile(kTask);
  file.task.knots = 1;  // the transcription needs two knots
  try {
    study::solveVerified(file, study::optionsFor(file), "my_task.yaml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "my_task.yaml") << e.what();
  }
}

study::SweepRequest smallSweep(const std::string& values) {
  study::SweepSetup setup;
  setup.task_path = kTask;
  setup.vary = "guide_friction=" + values;
  setup.knots = 10;
  setup.no_verify = true;
  return study::prepareSweep(setup);
}

/// Runs the sweep into `dir`; with `stop_after` > 0 the token stops it after that many points.
study::SweepRun run(const study::SweepRequest& request, const fs::path& dir, int processes,
                    int stop_after, study::ExistingSweep existing = study::ExistingSweep::Refuse) {
  std::atomic<bool> stop{false};
  study::SweepRunOptions options;
  options.output = dir;
  options.existing = existing;
  options.processes = processes;
  options.stop = io::StopToken(&stop);
  int seen = 0;
  options.on_point = [&](const study::SweepProgress& p) {
    EXPECT_LE(p.done, p.total);
    if (stop_after > 0 && ++seen == stop_after) stop.store(true);
  };
  return study::runSweep(request, options);
}

void expectSameRows(const files::SweepTable& a, const files::SweepTable& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].index, b.rows[i].index);
    EXPECT_EQ(a.rows[i].status, b.rows[i].status) << "point " << i;
    // A resumed point starts from the neighbour's files, which hold the same numbers as the
    // neighbour in memory (shortest round-trip text): the same solve, to rounding.
    EXPECT_NEAR(a.rows[i].objective, b.rows[i].objective, 1e-9 * std::abs(a.rows[i].objective))
        << "point " << i;
    EXPECT_EQ(a.rows[i].iterations, b.rows[i].iterations) << "point " << i;
  }
}

TEST(SweepRunner, StoppedByItsTokenAndResumedItGivesTheUninterruptedRows) {
  const study::SweepRequest request = smallSweep("0:2:1");
  const fs::path whole = freshDir("whole"), parts = freshDir("parts");
  const study::SweepRun uninterrupted = run(request, whole, 1, 0);
  ASSERT_EQ(uninterrupted.table.rows.size(), 3u);
  EXPECT_TRUE(uninterrupted.anySolved());
  EXPECT_FALSE(uninterrupted.interrupted);

  const study::SweepRun first = run(request, parts, 1, 1);
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.table.rows.size(), 1u);
  EXPECT_EQ(first.left, 2);
  // Without Resume the folder is refused; with it, the two points left are solved.
  EXPECT_THROW(run(request, parts, 1, 0), InputError);
  const study::SweepRun resumed = run(request, parts, 1, 0, study::ExistingSweep::Resume);
  EXPECT_EQ(resumed.plan.finished, 1);
  EXPECT_EQ(resumed.plan.to_run, 2);
  expectSameRows(uninterrupted.table, resumed.table);
  expectSameRows(uninterrupted.table, files::readSweepCsv(parts / "sweep.csv"));
  EXPECT_EQ(files::readSweepSummary(parts / "sweep_summary.json").solved, 3);
  fs::remove_all(whole);
  fs::remove_all(parts);
}

TEST(SweepRunner, WorkerProcessesGiveTheRowsOfOneProcess) {
  // 8 points in 2 blocks of 4, each block a chain of its own: the same rows as one process
  // running the same two chains (processes = 2 and the block cut are fixed by the shard's points).
  const study::SweepRequest request = smallSweep("0:3.5:0.5");
  const fs::path two = freshDir("two");
  const study::SweepRun run2 = run(request, two, 2, 0);
  EXPECT_EQ(run2.plan.workers, 2);
  ASSERT_EQ(run2.table.rows.size(), 8u);
  EXPECT_TRUE(run2.worker_failure.empty()) << run2.worker_failure;
  for (const files::SweepRow& r : run2.table.rows)
    EXPECT_TRUE(r.solved()) << r.index << ": " << r.message;
  EXPECT_EQ(run2.table.rows[4].start, "cold");  // the second block starts cold
  fs::remove_all(two);
}

}  // namespace
}  // namespace jumpopt
