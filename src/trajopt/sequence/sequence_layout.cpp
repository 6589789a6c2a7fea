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
  if (task.scheme == Scheme::HermiteSimpson) placeMidpoints(task, next);
  size_ = next;
}

/// Per interval q_m, q̇_m, q̈_m and d_m, then (with a power split) the midpoints' P⁺, P⁻.
void SequenceLayout::placeMidpoints(const JumpTask& task, int& next) {
  int intervals = 0;
  for (int k = 0; k < knots_.totalKnots(); ++k) {
    const bool last = k == knots_.lastKnot(knots_.phaseOf(k));
    midpoint_.push_back(last ? -1 : next);
    interval_.push_back(last ? -1 : intervals++);
    if (!last) next += 3 * n_ + contactsAt(k).size();
  }
  if (task.objective.energy != 0.0) {
    midpoint_power_ = next;
    next += 2 * actuators_ * intervals;
  }
}

std::vector<SequencePoint> SequenceLayout::points() const {
  std::vector<SequencePoint> out;
  for (int k = 0; k < knots_.totalKnots(); ++k) out.push_back({k, false});
  for (int k = 0; k < static_cast<int>(midpoint_.size()); ++k)
    if (midpoint_[k] >= 0) out.push_back({k, true});
  return out;
}

Combination SequenceLayout::torqueAt(SequencePoint p, int a) const {
  if (!p.midpoint) return torqueAt(p.k, a);
  Combination out;
  for (const int k : {p.k, p.k + 1})
    for (const auto& [variable, weight] : torqueAt(k, a)) {
      // A polynomial's coefficients appear at both knots: one entry each.
      const auto same = std::find_if(out.begin(), out.end(),
                                     [v = variable](const auto& e) { return e.first == v; });
      if (same == out.end())
        out.emplace_back(variable, 0.5 * weight);
      else
        same->second += 0.5 * weight;
    }
  return out;
}

int SequenceLayout::powerAt(SequencePoint p, int a, bool minus) const {
  if (!p.midpoint) return power(p.k, a, minus);
  if (midpoint_power_ < 0) return -1;
  return midpoint_power_ + (interval_[p.k] * actuators_ + a) * 2 + (minus ? 1 : 0);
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
