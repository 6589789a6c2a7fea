// Hostile names through every command that reads a name and every file it writes (issue 24,
// item 1). The corpus (hostile/hostile_corpus.hpp) has names the validator rejects (controls,
// invalid UTF-8, separators) and names it allows, each a payload for one output language
// (gnuplot's quotes, `!`, system(), backticks, $(...), HTML, CSV delimiters). Every payload that
// could run writes the sentinel file $S: it must never exist. The CLI runs in a temporary
// working directory; the allowed names must come back exactly from the repo's own readers, and
// the report's self-check must pass in a browser. Result files are untrusted too: hand-crafted
// ones go through `jumpopt report`.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hostile/hostile_corpus.hpp"
#include "hostile/hostile_page.hpp"
#include "jumpopt/files/search_files.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "report/report_test_support.hpp"

namespace fs = std::filesystem;
using namespace jumpopt;
using hostile::rawControlIn;
using hostile::readText;
using hostile::writeText;

namespace {

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

class HostileNames : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = report::testing::scratch("hostile_names");
    sentinel_ = dir_ / "SENTINEL";
    writeText(dir_ / "robot.yaml", hostile::robotYaml(names_));
    writeText(dir_ / "task.yaml", hostile::taskYaml(names_));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void TearDown() override { EXPECT_FALSE(fs::exists(sentinel_)) << "a name ran a command"; }

  static hostile::Run cli(const std::vector<std::string>& args) {
    hostile::Run run = hostile::runJumpopt(args, dir_, sentinel_);
    EXPECT_EQ(rawControlIn(run.out), "") << "raw control byte on stdout";
    EXPECT_EQ(rawControlIn(run.err), "") << "raw control byte on stderr";
    return run;
  }

  static inline fs::path dir_, sentinel_;
  static inline const hostile::AllowedNames names_;
};

}  // namespace

TEST_F(HostileNames, RejectedNamesFailEveryCommandNamingTheField) {
  for (const auto& [what, name] : hostile::rejectedNames()) {
    SCOPED_TRACE(what);
    hostile::AllowedNames bad = names_;
    bad.hip = name;  // a joint name: model, simulate, search, solve and sweep all read it
    const fs::path robot = dir_ / "bad_robot.yaml";
    writeText(robot, hostile::robotYaml(bad));
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"model", "check", robot.string()},
          {"model", "describe", robot.string()},
          {"simulate", robot.string(), "--p", "0.0775", "--z1", "0.03", "-o", "bad_sim"},
          {"search", robot.string(), "--p", "0.07:0.08:0.01", "--z1", "0.03:0.04:0.01", "-o",
           "bad_search"}}) {
      const hostile::Run run = cli(args);
      EXPECT_EQ(run.exit_code, 1) << args[0] << ": " << run.err;
      // The field (the first joint's name) and the reason, never the name itself.
      EXPECT_NE(run.err.find("bad_robot.yaml"), std::string::npos) << run.err;
      EXPECT_NE(run.err.find("joints[0].name"), std::string::npos) << run.err;
    }
    EXPECT_FALSE(fs::exists(dir_ / "bad_sim" / "simulation.json"));
  }
}

TEST_F(HostileNames, RejectedTaskNamesFailSolveAndSweep) {
  for (const auto& [what, name] : hostile::rejectedNames()) {
    SCOPED_TRACE(what);
    hostile::AllowedNames bad = names_;
    bad.task = name;
    writeText(dir_ / "bad_task.yaml", hostile::taskYaml(bad));
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"solve", "bad_task.yaml", "-o", "bad_solve"},
          {"sweep", "bad_task.yaml", "--vary", "goal_height=0.1,0.2", "-o", "bad_sweep"}}) {
      const hostile::Run run = cli(args);
      EXPECT_EQ(run.exit_code, 1) << args[0] << ": " << run.err;
      EXPECT_NE(run.err.find("bad_task.yaml: name"), std::string::npos) << run.err;
    }
  }
}

