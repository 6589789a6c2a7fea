// The task key flight_boundary_clearance (issue 21): false drops each foot's clearance row at a
// flight's first knot after its lift-off and its last knot before its touch-down, where the
// stance's and the touch-down's rows already hold the foot on the ground (a row there is
// active and dependent on them: the biped over the keep-out box stalled at a dual
// infeasibility of 1e3-1e5). The default keeps them: the forward jump needs them.
#include <gtest/gtest.h>

#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kRobot = test::bipedRobotLine();
/// Push on both feet, flight, landing on both feet: 4 knots each.
const std::string kPhases = test::kBipedHopPhases;

bool hasRow(const SequenceProblem& problem, const std::string& name) {
  for (int r = 0; r < problem.numConstraints(); ++r)
    if (problem.constraintName(r) == name) return true;
  return false;
}

std::string clearance(int k, const std::string& foot) {
  return "clearance[" + std::to_string(k) + "]." + foot;
}

TEST(SequenceBoundaryClearance, FalseDropsTheFootRowsAtTheFlightsBoundaryKnotsOnly) {
  const TaskFile kept = parseTaskFile(kRobot + kPhases, "task.yaml", ".");
  const TaskFile dropped =
      parseTaskFile(kRobot + kPhases + "flight_boundary_clearance: false\n", "task.yaml", ".");
  EXPECT_TRUE(kept.task.flight_boundary_clearance);
  EXPECT_FALSE(dropped.task.flight_boundary_clearance);
  const SequenceProblem with_rows(kept.task);
  const SequenceProblem without(dropped.task);
  EXPECT_EQ(without.numConstraints(), with_rows.numConstraints() - 4);  // 2 feet, 2 knots
  const PhaseKnots knots(kept.task.phases);
  const int first = knots.firstKnot(1), last = knots.lastKnot(1);
  for (const std::string foot : {"left_foot", "right_foot"}) {
    for (int k = first; k <= last; ++k)  // the default: every flight knot has the row
      EXPECT_TRUE(hasRow(with_rows, clearance(k, foot))) << foot << " knot " << k;
    EXPECT_FALSE(hasRow(without, clearance(first, foot))) << foot;
    EXPECT_FALSE(hasRow(without, clearance(last, foot))) << foot;
    for (int k = first + 1; k < last; ++k)  // the knots in between keep theirs
      EXPECT_TRUE(hasRow(without, clearance(k, foot))) << foot << " knot " << k;
  }
}

TEST(SequenceBoundaryClearance, TheKeyIsABooleanOfASequence) {
  const auto error = [](const std::string& text) {
    return test::errorOf([&] { parseTaskFile(text, "task.yaml", "."); });
  };
  const std::string value = error(kRobot + kPhases + "flight_boundary_clearance: 0.5\n");
  EXPECT_NE(value.find("task.yaml: flight_boundary_clearance"), std::string::npos) << value;
  EXPECT_NE(value.find("false"), std::string::npos) << value;
  const std::string single = error(kRobot + "flight_boundary_clearance: false\n");
  EXPECT_NE(single.find("task.yaml: flight_boundary_clearance"), std::string::npos) << single;
  EXPECT_NE(single.find("two or more phases"), std::string::npos) << single;
}

}  // namespace
}  // namespace jumpopt::trajopt
