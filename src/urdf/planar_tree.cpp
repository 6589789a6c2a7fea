// The URDF tree reduced to the plane (planar_tree.hpp).

#include "planar_tree.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <fmt/format.h>

#include "jumpopt/input_error.hpp"

namespace jumpopt::urdf::detail {

PlaneBasis PlaneBasis::of(SagittalPlane plane) {
  const Eigen::Vector3d e2 = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e1 =
      plane == SagittalPlane::XZ ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  // n = e2 × e1 makes a positive rotation about n turn e1 toward −e2, jumpopt's sign of angles.
  return {e1, e2, e2.cross(e1)};
}

PlanarMass combine(const std::vector<PlanarMass>& parts) {
  if (parts.size() == 1) return parts.front();
  PlanarMass total;
  Vec2<double> moment = Vec2<double>::Zero();
  for (const PlanarMass& p : parts) {
    total.mass += p.mass;
    moment += p.mass * p.com;
  }
  if (total.mass > 0.0) total.com = moment / total.mass;
  for (const PlanarMass& p : parts) {
    total.inertia += p.inertia + p.mass * (p.com - total.com).squaredNorm();
  }
  return total;
}

namespace {

using ::urdf::Joint;

Eigen::Matrix3d rotationOf(const ::urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
}
Eigen::Vector3d vectorOf(const ::urdf::Vector3& v) { return {v.x, v.y, v.z}; }

const char* typeName(int type) {
  switch (type) {
    case Joint::REVOLUTE:
      return "revolute";
    case Joint::CONTINUOUS:
      return "continuous";
    case Joint::PRISMATIC:
      return "prismatic";
    case Joint::FLOATING:
      return "floating";
    case Joint::PLANAR:
      return "planar";
    case Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

std::string vectorText(const Eigen::Vector3d& v) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x(), v.y(), v.z());
}

class TreeReducer {
 public:
  TreeReducer(const UrdfImportOptions& options, ImportReport& report)
      : options_(options),
        basis_(PlaneBasis::of(options.plane.value_or(SagittalPlane::XZ))),
        report_(report) {}

  PlanarTree reduce(const ::urdf::Link& root) {
    startFrame(root.name);
    place(root, PlacedLink{});
    return std::move(tree_);
  }

 private:
  InputError jointError(const Joint& joint, const std::string& why) const {
    return InputError(options_.file_label, fmt::format("joint '{}'", joint.name), why);
  }

  void startFrame(const std::string& link) {
    tree_.frame_links.push_back(link);
    parts_.emplace_back();
  }

  void place(const ::urdf::Link& link, const PlacedLink& placed) {
    tree_.links[link.name] = placed;
    addMass(link, placed);
    for (const auto& joint : link.child_joints) {
      const auto child =
          std::find_if(link.child_links.begin(), link.child_links.end(),
                       [&](const auto& l) { return l->name == joint->child_link_name; });
      assert(child != link.child_links.end());
      placeChild(*joint, **child, placed);
    }
  }

  void placeChild(const Joint& joint, const ::urdf::Link& child, const PlacedLink& parent) {
    if (joint.mimic) {
      throw jointError(joint, fmt::format("mimics joint '{}': a coupled joint is a closed "
                                          "constraint the planar tree cannot express (lock it)",
                                          joint.mimic->joint_name));
    }
    const Eigen::Matrix3d origin_rotation =
        rotationOf(joint.parent_to_joint_origin_transform.rotation);
    const Eigen::Vector3d origin_position =
        vectorOf(joint.parent_to_joint_origin_transform.position);
    const Eigen::Vector3d joint_point = parent.origin + parent.rotation * origin_position;
    noteOutOfPlane(fmt::format("joint '{}'", joint.name), joint_point);
    const auto lock = options_.locked.find(joint.name);
    if (joint.type == Joint::FIXED || lock != options_.locked.end()) {
      PlacedLink placed{parent.frame, parent.rotation * origin_rotation, joint_point};
      if (joint.type != Joint::FIXED) lockAt(joint, lock->second, placed);
      report_.merged.push_back(fmt::format("link '{}' into '{}' ({} joint '{}')", child.name,
                                           tree_.frame_links[parent.frame],
                                           joint.type == Joint::FIXED ? "fixed" : "locked",
                                           joint.name));
      place(child, placed);
      return;
    }
    if (joint.type == Joint::PRISMATIC) {
      throw jointError(joint, "is prismatic: jumpopt's joints are revolute; lock it at a "
                              "position (--lock " +
                                  joint.name + "=METRES)");
    }
    if (joint.type == Joint::FLOATING || joint.type == Joint::PLANAR) {
      throw jointError(joint, fmt::format("is a {} joint inside the tree: only the root link "
                                          "moves freely (it has no single angle to lock at)",
                                          typeName(joint.type)));
    }
    if (joint.type != Joint::REVOLUTE && joint.type != Joint::CONTINUOUS) {
      throw jointError(joint, "has an unknown type");
    }
    const Eigen::Matrix3d rotation = parent.rotation * origin_rotation;
    const Eigen::Vector3d axis = rotation * vectorOf(joint.axis).normalized();
    if (axis.cross(basis_.n).norm() > kAxisTolerance) {
      throw jointError(
          joint,
          fmt::format("its axis {} is {} in the plane's frame, not the plane's normal "
                      "{}: it moves out of the sagittal plane (lock it with --lock {}=ANGLE)",
                      vectorText(vectorOf(joint.axis)), vectorText(axis), vectorText(basis_.n),
                      joint.name));
    }
    PlanarJoint planar{&joint, parent.frame, basis_.project(joint_point),
                       axis.dot(basis_.n) > 0.0 ? 1.0 : -1.0};
    tree_.joints.push_back(planar);
    startFrame(child.name);
    place(child,
          PlacedLink{static_cast<int>(tree_.joints.size()), rotation, Eigen::Vector3d::Zero()});
  }