TEST_F(HostileNames, AllowedNamesFlowThroughModelAndSimulate) {
  EXPECT_EQ(cli({"model", "check", "robot.yaml"}).exit_code, 0);
  const hostile::Run describe = cli({"model", "describe", "robot.yaml"});
  EXPECT_EQ(describe.exit_code, 0) << describe.err;
  EXPECT_NE(describe.out.find(names_.hip), std::string::npos) << describe.out;

  const hostile::Run sim = cli(
      {"simulate", "robot.yaml", "--p", "0.0775", "--z1", "0.03", "--until", "apex", "-o", "sim"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const files::SimulationData json = files::readSimulationJson(dir_ / "sim" / "simulation.json");
  EXPECT_EQ(json.robot, names_.robot);
  EXPECT_EQ(json.actuators, std::vector<std::string>{names_.hip});
  EXPECT_TRUE(contains(json.coordinates, names_.knee));
  const files::SimulationHistory csv = files::readSimulationCsv(dir_ / "sim" / "simulation.csv");
  ASSERT_NE(csv.column("tau." + names_.hip), nullptr);
  ASSERT_NE(csv.column("q." + names_.knee), nullptr);
  ASSERT_NE(csv.column(names_.foot + ".fz"), nullptr);
  EXPECT_EQ(*csv.column("tau." + names_.hip), *json.column("tau." + names_.hip));
  hostile::expectInertPage(dir_ / "sim");
}

TEST_F(HostileNames, AllowedNamesFlowThroughSearch) {
  const hostile::Run run = cli({"search", "robot.yaml", "--p", "0.06:0.08:0.02", "--z1",
                                "0.03:0.05:0.02", "--metric", "body", "-o", "search"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const files::SearchData search = files::readSearchJson(dir_ / "search" / "search.json");
  EXPECT_EQ(search.robot, names_.robot);
  EXPECT_EQ(search.points.size(), 4u);
  hostile::expectInertPage(dir_ / "search");
}

TEST_F(HostileNames, AllowedNamesFlowThroughSolveAndItsReport) {
  // Hermite–Simpson, so that midpoints.csv is written too.
  const hostile::Run run =
      cli({"solve", "task.yaml", "--scheme", "hermite_simpson", "-o", "solve"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const fs::path out = dir_ / "solve";
  const files::SolutionData sol = files::readSolutionJson(out / "solution.json");
  EXPECT_EQ(sol.robot, names_.robot);
  EXPECT_EQ(sol.actuators, std::vector<std::string>{names_.hip});
  EXPECT_TRUE(contains(sol.constraint_rows, names_.foot + ".x"));
  EXPECT_EQ(nlohmann::json::parse(readText(out / "solution.json"))["task"], names_.task);
  const files::CsvTable knots = files::readKnotsCsv(out / "knots.csv");
  for (const std::string& column :
       {"q." + names_.hip, "qd." + names_.knee, "tau." + names_.hip, "d." + names_.foot + ".z"})
    EXPECT_TRUE(contains(knots.names, column)) << column;
  EXPECT_EQ(knots.column("tau." + names_.hip, "knots.csv"), sol.tau.at(names_.hip));
  const files::CsvTable midpoints = files::readMidpointsCsv(out / "midpoints.csv");
  EXPECT_EQ(midpoints.names, knots.names);
  const files::TorquePolynomialData torque = files::readTorqueCsv(out / "torque.csv");
  EXPECT_EQ(torque.actuators, std::vector<std::string>{names_.hip});
  files::readSimulationCsv(out / "simulation.csv");
  files::readSimulationJson(out / "simulation.json");
  hostile::expectInertPage(out);
  // `jumpopt report` again, then the page in a browser.
  ASSERT_EQ(cli({"report", "solve"}).exit_code, 0);
  const std::string status = hostile::selfCheck(out / "report.html");
  EXPECT_EQ(status.rfind("ok", 0), 0u) << status;
}

TEST_F(HostileNames, AllowedNamesFlowThroughASweepOfAJointParameter) {
  const std::string parameter = "gear_ratio." + names_.hip;
  const hostile::Run run =
      cli({"sweep", "task.yaml", "--vary", parameter + "=24,26", "-o", "sweep"});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const files::SweepTable table = files::readSweepCsv(dir_ / "sweep" / "sweep.csv");
  EXPECT_EQ(table.parameter, parameter);
  EXPECT_EQ(table.rows.size(), 2u);
  hostile::expectInertPage(dir_ / "sweep");
}

TEST_F(HostileNames, UrdfNamesFollowTheSameRuleAndSurviveTheImport) {
  const std::string urdf =
      readText(std::string(JUMPOPT_SOURCE_DIR) + "/robots/urdf/two_dof_leg.urdf");
  const auto withHip = [&](const std::string& xml_name) {
    std::string text = urdf;
    const std::string hip = "<joint name=\"hip\"";
    text.replace(text.find(hip), hip.size(), "<joint name=\"" + xml_name + "\"");
    return text;
  };
  const std::vector<std::string> flags = {"--fix", "alpha", "--foot", "foot=foot"};
  const auto command = [&](std::vector<std::string> args) {
    args.insert(args.end(), flags.begin(), flags.end());
    return cli(args);
  };
  // A character reference puts a line break in the attribute, as XML allows.
  writeText(dir_ / "bad.urdf", withHip("hip&#10;!touch $S"));
  const hostile::Run bad = command({"model", "describe", "bad.urdf"});
  EXPECT_EQ(bad.exit_code, 1);
  // The XML check (src/urdf/urdf_xml.cpp) refuses it before the import's name rule sees it.
  EXPECT_NE(bad.err.find("bad.urdf: line 20: the joint's name contains a control character"),
            std::string::npos)
      << bad.err;
  // The allowed hip name, as XML: the robot file written by the import reads it back.
  writeText(dir_ / "ok.urdf", withHip("#h&apos;ip &quot;a,b&quot; `touch $S`"));
  const hostile::Run ok = command({"model", "import", "ok.urdf", "-o", "imported.yaml"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const Model imported = loadRobotFile((dir_ / "imported.yaml").string());
  ASSERT_FALSE(imported.joints.empty());
  EXPECT_TRUE(std::any_of(imported.joints.begin(), imported.joints.end(),
                          [&](const auto& joint) { return joint.name == names_.hip; }));
}
