// Plans replayed in MuJoCo (jumpopt/mujoco/validate.hpp) against jumpopt's simulator: the
// single-DOF leg (d_f = 0 and the calibrated 9.126 N) and the two-DOF leg's flat jump, solved
// here through `jumpopt solve` (the paper's N = 15), read back through report::loadSolution.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "jumpopt/mujoco/validate.hpp"
#include "jumpopt/report/results.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = JUMPOPT_SOURCE_DIR;
const std::string kCli = JUMPOPT_CLI;

/// Solves a task into a fresh folder with the CLI; returns the folder.
fs::path solve(const std::string& name, const std::string& task, const std::string& extra = "") {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("jumpopt_mujoco_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string command = kCli + " solve " + kSourceDir + "/examples/tasks/" + task + " -o " +
                              dir.string() + " --no-report --starts 1 " + extra + " > " +
                              dir.string() + ".log 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  return dir;
}

struct Replayed {
  report::SolutionData solution;
  report::SimulationData simulation;
  mujoco::ValidationResult result;
};

Replayed replay(const fs::path& dir) {
  Replayed r{files::readSolutionJson(dir / "solution.json"),
             files::readSimulationJson(dir / "simulation.json"),
             {}};
  const Model model = mujoco::resultFolderModel(dir, &r.simulation);
  mujoco::ValidateOptions options;
  if (r.simulation.mu) options.mu = *r.simulation.mu;
  r.result = mujoco::validate(r.solution, model, options);
  return r;
}

/// The acceptance: the CoM apex within 0.5 % of the simulator's (a stiff, resolved
/// contact gets that close; a mapping or contact error would be off by several percent), the
/// last ground contact within 3 ms of the plan's T (the contact's 2 ms time constant lets the
/// foot leave a little late or early, a wrong torque profile by tens of ms).
void expectMatchesTheSimulator(const Replayed& r) {
  ASSERT_TRUE(r.result.ok()) << r.result.status << ": " << r.result.message;
  EXPECT_NEAR(r.result.com_apex / r.simulation.com_apex, 1.0, 5e-3)
      << "MuJoCo " << r.result.com_apex << " m, simulator " << r.simulation.com_apex << " m";
  EXPECT_NEAR(r.result.take_off_time, r.solution.T, 3e-3);
  EXPECT_LT(r.result.max_penetration, 1e-3);
  // The stance energy ∫|τθ̇| of the same torque over nearly the same motion: within 1 % of the
  // simulator's on these jumps (docs/mujoco.md); 2 % leaves room for the soft contact's take-off
  // shift, while a torque or speed mapping error (a gear ratio, a sign) would change it by tens
  // of percent.
  double simulated = 0.0;
  for (const auto& [name, energy] : r.simulation.motor_energy) simulated += energy;
  EXPECT_NEAR(r.result.stance_energy / simulated, 1.0, 0.02);
}

TEST(MujocoReplay, SingleDofLegMaxHeightMatchesTheSimulator) {
  const fs::path dir = solve("single", "single_leg_max_height.yaml");
  expectMatchesTheSimulator(replay(dir));
}

TEST(MujocoReplay, SingleDofLegWithGuideFrictionMatchesTheSimulator) {
  // d_f as the slide's frictionloss: without it MuJoCo's apex would be some 10 % higher.
  const fs::path dir = solve("friction", "single_leg_max_height.yaml", "--friction 9.126");
  const Replayed r = replay(dir);
  EXPECT_NEAR(r.simulation.vertical_guide_friction, 9.126, 1e-12);
  expectMatchesTheSimulator(r);
}

TEST(MujocoReplay, TwoDofLegFlatJumpMatchesTheSimulatorAndWritesItsFiles) {
  const fs::path dir = solve("two_dof", "two_dof_leg_vertical_flat.yaml");
  const Replayed r = replay(dir);
  expectMatchesTheSimulator(r);
  mujoco::writeValidationFiles(dir, r.result, r.solution, &r.simulation);
  std::ifstream in(dir / "mujoco.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("format"), "jumpopt-mujoco");
  EXPECT_DOUBLE_EQ(j.at("mujoco").at("com_apex_m").get<double>(), r.result.com_apex);
  EXPECT_DOUBLE_EQ(j.at("simulator").at("com_apex_m").get<double>(), r.simulation.com_apex);
  const report::MujocoTrajectory csv = report::loadMujocoTrajectory(dir / "mujoco.csv");
  ASSERT_TRUE(csv.count("t") && csv.count("q.z") && csv.count("com.z"));
  EXPECT_EQ(csv.at("t").size(), r.result.history.size());
  EXPECT_TRUE(report::loadResultFolder(dir).mujoco.has_value());
}

TEST(MujocoReplay, OpenLoopWithoutTheTorqueFallsShort) {
  // The check can fail: the same plan with the torque scaled down does not reach the apex.
  const fs::path dir = solve("weak", "two_dof_leg_vertical_flat.yaml");
  Replayed r = replay(dir);
  for (auto& [name, c] : r.solution.tau_coefficients)
    for (double& v : c) v *= 0.8;
  const mujoco::ValidationResult weak =
      mujoco::validate(r.solution, mujoco::resultFolderModel(dir, &r.simulation), {});
  EXPECT_LT(weak.com_apex, 0.99 * r.result.com_apex);
}

}  // namespace
}  // namespace jumpopt
