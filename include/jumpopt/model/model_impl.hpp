#pragma once
// Implementation of ModelTpl's small member functions; included by model.hpp.

#include <algorithm>
#include <cmath>
#include <set>

#include "jumpopt/input_error.hpp"

namespace jumpopt {

inline double Motor::maxJointTorqueAt(double joint_speed) const {
  const double speed = std::abs(joint_speed) * gear_ratio;  // motor side
  double torque = tau_max;
  if (speed >= omega_max) {
    torque = 0.0;
  } else if (speed > omega_c) {
    torque = tau_max * (omega_max - speed) / (omega_max - omega_c);
  }
  return gear_ratio * torque;
}

inline TorqueRange Motor::jointTorqueRangeAt(double joint_speed) const {
  const double driving = maxJointTorqueAt(joint_speed);
  const double braking = this->braking == MotorBraking::CurrentLimit ? jointTorqueLimit() : driving;
  // At rest both directions drive.
  if (joint_speed > 0.0) return {-braking, driving};
  if (joint_speed < 0.0) return {-driving, braking};
  return {-driving, driving};
}

namespace detail {

inline std::string jointField(std::size_t j) { return "joints[" + std::to_string(j) + "]"; }

/// Orders joints so that each parent comes before its children, remapping parent and foot
/// frame indices. Throws on an unknown parent or a cycle.
template <class Scalar>
void sortJointsParentsFirst(std::vector<Joint<Scalar>>& joints, std::vector<Foot<Scalar>>& feet) {
  const int n = static_cast<int>(joints.size());
  for (int j = 0; j < n; ++j) {
    const int parent = joints[j].parent_frame;
    if (parent < 0 || parent > n)
      throw InputError("", jointField(j) + ".parent",
                       "parent frame " + std::to_string(parent) + " does not exist");
    if (parent == j + 1)
      throw InputError("", jointField(j) + ".parent", "a joint cannot carry its own parent link");
  }
  std::vector<int> order;  // order[new] = old joint index
  std::vector<bool> placed(n, false);
  while (static_cast<int>(order.size()) < n) {
    bool progress = false;
    for (int j = 0; j < n; ++j) {
      const int parent = joints[j].parent_frame;
      if (!placed[j] && (parent == 0 || placed[parent - 1])) {
        placed[j] = true;
        order.push_back(j);
        progress = true;
      }
    }
    if (!progress) {
      const int j =
          static_cast<int>(std::find(placed.begin(), placed.end(), false) - placed.begin());
      throw InputError("", jointField(j) + ".parent",
                       "the joints form a cycle; expected a tree rooted at the body");
    }
  }
  std::vector<int> new_frame(n + 1, 0);  // old frame -> new frame
  for (int k = 0; k < n; ++k) new_frame[order[k] + 1] = k + 1;
  std::vector<Joint<Scalar>> sorted;
  sorted.reserve(n);
  for (int k = 0; k < n; ++k) {
    sorted.push_back(joints[order[k]]);
    sorted.back().parent_frame = new_frame[sorted.back().parent_frame];
  }
  joints = std::move(sorted);
  for (std::size_t f = 0; f < feet.size(); ++f) {
    if (feet[f].frame < 0 || feet[f].frame > n)
      throw InputError("", "feet[" + std::to_string(f) + "].link", "the link does not exist");
    feet[f].frame = new_frame[feet[f].frame];
  }
}

inline double toDouble(double v) { return v; }
template <class Derived>
double toDouble(const Eigen::AutoDiffScalar<Derived>& v) {
  return v.value();
}

}  // namespace detail

template <class Scalar>
void ModelTpl<Scalar>::finalize() {
  using detail::toDouble;
  std::set<std::string> frame_names{body.name};
  std::set<std::string> joint_names;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const auto& joint = joints[j];
    const std::string field = detail::jointField(j);
    if (!joint_names.insert(joint.name).second)
      throw InputError("", field + ".name", "duplicate joint name '" + joint.name + "'");
    if (!frame_names.insert(joint.link.name).second)
      throw InputError("", field + ".link.name", "duplicate link name '" + joint.link.name + "'");
    if (toDouble(joint.link.mass) < 0 || toDouble(joint.link.inertia) < 0 ||
        toDouble(joint.link.length) < 0)
      throw InputError("", field + ".link", "mass, inertia and length must be non-negative");
    if (!(joint.lower_limit < joint.upper_limit))
      throw InputError("", field + ".limits", "expected lower limit < upper limit");
    if (joint.motor) {
      const Motor& m = *joint.motor;
      if (!(m.gear_ratio > 0 && m.tau_max > 0 && m.omega_c > 0 && m.omega_c < m.omega_max))
        throw InputError("", field + ".motor",
                         "expected gear_ratio > 0, tau_max > 0 and 0 < omega_c < omega_max");
    }
  }
  std::set<std::string> foot_names;
  for (std::size_t f = 0; f < feet.size(); ++f)
    if (!foot_names.insert(feet[f].name).second)
      throw InputError("", "feet[" + std::to_string(f) + "].name",
                       "duplicate foot name '" + feet[f].name + "'");
  if (toDouble(body.mass) < 0 || toDouble(body.inertia) < 0)
    throw InputError("", "body", "mass and inertia must be non-negative");

