#pragma once
/// @file
/// The terrain a contact sequence runs on (issue 21): the base ground (the plane z = x tan β of
/// the task's `ground.slope`, friction `ground.mu`) with flat-topped steps, boxes or platforms on
/// it, each an x-interval with a top height and its own friction, and keep-out boxes the body,
/// the joints and the feet must stay out of. The task file's `terrain:` (io/task_file.hpp) fills
/// it; the sequence NLP, the simulator's ground and the report's ground profile read it.
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace jumpopt {

/// A flat top over [x0, x1] at `height` (a step, a box, a platform): the ground under it is
/// hidden, and its sides are risers a foot cannot pass through [m].
struct TerrainStep {
  std::string name;  ///< what a phase's `surface:` names it by
  double x0 = 0.0, x1 = 0.0;
  double height = 0.0;
  /// μ of its top's friction cone; infinity: no cone (as ground.mu's default).
  double mu = std::numeric_limits<double>::infinity();
};

/// A region no point of the robot may enter: x0 < x1, z0 < z1 [m].
struct TerrainBox {
  std::string name;
  double x0 = 0.0, z0 = 0.0, x1 = 0.0, z1 = 0.0;
  /// How far outside the box a point (x, z) is: the largest of the distances to its four sides'
  /// lines, negative inside [m].
  double outside(double x, double z) const;
};

/// The surface index of the base ground (TerrainStep indices are 0, 1, ...).
inline constexpr int kBaseGround = -1;
/// The name a phase's `surface:` gives the base ground.
inline constexpr std::string_view kBaseGroundName = "ground";

struct Terrain {
  std::vector<TerrainStep> steps;  ///< in order of x, not overlapping (they may touch)
  std::vector<TerrainBox> keep_out;
  /// Width of the smooth step the NLP's clearance rows see in place of a riser or a box's side
  /// (a tanh of this width, the riser moved out by 4 widths so that the smooth profile lies
  /// above the true one at the riser) [m].
  double smoothing = 0.005;

  bool flat() const { return steps.empty() && keep_out.empty(); }
  /// The step whose [x0, x1] holds x (the later one where two touch), else kBaseGround.
  int surfaceAt(double x) const;
  /// A surface by name: kBaseGround for "ground", a step's index, or -2 for none.
  int findSurface(std::string_view name) const;
  /// The name of a surface index ("ground" for kBaseGround).
  std::string surfaceName(int surface) const;
  /// The height of `surface` at x: a step's top, or the base plane x tan slope [m].
  double surfaceHeight(int surface, double x, double slope) const;
  /// The terrain's height at x: the surface under x [m].
  double heightAt(double x, double slope) const { return surfaceHeight(surfaceAt(x), x, slope); }
  /// μ of `surface`: a step's own, or `base_mu` for the base ground.
  double surfaceFriction(int surface, double base_mu) const;
  double frictionAt(double x, double base_mu) const {
    return surfaceFriction(surfaceAt(x), base_mu);
  }
};

/// Checks what the readers and the NLP rely on, throwing InputError(file, field, ...) naming the
/// entry ("terrain.steps[1].x"): every interval with x0 < x1 (and z0 < z1), finite numbers,
/// friction > 0, steps in order of x and not overlapping, names unique and not "ground",
/// smoothing > 0.
void checkTerrain(const Terrain& terrain, const std::string& file);

}  // namespace jumpopt
