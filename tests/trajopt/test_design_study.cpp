// Design studies that solve (study/design_study.hpp, `jumpopt study`): a 3×3 grid of the
// single-DOF leg, every point verified by simulation and warm-started from its neighbour; a
// stopped study resumed gives the uninterrupted rows; two shards merged through the CLI give the
// one-process rows; a multistart's spread is recorded; the report draws the study's figures.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../test_support.hpp"
#include "jumpopt/files/study_files.hpp"
#include "jumpopt/study/design_study.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using files::StudyRow;
using files::StudyTable;

const std::string kTask =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/single_leg_max_height.yaml";
const std::vector<std::string> kGrid = {"gear_ratio=20:28:4", "link_length.tibia=0.18:0.22:0.02"};

study::StudyRequest gridRequest(int knots = 15) {
  study::StudySetup setup;
  setup.task_path = kTask;
  setup.varies = kGrid;
  setup.knots = knots;
  setup.pareto = "simulated_apex:max,energy:min";
  return study::prepareStudy(setup);
}

study::StudyRunOptions runOptions(const fs::path& out) {
  study::StudyRunOptions options;
  options.output = out;
  options.processes = 1;
  return options;
}

/// The same points with the same outcomes: statuses equal, objectives within `tolerance`
/// relative.
void expectSameRows(const StudyTable& a, const StudyTable& b, double tolerance) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].point.index, b.rows[i].point.index);
    EXPECT_EQ(a.rows[i].values, b.rows[i].values);
    EXPECT_EQ(a.rows[i].point.status, b.rows[i].point.status) << "point " << i;
    EXPECT_EQ(a.rows[i].verification, b.rows[i].verification) << "point " << i;
    EXPECT_NEAR(a.rows[i].point.objective, b.rows[i].point.objective,
                tolerance * std::abs(b.rows[i].point.objective))
        << "point " << i;
    EXPECT_EQ(a.rows[i].pareto, b.rows[i].pareto) << "point " << i;
  }
}

TEST(DesignStudyRun, ThreeByThreeGridVerifiedAndWarmStarted) {
  const fs::path out = test::freshDir("design_study_grid");
  const study::StudyRun run = study::runStudy(gridRequest(), runOptions(out));
  ASSERT_EQ(run.table.rows.size(), 9u);
  for (const StudyRow& r : run.table.rows) {
    EXPECT_EQ(r.point.status, "solved") << study::studyPointText(run.table, r) << r.point.message;
    EXPECT_EQ(r.verification, "verified") << "point " << r.point.index;
    EXPECT_EQ(r.point.start, r.point.index == 0 ? "cold" : "warm") << "point " << r.point.index;
    EXPECT_TRUE(fs::exists(out / "points" / study::studyPointFolderName(r) / "solution.json"));
    EXPECT_EQ(r.spread.starts, 1);
  }
  // A stronger motor (γ) and a longer tibia both let the leg push longer and harder: the best
  // design is the grid's corner of the largest of both.
  const int best = files::bestStudyRow(run.table);
  ASSERT_GE(best, 0);
  EXPECT_EQ(run.table.rows[best].values, (std::vector<double>{28, 0.22}));
  EXPECT_TRUE(run.table.rows[best].pareto) << "the highest jump is on the height-energy front";
  // What the file holds is what the run returned.
  const StudyTable back = files::readStudyCsv(out / "study.csv");
  EXPECT_EQ(files::studyCsvText(back), files::studyCsvText(run.table));
  EXPECT_TRUE(fs::exists(out / "study_summary.json"));
  EXPECT_NE(test::readFile(out / "study_summary.json").find("\"best\""), std::string::npos);
  // The same folder again: refused without --resume or --overwrite.
  EXPECT_NE(test::errorOf([&] {
              study::runStudy(gridRequest(), runOptions(out));
            }).find("--resume"),
            std::string::npos);
  // Resuming it with another study: refused, naming the file.
  study::StudyRunOptions resume = runOptions(out);
  resume.existing = study::ExistingSweep::Resume;
  EXPECT_NE(test::errorOf([&] { study::runStudy(gridRequest(16), resume); }).find("study.csv"),
            std::string::npos);
}

TEST(DesignStudyRun, WorkerProcessesWarmStartEachBlockFromItsOwnPoints) {
  const fs::path out = test::freshDir("design_study_workers");
  study::StudyRunOptions options = runOptions(out);
  options.processes = 2;
  const study::StudyRun run = study::runStudy(gridRequest(), options);
  ASSERT_EQ(run.plan.workers, 2);
  ASSERT_EQ(run.table.rows.size(), 9u);
  // Blocks of the run order: points 0-4 and 5-8; each block's first point starts cold, the others
  // from the point before them, which the same worker solved (the parent records the rows).
  for (const StudyRow& r : run.table.rows)
    EXPECT_EQ(r.point.start, r.point.index == 0 || r.point.index == 5 ? "cold" : "warm")
        << "point " << r.point.index;
}

