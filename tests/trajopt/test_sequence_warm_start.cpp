// A sequence's warm start (SequenceSolveOptions::warm_start, jumpopt solve --warm-start): the
// point rebuilt from a solved plan is the plan's optimum, a solve from its sequence.json ends at
// once at the same objective, and a result that does not fit the task is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "../test_support.hpp"
#include "jumpopt/files/sequence_files.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kExamples = std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/";

SequenceSolveOptions oneStartWithoutSimulation(const TaskFile& file) {
  SequenceSolveOptions options = study::sequenceSolveOptions(file);
  options.flight_speeds = {options.flight_speeds.front()};
  options.verify = false;  // the solve is under test, not the plan's simulation
  return options;
}

/// One cold solve of the short forward jump and its result folder, shared by the tests below.
class SequenceWarmStart : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = new TaskFile(test::shortForwardJump());
    cold_ = new SequenceResult(solveSequence(file_->task, oneStartWithoutSimulation(*file_)));
    dir_ = new std::filesystem::path(test::freshDir("sequence_warm_start"));
    study::writeSequenceFolder(*dir_, *file_, *cold_);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete cold_;
    delete file_;
  }
  static std::filesystem::path json() { return *dir_ / "sequence.json"; }
  /// readSequenceWarmStart's error on sequence.json with `from` replaced by `to` (or a note
  /// that `from` is not in the file, so that a changed format fails the test).
  static std::string errorOfEdited(const std::string& from, const std::string& to) {
    std::string text = test::readFile(json());
    const auto at = text.find(from);
    if (at == std::string::npos) return "the test's text '" + from + "' is not in the file";
    text.replace(at, from.size(), to);
    const std::filesystem::path bad = *dir_ / "edited.json";
    std::ofstream(bad, std::ios::binary) << text;
    return test::errorOf([&] { files::readSequenceWarmStart(bad, file_->task); });
  }
  static TaskFile* file_;
  static SequenceResult* cold_;
  static std::filesystem::path* dir_;
};
TaskFile* SequenceWarmStart::file_ = nullptr;
SequenceResult* SequenceWarmStart::cold_ = nullptr;
std::filesystem::path* SequenceWarmStart::dir_ = nullptr;

TEST_F(SequenceWarmStart, ThePointRebuiltFromTheSolvedPlanIsItsOptimum) {
  // q̈, the contact forces, the torque coefficients and the impulse are not in the plan; rebuilt
  // from the NLP's rows they must come back as the optimum had them. A wrong rebuild (zero
  // forces, a torque fit of the wrong powers, the impulse's sign) is off by newtons.
  ASSERT_TRUE(cold_->success()) << cold_->result.message;
  SequenceProblem problem(file_->task);
  const Eigen::VectorXd rebuilt = problem.initialGuessFrom(cold_->plan);
  const Eigen::VectorXd& optimum = cold_->result.x;
  ASSERT_EQ(rebuilt.size(), optimum.size());
  const Eigen::VectorXd scale = optimum.cwiseAbs().cwiseMax(1.0);
  const double worst = ((rebuilt - optimum).cwiseAbs().cwiseQuotient(scale)).maxCoeff();
  std::printf("rebuilt point vs optimum: worst relative difference %.3g\n", worst);
  EXPECT_LT(worst, 1e-5);
}

TEST_F(SequenceWarmStart, ASolveFromTheSavedOptimumEndsAtOnceAtItsObjective) {
  ASSERT_TRUE(cold_->success()) << cold_->result.message;
  SequenceSolveOptions options = oneStartWithoutSimulation(*file_);
  options.warm_start = files::readSequenceWarmStart(json(), file_->task);
  const SequenceResult warm = solveSequence(file_->task, options);
  std::printf("cold %d iterations (%.2f s), warm %d iterations (%.2f s), objective %.9f / %.9f\n",
              cold_->result.iterations, cold_->result.wall_time, warm.result.iterations,
              warm.result.wall_time, cold_->result.objective, warm.result.objective);
  ASSERT_TRUE(warm.success()) << warm.result.message;
  ASSERT_EQ(warm.starts.size(), 1u);
  EXPECT_TRUE(warm.starts[0].warm_start);
  // From its guess the solve takes 466 iterations; from the optimum 42 (IPOPT pushes the
  // variables at their bounds inside by its bound_push and starts every multiplier at 1, then
  // brings its barrier from primal_warm_start_mu_init 1e-4 down to the tolerance).
  EXPECT_LE(warm.result.iterations, 60);
  EXPECT_LT(warm.result.iterations, cold_->result.iterations / 5);
  EXPECT_NEAR(warm.result.objective, cold_->result.objective,
              1e-5 * std::max(1.0, std::abs(cold_->result.objective)));
  std::string starts_line;
  for (const study::SummaryLine& line : study::sequenceSummaryLines(*file_, warm))
    if (line.label == "starts") starts_line = line.text;
  EXPECT_NE(starts_line.find("best start 0 (warm start)"), std::string::npos) << starts_line;
}

