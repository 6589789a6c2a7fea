#include "sequence_layout.hpp"

#include <algorithm>
#include <cmath>

namespace jumpopt::trajopt::detail {

SequenceLayout::SequenceLayout(const JumpTask& task, const std::vector<ConstraintSet>& contacts)
    : n_(task.model.dof()),
      actuators_(task.model.actuatorCount()),
      knots_(task.phases),
      boundaries_(phaseBoundaries(task.phases)),
      contacts_(&contacts) {
  int next = 0;
  for (int k = 0; k < knots_.totalKnots(); ++k) {
    knot_.push_back(next);
    next += 3 * n_ + contactsAt(k).size();
  }
  for (const ContactPhase& phase : task.phases) {
    torque_.push_back(next);
    order_.push_back(std::min(task.order, phase.knots - 1));
    for (int i = 0; i < (order_.back() + 1) * actuators_; ++i) torque_variables_.push_back(next++);
  }
  for (const ContactPhase& phase : task.phases)
    duration_.push_back(phase.duration.free ? next++ : -1);
  for (const PhaseBoundary& boundary : boundaries_) {
    impulse_.push_back(boundary.touch_down.empty() ? -1 : next);
    if (!boundary.touch_down.empty()) next += contacts[boundary.before + 1].size();
  }
  for (const DesignValue& x : task.foot_x) foot_x_.push_back(x.free ? next++ : -1);
  if (task.objective.energy != 0.0) {  // seqflip: the power split of eq. (13)
    power_ = next;
    next += 2 * actuators_ * knots_.totalKnots();
  }
  size_ = next;
}

Combination SequenceLayout::torqueAt(int k, int a) const {
  const int phase = knots_.phaseOf(k);
  const int order = order_[phase];
  const int local = k - knots_.firstKnot(phase);
  const int last = knots_.lastKnot(phase) - knots_.firstKnot(phase);
  if (order == last) return {{torque_[phase] + local * actuators_ + a, 1.0}};
  Combination out;
  const double s = static_cast<double>(local) / last;
  for (int i = 0; i <= order; ++i)
    out.emplace_back(torque_[phase] + i * actuators_ + a, std::pow(s, i));
  return out;
}

}  // namespace jumpopt::trajopt::detail
