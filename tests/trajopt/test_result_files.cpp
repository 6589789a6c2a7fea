// The result files (files/): each written and read back by its one reader to the same numbers,
// and each reader's error for a file of another format or version. The paper's N = 15 task
// solves in about 20 ms, so every file here comes from a real solve.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/files/format.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/solution_files.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::errorOf;
using test::freshDir;

const std::string kTask =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/single_leg_max_height.yaml";

/// The paper's task at N = 15, solved, its files in a fresh folder.
struct SolvedFolder {
  TaskFile file = loadTaskFile(kTask);
  trajopt::JumpSolution solution;
  fs::path dir;
  explicit SolvedFolder(const std::string& name, bool verify = true) {
    trajopt::JumpSolveOptions options = solveOptions(file);
    options.verify = verify;
    solution = trajopt::solveJump(file.task, options);
    dir = freshDir(name);
    files::writeSolutionFiles(dir, file, solution);
  }
};

void expectRowsEqual(const Eigen::MatrixXd& expected,
                     const std::map<std::string, std::vector<double>>& series,
                     const std::vector<std::string>& names) {
  ASSERT_EQ(static_cast<std::size_t>(expected.rows()), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    ASSERT_TRUE(series.count(names[i])) << names[i];
    const std::vector<double>& row = series.at(names[i]);
    ASSERT_EQ(row.size(), static_cast<std::size_t>(expected.cols())) << names[i];
    // Exact: numbers are written in the shortest form that reads back to the same double.
    for (std::size_t k = 0; k < row.size(); ++k)
      EXPECT_EQ(row[k], expected(i, k)) << names[i] << "[" << k << "]";
  }
}

TEST(SolutionFiles, SolutionJsonReadsBackTheSameTrajectory) {
  const SolvedFolder s("solution");
  ASSERT_TRUE(s.solution.success());
  const files::SolutionData data = files::readSolutionJson(s.dir / "solution.json");
  const Model& model = s.file.task.model;
  const auto& t = s.solution.trajectory;
  EXPECT_EQ(data.status, "solved");
  EXPECT_EQ(data.T, t.duration);
  EXPECT_EQ(data.h_max_predicted, s.solution.predicted_apex);
  EXPECT_EQ(data.h_max_simulated, s.solution.verification.simulated_apex);
  EXPECT_EQ(data.feet_x, t.foot_x);
  ASSERT_EQ(data.t.size(), static_cast<std::size_t>(t.time.size()));
  for (int k = 0; k < t.time.size(); ++k) EXPECT_EQ(data.t[k], t.time[k]);
  expectRowsEqual(t.q, data.q, model.coordinateNames());
  expectRowsEqual(t.qdd, data.qdd, model.coordinateNames());
  expectRowsEqual(t.tau, data.tau, data.actuators);
  expectRowsEqual(t.tau_coefficients, data.tau_coefficients, data.actuators);

  // The warm start reads the same file through the same reader: the trajectory comes back whole.
  const trajopt::JumpTrajectory back =
      files::readWarmStart((s.dir / "solution.json").string(), s.file.task);
  EXPECT_EQ(back.q, t.q);
  EXPECT_EQ(back.qd, t.qd);
  EXPECT_EQ(back.qdd, t.qdd);
  EXPECT_EQ(back.tau, t.tau);
  EXPECT_EQ(back.force, t.force);
  EXPECT_EQ(back.tau_coefficients, t.tau_coefficients);
  EXPECT_EQ(back.duration, t.duration);
  EXPECT_EQ(back.foot_x, t.foot_x);
  fs::remove_all(s.dir);
}

TEST(SolutionFiles, KnotsAndTorqueCsvReadBackTheSameNumbers) {
  const SolvedFolder s("csv");
  const auto& t = s.solution.trajectory;
  const files::CsvTable knots = files::readKnotsCsv(s.dir / "knots.csv");
  ASSERT_EQ(knots.rows, static_cast<std::size_t>(t.time.size()));
  const std::vector<double>& time = knots.column("t", "knots.csv");
  for (int k = 0; k < t.time.size(); ++k) EXPECT_EQ(time[k], t.time[k]);
  const Model& model = s.file.task.model;
  for (int i = 0; i < model.dof(); ++i) {
    const std::vector<double>& q = knots.column("q." + model.coordinateNames()[i], "knots.csv");
    for (int k = 0; k < t.time.size(); ++k) EXPECT_EQ(q[k], t.q(i, k));
  }
  EXPECT_EQ(knots.units[0], "s");

  const files::TorquePolynomialData torque = files::readTorqueCsv(s.dir / "torque.csv");
  EXPECT_EQ(torque.T, t.duration);
  ASSERT_EQ(torque.coefficients.size(), static_cast<std::size_t>(t.tau_coefficients.rows()));
  for (int a = 0; a < t.tau_coefficients.rows(); ++a)
    for (int i = 0; i < t.tau_coefficients.cols(); ++i)
      EXPECT_EQ(torque.coefficients[a][i], t.tau_coefficients(a, i));
  fs::remove_all(s.dir);
}

