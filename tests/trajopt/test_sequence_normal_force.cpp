// The least normal force of a contact sequence (ground.min_normal_force, issue 21): each stance
// foot carries at least N at every stance knot but the knot where it lifts off, and the task
// reader's errors for the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"

namespace jumpopt::trajopt {
namespace {

/// The forward jump with 7 knots a phase (as test_sequence_solve's): solves in seconds.
TaskFile shortForwardJump() {
  TaskFile file = loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) +
                               "/examples/tasks/two_dof_leg_forward_jump.yaml");
  for (ContactPhase& phase : file.task.phases) phase.knots = 7;
  // Without the example's static last knot, as this test was measured: with it the optimum's
  // least stance force is 5.9 N, above the bound below, which would then bind nothing.
  file.task.final_static = false;
  return file;
}

/// f_n of each stance knot's foot at x, by row name ("[k].foot"), read off the NLP's
/// normal_force rows (−sin β d_x + cos β d_z, the force on the surface's normal).
std::map<std::string, double> normalForces(SequenceProblem& problem, const Eigen::VectorXd& x) {
  Eigen::VectorXd g(problem.numConstraints());
  problem.constraints(x, g);
  std::map<std::string, double> out;
  for (int r = 0; r < problem.numConstraints(); ++r) {
    const std::string name = problem.constraintName(r);
    if (name.rfind("normal_force", 0) == 0) out[name.substr(12)] = g[r];
  }
  return out;
}

double smallest(const std::map<std::string, double>& forces) {
  double out = kInfinity;
  for (const auto& [name, f] : forces) out = std::min(out, f);
  return out;
}

// Long: two solves of the short forward jump (357 and 233 iterations, 6 s at load 3).
TEST(SequenceNormalForceLong, EveryStanceKnotButTheLiftOffCarriesTheLeastForce) {
  TaskFile file = shortForwardJump();
  // Without the key the plan unloads the foot to a few newtons near lift-off and at touch-down
  // (the leg weighs 10.4 N): this checks that the bound below is active, so that the test fails
  // if the rows ignore it.
  constexpr double kLeast = 4.0;  // [N]
  {
    SequenceProblem plain(file.task);
    const SolveResult r = solveWithIpopt(plain, file.solver, file.ipopt);
    ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
    EXPECT_LT(smallest(normalForces(plain, r.x)), kLeast);
    std::printf("without the bound: least stance normal force %.3f N, %d iterations\n",
                smallest(normalForces(plain, r.x)), r.iterations);
  }
  file.task.min_normal_force = kLeast;
  SequenceProblem problem(file.task);
  const SolveResult r = solveWithIpopt(problem, file.solver, file.ipopt);
  ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
  std::printf("with %.1f N: %d iterations\n", kLeast, r.iterations);
  const std::map<std::string, double> forces = normalForces(problem, r.x);
  // Every stance knot but the lift-off one (whose force is held at zero, the take-off
  // condition) has its row: the push's first six knots, the landing stance's seven.
  const PhaseKnots knots(file.task.phases);
  const std::string foot = "." + file.task.model.feet[0].name;
  for (int k = 0; k < knots.totalKnots(); ++k) {
    const std::string at = "[" + std::to_string(k) + "]" + foot;
    const bool lift_off = k == knots.lastKnot(0);
    const bool stance = knots.phaseOf(k) != 1;
    EXPECT_EQ(forces.count(at), stance && !lift_off ? 1u : 0u) << at;
  }
  // The rows hold to IPOPT's constraint tolerance (1e-8 on forces of ~10 N; 1e-6 is room).
  for (const auto& [at, f] : forces) EXPECT_GE(f, kLeast - 1e-6) << at;
}

TEST(SequenceNormalForce, TheReaderNamesTheFieldAndTheRange) {
  const std::string robot =
      "robot: " + std::string(JUMPOPT_SOURCE_DIR) + "/robots/two_dof_leg.yaml\n";
  const std::string phases = "phases:\n  - {contacts: [foot], duration: 0.1, knots: 5}\n"
                             "  - {contacts: [], duration: 0.2, knots: 5}\n"
                             "objective: {distance: 1}\n";
  EXPECT_EQ(parseTaskFile(robot + phases, "task.yaml", ".").task.min_normal_force, 0.0);
  EXPECT_EQ(parseTaskFile(robot + phases + "ground: {mu: 1, min_normal_force: 2.5}\n", "task.yaml",
                          ".")
                .task.min_normal_force,
            2.5);
  const auto error = [&](const std::string& text) {
    return test::errorOf([&] { parseTaskFile(text, "task.yaml", "."); });
  };
  const std::string negative = error(robot + phases + "ground: {min_normal_force: -1}\n");
  EXPECT_NE(negative.find("task.yaml"), std::string::npos) << negative;
  EXPECT_NE(negative.find("ground.min_normal_force"), std::string::npos) << negative;
  EXPECT_NE(negative.find(">= 0"), std::string::npos) << negative;
  const std::string single = error(robot + "ground: {min_normal_force: 1}\n");
  EXPECT_NE(single.find("ground.min_normal_force"), std::string::npos) << single;
  EXPECT_NE(single.find("two or more phases"), std::string::npos) << single;
}

}  // namespace
}  // namespace jumpopt::trajopt
