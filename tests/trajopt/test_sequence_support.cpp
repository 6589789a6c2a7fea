// The final stance's support margin (`final_stance: {support_margin: m}`, issue 21): the CoM's
// x at least m inside the interval between the final stance's back and front feet at its knots
// but the first; its rows' values, their exact derivatives, the reader's errors and a short
// biped hop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <utility>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

/// The biped's small hop (push, flight, landing on both feet; the left foot starts at +5 cm, the
/// right at −5 cm) with `knots` knots a phase and the given final_stance keys.
TaskFile bipedHop(int knots, const std::string& final_stance) {
  TaskFile file = parseTaskFile(test::bipedRobotLine() + test::kBipedHopPhases + "final_stance: {" +
                                    final_stance + "}\n",
                                "task.yaml", ".");
  for (ContactPhase& phase : file.task.phases) phase.knots = knots;
  return file;
}

/// The rows whose name starts with "support[", by name.
std::map<std::string, double> supportRows(SequenceProblem& problem, const Eigen::VectorXd& x) {
  std::map<std::string, double> out;
  for (const auto& [name, value] : test::rowsByName(problem, x))
    if (name.rfind("support[", 0) == 0) out[name] = value;
  return out;
}

/// The CoM's x minus a foot's x in posture q, by the model's own functions.
double comAheadOf(const Model& model, const DofVector<double>& q, int foot) {
  const auto kin =
      forwardKinematics(model, q, DofVector<double>(DofVector<double>::Zero(q.size())));
  return comPosition(model, kin).x() - pointPosition(kin, footPoint(model, foot)).x();
}

// Two rows at each knot of the landing stance but its first (the touch-down), x_c − x_right and
// x_left − x_c (the right foot starts behind, at −5 cm), bounded below by the margin; at the
// guess and at the guess with every variable moved by up to 5 %, each equals the model's CoM
// and feet at that knot. Fails if the rows read the body's x rather than the CoM's (checked by
// that mutation), swap the feet, sit at other knots or ignore the margin. Rounding only: 1e-12
// on ~0.1 m.
TEST(SequenceSupport, RowsAreTheCoMsDistanceInsideTheOuterFeetAfterTheTouchDown) {
  TaskFile file = bipedHop(4, "support_margin: 0.02");
  const Model& model = file.task.model;
  const int left = model.findFoot("left_foot"), right = model.findFoot("right_foot");
  SequenceProblem problem(file.task);
  const PhaseKnots knots(file.task.phases);
  const int landing = knots.phaseCount() - 1;
  const auto rowName = [](int k, const std::string& what) {
    return "support[" + std::to_string(k) + "]." + what;
  };
  Eigen::VectorXd x = problem.guess();
  for (int moved = 0; moved < 2; ++moved) {
    if (moved == 1) {
      std::mt19937 random(5);
      std::uniform_real_distribution<double> noise(-0.05, 0.05);
      for (int i = 0; i < x.size(); ++i) x[i] += noise(random) * std::max(1.0, std::abs(x[i]));
    }
    const std::map<std::string, double> rows = supportRows(problem, x);
    ASSERT_EQ(rows.size(), 2u * (file.task.phases[landing].knots - 1));
    const SequencePlan plan = problem.plan(x);
    for (int k = knots.firstKnot(landing) + 1; k <= knots.lastKnot(landing); ++k) {
      const DofVector<double> q = plan.q.row(k).transpose();
      EXPECT_NEAR(rows.at(rowName(k, "behind_com.right_foot")), comAheadOf(model, q, right), 1e-12)
          << moved << " " << k;
      EXPECT_NEAR(rows.at(rowName(k, "ahead_of_com.left_foot")), -comAheadOf(model, q, left), 1e-12)
          << moved << " " << k;
    }
  }
  const int last = knots.lastKnot(landing);
  for (const std::string& name :
       {rowName(last, "behind_com.right_foot"), rowName(last, "ahead_of_com.left_foot")}) {
    EXPECT_EQ(test::rowBounds(problem, name).x(), 0.02) << name;
    EXPECT_TRUE(std::isinf(test::rowBounds(problem, name).y())) << name;
  }
  // Opt-in: no rows without the key.
  SequenceProblem without(bipedHop(4, "").task);
  EXPECT_TRUE(supportRows(without, without.guess()).empty());
}

