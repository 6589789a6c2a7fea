// A plan the open-loop simulation contradicts is not a success (issue 24, item 2): the verdict
// and its tolerances (trajopt/verification_verdict.hpp), where it is written (solution.json, the
// summary line, a sweep's row), `jumpopt solve`'s exit code and stderr, a start inside the ground
// refused, and a design task's simulation files on the designed robot.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../test_support.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/solve_summary.hpp"
#include "jumpopt/study/verified_solve.hpp"
#include "jumpopt/trajopt/jump_problem.hpp"
#include "jumpopt/trajopt/sweep.hpp"
#include "jumpopt/trajopt/verification_verdict.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::freshDir;
using trajopt::VerificationStatus;

const std::string kExamples = std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/";
const std::string kTask = kExamples + "single_leg_max_height.yaml";

// --- the verdict ------------------------------------------------------------------------------

/// A verification that the simulation reached the apex, `simulated` against `predicted`.
trajopt::Verification reached(double predicted, double simulated) {
  trajopt::Verification v;
  v.ran = true;
  v.simulation.status = sim::SimulationStatus::Completed;
  v.predicted_apex = predicted;
  v.simulated_apex = simulated;
  return v;
}

TEST(VerificationVerdict, TheApexWithinItsToleranceIsVerifiedBeyondItContradicted) {
  const trajopt::JumpTask task = loadTaskFile(kTask).task;
  const trajopt::JumpTrajectory t;
  // The largest honest disagreement measured (3.2 %, N = 15 trapezoidal) is verified.
  EXPECT_EQ(trajopt::judgeVerification(task, t, reached(2.0025, 2.0687)).status,
            VerificationStatus::Verified);
  // The issue's plan: 1.876 m predicted, 0.031 m simulated.
  const auto issue = trajopt::judgeVerification(task, t, reached(1.876, 0.031));
  EXPECT_EQ(issue.status, VerificationStatus::Contradicted);
  EXPECT_EQ(issue.reason.rfind("apex: predicted 1.8760 m, simulated 0.0310 m", 0), 0u)
      << issue.reason;
  // Just past the tolerance either way.
  const double s = 2.0;
  EXPECT_EQ(trajopt::judgeVerification(task, t,
                                       reached(s * (1 + 1.01 * trajopt::kApexTolerance), s))
                .status,
            VerificationStatus::Contradicted);
  EXPECT_EQ(trajopt::judgeVerification(task, t,
                                       reached(s * (1 - 0.99 * trajopt::kApexTolerance), s))
                .status,
            VerificationStatus::Verified);
  trajopt::Verification skipped;
  EXPECT_EQ(trajopt::judgeVerification(task, t, skipped).status, VerificationStatus::NotRun);
}

TEST(VerificationVerdict, ACollisionASlipOrNoTakeOffContradictsThePlan) {
  const trajopt::JumpTask task = loadTaskFile(kTask).task;
  const trajopt::JumpTrajectory t;
  trajopt::Verification v = reached(2.0, 2.0);
  v.simulation.status = sim::SimulationStatus::Collided;
  v.simulation.message = "the body point reaches the ground at t = 0.01 s";
  auto verdict = trajopt::judgeVerification(task, t, v);
  EXPECT_EQ(verdict.status, VerificationStatus::Contradicted);
  EXPECT_EQ(verdict.reason, "collision: the body point reaches the ground at t = 0.01 s");
  v.simulation.status = sim::SimulationStatus::Slipped;
  EXPECT_EQ(trajopt::judgeVerification(task, t, v).reason.rfind("slip: ", 0), 0u);
  v = reached(2.0, std::numeric_limits<double>::quiet_NaN());
  verdict = trajopt::judgeVerification(task, t, v);
  EXPECT_EQ(verdict.status, VerificationStatus::Contradicted);
  EXPECT_EQ(verdict.reason.rfind("no take-off", 0), 0u) << verdict.reason;
}

TEST(VerificationVerdict, AnEnergyObjectiveIsJudgedOnItsEnergyToo) {
  const trajopt::JumpTask task = loadTaskFile(kExamples + "single_leg_min_energy.yaml").task;
  trajopt::JumpTrajectory t;
  t.energy = 6.0;
  trajopt::Verification v = reached(0.8, 0.8);
  v.simulated_energy = 6.0 / (1 + 0.99 * trajopt::kEnergyTolerance);
  EXPECT_EQ(trajopt::judgeVerification(task, t, v).status, VerificationStatus::Verified);
  v.simulated_energy = 6.0 / (1 + 1.5 * trajopt::kEnergyTolerance);  // the issue's: 60 %
  const auto verdict = trajopt::judgeVerification(task, t, v);
  EXPECT_EQ(verdict.status, VerificationStatus::Contradicted);
  EXPECT_EQ(verdict.reason.rfind("energy: planned 6.0000 J", 0), 0u) << verdict.reason;
  // The height objective's energy is not a prediction of the plan: not judged.
  EXPECT_EQ(trajopt::judgeVerification(loadTaskFile(kTask).task, t, v).status,
            VerificationStatus::Verified);
}

