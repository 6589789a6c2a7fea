// Contact sequences (issue 21, step 1): the task file's `phases:` list, its checks in the file's
// error style, what a sequence's boundaries mean, its knot numbering, and that a one-phase list
// is today's single stance to the last number.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/jump_problem.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kRobots = std::string(JUMPOPT_SOURCE_DIR) + "/robots";

TaskFile parse(const std::string& text) { return parseTaskFile(text, "task.yaml", kRobots); }

/// The what() of parsing `text` as task.yaml; "" if it parses.
std::string taskError(const std::string& text) {
  return test::errorOf([&] { parse(text); });
}

void expectContains(const std::string& text, const std::string& piece) {
  EXPECT_NE(text.find(piece), std::string::npos) << "'" << piece << "' not in: " << text;
}

const std::string kLeg = "robot: two_dof_leg.yaml\n";
const std::string kForwardJump = kLeg +
                                 "phases:\n"
                                 "  - {name: push, contacts: [foot], duration: 0.1, knots: 12}\n"
                                 "  - {contacts: [], duration: {min: 0.1, max: 0.4}}\n"
                                 "  - {name: land, contacts: [foot], duration: {initial: 0.2, "
                                 "free: true, bounds: [0.1, 0.3]}, knots: 8}\n";

TEST(PhasesFile, ReadsAnOrderedSequence) {
  const JumpTask task = parse(kForwardJump).task;
  ASSERT_EQ(task.phases.size(), 3u);
  EXPECT_TRUE(task.isSequence());
  EXPECT_EQ(task.phases[0].name, "push");
  EXPECT_EQ(task.phases[0].contacts, std::vector<int>{0});
  EXPECT_FALSE(task.phases[0].duration.free);
  EXPECT_EQ(task.phases[0].duration.initial, 0.1);
  EXPECT_EQ(task.phases[0].knots, 12);
  // {min, max}: free between them, from their mean.
  EXPECT_TRUE(task.phases[1].isFlight());
  EXPECT_TRUE(task.phases[1].duration.free);
  EXPECT_EQ(task.phases[1].duration.lower, 0.1);
  EXPECT_EQ(task.phases[1].duration.upper, 0.4);
  EXPECT_DOUBLE_EQ(task.phases[1].duration.initial, 0.25);
  EXPECT_EQ(task.phases[1].knots, 15);  // the default N
  EXPECT_EQ(phaseLabel(task.phases, 1), "phase 2");
  EXPECT_TRUE(task.phases[2].duration.free);
  EXPECT_EQ(task.phases[2].duration.upper, 0.3);
  // The first phase's feet are the stance whose x the task's `feet` give.
  EXPECT_EQ(task.stance_feet, std::vector<int>{0});
  EXPECT_EQ(task.foot_x.size(), 1u);
}

TEST(PhasesFile, OnePhaseIsTodaysSingleStance) {
  const std::string today = kLeg + "stance_feet: [foot]\nknots: 12\n"
                                   "duration: {initial: 0.1, free: true, bounds: [0.05, 0.2]}\n";
  const std::string listed = kLeg + "phases:\n  - contacts: [foot]\n    knots: 12\n"
                                    "    duration: {min: 0.05, max: 0.2, initial: 0.1}\n";
  const JumpTask a = parse(today).task;
  const JumpTask b = parse(listed).task;
  EXPECT_TRUE(b.phases.empty());
  EXPECT_FALSE(b.isSequence());
  EXPECT_EQ(a.stance_feet, b.stance_feet);
  EXPECT_EQ(a.knots, b.knots);
  EXPECT_EQ(a.duration.initial, b.duration.initial);
  EXPECT_EQ(a.duration.lower, b.duration.lower);
  EXPECT_EQ(a.duration.upper, b.duration.upper);
  EXPECT_EQ(a.duration.free, b.duration.free);
  // The same NLP: sizes, names and the guess, exactly (nothing is solved here).
  const JumpProblem pa(a), pb(b);
  ASSERT_EQ(pa.numVariables(), pb.numVariables());
  ASSERT_EQ(pa.numConstraints(), pb.numConstraints());
  for (int r = 0; r < pa.numConstraints(); ++r)
    ASSERT_EQ(pa.constraintName(r), pb.constraintName(r));
  EXPECT_EQ(pa.defaultInitialGuess(), pb.defaultInitialGuess());
  // A held duration reads as the top-level one: the default bounds widened to it.
  const JumpTask held = parse(kLeg + "phases: [{contacts: [foot], duration: 0.6}]\n").task;
  const JumpTask top = parse(kLeg + "duration: 0.6\n").task;
  EXPECT_EQ(held.duration.free, top.duration.free);
  EXPECT_EQ(held.duration.lower, top.duration.lower);
  EXPECT_EQ(held.duration.upper, top.duration.upper);
}

