// The CLI's .mat output: `jumpopt solve --mat`, `jumpopt sweep --mat`, `jumpopt sweep merge
// --mat` and `jumpopt export DIR --mat` on real results (the paper's N = 15 max-height task
// solves in about 20 ms; the sweeps run three points at N = 10 without verification), and the
// export's errors and exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "mat/mat_test_support.hpp"
#include "test_support.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::dimsOf;
using test::doublesOf;
using test::fieldOf;
using test::MatFileReader;
using test::MatVariable;
using test::runCli;
using test::textOf;
using test::textsOf;

const std::string kSource = JUMPOPT_SOURCE_DIR;
const std::string kTask = kSource + "/examples/tasks/single_leg_max_height.yaml";

std::string shellQuoted(const fs::path& path) { return "'" + path.string() + "'"; }

/// The .mat's matrix `name` equals the JSON's series, column by column, to the bit.
void expectSameSeries(const MatFileReader& mat, const std::string& name,
                      const std::vector<std::string>& names,
                      const std::map<std::string, std::vector<double>>& series, std::size_t n) {
  const MatVariable v = mat.read(name);
  ASSERT_NE(v, nullptr) << name;
  ASSERT_EQ(dimsOf(v.get()), (std::vector<std::size_t>{n, names.size()})) << name;
  const std::vector<double> values = doublesOf(v.get());
  for (std::size_t c = 0; c < names.size(); ++c)
    for (std::size_t k = 0; k < n; ++k)
      EXPECT_EQ(values[c * n + k], series.at(names[c])[k]) << name << "." << names[c] << k;
}

TEST(MatCli, SolveWritesSolutionMatEqualToSolutionJsonAndExportWritesTheSameBytes) {
  const fs::path dir = test::freshDir("mat_cli_solve");
  const fs::path out = dir / "out";
  const test::CliResult solve =
      runCli("solve " + shellQuoted(kTask) + " -o " + shellQuoted(out) + " --no-report --mat", dir);
  ASSERT_EQ(solve.exit_code, 0) << solve.out << solve.err;
  EXPECT_NE(solve.out.find((out / "solution.mat").string()), std::string::npos) << solve.out;

  const files::SolutionData json = files::readSolutionJson(out / "solution.json");
  const std::size_t n = json.t.size();
  ASSERT_EQ(n, 15u);
  {
    const MatFileReader mat(out / "solution.mat");
    ASSERT_TRUE(mat.open());
    expectSameSeries(mat, "q", json.coordinates, json.q, n);
    expectSameSeries(mat, "qd", json.coordinates, json.qd, n);
    expectSameSeries(mat, "qdd", json.coordinates, json.qdd, n);
    expectSameSeries(mat, "tau", json.actuators, json.tau, n);
    expectSameSeries(mat, "forces", json.constraint_rows, json.force, n);
    EXPECT_EQ(textsOf(mat.read("coordinates").get()), json.coordinates);
    const MatVariable summary = mat.read("summary");
    ASSERT_NE(summary, nullptr);
    EXPECT_EQ(textOf(fieldOf(summary.get(), "status")), "solved");
    EXPECT_EQ(doublesOf(fieldOf(summary.get(), "h_max_predicted")),
              std::vector<double>{json.h_max_predicted});
    EXPECT_EQ(doublesOf(fieldOf(summary.get(), "T")), std::vector<double>{json.T});
  }

  // export reads the same solution.json, so it writes the same file, byte for byte (the header
  // text is jumpopt's own, without a date).
  const std::string first = test::readFile(out / "solution.mat");
  fs::remove(out / "solution.mat");
  const test::CliResult exported = runCli("export " + shellQuoted(out) + " --mat", dir);
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_EQ(exported.out, "mat         " + (out / "solution.mat").string() + "\n");
  EXPECT_EQ(test::readFile(out / "solution.mat"), first);
}

TEST(MatCli, SweepWritesSweepMatWithItsRowsAndParameter) {
  const fs::path dir = test::freshDir("mat_cli_sweep");
  const fs::path out = dir / "out";
  const test::CliResult sweep =
      runCli("sweep " + shellQuoted(kTask) + " --vary guide_friction=0:0.4:0.2 --knots 10 -o " +
                 shellQuoted(out) + " --no-verify --no-report --mat",
             dir);
  ASSERT_EQ(sweep.exit_code, 0) << sweep.out << sweep.err;
  const files::SweepTable table = files::readSweepCsv(out / "sweep.csv");
  ASSERT_EQ(table.rows.size(), 3u);
  const MatFileReader mat(out / "sweep.mat");
  ASSERT_TRUE(mat.open());
  EXPECT_EQ(textOf(mat.read("parameter").get()), "guide_friction");
  const MatVariable columns = mat.read("sweep");
  ASSERT_NE(columns, nullptr);
  std::vector<double> objective, value;
  for (const files::SweepRow& r : table.rows) {
    objective.push_back(r.objective);
    value.push_back(r.value);
  }
  EXPECT_EQ(doublesOf(fieldOf(columns.get(), "objective")), objective);
  EXPECT_EQ(doublesOf(fieldOf(columns.get(), "value")), value);
  EXPECT_EQ(textsOf(fieldOf(columns.get(), "status")),
            (std::vector<std::string>{"solved", "solved", "solved"}));
}

TEST(MatCli, SweepMergeWritesTheMergedSweepMat) {
  const fs::path dir = test::freshDir("mat_cli_merge");
  const std::string sweep = "sweep " + shellQuoted(kTask) +
                            " --vary guide_friction=0:0.4:0.2 --knots 10 --no-verify --no-report";
  for (const std::string shard : {"1", "2"}) {
    const test::CliResult r =
        runCli(sweep + " --shard " + shard + "/2 -o " + shellQuoted(dir / shard), dir);
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_FALSE(fs::exists(dir / shard / "sweep.mat")) << "no --mat, no sweep.mat";
  }
  const test::CliResult merged =
      runCli("sweep merge " + shellQuoted(dir / "all") + " " + shellQuoted(dir / "1") + " " +
                 shellQuoted(dir / "2") + " --no-report --mat",
             dir);
  ASSERT_EQ(merged.exit_code, 0) << merged.out << merged.err;
  const MatFileReader mat(dir / "all" / "sweep.mat");
  ASSERT_TRUE(mat.open());
  const MatVariable columns = mat.read("sweep");
  ASSERT_NE(columns, nullptr);
  // Row k is the point of index k: the shards' rows interleaved back into the run's order.
  EXPECT_EQ(doublesOf(fieldOf(columns.get(), "index")), (std::vector<double>{0, 1, 2}));
}

TEST(MatCli, ExportOfAFolderWithoutResultsFailsWithTheReason) {
  const fs::path dir = test::freshDir("mat_cli_empty");
  const fs::path empty = dir / "empty";
  fs::create_directories(empty);
  const test::CliResult r = runCli("export " + shellQuoted(empty) + " --mat", dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no solution.json or sweep.csv"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(empty));
}

TEST(MatCli, ExportWithoutAFormatIsAUsageError) {
  const fs::path dir = test::freshDir("mat_cli_usage");
  const test::CliResult r = runCli("export " + shellQuoted(dir), dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("choose a format: --mat"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace jumpopt
