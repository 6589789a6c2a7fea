// The task key `verification:` of a contact sequence (issue 21): how the simulator's tracking
// run follows the plan (quintic_reference, tracking_bandwidth, feedback_within_cone), read from
// the task file, carried by study::sequenceSolveOptions to solveSequence and from there to
// verifySequence.
// The backflip needs the quintic reference: with the cubic one its right foot lifts off 21 ms
// early (docs/method.md, "Stance tracking").
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kRobot = test::bipedRobotLine();
/// Push on both feet, flight, landing on both feet: 4 knots each.
const std::string kPhases = test::kBipedHopPhases;

TaskFile parse(const std::string& text) { return parseTaskFile(text, "task.yaml", "."); }

std::string errorOf(const std::string& text) {
  return test::errorOf([&] { parse(text); });
}

TEST(SequenceVerificationKeys, TheSectionReachesTheSolveOptions) {
  const TaskFile plain = parse(kRobot + kPhases);
  EXPECT_FALSE(plain.verification.quintic_reference.has_value());
  EXPECT_FALSE(plain.verification.tracking_bandwidth.has_value());
  const SequenceVerificationOptions defaults;
  const SequenceSolveOptions untouched = study::sequenceSolveOptions(plain);
  EXPECT_EQ(untouched.verification.quintic_reference, defaults.quintic_reference);
  EXPECT_EQ(untouched.verification.tracking_bandwidth, defaults.tracking_bandwidth);

  // Both values differ from the defaults (off, 4): the test fails if a key is not carried.
  const TaskFile file =
      parse(kRobot + kPhases + "verification: {quintic_reference: true, tracking_bandwidth: 2}\n");
  EXPECT_EQ(file.verification.quintic_reference, true);
  EXPECT_EQ(file.verification.tracking_bandwidth, 2.0);
  const SequenceSolveOptions options = study::sequenceSolveOptions(file);
  EXPECT_TRUE(options.verification.quintic_reference);
  EXPECT_EQ(options.verification.tracking_bandwidth, 2.0);
  // Off by default, on when asked (the test fails if the key is not carried).
  EXPECT_FALSE(plain.verification.feedback_within_cone.has_value());
  EXPECT_EQ(untouched.verification.feedback_within_cone, defaults.feedback_within_cone);
  const TaskFile cone = parse(
      kRobot + kPhases + "verification: {feedback_within_cone: true, tracking_bandwidth: 40}\n");
  EXPECT_EQ(cone.verification.feedback_within_cone, true);
  EXPECT_TRUE(study::sequenceSolveOptions(cone).verification.feedback_within_cone);
  // A key left out keeps its default; an explicit false is false.
  const TaskFile off = parse(kRobot + kPhases + "verification: {quintic_reference: false}\n");
  EXPECT_EQ(off.verification.quintic_reference, false);
  EXPECT_EQ(study::sequenceSolveOptions(off).verification.tracking_bandwidth,
            defaults.tracking_bandwidth);
}

TEST(SequenceVerificationKeys, ErrorsNameTheFieldAndWhatWasExpected) {
  const std::string boolean = errorOf(kRobot + kPhases + "verification: {quintic_reference: 2}\n");
  EXPECT_NE(boolean.find("task.yaml: verification.quintic_reference"), std::string::npos)
      << boolean;
  EXPECT_NE(boolean.find("true"), std::string::npos) << boolean;
  const std::string cone = errorOf(kRobot + kPhases + "verification: {feedback_within_cone: on}\n");
  EXPECT_NE(cone.find("task.yaml: verification.feedback_within_cone"), std::string::npos) << cone;
  EXPECT_NE(cone.find("true"), std::string::npos) << cone;
  const std::string bandwidth =
      errorOf(kRobot + kPhases + "verification: {tracking_bandwidth: 0}\n");
  EXPECT_NE(bandwidth.find("task.yaml: verification.tracking_bandwidth"), std::string::npos)
      << bandwidth;
  EXPECT_NE(bandwidth.find("> 0"), std::string::npos) << bandwidth;
  // The checker's hold and tolerances are no keys: a task cannot loosen its own check.
  const std::string hold = errorOf(kRobot + kPhases + "verification: {hold_time: 0.01}\n");
  EXPECT_NE(hold.find("hold_time"), std::string::npos) << hold;
  EXPECT_NE(hold.find("quintic_reference"), std::string::npos) << hold;  // the keys it knows
  const std::string single = errorOf(kRobot + "verification: {quintic_reference: true}\n");
  EXPECT_NE(single.find("task.yaml: verification"), std::string::npos) << single;
  EXPECT_NE(single.find("two or more phases"), std::string::npos) << single;
}

