// The product surface of a contact sequence (issue 21): solveSequence's status, multistart and
// figures, the result files' round trip and their reader on hostile input, the CLI's exit codes
// (study/sequence_solve.hpp) and report, and a one-phase `phases:` task on today's path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/files/sequence_files.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/report/gnuplot.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "jumpopt/trajopt/sequence_forces.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kExamples = std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/";

/// One solve of the short forward jump, from two starts, shared by the tests below.
class SequenceSolve : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = new TaskFile(test::shortForwardJump());
    SequenceSolveOptions options = study::sequenceSolveOptions(*file_);
    options.flight_speeds = multistartFlightSpeeds(2);
    result_ = new SequenceResult(solveSequence(file_->task, options));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete file_;
  }
  static TaskFile* file_;
  static SequenceResult* result_;
};
TaskFile* SequenceSolve::file_ = nullptr;
SequenceResult* SequenceSolve::result_ = nullptr;

TEST_F(SequenceSolve, ConvergesAndReportsItsFigures) {
  const SequenceResult& r = *result_;
  ASSERT_TRUE(r.success()) << r.statusText() << ": " << r.result.message;
  // A solved plan is simulated (verifySequence), and the status says what the simulation found.
  ASSERT_TRUE(r.simulation.has_value());
  EXPECT_NE(r.verification, VerificationStatus::NotRun);
  EXPECT_EQ(r.verification, r.simulation->status);
  EXPECT_EQ(r.statusText(), r.contradicted() ? "contradicted" : "solved");
  ASSERT_EQ(r.starts.size(), 2u);
  EXPECT_EQ(r.starts[0].flight_speed, 0.5);
  EXPECT_EQ(r.starts[1].flight_speed, 1.0);
  EXPECT_GE(r.converged_starts, 1);
  EXPECT_EQ(r.starts[r.best_start].status, SolveStatus::Success);
  EXPECT_EQ(r.result.iterations, r.starts[r.best_start].iterations);
  // Every converged start's plan is simulated; the best start is the one of least objective
  // among the confirmed ones, or among the converged ones when none is confirmed.
  int confirmed = 0;
  for (const SequenceStart& s : r.starts) {
    EXPECT_EQ(s.status == SolveStatus::Success, s.verification != VerificationStatus::NotRun);
    confirmed += s.verification == VerificationStatus::Verified;
  }
  EXPECT_EQ(r.confirmed_starts, confirmed);
  EXPECT_EQ(r.verification, r.starts[r.best_start].verification);
  for (const SequenceStart& s : r.starts) {
    const bool rival = confirmed > 0 ? s.verification == VerificationStatus::Verified
                                     : s.status == SolveStatus::Success;
    if (rival) {
      EXPECT_GE(s.objective, r.result.objective);
    }
  }
  const PhaseKnots knots(file_->task.phases);
  ASSERT_EQ(static_cast<int>(r.plan.t.size()), knots.totalKnots());
  // It jumps forward (a stance-only plan ends where it starts); the flight time is the flight
  // phase's duration, the apex above the start's height, the energy positive.
  const int ix = file_->task.model.bodyIndex(BodyAxis::X);
  const int iz = file_->task.model.bodyIndex(BodyAxis::Z);
  EXPECT_GT(r.figures.distance, 0.1);
  EXPECT_EQ(r.figures.distance, r.plan.q(knots.totalKnots() - 1, ix) - r.plan.q(0, ix));
  EXPECT_EQ(r.figures.flight_time, r.plan.durations[1]);
  EXPECT_GE(r.figures.apex, r.plan.q(0, iz));
  EXPECT_GT(r.figures.energy, 0.0);
  EXPECT_EQ(r.figures.durations, r.plan.durations);
  std::printf(
      "short forward jump: %.4f m, flight %.1f ms, %d of %zu starts, %d iterations, %.2f s\n",
      r.figures.distance, 1e3 * r.figures.flight_time, r.converged_starts, r.starts.size(),
      r.result.iterations, r.result.wall_time);
}