  detail::sortJointsParentsFirst(joints, feet);

  int index = 0;
  for (auto& coordinate : body.coordinates)
    coordinate.index = coordinate.mode == CoordinateMode::Fixed ? -1 : index++;
  actuated_joints_.clear();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    joints[j].index = index++;
    if (joints[j].actuated()) actuated_joints_.push_back(static_cast<int>(j));
  }
  dof_ = index;
  if (dof_ > kMaxDof)
    throw InputError("", "joints",
                     "the model has " + std::to_string(dof_) + " coordinates; at most " +
                         std::to_string(kMaxDof) + " are supported");
  if (dof_ == 0) throw InputError("", "", "the model has no degree of freedom");
}

template <class Scalar>
int ModelTpl<Scalar>::angleIndex(int frame) const {
  return frame == 0 ? bodyIndex(BodyAxis::Alpha) : joints[frame - 1].index;
}

template <class Scalar>
std::vector<std::string> ModelTpl<Scalar>::coordinateNames() const {
  std::vector<std::string> names;
  for (int a = 0; a < 3; ++a)
    if (body.coordinates[a].mode != CoordinateMode::Fixed) names.emplace_back(kBodyAxisNames[a]);
  for (const auto& joint : joints) names.push_back(joint.name);
  return names;
}

template <class Scalar>
int ModelTpl<Scalar>::findFrame(const std::string& link_name) const {
  for (int f = 0; f < frameCount(); ++f)
    if (frameName(f) == link_name) return f;
  return -1;
}

template <class Scalar>
int ModelTpl<Scalar>::findFoot(const std::string& foot_name) const {
  for (std::size_t f = 0; f < feet.size(); ++f)
    if (feet[f].name == foot_name) return static_cast<int>(f);
  return -1;
}

template <class Scalar>
Scalar ModelTpl<Scalar>::totalMass() const {
  Scalar total = body.mass;
  for (const auto& joint : joints) total += joint.link.mass;
  return total;
}

namespace detail {
template <class Other>
Other castScalar(double v) {
  return Other(v);
}
template <class Other, class Derived>
Other castScalar(const Eigen::AutoDiffScalar<Derived>& v) {
  return Other(v.value());
}
}  // namespace detail

template <class Scalar>
template <class Other>
ModelTpl<Other> ModelTpl<Scalar>::cast() const {
  using detail::castScalar;
  ModelTpl<Other> out;
  out.name = name;
  out.gravity = castScalar<Other>(gravity);
  out.body.name = body.name;
  out.body.mass = castScalar<Other>(body.mass);
  out.body.inertia = castScalar<Other>(body.inertia);
  out.body.com = Vec2<Other>(castScalar<Other>(body.com.x()), castScalar<Other>(body.com.y()));
  out.body.coordinates = body.coordinates;
  for (const auto& j : joints) {
    Joint<Other> o;
    o.name = j.name;
    o.parent_frame = j.parent_frame;
    o.position = Vec2<Other>(castScalar<Other>(j.position.x()), castScalar<Other>(j.position.y()));
    o.motor = j.motor;
    o.lower_limit = j.lower_limit;
    o.upper_limit = j.upper_limit;
    o.link.name = j.link.name;
    o.link.mass = castScalar<Other>(j.link.mass);
    o.link.length = castScalar<Other>(j.link.length);
    o.link.com = Vec2<Other>(castScalar<Other>(j.link.com.x()), castScalar<Other>(j.link.com.y()));
    o.link.inertia = castScalar<Other>(j.link.inertia);
    out.joints.push_back(o);
  }
  for (const auto& f : feet) {
    Foot<Other> o;
    o.name = f.name;
    o.frame = f.frame;
    o.position = Vec2<Other>(castScalar<Other>(f.position.x()), castScalar<Other>(f.position.y()));
    o.rail = f.rail;
    out.feet.push_back(o);
  }
  out.finalize();
  return out;
}

}  // namespace jumpopt
