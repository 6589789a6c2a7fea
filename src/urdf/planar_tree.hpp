#pragma once
// The reduction of a URDF's kinematic tree to jumpopt's planar tree (urdf_import.hpp): which
// URDF links ride on which planar frame, where, and with what mass.

#include <map>
#include <string>
#include <vector>

#include <urdf_model/model.h>
#include <Eigen/Geometry>

#include "jumpopt/urdf/urdf_import.hpp"

namespace jumpopt::urdf::detail {

/// The sagittal plane's basis: e1 horizontal, e2 up, normal n = e2 × e1 (the pitch axis).
struct PlaneBasis {
  Eigen::Vector3d e1, e2, n;
  Vec2<double> project(const Eigen::Vector3d& v) const { return {v.dot(e1), v.dot(e2)}; }
  static PlaneBasis of(SagittalPlane plane);
};

/// A URDF link on a planar frame: its frame's pose relative to the planar frame at zero pitch.
struct PlacedLink {
  int frame = 0;  ///< 0 the body, j + 1 the link of planar joint j (in PlanarTree::joints order)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< C
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();        ///< [m]
};

/// A rigid body reduced to the plane.
struct PlanarMass {
  double mass = 0.0;
  Vec2<double> com = Vec2<double>::Zero();
  double inertia = 0.0;  ///< about n̂ through the centre of mass
};

/// One planar joint of the reduced tree.
struct PlanarJoint {
  const ::urdf::Joint* urdf = nullptr;
  int parent_frame = 0;
  Vec2<double> position = Vec2<double>::Zero();
  double sign = 1.0;  ///< +1 if the URDF axis is +n̂, −1 if −n̂ (the angle is then −θ_URDF)
};

struct PlanarTree {
  std::vector<PlanarJoint> joints;
  std::vector<std::string> frame_links;  ///< the URDF link that starts each frame
  std::vector<PlanarMass> masses;        ///< per frame, every merged link combined
  std::map<std::string, PlacedLink> links;
};

/// Walks the tree from its root, merging fixed and locked joints and throwing InputError for a
/// joint the plane cannot hold (naming it and why). Fills the report's merged, locked and
/// dropped lists.
PlanarTree reduceTree(const ::urdf::ModelInterface& urdf, const UrdfImportOptions& options,
                      ImportReport& report);

/// Masses combined: total mass, centre of mass, inertia by the parallel-axis theorem. One body
/// is returned as it is (so that a round trip through URDF is exact).
PlanarMass combine(const std::vector<PlanarMass>& parts);

}  // namespace jumpopt::urdf::detail
