// The joints' clearance over the ground (JumpTask::joint_clearance, issue 21): only feet may touch
// the ground, so the body point and every joint stay at least a margin above the base ground's
// plane at every knot. Without it the backflip's least-energy plan stood its right leg with the
// knee 13 cm below the ground (the foot coming back up to it) through both stances; the
// simulator arms its watch of a point that starts below the ground only once it is above, so the
// push ran, and the knee, swinging back down for the landing, hit the ground 27 ms before the
// planned touch-down. The margin is room for the tracking run's deviation from the plan between
// knots. docs/method.md, "The joints above the ground", says why the backflip does not use it
// yet.
#include <string>
#include <vector>

#include "../terms/joint_clearance.hpp"
#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// u = (q at a knot).
class JointClearance final : public TermOf<JointClearance> {
 public:
  JointClearance(TermShape shape, std::vector<int> frames, double slope)
      : TermOf(std::move(shape)), frames_(std::move(frames)), slope_(slope) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* /*G*/) const {
    frameHeights(knotPositionKinematics(e.model(), u), frames_, slope_, f);
  }

 private:
  std::vector<int> frames_;
  double slope_ = 0.0;
};

}  // namespace

void addJointClearance(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  if (!task.joint_clearance) return;
  const std::vector<int> frames = clearanceFrames(task.model);
  for (const SequencePoint p : layout.points()) {  // with Hermite–Simpson the midpoints too
    // A phase's first knot after a boundary has the q of the one before it (continuity_q):
    // its rows would repeat theirs.
    const int phase = layout.phaseOf(p);
    if (!p.midpoint && phase > 0 && p.k == layout.knots().firstKnot(phase)) continue;
    TermShape shape;
    for (int frame : frames)
      shape.rows.push_back(out.rows.add("joint_clearance[" + SequenceLayout::label(p) + "]." +
                                            clearanceFrameName(task.model, frame),
                                        *task.joint_clearance, kInfinity));
    for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.qAt(p, i));
    out.terms.push_back(std::make_unique<JointClearance>(std::move(shape), frames, task.slope));
  }
}

}  // namespace jumpopt::trajopt::detail