/// Each stance knot's |f_t| / f_n of a solved x, read off the NLP's own rows: the normal-force
/// row is f_n, and `exact`'s friction+ row is f_t − μ f_n with the ground's μ (no margin), so
/// f_t is that row plus μ f_n whatever margin x was solved with.
std::vector<double> frictionRatios(SequenceProblem& exact, const Eigen::VectorXd& x, double mu) {
  Eigen::VectorXd g(exact.numConstraints());
  exact.constraints(x, g);
  std::map<std::string, double> rows;
  for (int r = 0; r < exact.numConstraints(); ++r) rows[exact.constraintName(r)] = g[r];
  std::vector<double> out;
  for (const auto& [name, normal] : rows) {
    if (name.rfind("normal_force", 0) != 0) continue;
    const double tangential = rows.at("friction+" + name.substr(12)) + mu * normal;
    if (normal > 1e-6) out.push_back(std::abs(tangential) / normal);
  }
  return out;
}

TEST(SequenceFrictionMargin, ThePlanStaysInsideTheNarrowedCone) {
  // ground: {friction_margin: m}: the plan's cone is μ (1 − m) at every stance knot, the
  // simulator keeps μ. The forward jump presses against its cone (the push is as flat as the
  // friction allows), so the largest ratio is the plan's cone itself: μ (1 − m) with the
  // margin, where without it the same jump reaches μ, and the check below could not pass.
  TaskFile file = test::shortForwardJump();
  file.task.friction_margin = 0.2;
  // The rows under test are the cone's: without the example's knee clearance (1 cm), whose rows
  // this 7-knot variant with the margin meets only after IPOPT's 3000 iterations.
  file.task.joint_clearance.reset();
  const double mu = file.task.friction_mu;
  ASSERT_TRUE(std::isfinite(mu));
  SequenceProblem problem(file.task);
  const SolveResult result = solveWithIpopt(problem, file.solver, file.ipopt);
  ASSERT_EQ(result.status, SolveStatus::Success) << result.message;
  JumpTask no_margin = file.task;
  no_margin.friction_margin = 0.0;
  // The example's lift-off margin too: else the row at the last loaded knot reads t + 0.8 n as
  // the tangential force (its cone μ / 5, a ratio of 1 where the plan presses on it).
  no_margin.lift_off_friction_margin = 0.0;
  SequenceProblem exact(no_margin);
  const std::vector<double> ratios = frictionRatios(exact, result.x, mu);
  ASSERT_FALSE(ratios.empty());
  const double largest = *std::max_element(ratios.begin(), ratios.end());
  // The rows hold to IPOPT's constraint tolerance (1e-8 N here; forces of ~10 N): 1e-6 in the
  // ratio. Active: within 1e-3 of the narrowed cone (an inactive cone leaves tenths).
  EXPECT_LE(largest, mu * (1.0 - 0.2) + 1e-6);
  EXPECT_GT(largest, mu * (1.0 - 0.2) - 1e-3);
  // And the simulator's ground is the task's μ, not the plan's.
  const SequenceVerification v = verifySequence(file.task, problem.plan(result.x));
  EXPECT_EQ(v.tracking.simulation.ground.mu, mu);
}

TEST(SequencePlanFigures, EnergyIsTheTrapezoidRulePhaseByPhase) {
  // A plan with known values: one actuator at τ = 2 N m, its joint at θ̇ = 3 rad/s in the first
  // phase and 0 in the second: |τ θ̇| = 6 W for the first phase's T = 0.1 s, so 0.6 J exactly
  // (up to rounding of the sum), and nothing from the second phase or across the boundary.
  TaskFile file = test::shortForwardJump();
  const JumpTask& task = file.task;
  const PhaseKnots knots(task.phases);
  SequencePlan plan;
  plan.durations = {0.1, 0.2, 0.3};
  plan.t = knots.knotTimes(plan.durations);
  const int n = task.model.dof(), count = knots.totalKnots();
  plan.q = Eigen::MatrixXd::Zero(count, n);
  plan.qd = Eigen::MatrixXd::Zero(count, n);
  plan.tau = Eigen::MatrixXd::Zero(count, task.actuatorCount());
  const int joint = task.model.joints[task.model.actuatedJoints()[0]].index;
  for (int k = 0; k < count; ++k) {
    plan.phase.push_back(knots.phaseOf(k));
    plan.tau(k, 0) = 2.0;
    if (knots.phaseOf(k) == 0) plan.qd(k, joint) = 3.0;
  }
  const SequenceFigures f = sequenceFigures(task, plan);
  EXPECT_NEAR(f.energy, 0.6, 1e-12);
  EXPECT_EQ(f.flight_time, 0.2);
}

