// The touch-down speed of a sequence's landing feet: each foot that touches down arrives moving
// into its surface at least JumpTask::touch_down_speed fast, n · ṗ_foot(q⁻, q̇⁻) ≤ −v_n, at most
// JumpTask::max_touch_down_speed fast, n · ṗ_foot ≥ −v_max (one row with both bounds), and
// along it at most JumpTask::touch_down_tangential_speed, |t · ṗ_foot| ≤ v_t (ground speed
// matching). Without them the distance's optimum swings the leg forward at 30-40 rad/s into the
// landing and lets the plastic impact absorb the swing for free: the impulse is in the plan's
// cone, but an event a fraction of a millisecond off the plan's meets a foot sliding at metres a
// second, and the tracked foot slips or bounces off (docs/method.md, "Contact sequences"). The
// upper bound: a foot dropped in at metres a second makes the landing stance's first forces hang
// on the simulated post-impact state.
#include <algorithm>
#include <cmath>
#include <string>

#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// The arriving feet's velocity along their surface's normal, n · J_foot(q) q̇, then (with
/// `tangential`) along its tangent, at the flight's last knot (before the impact). u = (q, q̇).
class TouchDownSpeed final : public TermOf<TouchDownSpeed> {
 public:
  struct Foot {
    int foot = 0;
    double slope = 0.0;  ///< β of the surface it lands on [rad]
  };
  TouchDownSpeed(TermShape shape, std::vector<Foot> feet, bool tangential)
      : TermOf(std::move(shape)), feet_(std::move(feet)), tangential_(tangential) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* /*G*/) const {
    const ModelTpl<S>& model = e.model();
    const int n = model.dof();
    const auto kin = forwardKinematics(model, segment(u, 0, n), segment(u, n, n));
    const std::size_t count = feet_.size();
    for (std::size_t i = 0; i < count; ++i) {
      const Vec2<S> v = pointVelocity(kin, footPoint(model, feet_[i].foot));
      const double sb = std::sin(feet_[i].slope), cb = std::cos(feet_[i].slope);
      f[i] = -sb * v.x() + cb * v.y();
      if (tangential_) f[count + i] = cb * v.x() + sb * v.y();
    }
  }

 private:
  std::vector<Foot> feet_;
  bool tangential_ = false;
};

}  // namespace

void addTouchDownSpeeds(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  const bool normal = task.touch_down_speed > 0.0 || std::isfinite(task.max_touch_down_speed);
  const bool tangential = std::isfinite(task.touch_down_tangential_speed);
  if (!normal && !tangential) return;
  const auto& boundaries = layout.boundaries();
  for (std::size_t b = 0; b < boundaries.size(); ++b) {
    if (boundaries[b].touch_down.empty()) continue;
    const int after = boundaries[b].before + 1;
    const int k_minus = layout.knots().lastKnot(boundaries[b].before);
    const std::string at = "[" + std::to_string(b) + "].";
    TermShape shape;
    std::vector<TouchDownSpeed::Foot> feet;
    for (int foot : boundaries[b].touch_down) {
      feet.push_back({foot, footSurfaceSlope(task, after, foot)});
      shape.rows.push_back(out.rows.add("touch_down_speed" + at + task.model.feet[foot].name,
                                        -task.max_touch_down_speed, -task.touch_down_speed));
    }
    if (tangential)
      for (int foot : boundaries[b].touch_down)
        shape.rows.push_back(
            out.rows.add("touch_down_tangential_speed" + at + task.model.feet[foot].name,
                         -task.touch_down_tangential_speed, task.touch_down_tangential_speed));
    for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.q(k_minus, i));
    for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.qd(k_minus, i));
    out.terms.push_back(
        std::make_unique<TouchDownSpeed>(std::move(shape), std::move(feet), tangential));
  }
}

}  // namespace jumpopt::trajopt::detail
