// The joint-clearance family (JumpTask::joint_clearance): only feet may touch the ground, so the
// body point and every joint stay at least a margin above the base ground's plane at every knot
// of the stance. A knee bends one way, so a foot behind and below the hips has its knee below
// the hip–foot line: without these rows the biped's and the quadruped's max-height plans on flat
// ground stood a rear knee 14 cm inside the ground (the simulator now fails such a start).
#include <string>
#include <vector>

#include "families.hpp"
#include "joint_clearance.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// u = (q at a knot, the free link lengths).
class StanceJointClearance final : public TermOf<StanceJointClearance> {
 public:
  StanceJointClearance(TermShape shape, std::vector<int> frames, double slope, int length_offset)
      : TermOf(std::move(shape)),
        frames_(std::move(frames)),
        slope_(slope),
        length_offset_(length_offset) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* /*G*/) const {
    const ModelTpl<S>& model = e.designedModel(length_offset_, u);
    const int n = model.dof();
    const auto kin =
        forwardKinematics(model, segment(u, 0, n), DofVector<S>(DofVector<S>::Zero(n)));
    frameHeights(kin, frames_, slope_, f);
  }

 private:
  std::vector<int> frames_;
  double slope_ = 0.0;
  int length_offset_ = -1;
};

}  // namespace

std::vector<int> clearanceFrames(const Model& model) {
  std::vector<int> frames{0};
  for (int frame = 1; frame < model.frameCount(); ++frame) {
    const Joint<double>& joint = model.joints[frame - 1];
    if (joint.parent_frame != 0 || !joint.position.isZero()) frames.push_back(frame);
  }
  return frames;
}

std::string clearanceFrameName(const Model& model, int frame) {
  return frame == 0 ? std::string("body") : model.joints[frame - 1].name;
}

void addJointClearanceTerms(TermAssembly& assembly) {
  const JumpTask& task = assembly.task();
  if (!task.joint_clearance) return;
  const Layout& layout = assembly.layout();
  const std::vector<int> frames = clearanceFrames(task.model);
  for (int k = 0; k < layout.knots(); ++k) {
    TermShape shape;
    for (int frame : frames)
      shape.rows.push_back(assembly.addRow("joint_clearance[" + std::to_string(k) + "]." +
                                               clearanceFrameName(task.model, frame),
                                           *task.joint_clearance, kInfinity));
    for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.q(k, i));
    const int length_offset = assembly.addLengthInputs(shape.nonlinear);
    assembly.add(std::make_unique<StanceJointClearance>(std::move(shape), frames, task.slope,
                                                        length_offset));
  }
}

}  // namespace jumpopt::trajopt::detail