TEST(DesignStudyRun, StoppedAndResumedEqualsUninterrupted) {
  const fs::path dir = test::freshDir("design_study_resume");
  const study::StudyRun whole = study::runStudy(gridRequest(), runOptions(dir / "whole"));
  std::atomic<bool> stop{false};
  study::StudyRunOptions first = runOptions(dir / "stopped");
  first.stop = io::StopToken(&stop);
  first.on_point = [&](const study::StudyProgress& p) {
    if (p.done == 4) stop.store(true);
  };
  const study::StudyRun partial = study::runStudy(gridRequest(), first);
  EXPECT_TRUE(partial.interrupted);
  EXPECT_EQ(partial.table.rows.size(), 4u);
  study::StudyRunOptions again = runOptions(dir / "stopped");
  again.existing = study::ExistingSweep::Resume;
  const study::StudyRun resumed = study::runStudy(gridRequest(), again);
  EXPECT_EQ(resumed.plan.finished, 4);
  // Point 4 starts from point 3's files (its trajectory with τ's coefficients and its
  // multipliers in shortest round-trip text), which are the numbers the uninterrupted run had in
  // memory: the same iterations, so the same optimum to rounding.
  expectSameRows(resumed.table, whole.table, 1e-12);
}

TEST(DesignStudyRun, MultistartSpreadIsRecorded) {
  study::StudySetup setup;
  setup.task_path = kTask;
  setup.sample = 2;
  setup.box = {"gear_ratio=20:28"};
  setup.seed = 5;
  setup.knots = 10;
  setup.starts = 3;
  setup.no_verify = true;
  const fs::path out = test::freshDir("design_study_starts");
  const study::StudyRun run = study::runStudy(study::prepareStudy(setup), runOptions(out));
  ASSERT_EQ(run.table.rows.size(), 2u);
  EXPECT_EQ(run.table.kind, "sample");
  for (const StudyRow& r : run.table.rows) {
    EXPECT_EQ(r.spread.starts, 3);
    EXPECT_GE(r.spread.converged, 1);
    EXPECT_LE(r.spread.objective_min, r.spread.objective_max);
    // The best start is the reported optimum: the least objective of the converged starts.
    if (r.point.solved()) EXPECT_NEAR(r.spread.objective_min, r.point.objective, 1e-9);
    EXPECT_EQ(r.verification, "not run");
  }
}

TEST(DesignStudyCli, TwoShardsMergedEqualTheOneProcessStudy) {
  const fs::path dir = test::freshDir("design_study_shards");
  const std::string study = "study '" + kTask + "' --vary " + kGrid[0] + " --vary " + kGrid[1] +
                            " --processes 1 --pareto simulated_apex:max,energy:min";
  const auto all = test::runCli(study + " --no-report -o '" + (dir / "all").string() + "'", dir);
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_NE(all.err.find("[9/9] gear_ratio = "), std::string::npos)
      << "one progress line per point in a log: " << all.err;
  for (const char* shard : {"1", "2"}) {
    const auto r = test::runCli(study + " --no-report --shard " + shard + "/2 -o '" +
                                    (dir / ("shard" + std::string(shard))).string() + "'",
                                dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto merged =
      test::runCli("study merge '" + (dir / "merged").string() + "' '" + (dir / "shard1").string() +
                       "' '" + (dir / "shard2").string() + "'",
                   dir);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(files::readStudyCsv(dir / "shard1" / "study.csv").rows.size(), 5u);
  // The shards warm-start from points two steps along the serpentine, the one process from the
  // next one: the same local optima, to IPOPT's tolerance (tol 1e-8 on the scaled KKT error:
  // 1e-7 relative on the objective leaves a margin of ten).
  expectSameRows(files::readStudyCsv(dir / "merged" / "study.csv"),
                 files::readStudyCsv(dir / "all" / "study.csv"), 1e-7);
  for (const StudyRow& r : files::readStudyCsv(dir / "merged" / "study.csv").rows)
    EXPECT_TRUE(
        fs::exists(dir / "merged" / "points" / study::studyPointFolderName(r) / "solution.json"));
  // The merged folder's report: the heat map, the slice and the front.
  for (const char* figure : {"design_heatmap", "design_slice", "design_pareto"})
    EXPECT_TRUE(fs::exists(dir / "merged" / "figures" / (std::string(figure) + ".svg"))) << figure;
  // A shard of another study does not merge.
  const auto other =
      test::runCli("study '" + kTask + "' --vary gear_ratio=20,24 --vary link_length.tibia=0.2 " +
                       "--no-report --shard 1/2 -o '" + (dir / "other").string() + "'",
                   dir);
  ASSERT_EQ(other.exit_code, 0) << other.err;
  const auto refused =
      test::runCli("study merge '" + (dir / "bad").string() + "' '" + (dir / "shard1").string() +
                       "' '" + (dir / "other").string() + "' --no-report",
                   dir);
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("other"), std::string::npos) << refused.err;
}

}  // namespace
}  // namespace jumpopt
