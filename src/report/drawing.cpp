#include "jumpopt/report/drawing.hpp"

#include <cmath>
#include <stdexcept>

#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::report {

namespace {

constexpr double kSame = 1e-9;  // [m]: points closer than this are one point

int linkJointPoint(int joint) { return 1 + 2 * joint; }
int linkEndPoint(int joint) { return 2 + 2 * joint; }

/// Index of the point where frame `frame`'s origin is drawn.
int frameOriginPoint(int frame) { return frame == 0 ? 0 : linkJointPoint(frame - 1); }

DofVector<double> toDof(const Model& model, const std::vector<double>& q) {
  if (static_cast<int>(q.size()) != model.dof())
    throw std::invalid_argument("robotPose: expected " + std::to_string(model.dof()) +
                                " coordinates, got " + std::to_string(q.size()));
  DofVector<double> v(model.dof());
  for (int i = 0; i < model.dof(); ++i) v[i] = q[i];
  return v;
}

}  // namespace

RobotTopology robotTopology(const Model& model) {
  RobotTopology top;
  const int joints = static_cast<int>(model.joints.size());
  for (int j = 0; j < joints; ++j) {
    const auto& joint = model.joints[j];
    top.segments.push_back({linkJointPoint(j), linkEndPoint(j)});
    // The parent's structure up to this joint, unless the joint sits at the parent's far end.
    const int parent = joint.parent_frame;
    const bool at_parent_end =
        parent > 0 && std::abs(joint.position.x() - model.joints[parent - 1].link.length) < kSame &&
        std::abs(joint.position.y()) < kSame;
    const bool at_parent_origin = joint.position.norm() < kSame;
    if (!at_parent_end && !at_parent_origin)
      top.segments.push_back({frameOriginPoint(parent), linkJointPoint(j)});
  }
  for (int f = 0; f < static_cast<int>(model.feet.size()); ++f) {
    const int index = 1 + 2 * joints + f;
    top.feet.push_back(index);
    const auto& foot = model.feet[f];
    if (foot.frame > 0) {
      const auto& link = model.joints[foot.frame - 1].link;
      const bool at_end =
          std::abs(foot.position.x() - link.length) < kSame && std::abs(foot.position.y()) < kSame;
      if (!at_end) top.segments.push_back({frameOriginPoint(foot.frame), index});
    } else {
      top.segments.push_back({0, index});
    }
  }
  top.body = 0;
  top.com = 1 + 2 * joints + static_cast<int>(model.feet.size());
  top.point_count = top.com + 1;
  return top;
}

std::vector<Point2> robotPose(const Model& model, const std::vector<double>& q) {
  const DofVector<double> qv = toDof(model, q);
  const FrameKinematics<double> kin =
      forwardKinematics(model, qv, DofVector<double>::Zero(model.dof()));
  const int joints = static_cast<int>(model.joints.size());
  std::vector<Point2> points(1 + 2 * joints + model.feet.size() + 1);
  points[0] = {kin.origin(0, 0), kin.origin(1, 0)};
  for (int j = 0; j < joints; ++j) {
    const int frame = j + 1;
    const Vec2<double> origin = kin.origin.col(frame);
    const Vec2<double> end =
        origin + kin.toWorld(frame, Vec2<double>(model.joints[j].link.length, 0.0));
    points[linkJointPoint(j)] = {origin.x(), origin.y()};
    points[linkEndPoint(j)] = {end.x(), end.y()};
  }
  for (int f = 0; f < static_cast<int>(model.feet.size()); ++f) {
    const Vec2<double> p = pointPosition(kin, footPoint(model, f));
    points[1 + 2 * joints + f] = {p.x(), p.y()};
  }
  const Vec2<double> com = comPosition(model, kin);
  points.back() = {com.x(), com.y()};
  return points;
}

std::vector<std::pair<bool, double>> guideLines(const Model& model, const std::vector<double>& q) {
  std::vector<std::pair<bool, double>> lines;
  const auto& x = model.body.coordinates[static_cast<int>(BodyAxis::X)];
  const auto& z = model.body.coordinates[static_cast<int>(BodyAxis::Z)];
  if (x.mode == CoordinateMode::Guided) lines.push_back({true, x.value});
  if (z.mode == CoordinateMode::Guided) lines.push_back({false, z.value});
  const std::vector<Point2> pose = robotPose(model, q);
  const int joints = static_cast<int>(model.joints.size());
  for (int f = 0; f < static_cast<int>(model.feet.size()); ++f) {
    if (!model.feet[f].rail) continue;
    const Point2 foot = pose[1 + 2 * joints + f];
    const bool vertical = model.feet[f].rail->held == BodyAxis::X;
    lines.push_back({vertical, vertical ? foot.x : foot.z});
  }
  return lines;
}

}  // namespace jumpopt::report
