#include "jumpopt/report/terrain.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace jumpopt::report {

double GroundProfile::heightAt(double x) const {
  if (segments.empty()) return 0.0;
  if (x <= segments.front().x0) return segments.front().z0;
  for (const GroundSegment& s : segments)
    if (x >= s.x0 && x <= s.x1) return s.z0 + (s.z1 - s.z0) * (x - s.x0) / (s.x1 - s.x0);
  if (x >= segments.back().x1) return segments.back().z1;
  // Between two pieces (a gap): the lower neighbour's height, the safer drawing.
  for (std::size_t i = 0; i + 1 < segments.size(); ++i)
    if (x > segments[i].x1 && x < segments[i + 1].x0)
      return std::min(segments[i].z1, segments[i + 1].z0);
  return 0.0;
}

std::pair<double, double> GroundProfile::heightRange(double x0, double x1) const {
  double lo = std::min(heightAt(x0), heightAt(x1)), hi = std::max(heightAt(x0), heightAt(x1));
  for (const GroundSegment& s : segments)
    for (const auto& [x, z] : {std::pair{s.x0, s.z0}, std::pair{s.x1, s.z1}})
      if (x >= x0 && x <= x1) lo = std::min(lo, z), hi = std::max(hi, z);
  return {lo, hi};
}

GroundProfile planeGround(double slope, double x0, double x1) {
  assert(x0 < x1);
  const double rise = std::tan(slope);
  GroundProfile profile;
  profile.segments.push_back({x0, rise * x0, x1, rise * x1});
  return profile;
}

GroundProfile terrainGround(const Terrain& terrain, double slope, double x0, double x1) {
  assert(x0 < x1);
  if (!terrain.steps.empty()) {
    x0 = std::min(x0, terrain.steps.front().x0);
    x1 = std::max(x1, terrain.steps.back().x1);
  }
  const double rise = std::tan(slope);
  GroundProfile profile;
  const auto plane = [&](double from, double to) {
    if (from < to) profile.segments.push_back({from, rise * from, to, rise * to});
  };
  double x = x0;
  for (const TerrainStep& step : terrain.steps) {
    plane(x, step.x0);
    profile.segments.push_back({step.x0, step.height, step.x1, step.height});
    x = step.x1;
  }
  plane(x, x1);
  for (const TerrainBox& box : terrain.keep_out)
    profile.keep_out.push_back({box.x0, box.z0, box.x1, box.z1, box.name});
  return profile;
}

GroundProfile groundProfile(const ResultFolder& folder, double x0, double x1) {
  // A sequence's own ground: its slope, steps and keep-out boxes (sequence.json's `ground`).
  if (folder.sequence && !folder.solution)
    return terrainGround(folder.sequence->terrain, folder.sequence->slope_rad, x0, x1);
  const double slope = folder.simulation && std::isfinite(folder.simulation->ground_slope)
                           ? folder.simulation->ground_slope
                           : 0.0;
  return planeGround(slope, x0, x1);
}

}  // namespace jumpopt::report
