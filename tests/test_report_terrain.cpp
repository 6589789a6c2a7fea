// The report's ground for a task's terrain (issue 21): the plane between the steps, each step's
// top as a flat piece, and the keep-out boxes by name.
#include <gtest/gtest.h>

#include "jumpopt/model/terrain.hpp"
#include "jumpopt/report/terrain.hpp"

namespace jumpopt {
namespace {

TEST(ReportTerrain, ProfileHasTheStepsAndBoxes) {
  Terrain terrain;
  terrain.steps = {{"box", 0.5, 1.0, 0.3}};
  terrain.keep_out = {{"wall", 2.0, 0.0, 2.2, 0.4}};
  const report::GroundProfile profile = report::terrainGround(terrain, 0.0, -1.0, 3.0);
  ASSERT_EQ(profile.segments.size(), 3u);  // ground, the box's top, ground
  EXPECT_DOUBLE_EQ(profile.heightAt(0.0), 0.0);
  EXPECT_DOUBLE_EQ(profile.heightAt(0.75), 0.3);
  EXPECT_DOUBLE_EQ(profile.heightAt(2.5), 0.0);
  ASSERT_EQ(profile.keep_out.size(), 1u);
  EXPECT_EQ(profile.keep_out[0].label, "wall");
  EXPECT_DOUBLE_EQ(profile.keep_out[0].z1, 0.4);
}

}  // namespace
}  // namespace jumpopt