TEST(PhasesFile, ErrorsNameTheFieldAndWhatWasExpected) {
  const std::string phases = kLeg + "phases:\n";
  const std::pair<std::string, std::string> cases[] = {
      {phases + "  - {contacts: [toe], duration: 0.1}\n",
       "task.yaml: phases[0].contacts[0]: no foot named 'toe'"},
      {phases + "  - {contacts: [foot, foot], duration: 0.1}\n",
       "task.yaml: phases[0].contacts[1]: foot listed twice"},
      {phases + "  - {contacts: foot, duration: 0.1}\n",
       "task.yaml: phases[0].contacts: expected a list of foot names, [] for a flight"},
      {phases + "  - {contacts: [], duration: 0.1}\n  - {contacts: [foot], duration: 0.1}\n",
       "task.yaml: phases[0]: a sequence starts on the ground"},
      {phases + "  - {contacts: [foot], duration: 0.1}\n  - {contacts: [], duration: 0.1}\n"
                "  - {contacts: [], duration: 0.1}\n",
       "task.yaml: phases[2]: two flights in a row: make them one phase"},
      {phases + "  - {contacts: [foot]}\n", "task.yaml: phases[0].duration: missing required"},
      {phases + "  - {contacts: [foot], duration: {min: 0.3, max: 0.1}}\n",
       "task.yaml: phases[0].duration: expected min <= max"},
      {phases + "  - {contacts: [foot], duration: {min: 0.1, max: 0.3, initial: 0.5}}\n",
       "task.yaml: phases[0].duration.initial: expected an initial duration between min and max"},
      {phases + "  - {contacts: [foot], duration: {min: 0.1}}\n",
       "task.yaml: phases[0].duration.max: missing required"},
      {phases + "  - {contacts: [foot], duration: -0.1}\n",
       "task.yaml: phases[0].duration: a phase's duration must be positive"},
      {phases + "  - {contacts: [foot], duration: 0.1, knots: 1}\n",
       "task.yaml: phases[0].knots: expected a whole number from 2 to 2000"},
      {phases + "  - {contacts: [foot], duration: 0.1, knot: 9}\n",
       "task.yaml: phases[0].knot: unknown field 'knot'"},
      {kLeg + "phases: []\n", "task.yaml: phases: expected at least one phase"},
      {kLeg + "phases: {contacts: [foot]}\n", "task.yaml: phases: expected a list"},
      {kLeg + "knots: 20\nphases: [{contacts: [foot], duration: 0.1}]\n",
       "task.yaml: knots: with phases: each phase gives its own (phases[i].knots)"},
      {kLeg + "stance_feet: [foot]\nphases: [{contacts: [foot], duration: 0.1}]\n",
       "task.yaml: stance_feet: with phases: each phase gives its own (phases[i].contacts)"},
      {kLeg + "gait: {desired_velocity: -1}\nphases: [{contacts: [foot], duration: 0.1}]\n",
       "task.yaml: gait: a gait is its own sequence"},
      {kLeg + "objective: {distance: 1}\n",
       "task.yaml: objective.distance: the distance is a sequence's objective (phases:)"},
  };
  for (const auto& [text, expected] : cases) expectContains(taskError(text), expected);
  // A hostile file cannot ask for a sequence no machine holds: 33 phases, or 2 x 1001 knots.
  std::string many = phases;
  for (int p = 0; p < 33; ++p)
    many += p % 2 == 0 ? "  - {contacts: [foot], duration: 0.1}\n"
                       : "  - {contacts: [], duration: 0.1}\n";
  expectContains(taskError(many), "task.yaml: phases: expected at most 32 phases, got 33");
  expectContains(taskError(phases + "  - {contacts: [foot], duration: 0.1, knots: 1001}\n"
                                    "  - {contacts: [], duration: 0.1, knots: 1001}\n"),
                 "task.yaml: phases: expected at most 2000 knots over all phases, got 2002");
  // The line is given, so the user finds the phase.
  expectContains(taskError(phases + "  - {contacts: [foot], duration: 0.1}\n"
                                    "  - {contacts: [toe], duration: 0.1}\n"),
                 "line 4");
}

