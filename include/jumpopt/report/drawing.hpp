#pragma once
/// @file
/// The robot as line segments, for the snapshot figure and the animation: the same geometry
/// forwardKinematics() gives the dynamics, so what is drawn is what was simulated.
///
/// A drawing has a fixed topology (which points are joined) and, per posture, the world
/// positions of its points: point 0 is the body point, then for every link its joint (the
/// link frame's origin) and its far end (origin + length along the link's x axis), then the
/// feet, then the centre of mass of the whole robot. Segments join a link's joint to its far
/// end, a parent's frame origin to a child joint that is not at the parent's far end (the body
/// to its hips), and a link's joint to a foot that is not at the link's end.

#include <string>
#include <vector>

#include "jumpopt/model/model.hpp"

namespace jumpopt::report {

struct Point2 {
  double x = 0.0, z = 0.0;
};

struct RobotTopology {
  std::vector<std::pair<int, int>> segments;  ///< indices into a pose's points
  std::vector<int> feet;                      ///< indices of the foot points
  int body = 0;                               ///< index of the body point
  int com = 0;                                ///< index of the whole-robot centre of mass
  int point_count = 0;
};

RobotTopology robotTopology(const Model& model);

/// The points of the drawing at posture q (size model.dof()).
std::vector<Point2> robotPose(const Model& model, const std::vector<double>& q);

/// The guide lines of guided body coordinates and foot rails, {vertical?, x or z value}: a
/// foot rail is drawn where that foot is at posture q.
std::vector<std::pair<bool, double>> guideLines(const Model& model, const std::vector<double>& q);

}  // namespace jumpopt::report
