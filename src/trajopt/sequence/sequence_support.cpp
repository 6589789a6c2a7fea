// The final stance's support margin (JumpTask::final_support_margin, issue 21): the CoM's
// horizontal coordinate at least a margin inside the interval between the final stance's back
// and front feet. A point-foot robot whose feet land on one point stands on a pivot, an inverted
// pendulum that joint tracking cannot balance: the backflip's plan did, and the simulator's hold
// after the plan's end tipped it (its left foot left the cone 0.16 s into the hold). The static
// criterion of legged robots is the CoM over the support polygon with a margin; in the plane the
// polygon is the interval between the outermost feet.
//
// The rows hold at every knot of the final stance but its first. On the backflip (margins
// 1-4 cm, with and without final_stance.static) rows at the last knot alone solved 3 of 8
// variants: at 1 cm a pivot on feet 2.5-3.4 cm apart, crouched to the body's least height with
// the CoM on the margin over the back foot (whose tracking slipped 20-40 ms into the landing),
// at 2 cm feet 27 cm apart but the front one drifting 3 cm into the ground by the last knot
// (the stance holds its feet at the acceleration level). Rows at every knot after the
// touch-down solved 5 of 6, landing the feet 21-26 cm apart and standing, the body's turn
// absorbed at the hips with the CoM between the feet throughout (bench/README.md, "The final
// stance's support margin"). The first knot is left out: its posture is the flight's last (a
// touch-down) or the phase before's, which the stance cannot change; with it, the 1 cm variant
// ended infeasible and the 2 cm one at the iteration limit.
#include <algorithm>
#include <numeric>
#include <string>
#include <vector>

#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// x_c − x_back and x_front − x_c at a knot, x world coordinates (gravity along −z, also on a
/// slope: the base ground is the plane z = x tan β, gravity stays vertical). u = (q).
class SupportMargin final : public TermOf<SupportMargin> {
 public:
  SupportMargin(TermShape shape, SupportEnds ends) : TermOf(std::move(shape)), ends_(ends) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* /*G*/) const {
    const ModelTpl<S>& model = e.model();
    const auto kin = knotPositionKinematics(model, u);
    const S com = comPosition(model, kin).x();
    f[0] = com - pointPosition(kin, footPoint(model, ends_.back)).x();
    f[1] = pointPosition(kin, footPoint(model, ends_.front)).x() - com;
  }

 private:
  SupportEnds ends_;
};

/// Where a foot starts: task.foot_x for a foot of the first stance, else the seed posture's.
double startX(const JumpTask& task, int foot) {
  for (std::size_t s = 0; s < task.stance_feet.size() && s < task.foot_x.size(); ++s)
    if (task.stance_feet[s] == foot) return task.foot_x[s].initial;
  const Model& model = task.model;
  const auto kin = forwardKinematics(model, task.seed_posture,
                                     DofVector<double>(DofVector<double>::Zero(model.dof())));
  return pointPosition(kin, footPoint(model, foot)).x();
}

}  // namespace

SupportEnds finalSupportEnds(const JumpTask& task) {
  std::vector<int> feet = task.phases.back().contacts;
  std::vector<double> x;
  for (int foot : feet) x.push_back(startX(task, foot));
  std::vector<std::size_t> order(feet.size());
  std::iota(order.begin(), order.end(), 0);
  // Stable, and by the model's foot order on a tie: two feet starting at one x keep theirs.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return x[a] < x[b] || (x[a] == x[b] && feet[a] < feet[b]);
  });
  return {feet[order.front()], feet[order.back()]};
}

void addFinalSupport(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  if (task.final_support_margin <= 0.0) return;
  const SupportEnds ends = finalSupportEnds(task);
  const int last = layout.knots().phaseCount() - 1;
  for (int k = layout.knots().firstKnot(last) + 1; k <= layout.knots().lastKnot(last); ++k) {
    const std::string at = "support[" + std::to_string(k) + "].";
    TermShape shape;
    shape.rows = {out.rows.add(at + "behind_com." + task.model.feet[ends.back].name,
                               task.final_support_margin, kInfinity),
                  out.rows.add(at + "ahead_of_com." + task.model.feet[ends.front].name,
                               task.final_support_margin, kInfinity)};
    for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.q(k, i));
    out.terms.push_back(std::make_unique<SupportMargin>(std::move(shape), ends));
  }
}

}  // namespace jumpopt::trajopt::detail
