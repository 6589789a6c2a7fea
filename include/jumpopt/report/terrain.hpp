#pragma once
/// @file
/// The ground the report draws, as a neutral profile: straight pieces of ground in order of x
/// (a flat piece is a step or a platform, a slanted one a slope; a riser joins neighbours at
/// different heights) and the keep-out boxes the robot must clear. The animation and the x-z
/// figures draw only this, so a task with steps and platforms needs only to build one.

#include <string>
#include <vector>

#include "jumpopt/model/terrain.hpp"
#include "jumpopt/report/results.hpp"

namespace jumpopt::report {

/// Ground from (x0, z0) to (x1, z1) [m], x0 < x1.
struct GroundSegment {
  double x0 = 0.0, z0 = 0.0, x1 = 0.0, z1 = 0.0;
};

/// A region the body and feet must stay out of [m].
struct KeepOutBox {
  double x0 = 0.0, z0 = 0.0, x1 = 0.0, z1 = 0.0;
  std::string label;
};

struct GroundProfile {
  std::vector<GroundSegment> segments;  ///< in order of x, not overlapping
  std::vector<KeepOutBox> keep_out;
  /// The ground's height at x: on the first piece that covers it; beyond the ends, the end's
  /// height; 0 without pieces.
  double heightAt(double x) const;
  /// The lowest and highest ground point over [x0, x1] (pieces and their ends within it).
  std::pair<double, double> heightRange(double x0, double x1) const;
};

/// Today's ground (sim::Ground): the plane through the origin rising by `slope` [rad] toward +x,
/// as one piece over [x0, x1].
GroundProfile planeGround(double slope, double x0, double x1);

/// A task's terrain (issue 21) over [x0, x1], widened to hold every step: the plane rising by
/// `slope` between the steps, each step's top as a flat piece (the drawing's risers join them),
/// and the terrain's keep-out boxes labelled by name.
GroundProfile terrainGround(const Terrain& terrain, double slope, double x0, double x1);

/// The ground of a folder's results over [x0, x1]: a sequence's terrain (sequence.json's
/// ground), else simulation.json's ground.slope, else flat.
GroundProfile groundProfile(const ResultFolder& folder, double x0, double x1);

}  // namespace jumpopt::report
