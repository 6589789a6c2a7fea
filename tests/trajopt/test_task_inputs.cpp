// Task files and a solve's files read back (issue 24, "also found"): a key given twice in any of
// the task's maps, or an unknown key inside a design value, is an error naming the file and the
// key (yaml-cpp keeps both entries, and the last one used to win); solution.json's
// objective_name names the objective that was solved; and `simulate --torque` replays the
// torque.csv of a solution folder (it used to refuse it).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "../test_support.hpp"
#include "jumpopt/files/solution_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/task_file.hpp"

namespace jumpopt {
namespace {

const std::string kRobots = std::string(JUMPOPT_SOURCE_DIR) + "/robots";

/// The what() of parsing `text` as task.yaml (robots relative to robots/); "" if it parses.
std::string taskError(const std::string& text) {
  return test::errorOf([&] { parseTaskFile(text, "task.yaml", kRobots); });
}

void expectContains(const std::string& text, const std::string& piece) {
  EXPECT_NE(text.find(piece), std::string::npos) << "'" << piece << "' not in: " << text;
}

TEST(TaskFileKeys, ADuplicateKeyInAnyMapIsAnErrorNamingIt) {
  const std::string leg = "robot: two_dof_leg.yaml\n";
  const std::pair<std::string, std::string> cases[] = {
      {leg + "feet: {foot: {x: 0.05}, foot: {x: 0.1}}\n", "task.yaml: feet.foot: duplicate key"},
      {leg + "gear_ratio: {hip: 20, knee: 22, hip: 30}\n",
       "task.yaml: gear_ratio.hip: duplicate key 'hip'"},
      {leg + "seed_posture: {hip: -1.0, knee: 2.7, hip: -0.5}\n",
       "task.yaml: seed_posture.hip: duplicate key 'hip'"},
      {leg + "link_lengths: {femur: 0.2, femur: 0.25}\n",
       "task.yaml: link_lengths.femur: duplicate key 'femur'"},
      {leg + "gait:\n  desired_velocity: -1\n  touchdown_posture: {hip: [-1, 0], hip: [0, 1]}\n",
       "task.yaml: gait.touchdown_posture.hip: duplicate key 'hip'"},
      // The maps of fixed keys were checked already; they stay so.
      {leg + "duration: {initial: 0.09, initial: 0.1}\n", "task.yaml: duration.initial: duplicate"},
      {leg + "knots: 10\nknots: 12\n", "task.yaml: knots: duplicate"},
  };
  for (const auto& [text, expected] : cases) expectContains(taskError(text), expected);
  // The first occurrence's place is given, so the user finds both.
  expectContains(taskError(leg + "feet: {foot: {x: 0.05}, foot: {x: 0.1}}\n"),
                 "(first given at line 2");
}

TEST(TaskFileKeys, UnknownKeysInsideADesignValueAreErrors) {
  const std::string leg = "robot: two_dof_leg.yaml\n";
  expectContains(taskError(leg + "feet: {foot: {x: 0.05, bogus: 1}}\n"),
                 "task.yaml: feet.foot.bogus: unknown field 'bogus'");
  // A shared gear ratio with a stray key: named as a design value's key, not "no joint 'initial'".
  expectContains(taskError(leg + "gear_ratio: {initial: 20, bogus: 1}\n"),
                 "task.yaml: gear_ratio.bogus: unknown field 'bogus'");
  expectContains(taskError(leg + "gear_ratio: {x: 20, bogus: 1}\n"),
                 "task.yaml: gear_ratio.bogus: unknown field 'bogus'");
  expectContains(taskError(leg + "link_lengths: {femur: {initial: 0.2, bound: [0.1, 0.3]}}\n"),
                 "did you mean 'bounds'?");
  // A foot out of the stance is read too: its value used to be ignored, typos and all.
  expectContains(taskError("robot: biped.yaml\nstance_feet: [left_foot]\n"
                           "feet: {left_foot: {x: 0.08}, right_foot: {x: -0.08, fre: true}}\n"),
                 "task.yaml: feet.right_foot.fre: unknown field 'fre'");
  // And the good forms still read.
  const TaskFile shared = parseTaskFile(leg + "gear_ratio: {x: 20}\n", "task.yaml", kRobots);
  ASSERT_EQ(shared.task.gear_ratio.size(), 2u);
  EXPECT_EQ(shared.task.gear_ratio[1].initial, 20.0);
  const TaskFile each = parseTaskFile(leg + "gear_ratio: {knee: 30}\n", "task.yaml", kRobots);
  EXPECT_EQ(each.task.gear_ratio[0].initial, 24.0);  // the robot file's
  EXPECT_EQ(each.task.gear_ratio[1].initial, 30.0);
}

TEST(TaskFileKeys, AYamlMarkPastTheEndOfTheTextIsAnInputError) {
  // Finding 9: a task file with NUL bytes, where yaml-cpp marks a second document past the end of
  // the text; parseYamlDocument's look for "---" there threw std::out_of_range.
  const std::string text =
      test::readFile(std::filesystem::path(JUMPOPT_SOURCE_DIR) /
                     "fuzz/corpus/task_file/regression_yaml_mark_past_end.yaml");
  try {
    (void)parseTaskFile(text, "task.yaml", std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "task.yaml") << e.what();
  }
}

TEST(ObjectiveName, NamesEveryTermWithItsWeight) {
  const auto name = [](const std::string& text) {
    return files::objectiveName(parseTaskFile(text, "task.yaml", kRobots).task);
  };
  const std::string leg = "robot: single_dof_leg.yaml\n";
  EXPECT_EQ(name(leg), "-(body apex), eq. (11)");  // the default objective
  EXPECT_EQ(name(leg + "objective: {com_height: 1}\n"), "-(CoM apex), eq. (10)");
  // It used to say "-(body apex), eq. (11)" for all of these.
  EXPECT_EQ(name(leg + "objective: {energy: 1}\ngoal_height: 0.8\n"),
            "mechanical energy [J], eq. (13)");
  EXPECT_EQ(name(leg + "objective: {energy: 1}\ngoal_height: 0.8\nenergy_model: paper\n"),
            "mechanical energy [J], eq. (13) with |tau| |thetadot|");
  EXPECT_EQ(name(leg + "objective: {cost_of_transport: 1}\n"), "cost of transport, eq. (29)");
  EXPECT_EQ(name("robot: two_dof_leg.yaml\nobjective: {cost_of_transport: 1}\n"
                 "gait: {desired_velocity: -1}\n"),
            "cost of transport, eq. (38)");
  EXPECT_EQ(name(leg + "objective: {body_height: 1, energy: 0.01}\ntorque_regularization: 1e-6\n"),
            "-(body apex), eq. (11) + 0.01 x (mechanical energy [J], eq. (13)) + 1e-06 x (sum of "
            "squared torque coefficients)");
  EXPECT_EQ(name(leg + "objective: {body_height: 0}\ngoal_height: 0.8\n"), "0 (feasibility only)");
}

TEST(ObjectiveName, SolutionJsonNamesTheSolvedObjective) {
  const std::filesystem::path dir = test::freshDir("objective_name");
  const std::string task =
      std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/single_leg_min_energy.yaml";
  // N = 15 instead of the task's 60: the name, not the optimum, is under test (0.3 s).
  const test::CliResult r = test::runCli("solve '" + task + "' --knots 15 --processes 1 " +
                                             "--no-report -o '" + dir.string() + "/out'",
                                         dir);
  ASSERT_TRUE(std::filesystem::exists(dir / "out" / "solution.json")) << r.err << r.out;
  const nlohmann::json json = nlohmann::json::parse(test::readFile(dir / "out" / "solution.json"));
  EXPECT_EQ(json["summary"]["objective_name"], "mechanical energy [J], eq. (13)");
}

TEST(TorqueReplay, SimulateReplaysASolutionFolderAsTheVerificationDid) {
  const std::filesystem::path dir = test::freshDir("torque_replay");
  const std::filesystem::path out = dir / "out";
  const std::string task =
      std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/single_leg_max_height.yaml";
  const test::CliResult solve =
      test::runCli("solve '" + task + "' --processes 1 --no-report -o '" + out.string() + "'", dir);
  ASSERT_EQ(solve.exit_code, 0) << solve.err << solve.out;
  const nlohmann::json solution = nlohmann::json::parse(test::readFile(out / "solution.json"));
  // The plan's first knot, at rest (a static start), as --q.
  std::string q;
  for (const auto& name : solution["coordinates"])
    q += fmt::format("{}{:.17g}", q.empty() ? "" : ",",
                     solution["knots"]["q"][name.get<std::string>()][0].get<double>());
  const test::CliResult replay =
      test::runCli("simulate '" + (out / "robot.yaml").string() + "' --torque '" +
                       (out / "torque.csv").string() + "' --q " + q +
                       " --until apex --no-report -o '" + (dir / "replay").string() + "'",
                   dir);
  ASSERT_EQ(replay.exit_code, 0) << replay.err << replay.out;
  const nlohmann::json simulated =
      nlohmann::json::parse(test::readFile(dir / "replay" / "simulation.json"));
  // The verification's own run: the same robot, torque law (held past T), start, integrator
  // and tolerances (rtol 1e-8); the start and the coefficients pass through text with 17
  // digits, exactly. 1e-6 m leaves room only for a different stance test of the start (--q
  // puts the feet within 1 um of the ground in stance).
  EXPECT_NEAR(simulated["apex"]["body"].get<double>(),
              solution["summary"]["h_max_simulated_flight"].get<double>(), 1e-6);
}

}  // namespace
}  // namespace jumpopt
