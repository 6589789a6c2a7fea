// Applying a task's design values (gear ratios, link lengths) to a model.
#include "design.hpp"

#include "jumpopt/input_error.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt::trajopt {

namespace detail {

LinkScaling linkScaling(const Model& model, const std::string& link_name,
                        const std::string& field) {
  const int frame = model.findFrame(link_name);
  if (frame < 0)
    throw InputError("", field, "no link named '" + link_name + "' in robot '" + model.name + "'");
  if (frame == 0)
    throw InputError("", field, "'" + link_name + "' is the body, not a link: it has no length");
  LinkScaling out;
  out.joint = frame - 1;
  const Link<double>& link = model.joints[out.joint].link;
  if (!(link.length > 0.0))
    throw InputError("", field,
                     "link '" + link_name + "' has length 0 in the robot file: nothing to scale");
  out.length = link.length;
  out.inertia = link.inertia;
  out.com = link.com;
  for (std::size_t j = 0; j < model.joints.size(); ++j)
    if (model.joints[j].parent_frame == frame)
      out.child_joints.emplace_back(static_cast<int>(j), model.joints[j].position);
  for (std::size_t f = 0; f < model.feet.size(); ++f)
    if (model.feet[f].frame == frame)
      out.feet.emplace_back(static_cast<int>(f), model.feet[f].position);
  return out;
}

std::vector<LinkScaling> freeLinkScalings(const JumpTask& task) {
  std::vector<LinkScaling> out;
  for (const LinkLengthDesign& l : task.link_lengths)
    if (l.length.free) out.push_back(linkScaling(task.model, l.link, "link_lengths"));
  return out;
}

}  // namespace detail

bool JumpTask::hasFreeGearRatio() const {
  for (const DesignValue& g : gear_ratio)
    if (g.free) return true;
  return false;
}

bool JumpTask::hasFreeLinkLength() const {
  for (const LinkLengthDesign& l : link_lengths)
    if (l.length.free) return true;
  return false;
}

Model applyDesign(const Model& model, const JumpTask& task, const std::vector<double>& gear_ratio,
                  const std::vector<double>& lengths) {
  Model out = model;
  if (!gear_ratio.empty()) {
    if (static_cast<int>(gear_ratio.size()) != model.actuatorCount())
      throw InputError("", "gear_ratio",
                       "expected one gear ratio per actuator (" +
                           std::to_string(model.actuatorCount()) + "), got " +
                           std::to_string(gear_ratio.size()));
    for (int a = 0; a < model.actuatorCount(); ++a) {
      if (!(gear_ratio[a] > 0.0))
        throw InputError("", "gear_ratio", "gear ratios must be positive");
      out.joints[model.actuatedJoints()[a]].motor->gear_ratio = gear_ratio[a];
    }
  }
  if (!lengths.empty()) {
    if (lengths.size() != task.link_lengths.size())
      throw InputError("", "link_lengths", "expected one length per listed link");
    for (std::size_t i = 0; i < lengths.size(); ++i) {
      const std::string& name = task.link_lengths[i].link;
      if (!(lengths[i] > 0.0))
        throw InputError("", "link_lengths." + name, "link lengths must be positive");
      // Scaled from the geometry it has now (scalings compose: s₁ s₂ = the product).
      const detail::LinkScaling ref = detail::linkScaling(out, name, "link_lengths." + name);
      detail::scaleLink(out, ref, lengths[i]);
    }
  }
  return out;
}

Model initialDesignModel(const JumpTask& task) {
  std::vector<double> gears, lengths;
  for (const DesignValue& g : task.gear_ratio) gears.push_back(g.initial);
  for (const LinkLengthDesign& l : task.link_lengths) lengths.push_back(l.length.initial);
  return applyDesign(task.model, task, gears, lengths);
}

}  // namespace jumpopt::trajopt
