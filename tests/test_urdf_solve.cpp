// URDF robots through the optimizer: a robot exported to URDF and imported again jumps as high,
// and the shipped planar-leg URDF (robots/urdf/) solves the max-height task end to end,
// confirmed by simulation.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "jumpopt/urdf/urdf_export.hpp"
#include "jumpopt/urdf/urdf_import.hpp"

namespace jumpopt {
namespace {

const std::string kSource = JUMPOPT_SOURCE_DIR;

trajopt::JumpSolution solve(const TaskFile& file) {
  return trajopt::solveJump(file.task, solveOptions(file));  // as `jumpopt solve` does
}

TEST(UrdfSolve, TheSingleLegThroughUrdfJumpsAsHigh) {
  const TaskFile original = loadTaskFile(kSource + "/examples/tasks/single_leg_max_height.yaml");
  TaskFile round_trip = original;
  round_trip.task.model = urdf::importUrdf(urdf::exportUrdf(original.task.model), {});
  const trajopt::JumpSolution a = solve(original);
  const trajopt::JumpSolution b = solve(round_trip);
  ASSERT_TRUE(a.success());
  ASSERT_TRUE(b.success());
  const double h_a = trajopt::predictedApex(original.task, a.trajectory);
  const double h_b = trajopt::predictedApex(round_trip.task, b.trajectory);
  // 1e-6 relative, the acceptance's: the same model gives the same IPOPT iterates, so anything
  // above rounding would mean the model changed.
  EXPECT_NEAR(h_b, h_a, 1e-6 * h_a);
}

// The options docs/urdf.md gives for robots/urdf/two_dof_leg.urdf.
urdf::UrdfImportOptions twoDofLegOptions() {
  urdf::UrdfImportOptions options;
  std::array<BodyCoordinate, 3> base{};
  base[2].mode = CoordinateMode::Fixed;  // --fix alpha
  options.base = base;
  options.feet = {urdf::parseFootSpec("foot=foot")};
  options.motors[""] = urdf::MotorSpec{24.0, 1755.0};  // --gear-ratio 24 --corner-speed 1755
  return options;
}

TEST(UrdfSolve, TheShippedLegUrdfSolvesMaxHeightConfirmedBySimulation) {
  // The shipped robot file is what the import gives today.
  const Model imported =
      urdf::loadUrdfFile(kSource + "/robots/urdf/two_dof_leg.urdf", twoDofLegOptions());
  const Model shipped = loadRobotFile(kSource + "/robots/urdf/two_dof_leg.yaml");
  EXPECT_EQ(robotFileText(shipped), robotFileText(imported));
  // Its motors are the paper's (Table I) to rounding: 10.08 N m / 24 and 79.58 rad/s x 24.
  EXPECT_NEAR(imported.joints[0].motor->tau_max, 0.42, 1e-15);
  EXPECT_NEAR(imported.joints[0].motor->omega_max, 1910.0, 1e-11);

  const TaskFile file = loadTaskFile(kSource + "/examples/tasks/urdf_two_dof_leg_max_height.yaml");
  const trajopt::JumpSolution solution = solve(file);
  ASSERT_TRUE(solution.success()) << static_cast<int>(solution.result.status);
  ASSERT_TRUE(solution.verification.ran);
  // The simulation confirms the plan: the two-DOF leg's task file (same robot, same task, the
  // same Hermite-Simpson N = 30) is confirmed to 0.001 %; 0.1 % leaves room for the rounding of
  // the imported motor data and still catches a wrong model (a wrong mass or foot moves it by
  // percents).
  EXPECT_LT(std::abs(solution.verification.relative_error()), 1e-3);
  // It is the paper's two-DOF leg (hanging down at zero angles instead of pointing along x):
  // the same optimal jump as robots/two_dof_leg.yaml's task, to the solver's tolerance.
  const TaskFile paper = loadTaskFile(kSource + "/examples/tasks/two_dof_leg_vertical_flat.yaml");
  const trajopt::JumpSolution reference = solve(paper);
  ASSERT_TRUE(reference.success());
  EXPECT_NEAR(trajopt::predictedApex(file.task, solution.trajectory),
              trajopt::predictedApex(paper.task, reference.trajectory), 1e-5);
}

}  // namespace
}  // namespace jumpopt
