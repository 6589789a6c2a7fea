// The terrain of a sequence (issue 21): the model's heights and frictions, the task file's
// `terrain:`, `surface:` and `landing_targets:` and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "jumpopt/model/terrain.hpp"
#include "terrain_tasks.hpp"

namespace jumpopt::trajopt {
namespace {

using test_terrain::kPlatform;
using test_terrain::parse;
using test_terrain::parseError;
using test_terrain::platformTask;

TEST(Terrain, HeightsAndFrictionsAtPoints) {
  Terrain terrain;
  terrain.steps = {{"low", 0.0, 0.5, 0.1, 0.8}, {"high", 0.5, 1.0, 0.3, 0.4}};
  const double slope = 0.1, mu = 1.0;
  EXPECT_EQ(terrain.surfaceAt(-0.1), kBaseGround);
  EXPECT_DOUBLE_EQ(terrain.heightAt(-0.1, slope), -0.1 * std::tan(slope));  // the plane
  EXPECT_DOUBLE_EQ(terrain.frictionAt(-0.1, mu), 1.0);
  EXPECT_DOUBLE_EQ(terrain.heightAt(0.25, slope), 0.1);
  EXPECT_DOUBLE_EQ(terrain.frictionAt(0.25, mu), 0.8);
  // Where two steps touch, the later one.
  EXPECT_EQ(terrain.surfaceAt(0.5), 1);
  EXPECT_DOUBLE_EQ(terrain.heightAt(0.75, slope), 0.3);
  EXPECT_DOUBLE_EQ(terrain.frictionAt(0.75, mu), 0.4);
  EXPECT_DOUBLE_EQ(terrain.heightAt(1.5, slope), 1.5 * std::tan(slope));
  EXPECT_EQ(terrain.findSurface("high"), 1);
  EXPECT_EQ(terrain.findSurface("ground"), kBaseGround);
  EXPECT_EQ(terrain.findSurface("none"), -2);
  const TerrainBox box{"b", 0.0, 0.0, 1.0, 0.5};
  EXPECT_DOUBLE_EQ(box.outside(0.5, 0.25), -0.25);  // inside: to the nearest side
  EXPECT_DOUBLE_EQ(box.outside(1.5, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(box.outside(0.5, 0.75), 0.25);
}

TEST(Terrain, TaskFileReadsStepsBoxesSurfacesAndTargets) {
  const TaskFile file =
      parse(platformTask("terrain:\n"
                         "  steps: [{name: box, x: [0.1, 0.25], height: 0.05, mu: 0.6}]\n"
                         "  keep_out: [{name: wall, x: [0.5, 0.6], z: [0, 0.3]}]\n"
                         "  smoothing: 0.002\n"
                         "landing_targets:\n"
                         "  - {point: body, at: end, x: 0.2, tolerance: 0.02}\n"
                         "  - {point: foot, at: land, z: 0.05}\n"));
  const JumpTask& task = file.task;
  ASSERT_EQ(task.terrain.steps.size(), 1u);
  EXPECT_EQ(task.terrain.steps[0].name, "box");
  EXPECT_DOUBLE_EQ(task.terrain.steps[0].x1, 0.25);
  EXPECT_DOUBLE_EQ(task.terrain.steps[0].mu, 0.6);
  ASSERT_EQ(task.terrain.keep_out.size(), 1u);
  EXPECT_DOUBLE_EQ(task.terrain.keep_out[0].z1, 0.3);
  EXPECT_DOUBLE_EQ(task.terrain.smoothing, 0.002);
  EXPECT_EQ(task.phases[0].surface, kBaseGround);
  EXPECT_EQ(task.phases[2].surface, 0);
  ASSERT_EQ(task.landing_targets.size(), 2u);
  EXPECT_EQ(task.landing_targets[0].foot, -1);
  EXPECT_EQ(task.landing_targets[0].phase, -1);
  EXPECT_DOUBLE_EQ(task.landing_targets[0].x, 0.2);
  EXPECT_TRUE(std::isnan(task.landing_targets[0].z));
  EXPECT_DOUBLE_EQ(task.landing_targets[0].tolerance, 0.02);
  EXPECT_EQ(task.landing_targets[1].foot, 0);
  EXPECT_EQ(task.landing_targets[1].phase, 2);
  EXPECT_DOUBLE_EQ(task.landing_targets[1].tolerance, 0.01);  // the default
}

TEST(Terrain, TaskFileErrorsNameTheFieldAndWhatWasExpected) {
  const auto expectError = [](const std::string& yaml, const std::string& field,
                              const std::string& words) {
    const std::string error = parseError(yaml);
    EXPECT_NE(error.find("task.yaml"), std::string::npos) << error;
    EXPECT_NE(error.find(field), std::string::npos) << "expected " << field << " in: " << error;
    EXPECT_NE(error.find(words), std::string::npos) << "expected '" << words << "' in: " << error;
  };
  const auto steps = [](const std::string& list) {
    return platformTask("terrain:\n  steps: " + list + "\n");
  };
  expectError(steps("[{name: a, x: [0.0, 0.5], height: 0.1}, {name: box, x: [0.4, 0.8], "
                    "height: 0.2}]"),
              "terrain.steps[1]", "not overlap");
  // The library's rules (checkTerrain) are placed at their field's line and column.
  expectError(steps("[{name: a, x: [0.0, 0.5], height: 0.1}, {name: box, x: [0.4, 0.8], "
                    "height: 0.2}]"),
              "terrain.steps[1].x", ", column 65)");
  expectError(platformTask("terrain:\n  smoothing: -1\n"), "terrain.smoothing", "(line ");
  expectError(steps("[{name: box, x: [0.5, 0.5], height: 0.1}]"), "terrain.steps[0]",
              "lower < upper");
  expectError(steps("[{name: box, x: [0.1, 0.5], height: 0.1, mu: -0.2}]"), "terrain.steps[0].mu",
              "> 0");
  expectError(steps("[{name: ground, x: [0.1, 0.5], height: 0.1}]"), "terrain.steps[0]",
              "base ground");
  expectError(steps("[{name: box, x: [0.1, 0.5]}]"), "terrain.steps[0]", "missing required");
  expectError(platformTask("terrain:\n  keep_out: [{name: w, x: [0, 1], z: [0.3, 0.1]}]\n", ""),
              "terrain.keep_out[0]", "lower < upper");
  expectError(platformTask(kPlatform, "surface: roof"), "phases[2].surface", "no surface named");
  expectError(platformTask(""), "phases[2].surface", "no surface named 'box'");
  // The flight starts with no touch-down: nothing lands on a surface there.
  expectError(platformTask(kPlatform, "surface: box", 8, ", surface: box"), "phases[1].surface",
              "no foot touches down");
  expectError(platformTask(kPlatform + "landing_targets: [{point: body, at: nowhere, x: 1}]\n"),
              "landing_targets[0].at", "a phase's name");
  expectError(platformTask(kPlatform + "landing_targets: [{point: toe, at: end, x: 1}]\n"),
              "landing_targets[0].point", "a foot's name");
  expectError(platformTask(kPlatform + "landing_targets: [{point: body, at: end}]\n"),
              "landing_targets[0]", "expected x, z or both");
}

}  // namespace
}  // namespace jumpopt::trajopt