// The sequence's rules are checkSequence's alone; the reader places each of its errors at the
// field's line and column in the file. Fails if the reader drops the location (no line), places
// it at another node (another line) or checks a rule on its own with another message.
TEST(PhasesFile, TheLibrarysRulesAreReportedAtTheirLine) {
  const std::string head = kLeg + "phases:\n"                                // lines 1-2
                                  "  - {contacts: [foot], duration: 0.1}\n"  // line 3
                                  "  - {contacts: [], duration: 0.2}\n"      // line 4
                                  "  - contacts: [foot]\n"                   // line 5
                                  "    duration: 0.1\n";                     // line 6
  const std::pair<std::string, std::string> cases[] = {
      {head + "    torque_margin: 1\n",
       "task.yaml: phases[2].torque_margin: expected a fraction of the motors' limits in [0, 1) "
       "(the plan uses 1 - margin), got 1 (line 7, column 20)"},
      {head + "    touch_down_posture:\n      knee: [2, 1]\n",
       "task.yaml: phases[2].touch_down_posture.knee: expected [lower, upper] with lower <= "
       "upper, got [2, 1] (line 8, column 13)"},
      {kLeg + "phases:\n  - {contacts: [foot], duration: 0.1}\n"
              "  - {contacts: [], duration: 0.2, touch_down_posture: {knee: [0, 1]}}\n",
       "task.yaml: phases[1].touch_down_posture: no foot touches down at this phase's start: "
       "there is no touch-down posture (line 4, column 55)"},
      {kLeg + "phases:\n  - {contacts: [foot, foot], duration: 0.1}\n"
              "  - {contacts: [], duration: 0.2}\n",
       "task.yaml: phases[0].contacts[1]: foot 'foot' listed twice (line 3, column 23)"},
      {head + "final_stance:\n  torque_margin: -0.5\n",
       "task.yaml: final_stance.torque_margin: expected a fraction of the motors' limits in "
       "[0, 1) (the plan uses 1 - margin), got -0.5 (line 8, column 18)"},
      {head + "final_stance: {support_margin: -0.01}\n",
       "task.yaml: final_stance.support_margin: expected a distance >= 0 in m, got -0.01 (line 7, "
       "column 32)"},
      {head + "final_stance: {support_margin: 0.02}\n",
       "task.yaml: final_stance.support_margin: the CoM between the final stance's back and "
       "front feet needs two feet in it; it has one foot"},
      {kLeg + "phases:\n  - {contacts: [foot], duration: 0.1}\n"
              "  - {contacts: [], duration: 0.2}\nfinal_stance: {static: true}\n",
       "task.yaml: final_stance: the last knot of a final stance: the sequence ends in a flight "
       "(line 5, column 15)"},
  };
  for (const auto& [text, expected] : cases) expectContains(taskError(text), expected);
}

TEST(PhasesBoundaries, FollowFromTheContactSets) {
  // The quadruped onto a box: all four -> rear pair -> flight -> front pair -> all four.
  const std::string text = "robot: quadruped.yaml\nphases:\n"
                           "  - {contacts: [front_a_foot, front_b_foot, rear_a_foot, rear_b_foot],"
                           " duration: 0.1}\n"
                           "  - {contacts: [rear_b_foot, rear_a_foot], duration: 0.05}\n"
                           "  - {contacts: [], duration: 0.2}\n"
                           "  - {contacts: [front_a_foot, front_b_foot], duration: 0.05}\n"
                           "  - {contacts: [front_a_foot, front_b_foot, rear_a_foot, rear_b_foot],"
                           " duration: 0.2}\n";
  const JumpTask task = parse(text).task;
  const std::vector<PhaseBoundary> b = phaseBoundaries(task.phases);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0].lift_off, (std::vector<int>{0, 1}));  // the front pair leaves
  EXPECT_TRUE(b[0].touch_down.empty());
  EXPECT_TRUE(b[0].velocityContinuous());
  EXPECT_EQ(b[1].lift_off, (std::vector<int>{2, 3}));  // sorted, whatever the file's order
  EXPECT_TRUE(b[2].lift_off.empty());
  EXPECT_EQ(b[2].touch_down, (std::vector<int>{0, 1}));
  EXPECT_FALSE(b[2].velocityContinuous());  // the front feet's impact
  EXPECT_EQ(b[3].touch_down, (std::vector<int>{2, 3}));
  EXPECT_EQ(b[3].before, 3);
  EXPECT_EQ(contactNames(task.model, task.phases[1].contacts), "[rear_b_foot, rear_a_foot]");
  EXPECT_EQ(contactNames(task.model, task.phases[2].contacts), "[]");
}

