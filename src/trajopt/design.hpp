#pragma once
// Design variables of a JumpProblem (internal): how a link length scales the model's geometry,
// in any scalar, so that the NLP's terms can take the lengths as jet directions.
#include <utility>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt::trajopt::detail {

/// The reference geometry of one scalable link (see LinkLengthDesign): the values a scale factor
/// s = l / length multiplies.
struct LinkScaling {
  int joint = -1;  ///< the joint carrying the link (index into model.joints)
  double length = 0.0, inertia = 0.0;
  Vec2<double> com{Vec2<double>::Zero()};
  std::vector<std::pair<int, Vec2<double>>> child_joints;  ///< joints on this link, their positions
  std::vector<std::pair<int, Vec2<double>>> feet;          ///< feet on this link, their positions
};

/// The scaling of the link `link_name` from its geometry in `model`. Throws InputError (field
/// `field`) for an unknown link, the body or a link of zero length.
LinkScaling linkScaling(const Model& model, const std::string& link_name, const std::string& field);

/// The scalings of the task's free link lengths, in the order of their variables (from the
/// geometry of task.model, the reference design).
std::vector<LinkScaling> freeLinkScalings(const JumpTask& task);

/// Sets the link's fields for length `length`: cheap field assignments from the reference.
template <class S>
void scaleLink(ModelTpl<S>& model, const LinkScaling& ref, const S& length) {
  const S s = length * (1.0 / ref.length);
  Link<S>& link = model.joints[ref.joint].link;
  link.length = length;
  link.com = Vec2<S>(s * ref.com.x(), s * ref.com.y());
  link.inertia = s * s * ref.inertia;
  for (const auto& [j, p] : ref.child_joints)
    model.joints[j].position = Vec2<S>(s * p.x(), s * p.y());
  for (const auto& [f, p] : ref.feet) model.feet[f].position = Vec2<S>(s * p.x(), s * p.y());
}

}  // namespace jumpopt::trajopt::detail