TEST_F(SequenceSolve, ResultFilesReadBackExactly) {
  const std::filesystem::path dir = test::freshDir("sequence_round_trip");
  study::writeSequenceFolder(dir, *file_, *result_);
  const SequenceResult& r = *result_;
  const Model& model = file_->task.model;
  const files::SequenceData d = files::readSequenceJson(dir / "sequence.json");
  EXPECT_EQ(d.robot, model.name);
  EXPECT_EQ(d.status, r.statusText());
  EXPECT_EQ(d.verification_status, toString(r.verification));
  EXPECT_EQ(d.verification_reason, r.verification_reason);
  EXPECT_EQ(d.iterations, r.result.iterations);
  EXPECT_EQ(d.objective, r.result.objective);
  EXPECT_EQ(d.solve_time_s, r.result.wall_time);
  EXPECT_EQ(d.distance_m, r.figures.distance);
  EXPECT_EQ(d.flight_time_s, r.figures.flight_time);
  EXPECT_EQ(d.apex_m, r.figures.apex);
  EXPECT_EQ(d.energy_J, r.figures.energy);
  EXPECT_EQ(d.best_start, r.best_start);
  EXPECT_EQ(d.converged_starts, r.converged_starts);
  EXPECT_EQ(d.variables, r.variables);
  EXPECT_EQ(d.constraints, r.constraints);
  ASSERT_EQ(d.phases.size(), 3u);
  EXPECT_EQ(d.phases[0].name, "push");
  EXPECT_EQ(d.phases[0].contacts, std::vector<std::string>{"foot"});
  EXPECT_TRUE(d.phases[1].isFlight());
  for (std::size_t p = 0; p < 3; ++p) EXPECT_EQ(d.phases[p].duration_s, r.plan.durations[p]);
  ASSERT_EQ(d.starts.size(), r.starts.size());
  EXPECT_EQ(d.starts[1].flight_speed, r.starts[1].flight_speed);
  EXPECT_EQ(d.starts[1].objective, r.starts[1].objective);
  EXPECT_EQ(d.t, r.plan.t);
  EXPECT_EQ(d.phase, r.plan.phase);
  const files::CsvTable csv = files::readSequenceKnotsCsv(dir / "sequence_knots.csv");
  ASSERT_EQ(csv.rows, r.plan.t.size());
  EXPECT_EQ(csv.column("t", ""), r.plan.t);
  const std::vector<std::string> coordinates = model.coordinateNames();
  for (int k = 0; k < static_cast<int>(r.plan.t.size()); ++k) {
    EXPECT_EQ(csv.column("phase", "")[k], r.plan.phase[k]);
    for (int i = 0; i < model.dof(); ++i) {
      EXPECT_EQ(d.q.at(coordinates[i])[k], r.plan.q(k, i));
      EXPECT_EQ(d.qd.at(coordinates[i])[k], r.plan.qd(k, i));
      EXPECT_EQ(csv.column("q." + coordinates[i], "")[k], r.plan.q(k, i));
      EXPECT_EQ(csv.column("qd." + coordinates[i], "")[k], r.plan.qd(k, i));
    }
    for (int a = 0; a < model.actuatorCount(); ++a) {
      const std::string name = model.joints[model.actuatedJoints()[a]].name;
      EXPECT_EQ(d.tau.at(name)[k], r.plan.tau(k, a));
      EXPECT_EQ(csv.column("tau." + name, "")[k], r.plan.tau(k, a));
    }
  }
  // The feet's forces: the writer's, read back exactly; and, the plan being solved, inside the
  // cone the NLP held at each stance knot, mu (1 - margin) (the plan's forces are its own d:
  // 1e-4 N of slack is the solve's 1e-6 tolerance on the dynamics rows through eq. 28).
  const KnotContactForces forces = knotContactForces(file_->task, r.plan);
  const std::string foot = model.feet[0].name;
  const double mu = file_->task.friction_mu * (1.0 - file_->task.friction_margin);
  int stance_knots = 0;
  for (int k = 0; k < static_cast<int>(r.plan.t.size()); ++k) {
    const double fn = forces.normal(k, 0), ft = forces.tangential(k, 0);
    EXPECT_EQ(csv.column("f_n." + foot, "")[k], fn);
    EXPECT_EQ(csv.column("f_t." + foot, "")[k], ft);
    if (file_->task.phases[r.plan.phase[k]].isFlight()) {
      EXPECT_EQ(fn, 0.0) << k;
      continue;
    }
    ++stance_knots;
    EXPECT_GT(fn, -1e-4) << k;
    EXPECT_LE(std::abs(ft), mu * std::max(fn, 0.0) + 1e-4) << k << ": " << fn << ", " << ft;
  }
  EXPECT_EQ(stance_knots, 14);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "robot.yaml"));
}