  // The child's frame with the joint held at `value` (an angle about the axis, or a distance
  // along it).
  void lockAt(const Joint& joint, double value, PlacedLink& placed) {
    const Eigen::Vector3d axis = vectorOf(joint.axis).normalized();
    if (joint.type == Joint::REVOLUTE || joint.type == Joint::CONTINUOUS) {
      placed.rotation = placed.rotation * Eigen::AngleAxisd(value, axis).toRotationMatrix();
    } else if (joint.type == Joint::PRISMATIC) {
      placed.origin += placed.rotation * axis * value;
    } else {
      throw jointError(joint, fmt::format("is a {} joint: it has more than one coordinate, so it "
                                          "cannot be locked at one value",
                                          typeName(joint.type)));
    }
    report_.locked.push_back(fmt::format("joint '{}' ({}) at {} {}", joint.name,
                                         typeName(joint.type), value,
                                         joint.type == Joint::PRISMATIC ? "m" : "rad"));
  }

  void addMass(const ::urdf::Link& link, const PlacedLink& placed) {
    if (!link.inertial) return;
    const ::urdf::Inertial& in = *link.inertial;
    if (!(in.mass >= 0.0)) {
      throw InputError(options_.file_label, fmt::format("link '{}'", link.name),
                       fmt::format("mass {} is negative", in.mass));
    }
    Eigen::Matrix3d inertia;
    inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Matrix3d to_plane = placed.rotation * rotationOf(in.origin.rotation);
    const Eigen::Vector3d com = placed.origin + placed.rotation * vectorOf(in.origin.position);
    noteOutOfPlane(fmt::format("link '{}' centre of mass", link.name), com);
    PlanarMass part{in.mass, basis_.project(com),
                    basis_.n.dot(to_plane * inertia * to_plane.transpose() * basis_.n)};
    if (part.inertia < 0.0) {
      throw InputError(
          options_.file_label, fmt::format("link '{}'", link.name),
          fmt::format("its inertia about the plane's normal is negative ({:g} kg m^2): "
                      "not a physical inertia tensor",
                      part.inertia));
    }
    parts_[placed.frame].push_back(part);
    tree_.masses.resize(parts_.size());
    tree_.masses[placed.frame] = combine(parts_[placed.frame]);
  }

  void noteOutOfPlane(const std::string& what, const Eigen::Vector3d& point) {
    const double offset = point.dot(basis_.n);
    if (std::abs(offset) > 1e-12) {
      report_.dropped.push_back(fmt::format(
          "{}: {:.6g} m out of the plane (along the normal; no effect on planar motion)", what,
          offset));
    }
  }

  // |axis × n| of a planar joint's axis: rpy angles written with 16 digits leave 1e-16.
  static constexpr double kAxisTolerance = 1e-9;

  const UrdfImportOptions& options_;
  PlaneBasis basis_;
  ImportReport& report_;
  PlanarTree tree_;
  std::vector<std::vector<PlanarMass>> parts_;
};

}  // namespace

PlanarTree reduceTree(const ::urdf::ModelInterface& urdf, const UrdfImportOptions& options,
                      ImportReport& report) {
  for (const auto& [name, value] : options.locked) {
    if (!urdf.getJoint(name)) {
      throw InputError(options.file_label, "lock " + name, "the URDF has no joint '" + name + "'");
    }
  }
  PlanarTree tree = TreeReducer(options, report).reduce(*urdf.getRoot());
  tree.masses.resize(tree.frame_links.size());
  return tree;
}

}  // namespace jumpopt::urdf::detail
