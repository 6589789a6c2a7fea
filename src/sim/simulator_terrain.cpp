// The simulator on terrain (issue 21): what a collision with a step's riser or a keep-out box
// is, and how a touch-down at a riser is told from one on a top. The plane alone (no steps, no
// boxes) gives exactly the plane's values: the watches are the same numbers as before.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "simulator_run.hpp"

namespace jumpopt::sim::internal {

namespace {

/// A riser's or a top's edge is located to the event tolerance in time; a foot landing on a top
/// is there within rounding of its height, one at a riser misses it by the riser's height at
/// the located instant (cm).
constexpr double kOnSurface = 1e-6;  // [m]

/// How deep a joint or the body point may start inside the ground [m]. A posture built on the
/// ground line (a joint placed exactly on it) or a plan's knot (IPOPT's clearance rows hold to
/// its constraint tolerance, 1e-6 m) is inside by rounding; a plan that ignores a joint is
/// inside by centimetres (a backflip's knee ran its whole push 13 cm underground).
constexpr double kStartDepthTolerance = 1e-3;

Vec2<double> watchedPoint(const Model& model, const Watch& watch,
                          const FrameKinematics<double>& k) {
  return watch.foot_point ? pointPosition(k, footPoint(model, watch.foot))
                          : Vec2<double>(k.origin.col(watch.foot));
}

}  // namespace

bool Run::startsClearOfTheGround(const OdeState& x) {
  const State s = unpack(x);
  const FrameKinematics<double> k = forwardKinematics(model_, s.q, s.qd);
  for (int f = 0; f < model_.frameCount(); ++f) {
    const double depth = -options_.ground.heightAbove(Vec2<double>(k.origin.col(f)));
    if (!(depth > kStartDepthTolerance)) continue;
    const std::string what =
        f == 0 ? "the body point" : "joint '" + model_.joints[f - 1].name + "'";
    std::ostringstream detail;
    detail.precision(3);
    detail << what << " starts " << depth * 1e3 << " mm below the ground";
    result_.events.push_back({EventKind::GroundCollision, 0.0, f, detail.str()});
    fail(SimulationStatus::Collided, detail.str() + " at t = 0 s (only feet may touch it)");
    return false;
  }
  return true;
}

double Run::footX(int foot, const OdeState& x) const {
  const State s = unpack(x);
  return pointPosition(forwardKinematics(model_, s.q, s.qd), footPoint(model_, foot)).x();
}

double Run::collisionClearance(const Watch& watch, const Evaluation& e) const {
  const Ground& ground = options_.ground;
  const Vec2<double> p = watchedPoint(model_, watch, e.kin);
  // A foot is watched for the boxes only: the ground is its touch-down.
  double clearance =
      watch.foot_point ? std::numeric_limits<double>::infinity() : ground.heightAbove(p);
  for (const TerrainBox& box : ground.terrain.keep_out)
    clearance = std::min(clearance, box.outside(p.x(), p.y()));
  return clearance;
}

std::string Run::collisionDetail(const Watch& watch, const Evaluation& e) const {
  const Terrain& terrain = options_.ground.terrain;
  const Vec2<double> p = watchedPoint(model_, watch, e.kin);
  for (const TerrainBox& box : terrain.keep_out)
    if (box.outside(p.x(), p.y()) <= kOnSurface) return "enters keep-out box '" + box.name + "'";
  const int surface = terrain.surfaceAt(p.x());
  const double gap = options_.ground.heightAbove(p);
  if (terrain.steps.empty() || std::abs(gap) <= kOnSurface)
    return surface == kBaseGround ? "reaches the ground"
                                  : "reaches the top of '" + terrain.surfaceName(surface) + "'";
  std::ostringstream out;
  out << "hits a riser at x = " << p.x() << " m";
  return out.str();
}

std::string Run::riserHit(int foot, const OdeState& x) const {
  const Terrain& terrain = options_.ground.terrain;
  if (terrain.steps.empty()) return "";
  const State s = unpack(x);
  const Vec2<double> p =
      pointPosition(forwardKinematics(model_, s.q, s.qd), footPoint(model_, foot));
  if (std::abs(options_.ground.heightAbove(p)) <= kOnSurface) return "";
  std::ostringstream out;
  out << "hits a riser at x = " << p.x() << " m, z = " << p.y() << " m";
  return out.str();
}

}  // namespace jumpopt::sim::internal