// A plan keeps its knots only: a warm start into a Hermite–Simpson problem puts each midpoint on
// its interval's cubic through the rebuilt knots, so every Hermite row holds at the start where
// the cubic stays inside the variable's bounds (the start is clipped to them). Fails when the
// warm start leaves the midpoints at 0 (the rows are then the knots' means).
TEST_F(SequenceWarmStart, AWarmStartWithHermiteSimpsonPutsTheMidpointsOnTheCubic) {
  ASSERT_TRUE(cold_->success()) << cold_->result.message;
  JumpTask task = file_->task;
  task.scheme = Scheme::HermiteSimpson;
  SequenceProblem problem(task);
  const Eigen::VectorXd x = problem.initialGuessFrom(cold_->plan);
  Eigen::VectorXd lower(x.size()), upper(x.size());
  problem.variableBounds(lower, upper);
  const test::LayoutOf of(task);
  const std::map<std::string, double> rows = test::rowsByName(problem, x);
  const std::vector<std::string> names = task.model.coordinateNames();
  int inside = 0;
  for (const detail::SequencePoint p : of.layout.points()) {
    if (!p.midpoint) continue;
    for (int i = 0; i < of.layout.dof(); ++i) {
      const int v = of.layout.qAt(p, i);
      if (!(lower[v] < x[v] && x[v] < upper[v])) continue;
      // A flight's body x and z have the CoM's rows instead (no Hermite row).
      const std::string row = "hermite_q[" + std::to_string(p.k) + "]." + names[i];
      if (rows.count(row) == 0) continue;
      ++inside;
      EXPECT_NEAR(rows.at(row), 0.0, 1e-9) << row;
    }
  }
  EXPECT_GT(inside, 0);
}

TEST_F(SequenceWarmStart, AResultOfOtherKnotsIsRefusedNamingTheField) {
  TaskFile other = test::shortForwardJump();
  other.task.phases[1].knots = 8;
  const std::string error =
      test::errorOf([&] { files::readSequenceWarmStart(json(), other.task); });
  EXPECT_NE(error.find(json().string()), std::string::npos) << error;
  EXPECT_NE(error.find("phases[1].knots: is 7, the task's phase 1 has 8 knots"), std::string::npos)
      << error;
}

TEST_F(SequenceWarmStart, AResultOfOtherPhasesOrAnotherRobotIsRefused) {
  TaskFile fewer = test::shortForwardJump();
  fewer.task.phases.pop_back();
  EXPECT_NE(test::errorOf([&] {
              files::readSequenceWarmStart(json(), fewer.task);
            }).find("phases: has 3 phases, the task 2"),
            std::string::npos);
  TaskFile other_feet = test::shortForwardJump();
  other_feet.task.phases[2].contacts.clear();
  EXPECT_NE(test::errorOf([&] {
              files::readSequenceWarmStart(json(), other_feet.task);
            }).find("phases[2].contacts: is [foot], the task's phase 2 is on []"),
            std::string::npos);
  // The biped's coordinates are not the leg's.
  const TaskFile biped = loadTaskFile(kExamples + "biped_over_keep_out.yaml");
  const std::string robot =
      test::errorOf([&] { files::readSequenceWarmStart(json(), biped.task); });
  EXPECT_NE(robot.find("coordinates: is [x, z, hip, knee]"), std::string::npos) << robot;
}

TEST_F(SequenceWarmStart, AHostileResultIsRefusedByTheReadersChecks) {
  // The result files' reader runs first: a knot of another phase than its phase list says.
  EXPECT_NE(errorOfEdited("\"knots\": 7", "\"knots\": 6").find("phases[0].knots"),
            std::string::npos);
  // A number the reader takes (null is its NaN) but no solve can start from: knots.q.x's first.
  std::string text = test::readFile(json());
  const std::size_t q = text.find('[', text.find("\"x\"", text.find("\"q\": {")));
  ASSERT_NE(q, std::string::npos);
  text.replace(q + 1, text.find(',', q) - q - 1, "null");
  const std::filesystem::path bad = *dir_ / "null.json";
  std::ofstream(bad, std::ios::binary) << text;
  EXPECT_NE(test::errorOf([&] {
              files::readSequenceWarmStart(bad, file_->task);
            }).find("knots.q.x[0]: expected a finite number to start from"),
            std::string::npos);
  EXPECT_NE(test::errorOf([] { files::readSequenceWarmStart("/no/such/sequence.json", {}); }), "");
}

TEST_F(SequenceWarmStart, TheCliRefusesAMismatchedResultBeforeSolving) {
  const std::filesystem::path dir = test::freshDir("sequence_warm_start_cli");
  const test::CliResult run =
      test::runCli("solve '" + kExamples + "two_dof_leg_forward_jump.yaml' --knots 8 -o '" +
                       (dir / "out").string() + "' --no-report --warm-start '" + json().string() +
                       "'",
                   dir);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(json().string() + ": phases[0].knots: is 7, the task's phase 0 has 8"),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "sequence.json"));
}

}  // namespace
}  // namespace jumpopt::trajopt