TEST_F(SequenceSolve, ReaderNamesTheFileAndFieldOfHostileInput) {
  const std::filesystem::path dir = test::freshDir("sequence_hostile");
  study::writeSequenceFolder(dir, *file_, *result_);
  const std::filesystem::path good = dir / "sequence.json";
  struct Case {
    std::string from, to, field;
  };
  const Case cases[] = {
      {"\"jumpopt-sequence\"", "\"jumpopt-solution\"", "format"},
      {"\"version\": 1", "\"version\": 2", "version"},
      {"\"name\": \"push\"", "\"name\": \"pu\\u0007sh\"", "phases[0].name"},
      {"\"name\": \"push\"", "\"name\": 5", "phases[0].name"},
      {"\"knots\": 7", "\"knots\": 8", "phases[0].knots"},
      {"\"knots\": 7", "\"knots\": 1", "phases[0].knots"},
      {"\"contacts\": [\n        \"foot\"", "\"contacts\": [\n        7", "phases[0].contacts"},
      {"\"phase\": [\n      0", "\"phase\": [\n      3", "knots.phase[0]"},
      {"\"phase\": [\n      0", "\"phase\": [\n      0.5", "knots.phase[0]"},
      {"\"phase\": [\n      0,\n      0", "\"phase\": [\n      1,\n      0", "knots.phase[1]"},
      {"\"t\": [", "\"t\": \"x\", \"t0\": [", "knots.t"},
      // The verdict's status is the last key of its object (the writer's keys are sorted).
      {"\"status\": \"" + std::string(toString(result_->verification)) + "\"\n    }",
       "\"status\": \"fine\"\n    }", "summary.verification.status"},
      {"\"converged_starts\": ", "\"converged_starts\": 0.5, \"x\": ", "summary.converged_starts"},
  };
  for (const Case& c : cases) {
    const std::string error = test::sequenceJsonErrorOfEdited(good, c.from, c.to);
    EXPECT_NE(error.find("edited.json"), std::string::npos) << c.to << ": " << error;
    EXPECT_NE(error.find(c.field), std::string::npos) << c.to << ": " << error;
  }
  // Not JSON, and a truncated file: errors naming the file, never a crash.
  const std::filesystem::path bad = dir / "bad.json";
  std::ofstream(bad, std::ios::binary) << test::readFile(good).substr(0, 300);
  EXPECT_NE(test::errorOf([&] { files::readSequenceJson(bad); }).find("bad.json"),
            std::string::npos);
  // A knots table of another format.
  std::ofstream(dir / "k.csv", std::ios::binary) << "# format: jumpopt-knots, version 1\nt\n0\n";
  EXPECT_NE(test::errorOf([&] { files::readSequenceKnotsCsv(dir / "k.csv"); }).find("line 1"),
            std::string::npos);
}

TEST_F(SequenceSolve, ReportPlaysTheSequenceWithItsPhases) {
  const std::filesystem::path dir = test::freshDir("sequence_report");
  study::writeSequenceFolder(dir, *file_, *result_);
  report::ReportFiles written;
  try {
    written = report::writeReport(dir);
  } catch (const report::GnuplotMissing& e) {
    GTEST_SKIP() << e.what();
  }
  const std::string html = test::readFile(written.html);
  // The summary table of a sequence, the animation with the phases by name, the time plots.
  EXPECT_NE(html.find("sequence of 3 phases"), std::string::npos);
  EXPECT_NE(html.find("push (foot)"), std::string::npos);
  EXPECT_NE(html.find("land (foot)"), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "figures" / "joint_angles.svg"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "figures" / "torque.svg"));
}