TEST(VerificationVerdict, AGaitThatTheClosedLoopCannotRepeatContradictsItsPlan) {
  study::GaitCheck check;
  check.jumps = 50;
  check.one_cycle.completed = true;
  study::GaitMassRun nominal;
  nominal.closed_loop.completed = true;
  nominal.closed_loop.jumps_completed = 50;
  check.runs = {nominal};
  EXPECT_EQ(study::gaitContradiction(check), "");
  // The ±5 % runs are robustness, not the plan: a slip there is no contradiction.
  study::GaitMassRun heavy;
  heavy.body_mass_scale = 1.05;
  check.runs.push_back(heavy);
  EXPECT_EQ(study::gaitContradiction(check), "");
  check.runs[0].closed_loop.completed = false;
  check.runs[0].closed_loop.jumps_completed = 2;
  check.runs[0].closed_loop.stop_reason = "slip";
  EXPECT_EQ(study::gaitContradiction(check).rfind("gait: the closed loop completes 2 of 50", 0),
            0u);
  check.one_cycle.completed = false;
  check.one_cycle.message = "fell";
  EXPECT_NE(study::gaitContradiction(check).find("does not reach its touch-down (fell)"),
            std::string::npos);
}

// --- a contradicted plan, end to end ----------------------------------------------------------

/// The single leg with the projected transcription at N = 15: a spurious 4.2 m "jump" whose
/// torque, simulated, reaches 0.06 m (docs/results.md).
TaskFile contradictedTask() {
  TaskFile file = loadTaskFile(kTask);
  file.task.transcription = *trajopt::transcriptionFromName("projected");
  return file;
}

TEST(VerifiedSolve, AContradictedPlanIsSolvedByIpoptButNotASuccess) {
  const TaskFile file = contradictedTask();
  study::VerifiedSolveOptions options = study::optionsFor(file);
  options.solve.processes = 1;
  const study::VerifiedSolve solve = study::solveVerified(file, options);
  ASSERT_TRUE(solve.success()) << solve.solution.result.message;
  EXPECT_TRUE(solve.contradicted()) << solve.solution.verification.reason;
  EXPECT_EQ(solve.statusText(), "contradicted");
  bool verdict_line = false;
  for (const study::SummaryLine& line : study::summaryLines(file, solve))
    if (line.label == "verdict") verdict_line = line.text.rfind("contradicted: ", 0) == 0;
  EXPECT_TRUE(verdict_line);

  const fs::path dir = freshDir("contradicted_folder");
  study::writeSolutionFolder(dir, file, solve);
  const files::SolutionData data = files::readSolutionJson(dir / "solution.json");
  EXPECT_EQ(data.status, "solved");  // the solver's word stays
  EXPECT_EQ(data.verification_status, "contradicted");
  EXPECT_EQ(data.verification_reason, solve.solution.verification.reason);
  fs::remove_all(dir);
}

