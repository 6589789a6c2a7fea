// A sequence's ground in its result files and its report (issue 21: "the animation draws the
// terrain and the obstacles"): sequence.json carries the slope, the steps and the keep-out boxes
// (its one writer, files/sequence_files.cpp), its reader checks them as a task file's terrain,
// and the report draws the ground from them. No solve: the plan is the NLP's guess.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/report/gnuplot.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt {
namespace {

const std::string kTasks = std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/";

/// The task's result folder with the guess as its plan, written by the library's writer (3 knots
/// a phase: the ground is what is under test, and the quadruped's NLP takes seconds to build).
std::filesystem::path writeGuessFolder(const std::string& name, TaskFile file) {
  for (trajopt::ContactPhase& phase : file.task.phases) phase.knots = 3;
  const trajopt::SequenceProblem problem(file.task);
  trajopt::SequenceResult result;
  result.plan = problem.plan(problem.guess());
  const std::filesystem::path dir = test::freshDir(name);
  study::writeSequenceFolder(dir, file, result);
  return dir;
}

TEST(SequenceGround, TheResultFileCarriesTheTerrainAndTheSlope) {
  TaskFile box = loadTaskFile(kTasks + "quadruped_onto_box.yaml");
  box.task.slope = 0.05;  // a step on a slanted base ground: both in the file
  const files::SequenceData onto =
      files::readSequenceJson(writeGuessFolder("ground_box", box) / "sequence.json");
  EXPECT_DOUBLE_EQ(onto.slope_rad, 0.05);
  EXPECT_DOUBLE_EQ(onto.mu, box.task.friction_mu);
  ASSERT_EQ(onto.terrain.steps.size(), 1u);
  const TerrainStep& step = onto.terrain.steps[0];
  EXPECT_EQ(step.name, "box");
  EXPECT_DOUBLE_EQ(step.x0, 0.45);
  EXPECT_DOUBLE_EQ(step.x1, 1.05);
  EXPECT_DOUBLE_EQ(step.height, 0.33);
  EXPECT_DOUBLE_EQ(step.mu, 0.8);
  const TaskFile hurdle = loadTaskFile(kTasks + "biped_over_keep_out.yaml");
  const files::SequenceData over =
      files::readSequenceJson(writeGuessFolder("ground_hurdle", hurdle) / "sequence.json");
  EXPECT_DOUBLE_EQ(over.slope_rad, 0.0);
  ASSERT_EQ(over.terrain.keep_out.size(), 1u);
  const TerrainBox& k = over.terrain.keep_out[0];
  EXPECT_EQ(k.name, "hurdle");
  EXPECT_DOUBLE_EQ(k.x0, 0.25);
  EXPECT_DOUBLE_EQ(k.x1, 0.35);
  EXPECT_DOUBLE_EQ(k.z0, 0.0);
  EXPECT_DOUBLE_EQ(k.z1, 0.12);
}

TEST(SequenceGround, TheReaderChecksTheGroundAsATaskFilesTerrain) {
  const TaskFile box = loadTaskFile(kTasks + "quadruped_onto_box.yaml");
  const std::filesystem::path good = writeGuessFolder("ground_hostile", box) / "sequence.json";
  const std::string text = test::readFile(good);
  ASSERT_NE(text.find("\"slope_rad\": 0.0"), std::string::npos) << text.substr(0, 600);
  struct Case {
    std::string from, to, field;
  };
  const Case cases[] = {
      {"\"slope_rad\": 0.0", "\"slope_rad\": 2.0", "ground.slope_rad"},
      {"\"slope_rad\": 0.0", "\"slope_rad\": \"steep\"", "ground.slope_rad"},
      {"\"height\": 0.33", "\"height\": null", "terrain.steps[0].height"},
      {"\"name\": \"box\"", "\"name\": \"ground\"", "terrain.steps[0].name"},
      {"\"name\": \"box\"", "\"name\": \"b\\u0007ox\"", "ground.steps[0].name"},
      {"\"steps\": [", "\"steps\": 5, \"s\": [", "ground.steps"},
      {"\"keep_out\": []", "\"keep_out\": [{\"name\": \"k\", \"x\": [1, 0], \"z\": [0, 1]}]",
       "ground.keep_out[0].x"},
      {"\"mu\": 0.8", "\"mu\": -1", "ground.mu"},  // the base ground's, written first
  };
  for (const Case& c : cases) {
    const std::string error = test::sequenceJsonErrorOfEdited(good, c.from, c.to);
    EXPECT_NE(error.find("edited.json"), std::string::npos) << c.to << ": " << error;
    EXPECT_NE(error.find(c.field), std::string::npos) << c.to << ": " << error;
  }
  // A file without a ground (written before it had one) reads as flat ground.
  std::string flat = text;
  const auto at = flat.find("\"ground\":");
  ASSERT_NE(at, std::string::npos);
  flat.replace(at, std::string("\"ground\":").size(), "\"ground_of_another_tool\":");
  std::ofstream(good.parent_path() / "flat.json", std::ios::binary) << flat;
  const files::SequenceData d = files::readSequenceJson(good.parent_path() / "flat.json");
  EXPECT_EQ(d.slope_rad, 0.0);
  EXPECT_TRUE(d.terrain.flat());
}

TEST(SequenceGround, TheReportDrawsTheStepAndTheKeepOutBox) {
  for (const char* name : {"quadruped_onto_box.yaml", "biped_over_keep_out.yaml"}) {
    const std::filesystem::path dir =
        writeGuessFolder(std::string("ground_report_") + name, loadTaskFile(kTasks + name));
    report::ReportFiles written;
    try {
      written = report::writeReport(dir);
    } catch (const report::GnuplotMissing& e) {
      GTEST_SKIP() << e.what();
    }
    const std::string html = test::readFile(written.html);
    // The animation's data: the ground's pieces [x0, z0, x1, z1] and the keep-out boxes.
    const auto ground = html.find("\"ground\":[");
    ASSERT_NE(ground, std::string::npos) << name;
    const std::string pieces = html.substr(ground, html.find("]]", ground) - ground);
    if (std::string(name) == "quadruped_onto_box.yaml") {
      EXPECT_NE(pieces.find("[0.45,0.33,1.05,0.33]"), std::string::npos) << pieces;
      // Each phase's feet down, by their index in the robot's feet: the rear pair pushes alone.
      EXPECT_NE(html.find("\"rear_push (rear_a_foot, rear_b_foot)\",[2,3]]"), std::string::npos);
      EXPECT_NE(html.find("\"flight\",[]]"), std::string::npos);
    } else {
      EXPECT_NE(html.find("\"keep_out\":[[0.25,0.0,0.35,0.12,\"hurdle\"]]"), std::string::npos)
          << html.substr(html.find("\"keep_out\""), 80);
    }
  }
}

}  // namespace
}  // namespace jumpopt