TEST(PhasesKnots, NumberEveryPhasesKnotsInOneSequence) {
  const JumpTask task = parse(kForwardJump).task;  // 12 + 15 + 8 knots
  const PhaseKnots knots(task.phases);
  EXPECT_EQ(knots.phaseCount(), 3);
  EXPECT_EQ(knots.totalKnots(), 35);
  EXPECT_EQ(knots.firstKnot(1), 12);
  EXPECT_EQ(knots.lastKnot(0), 11);
  EXPECT_EQ(knots.lastKnot(2), 34);
  EXPECT_EQ(knots.phaseOf(0), 0);
  EXPECT_EQ(knots.phaseOf(11), 0);
  EXPECT_EQ(knots.phaseOf(12), 1);  // a boundary's second knot is the later phase's first
  EXPECT_EQ(knots.phaseOf(26), 1);
  EXPECT_EQ(knots.phaseOf(27), 2);
  EXPECT_EQ(knots.phaseOf(34), 2);
  const std::vector<double> times = knots.knotTimes({0.11, 0.28, 0.21});
  ASSERT_EQ(times.size(), 35u);
  // The times are sums of a few numbers below 1 s: rounding leaves them within ~1e-16 s, so
  // 1e-12 s tells a wrong step (of 0.01 s and more) from rounding.
  constexpr double kRounding = 1e-12;
  EXPECT_NEAR(times[1], 0.01, kRounding);               // Δt = 0.11 / 11 in the push
  EXPECT_EQ(times[11], times[12]);                      // a boundary's two knots, one time
  EXPECT_NEAR(times[13] - times[12], 0.02, kRounding);  // Δt = 0.28 / 14 in the flight
  EXPECT_NEAR(times[28] - times[27], 0.03, kRounding);  // Δt = 0.21 / 7 in the landing
  EXPECT_NEAR(times[34], 0.6, kRounding);
  const std::vector<double> starts = phaseStartTimes({0.1, 0.25, 0.2});
  ASSERT_EQ(starts.size(), 4u);
  EXPECT_NEAR(starts[2], 0.35, kRounding);
  EXPECT_NEAR(starts[3], 0.55, kRounding);
}

TEST(PhasesProblem, ASequenceIsCheckedAndNotAJumpProblem) {
  JumpTask task = parse(kForwardJump).task;
  expectContains(test::errorOf([&] { JumpProblem problem(task); }),
                 "phases: a sequence of 3 phases is solved by SequenceProblem, not JumpProblem");
  // A task filled in code meets the file's rules too, named by field.
  JumpTask few = task;
  few.phases[1].knots = 1;
  expectContains(test::errorOf([&] { JumpProblem problem(few); }),
                 "phases[1].knots: expected at least 2 knots, got 1");
  JumpTask flights = task;
  flights.phases[2].contacts.clear();
  expectContains(test::errorOf([&] { JumpProblem problem(flights); }),
                 "phases[2]: two flights in a row");
  JumpTask unbounded = task;
  unbounded.phases[1].duration.upper = kInfinity;
  expectContains(test::errorOf([&] { JumpProblem problem(unbounded); }),
                 "phases[1].duration: expected a positive duration");
  JumpTask huge = task;
  huge.phases[1].knots = kMaxSequenceKnots;
  expectContains(test::errorOf([&] { JumpProblem problem(huge); }),
                 "phases: expected at most 2000 knots over all phases, got");
  JumpTask stray = task;
  stray.phases[0].contacts = {3};
  expectContains(test::errorOf([&] { JumpProblem problem(stray); }),
                 "phases[0].contacts[0]: foot index 3 is not a foot of the robot");
  JumpTask twice = task;
  twice.phases[2].contacts = {0, 0};
  expectContains(test::errorOf([&] { JumpProblem problem(twice); }),
                 "phases[2].contacts[1]: foot 'foot' listed twice");
  // The rules the reader no longer checks itself (TheLibrarysRulesAreReportedAtTheirLine):
  // a task built in code meets each, named by the same field.
  JumpTask margin = task;
  margin.phases[2].torque_margin = 1.0;
  expectContains(test::errorOf([&] { JumpProblem problem(margin); }),
                 "phases[2].torque_margin: expected a fraction of the motors' limits in [0, 1)");
  JumpTask posture = task;
  posture.phases[2].touch_down_joint_bounds = {{std::nan(""), std::nan("")}, {2.0, 1.0}};
  expectContains(test::errorOf([&] { JumpProblem problem(posture); }),
                 "phases[2].touch_down_posture." + task.model.joints[1].name +
                     ": expected [lower, upper] with lower <= upper, got [2, 1]");
  JumpTask push_posture = task;
  push_posture.phases[0].touch_down_joint_bounds = {{0.0, 1.0}};
  expectContains(test::errorOf([&] { JumpProblem problem(push_posture); }),
                 "phases[0].touch_down_posture: no foot touches down");
  JumpTask final_margin = task;
  final_margin.final_torque_margin = -0.5;
  expectContains(test::errorOf([&] { JumpProblem problem(final_margin); }),
                 "final_stance.torque_margin: expected a fraction");
  JumpTask flight_end = task;
  flight_end.phases.pop_back();
  flight_end.final_static = true;
  expectContains(test::errorOf([&] { JumpProblem problem(flight_end); }),
                 "final_stance: the last knot of a final stance: the sequence ends in a flight");
  JumpTask one = task;
  one.phases.resize(1);
  expectContains(test::errorOf([&] { JumpProblem problem(one); }),
                 "phases: a one-phase sequence is the single stance");
}

}  // namespace
}  // namespace jumpopt::trajopt