/// An NLP "solver" that returns the problem's initial point (the guess) as solved, so that
/// solveSequence goes on to verify a plan in milliseconds. With a `perturbation` p, each
/// variable moved by up to p of itself (at least p): a plan whose knots do not meet its
/// dynamics, so that the tracking's feedback works hard from the start.
class GuessAsSolution : public NlpSolver {
 public:
  explicit GuessAsSolution(double perturbation = 0.0) : perturbation_(perturbation) {}
  SolveResult solve(NlpProblem& problem, const SolverOptions& /*options*/) const override {
    SolveResult result;
    result.status = SolveStatus::Success;
    result.x.resize(problem.numVariables());
    problem.initialPoint(result.x);
    std::mt19937 random(11);
    std::uniform_real_distribution<double> noise(-perturbation_, perturbation_);
    if (perturbation_ > 0.0)
      for (Eigen::Index i = 0; i < result.x.size(); ++i)
        result.x[i] += noise(random) * std::max(1.0, std::abs(result.x[i]));
    problem.finalizeSolution(result);
    return result;
  }

 private:
  double perturbation_;
};

/// The tracking run solveSequence made in `r` is `asked`'s (the same history to its last state)
/// and not `other`'s, verified with one option changed: the option reached the run.
void expectTheRunAskedFor(const SequenceResult& r, const SequenceVerification& asked,
                          const SequenceVerification& other) {
  const auto& made = r.simulation->tracking.simulation.history;
  const auto& same = asked.tracking.simulation.history;
  ASSERT_FALSE(made.empty());
  ASSERT_EQ(made.size(), same.size());
  EXPECT_EQ(made.back().q, same.back().q);
  const auto& changed = other.tracking.simulation.history;
  EXPECT_TRUE(changed.size() != made.size() || changed.back().q != made.back().q);
}

TEST(SequenceVerificationKeys, SolveSequenceVerifiesWithTheTasksOptions) {
  const TaskFile file =
      parse(kRobot + kPhases + "verification: {quintic_reference: true, tracking_bandwidth: 2}\n");
  SequenceSolveOptions options = study::sequenceSolveOptions(file);
  options.nlp_solver = std::make_shared<const GuessAsSolution>();
  const SequenceResult r = solveSequence(file.task, options);
  ASSERT_TRUE(r.simulation.has_value());

  // The same plan verified directly with the task's options, and with the defaults.
  const SequenceVerification asked = verifySequence(file.task, r.plan, options.verification);
  const SequenceVerification defaults = verifySequence(file.task, r.plan, {});
  ASSERT_GT(r.simulation->kp.size(), 0);
  EXPECT_EQ(r.simulation->kp, asked.kp);
  // kp = I ω² with ω = bandwidth / T_0: half the default bandwidth is a quarter of its gain.
  EXPECT_NEAR(r.simulation->kp[0], 0.25 * defaults.kp[0], 1e-12 * defaults.kp[0]);
  // The quintic reference changes the tracking run (the guess's accelerations are not zero):
  // the run solveSequence made is the one asked for, not the cubic's.
  SequenceVerificationOptions cubic = options.verification;
  cubic.quintic_reference = false;
  expectTheRunAskedFor(r, asked, verifySequence(file.task, r.plan, cubic));
}

TEST(SequenceVerificationKeys, TheFeedbackWithinTheConesReachesTheTrackingRun) {
  const TaskFile file = parse(test::legRobotLine() + test::kLegJumpPhases + "ground: {mu: 0.5}\n" +
                              "verification: {feedback_within_cone: true}\n");
  SequenceSolveOptions options = study::sequenceSolveOptions(file);
  ASSERT_TRUE(options.verification.feedback_within_cone);
  options.nlp_solver = std::make_shared<const GuessAsSolution>(0.02);
  const SequenceResult r = solveSequence(file.task, options);
  ASSERT_TRUE(r.simulation.has_value());
  const SequenceVerification asked = verifySequence(file.task, r.plan, options.verification);
  // Without the bound the run differs (measured: the bound scales the feedback down in a third
  // of the stance's evaluations, and the body reaches the ground 9 ms later).
  SequenceVerificationOptions unbounded = options.verification;
  unbounded.feedback_within_cone = false;
  expectTheRunAskedFor(r, asked, verifySequence(file.task, r.plan, unbounded));
}

}  // namespace
}  // namespace jumpopt::trajopt