TEST(SequenceExitCode, FollowsTheStatusAndTheVerdict) {
  SequenceResult r;
  std::string message;
  r.result.status = SolveStatus::IterationLimit;
  r.result.solver_status = "Maximum_Iterations_Exceeded";
  EXPECT_EQ(study::sequenceExitCode(r, false, message), 1);
  EXPECT_NE(message.find("IterationLimit"), std::string::npos) << message;
  EXPECT_EQ(study::sequenceExitCode(r, true, message), 1);  // accepting a verdict is no pass
  r.result.status = SolveStatus::Success;
  EXPECT_EQ(study::sequenceExitCode(r, false, message), 0);
  EXPECT_EQ(message, "");
  r.verification = VerificationStatus::Contradicted;
  r.verification_reason = "landing: 5 cm from the plan";
  EXPECT_EQ(r.statusText(), "contradicted");
  EXPECT_EQ(study::sequenceExitCode(r, false, message), 3);
  EXPECT_NE(message.find("landing: 5 cm"), std::string::npos) << message;
  EXPECT_EQ(study::sequenceExitCode(r, true, message), 0);
  EXPECT_NE(message.find("accepted"), std::string::npos) << message;
  r.verification = VerificationStatus::Verified;
  EXPECT_EQ(study::sequenceExitCode(r, false, message), 0);
}

TEST(SequenceOptions, FromTheTaskFile) {
  TaskFile file = test::shortForwardJump();
  file.starts = 3;
  const SequenceSolveOptions options = study::sequenceSolveOptions(file);
  EXPECT_EQ(options.flight_speeds, (std::vector<double>{0.5, 1.0, 1.5}));
  EXPECT_EQ(options.solver.tolerance, file.solver.tolerance);
  EXPECT_EQ(options.solver.max_iterations, file.solver.max_iterations);
  SequenceSolveOptions none = options;
  none.flight_speeds.clear();
  EXPECT_THROW(solveSequence(file.task, none), std::invalid_argument);
  // A task SequenceProblem cannot transcribe: the InputError names the field.
  JumpTask transport = file.task;
  transport.objective.cost_of_transport = 1.0;
  EXPECT_NE(test::errorOf([&] { solveSequence(transport, options); }).find("objective"),
            std::string::npos);
}

TEST(SequenceOnePhase, GoesThroughTodaysPathWithTheSameNumbers) {
  // The vertical jump written as one phase is the task without phases: not a sequence, so
  // `jumpopt solve` takes solveJump, and the NLP is the same one, to the last bit.
  const std::string dir = kExamples;
  const std::string plain =
      "robot: ../../robots/two_dof_leg.yaml\nknots: 12\norder: 5\n"
      "objective: {com_height: 1.0}\nheight_metric: com\n"
      "duration: {initial: 0.09, free: true, bounds: [0.03, 0.2]}\n"
      "initial_body_height: {initial: 0.1, free: true, bounds: [0.05, 0.35]}\n"
      "seed_posture: {z: 0.1, hip: -1.0, knee: 2.7}\nground: {slope: 0 deg, mu: 0.8}\n";
  const std::string phased =
      "robot: ../../robots/two_dof_leg.yaml\norder: 5\n"
      "phases:\n  - {contacts: [foot], duration: {min: 0.03, max: 0.2, initial: 0.09}, knots: 12}\n"
      "objective: {com_height: 1.0}\nheight_metric: com\n"
      "initial_body_height: {initial: 0.1, free: true, bounds: [0.05, 0.35]}\n"
      "seed_posture: {z: 0.1, hip: -1.0, knee: 2.7}\nground: {slope: 0 deg, mu: 0.8}\n";
  const TaskFile a = parseTaskFile(plain, "plain.yaml", dir);
  const TaskFile b = parseTaskFile(phased, "phased.yaml", dir);
  EXPECT_FALSE(b.task.isSequence());
  EXPECT_EQ(b.task.knots, a.task.knots);
  EXPECT_EQ(b.task.stance_feet, a.task.stance_feet);
  JumpSolveOptions options = solveOptions(a);
  options.verify = false;
  const JumpSolution sa = solveJump(a.task, options);
  const JumpSolution sb = solveJump(b.task, options);
  ASSERT_TRUE(sa.success()) << sa.result.message;
  EXPECT_EQ(sb.result.iterations, sa.result.iterations);
  EXPECT_EQ(sb.result.objective, sa.result.objective);
  EXPECT_EQ(sb.predicted_apex, sa.predicted_apex);
  EXPECT_EQ(sb.trajectory.duration, sa.trajectory.duration);
}

}  // namespace
}  // namespace jumpopt::trajopt