TEST(SolutionFiles, WithoutVerificationTheNlpsPredictionIsStillWritten) {
  // The bug of issue 17: `solve --no-verify` wrote h_max_predicted 0, the prediction having been
  // taken from the verification that did not run. The paper's N = 15 NLP predicts 2.0025 m.
  const SolvedFolder s("no_verify", /*verify=*/false);
  EXPECT_FALSE(s.solution.verification.ran);
  EXPECT_NEAR(s.solution.predicted_apex, 2.0025, 1e-4);
  EXPECT_EQ(s.solution.predicted_apex, trajopt::predictedApex(s.file.task, s.solution.trajectory));
  const files::SolutionData data = files::readSolutionJson(s.dir / "solution.json");
  EXPECT_EQ(data.h_max_predicted, s.solution.predicted_apex);
  EXPECT_TRUE(std::isnan(data.h_max_simulated));
  fs::remove_all(s.dir);
}

TEST(ResultFormats, AFileOfAnotherFormatOrVersionIsNamedAndRefused) {
  const fs::path dir = freshDir("formats");
  io::writeFileAtomically(dir / "solution.json", R"({"format": "jumpopt-search", "version": 1})");
  std::string e = errorOf([&] { files::readSolutionJson(dir / "solution.json"); });
  EXPECT_NE(e.find("solution.json: format: expected \"jumpopt-solution\", got \"jumpopt-search\""),
            std::string::npos)
      << e;
  io::writeFileAtomically(dir / "solution.json", R"({"format": "jumpopt-solution", "version": 2})");
  e = errorOf([&] { files::readSolutionJson(dir / "solution.json"); });
  EXPECT_NE(e.find("version: expected version 1"), std::string::npos) << e;

  io::writeFileAtomically(dir / "knots.csv", "t [s],q.z [m]\n0,0.03\n");
  e = errorOf([&] { files::readKnotsCsv(dir / "knots.csv"); });
  EXPECT_NE(
      e.find(
          "knots.csv: line 1: expected a jumpopt-knots file (first line '# format: jumpopt-knots, "
          "version 1')"),
      std::string::npos)
      << e;
  io::writeFileAtomically(dir / "knots.csv", "# format: jumpopt-knots, version 7\nt [s]\n0\n");
  e = errorOf([&] { files::readKnotsCsv(dir / "knots.csv"); });
  EXPECT_NE(e.find("expected version 1 of jumpopt-knots"), std::string::npos) << e;
  // A torque file is not a knots file, though both are CSV.
  io::writeFileAtomically(dir / "torque.csv",
                          files::csvFormatLine(files::kKnotsCsv) + "t [s]\n0\n");
  e = errorOf([&] { files::readTorqueCsv(dir / "torque.csv"); });
  EXPECT_NE(e.find("expected a jumpopt-torque-polynomial file"), std::string::npos) << e;
  io::writeFileAtomically(dir / "sweep_summary.json",
                          R"({"format": "jumpopt-sweep-summary", "version": 3})");
  e = errorOf([&] { files::readSweepSummary(dir / "sweep_summary.json"); });
  EXPECT_NE(e.find("version: expected version 1"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(SweepFiles, SummaryReadsBackWhatWasWritten) {
  files::SweepTable table;
  table.parameter = "goal_height";
  table.task_fingerprint = "abc";
  table.points = 4;
  const auto row = [](int index, double value, const char* status, double eta, double energy) {
    files::SweepRow r;
    r.index = index;
    r.value = value;
    r.status = status;
    r.eta = eta;
    r.energy = energy;
    r.simulated_energy = energy * 1.01;
    if (r.status != "solved") r.message = "did not converge";
    return r;
  };
  table.rows = {row(0, 0.4, "solved", 0.30, 2.0), row(1, 0.5, "solved", 0.25, 2.5),
                row(2, 0.6, "IterationLimit", files::kSweepNaN, files::kSweepNaN)};
  const fs::path dir = freshDir("summary");
  const files::SweepSummary written = files::summarizeSweep(table, dir / "sweep.csv");
  io::writeFileAtomically(dir / "sweep_summary.json", files::sweepSummaryJsonText(written));
  const files::SweepSummary read = files::readSweepSummary(dir / "sweep_summary.json");
  EXPECT_EQ(read.parameter, "goal_height");
  EXPECT_EQ(read.points, 4);
  EXPECT_EQ(read.finished, 3);
  EXPECT_EQ(read.solved, 2);
  EXPECT_EQ(read.missing, 1);
  ASSERT_EQ(read.failed.size(), 1u);
  EXPECT_EQ(read.failed[0].status, "IterationLimit");
  EXPECT_EQ(read.failed[0].message, "did not converge");
  EXPECT_EQ(read.energy_increasing_in_value, written.energy_increasing_in_value);
  ASSERT_TRUE(read.energy_vs_simulation_max_relative_difference.has_value());
  // Exact: the JSON holds the shortest text of the double; 0.01 up to the rounding of 2.02 / 2.
  EXPECT_EQ(*read.energy_vs_simulation_max_relative_difference,
            *written.energy_vs_simulation_max_relative_difference);
  EXPECT_NEAR(*read.energy_vs_simulation_max_relative_difference, 0.01, 1e-15);
  EXPECT_EQ(read.has_min_eta, written.has_min_eta);
  EXPECT_EQ(read.min_eta_value, 0.5);
  EXPECT_EQ(read.min_eta, 0.25);
  EXPECT_EQ(read.csv, (dir / "sweep.csv").string());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace jumpopt