TEST(VerifiedSolve, AVerifiedPlanSaysSoInItsSolutionJson) {
  const TaskFile file = loadTaskFile(kTask);
  study::VerifiedSolveOptions options = study::optionsFor(file);
  options.solve.processes = 1;
  const study::VerifiedSolve solve = study::solveVerified(file, options);
  ASSERT_TRUE(solve.success());
  EXPECT_FALSE(solve.contradicted()) << solve.solution.verification.reason;
  const fs::path dir = freshDir("verified_folder");
  study::writeSolutionFolder(dir, file, solve);
  const files::SolutionData data = files::readSolutionJson(dir / "solution.json");
  EXPECT_EQ(data.verification_status, "verified");
  EXPECT_EQ(data.verification_reason, "");
  // A file from before the verdict was recorded reads as "not recorded"; a bad one is refused.
  nlohmann::json doc = nlohmann::json::parse(test::readFile(dir / "solution.json"));
  doc["summary"].erase("verification");
  std::ofstream(dir / "old.json") << doc.dump();
  EXPECT_EQ(files::readSolutionJson(dir / "old.json").verification_status, "");
  doc["summary"]["verification"] = {{"status", "fine"}, {"reason", ""}};
  std::ofstream(dir / "bad.json") << doc.dump();
  EXPECT_NE(test::errorOf([&] {
              files::readSolutionJson(dir / "bad.json");
            }).find("summary.verification.status"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(SweepPoint, AContradictedPlanIsItsOwnStatusInTheRow) {
  trajopt::SweepPointOptions options;
  const trajopt::SweepPointResult point =
      trajopt::solveSweepPoint(contradictedTask(), "guide_friction", 0, 0.0, nullptr, options);
  EXPECT_EQ(point.row.status, "contradicted") << point.row.message;
  EXPECT_FALSE(point.row.solved());
  EXPECT_NE(point.row.message.find("collision"), std::string::npos) << point.row.message;
}

/// A copy of the single-leg task in `dir` with `from` replaced by `to` (and the robot's path
/// made absolute).
fs::path editedTask(const fs::path& dir, const std::string& from, const std::string& to) {
  std::string text = test::readFile(kTask);
  const std::string robot = "robot: ../../robots/";
  text.replace(text.find(robot), robot.size(),
               "robot: " + std::string(JUMPOPT_SOURCE_DIR) + "/robots/");
  if (!from.empty()) text.replace(text.find(from), from.size(), to);
  const fs::path path = dir / "task.yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(SolveCli, AContradictedPlanExitsThreeUnlessAccepted) {
  const fs::path dir = freshDir("cli_contradicted");
  const std::string command = "solve '" + kTask + "' --transcription projected --no-report -o '" +
                              (dir / "out").string() + "'";
  const test::CliResult refused = test::runCli(command, dir);
  EXPECT_EQ(refused.exit_code, 3) << refused.out << refused.err;
  EXPECT_NE(refused.err.find("the open-loop simulation contradicts the plan: "), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.out.find("verdict     contradicted: "), std::string::npos) << refused.out;
  EXPECT_EQ(files::readSolutionJson(dir / "out" / "solution.json").verification_status,
            "contradicted");
  const test::CliResult accepted = test::runCli(command + " --accept-unverified", dir);
  EXPECT_EQ(accepted.exit_code, 0) << accepted.err;
  EXPECT_NE(accepted.err.find("warning: the open-loop simulation contradicts"), std::string::npos)
      << accepted.err;
  fs::remove_all(dir);
}

TEST(SolveCli, AFailedSolvePrintsItsStatusOnStderr) {
  const fs::path dir = freshDir("cli_failed");
  const fs::path task =
      editedTask(dir, "solver: {mu_init: 1e-3}", "solver: {mu_init: 1e-3, max_iterations: 2}");
  const test::CliResult r =
      test::runCli("solve '" + task.string() + "' --no-report -o '" + (dir / "out").string() + "'",
                   dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("jumpopt: error: the solve failed: IterationLimit"), std::string::npos)
      << r.err;
  fs::remove_all(dir);
}

// --- a start inside the ground ----------------------------------------------------------------

TEST(StartHeight, ALowerBoundBelowTheGroundIsRefusedNamingTheField) {
  trajopt::JumpTask task = loadTaskFile(kTask).task;
  task.initial_body_height = {0.03, -0.0006, 0.35, true};  // the issue's plan started 0.6 mm down
  try {
    trajopt::JumpProblem problem(task);
    FAIL() << "a start below the ground was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "initial_body_height.bounds") << e.what();
    EXPECT_NE(e.message().find("below the ground"), std::string::npos) << e.what();
  }
  task.initial_body_height = {-0.01, -0.01, -0.01, false};  // held below the ground
  EXPECT_NE(test::errorOf([&] { trajopt::JumpProblem problem(task); }).find("initial_body_height"),
            std::string::npos);
  task.initial_body_height = {0.03, 0.0, 0.35, true};  // on the ground is allowed
  EXPECT_NO_THROW(trajopt::JumpProblem problem(task));
}

TEST(StartHeight, TheSolveCommandNamesTheTaskFileAndTheField) {
  const fs::path dir = freshDir("cli_below_ground");
  const fs::path task = editedTask(dir, "bounds: [0.03, 0.35]", "bounds: [-0.01, 0.35]");
  const test::CliResult r =
      test::runCli("solve '" + task.string() + "' --no-report -o '" + (dir / "out").string() + "'",
                   dir);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.err.find(task.string() + ": initial_body_height.bounds: "), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "solution.json"));
  fs::remove_all(dir);
}

// --- a design task's simulation files ---------------------------------------------------------

TEST(DesignSolve, TheSimulationFilesAreOfTheDesignedRobot) {
  const TaskFile file = loadTaskFile(kExamples + "single_leg_design.yaml");
  study::VerifiedSolveOptions options = study::optionsFor(file);
  options.solve.processes = 1;
  const study::VerifiedSolve solve = study::solveVerified(file, options);
  ASSERT_TRUE(solve.success()) << solve.solution.result.message;
  ASSERT_TRUE(solve.has_design);
  const fs::path dir = freshDir("design_files");
  study::writeSolutionFolder(dir, file, solve);
  const files::SimulationData sim = files::readSimulationJson(dir / "simulation.json");
  // In flight the CoM is ballistic (the rail has no friction here), so the apex that eq. (10)
  // predicts from the take-off state is the flight's apex, to the simulator's accuracy (rtol
  // 1e-8 and the apex event's root: measured 8e-9 m, 2.962902851 against 2.962902859 m). 1e-6 m
  // is over 100 times that; with the task's robot instead of the designed one the two were
  // 6.5 cm apart (3.028 m against 2.963 m, issue 24).
  EXPECT_NEAR(sim.ballistic_com_apex, sim.com_apex, 1e-6);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace jumpopt