// The biped's hop at 3 knots a phase (the smallest sequence with a two-foot final stance).
TEST(SequenceSupport, DerivativesAreExact) {
  SequenceProblem problem(bipedHop(3, "support_margin: 0.03").task);
  ASSERT_EQ(supportRows(problem, problem.guess()).size(), 4u);  // two knots after the touch-down
  test::expectExactDerivatives(problem, problem.guess(), 23);
}

TEST(SequenceSupport, TheReaderAndTheCheckNameTheField) {
  EXPECT_EQ(bipedHop(4, "support_margin: 0.04").task.final_support_margin, 0.04);
  EXPECT_EQ(bipedHop(4, "").task.final_support_margin, 0.0);
  const auto error = [&](const std::string& keys) {
    return test::errorOf([&] { bipedHop(4, keys); });
  };
  const auto expectIn = [](const std::string& message, const std::string& part) {
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  // 0 is the default, no rows; a negative margin is checkSequence's error, placed in the file.
  EXPECT_EQ(bipedHop(4, "support_margin: 0").task.final_support_margin, 0.0);
  for (const auto& [bad, expected] :
       {std::pair{"-0.01", ">= 0"}, std::pair{"wide", "number"}, std::pair{"[0.01]", "number"}}) {
    const std::string message = error(std::string("support_margin: ") + bad);
    expectIn(message, "task.yaml");
    expectIn(message, "final_stance.support_margin");
    expectIn(message, expected);
  }
  // One foot in the final stance: no interval to be inside.
  const std::string one_foot = test::errorOf([] {
    parseTaskFile(test::legRobotLine() + test::kLegJumpPhases +
                      "final_stance: {support_margin: 0.02}\n",
                  "task.yaml", ".");
  });
  expectIn(one_foot, "task.yaml");
  expectIn(one_foot, "final_stance.support_margin");
  expectIn(one_foot, "two feet");
  // A task built in code: checkSequence's rule.
  JumpTask task = bipedHop(4, "").task;
  task.final_support_margin = -0.01;
  expectIn(test::errorOf([&] { checkSequence(task); }), "final_stance.support_margin");
  task.final_support_margin = 0.02;
  task.phases.back().contacts.pop_back();
  const std::string in_code = test::errorOf([&] { checkSequence(task); });
  expectIn(in_code, "final_stance.support_margin");
  expectIn(in_code, "one foot");
}

// Long (8-9 s for both solves): the hop solves with the margin, and its last CoM is inside the
// feet by at least the margin (1e-6: IPOPT's tolerance on the rows); without it the distance's
// optimum ends with both feet on one point and the CoM 0.36 m ahead of them (at rest for an
// instant only), so the test fails if the rows are not in the NLP.
TEST(SequenceSupportLong, TheHopEndsWithItsCoMInsideTheFeet) {
  for (const double margin : {0.0, 0.03}) {
    TaskFile file = bipedHop(5, margin > 0.0 ? "support_margin: " + std::to_string(margin) : "");
    SequenceProblem problem(file.task);
    const SolveResult r = solveWithIpopt(problem, file.solver, file.ipopt);
    ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
    const Model& model = file.task.model;
    const SequencePlan plan = problem.plan(r.x);
    const DofVector<double> q = plan.q.row(plan.q.rows() - 1).transpose();
    const double behind = comAheadOf(model, q, model.findFoot("right_foot"));
    const double ahead = -comAheadOf(model, q, model.findFoot("left_foot"));
    std::printf("margin %.2f: %d iterations, CoM %.4f m ahead of the back foot, %.4f m behind "
                "the front foot\n",
                margin, r.iterations, behind, ahead);
    if (margin > 0.0) {
      EXPECT_GE(behind, margin - 1e-6);
      EXPECT_GE(ahead, margin - 1e-6);
    } else {
      EXPECT_LT(std::min(behind, ahead), 0.03);  // the key, not the hop, holds the CoM inside
    }
  }
}

}  // namespace
}  // namespace jumpopt::trajopt
