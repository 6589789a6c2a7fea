#include "layout.hpp"

#include <cmath>

namespace jumpopt::trajopt::detail {

Layout::Layout(const JumpTask& task, const ConstraintSet& constraints)
    : n_(task.model.dof()),
      m_(constraints.size()),
      knots_(task.knots),
      actuators_(task.model.actuatorCount()),
      order_(task.order),
      torque_per_knot_(task.torquePerKnot()),
      force_per_knot_(task.transcription != Transcription::Paper) {
  stride_ = 3 * n_ + (force_per_knot_ ? m_ : 0);
  int next = q_ + knots_ * stride_;
  if (task.transcription == Transcription::Consistent) {
    slack_q_ = next;
    next += (knots_ - 1) * 2 * m_;
  }
  torque_ = next;
  next += (torque_per_knot_ ? knots_ : order_ + 1) * actuators_;
  if (!force_per_knot_) {
    force_poly_ = next;
    next += (order_ + 1) * m_;
  }
  if (task.duration.free) duration_ = next++;
  for (const DesignValue& x : task.foot_x) foot_x_.push_back(x.free ? next++ : -1);
  const bool gait = task.gait.enabled;
  const bool jump_cot = task.objective.cost_of_transport != 0.0 && !gait;
  if ((task.objective.energy != 0.0 || gait || jump_cot) &&
      task.energy_model != EnergyModel::MechanicalPaper) {
    power_ = next;
    next += knots_ * actuators_ * 2;
  }
  if (gait) {
    gait_ = next;
    next += 3 + m_;
  }
  if (jump_cot) {  // eq. (29): the stance energy and h_max as variables
    jump_cot_ = next;
    next += 2;
  }
  if (task.hasFreeGearRatio() || task.hasFreeLinkLength()) design_ = next;
  if (task.hasFreeGearRatio())
    for (const DesignValue& g : task.gear_ratio) gear_.push_back(g.free ? next++ : -1);
  if (task.hasFreeLinkLength())
    for (const LinkLengthDesign& l : task.link_lengths) {
      length_.push_back(l.length.free ? next++ : -1);
      length_names_.push_back(l.link);
      if (l.length.free) free_lengths_.push_back(length_.back());
    }
  if (task.scheme == Scheme::HermiteSimpson) {
    // Per-knot d is what the midpoint's force variables mirror (Paper has d as a polynomial and
    // is rejected with Hermite–Simpson in JumpProblem's validation).
    midpoint_ = next;
    next += (knots_ - 1) * stride_;
    if (power_ >= 0) {  // the power split at the midpoints: Simpson's rule for the energy
      mid_power_ = next;
      next += (knots_ - 1) * actuators_ * 2;
    }
  }
  size_ = next;
}

Combination Layout::torqueAt(int k, int a) const {
  if (torque_per_knot_) return {{torqueAtKnot(k, a), 1.0}};
  Combination out;
  const double s = knotPhase(k);
  for (int i = 0; i <= order_; ++i) out.emplace_back(torqueCoefficient(i, a), std::pow(s, i));
  return out;
}

Combination Layout::torqueAtMidpoint(int k, int a) const {
  if (torque_per_knot_) return {{torqueAtKnot(k, a), 0.5}, {torqueAtKnot(k + 1, a), 0.5}};
  Combination out;
  const double s = midpointPhase(k);
  for (int i = 0; i <= order_; ++i) out.emplace_back(torqueCoefficient(i, a), std::pow(s, i));
  return out;
}

Combination Layout::forceAt(int k, int r) const {
  if (force_per_knot_) return {{force(k, r), 1.0}};
  Combination out;
  const double s = knotPhase(k);
  for (int i = 0; i <= order_; ++i) out.emplace_back(forceCoefficient(i, r), std::pow(s, i));
  return out;
}

std::vector<PathPoint> Layout::pathPoints() const {
  std::vector<PathPoint> out;
  for (int k = 0; k < knots_; ++k) out.push_back({k, false});
  if (hasMidpoints())
    for (int k = 0; k + 1 < knots_; ++k) out.push_back({k, true});
  return out;
}

std::string Layout::name(int index, const std::vector<std::string>& coordinates,
                         const std::vector<std::string>& actuator_names,
                         const std::vector<std::string>& row_names) const {
  const auto at = [](const char* what, int k, const std::string& item) {
    return std::string(what) + "[" + std::to_string(k) + "]." + item;
  };
  if (mid_power_ >= 0 && index >= mid_power_) {
    const int i = index - mid_power_;
    return at(i % 2 == 0 ? "power+_mid" : "power-_mid", i / 2 / actuators_,
              actuator_names[(i / 2) % actuators_]);
  }
  if (midpoint_ >= 0 && index >= midpoint_) {
    const int k = (index - midpoint_) / stride_;
    const int i = (index - midpoint_) % stride_;
    if (i < n_) return at("q_mid", k, coordinates[i]);
    if (i < 2 * n_) return at("qd_mid", k, coordinates[i - n_]);
    if (i < 3 * n_) return at("qdd_mid", k, coordinates[i - 2 * n_]);
    return at("d_mid", k, row_names[i - 3 * n_]);
  }
  if (index < knots_ * stride_) {
    const int k = index / stride_;
    const int i = index % stride_;
    if (i < n_) return at("q", k, coordinates[i]);
    if (i < 2 * n_) return at("qd", k, coordinates[i - n_]);
    if (i < 3 * n_) return at("qdd", k, coordinates[i - 2 * n_]);
    return at("d", k, row_names[i - 3 * n_]);
  }
  if (slack_q_ >= 0 && index < torque_) {
    const int k = (index - slack_q_) / (2 * m_);
    const int i = (index - slack_q_) % (2 * m_);
    return i < m_ ? at("slack_q", k, row_names[i]) : at("slack_qd", k, row_names[i - m_]);
  }
  const int torque_end = torque_ + (torque_per_knot_ ? knots_ : order_ + 1) * actuators_;
  if (index < torque_end) {
    const int k = (index - torque_) / actuators_;
    return at(torque_per_knot_ ? "tau" : "tau_coef", k,
              actuator_names[(index - torque_) % actuators_]);
  }
  if (force_poly_ >= 0 && index < force_poly_ + (order_ + 1) * m_)
    return at("d_coef", (index - force_poly_) / m_, row_names[(index - force_poly_) % m_]);
  if (index == duration_) return "T";
  if (jump_cot_ >= 0 && index == jump_cot_) return "stance_energy";
  if (jump_cot_ >= 0 && index == jump_cot_ + 1) return "h_max";
  if (design_ >= 0 && index >= design_) {
    for (std::size_t a = 0; a < gear_.size(); ++a)
      if (gear_[a] == index) return "gear_ratio." + actuator_names[a];
    for (std::size_t i = 0; i < length_.size(); ++i)
      if (length_[i] == index) return "link_length." + length_names_[i];
  }
  if (gait_ >= 0 && index >= gait_) {
    if (index == gait_) return "zd_touchdown";
    if (index <= gait_ + m_) return "impulse." + row_names[index - gait_ - 1];
    return index == gait_ + 1 + m_ ? "cycle_energy" : "step_length";
  }
  if (power_ >= 0 && index >= power_) {
    const int i = index - power_;
    return at(i % 2 == 0 ? "power+" : "power-", i / 2 / actuators_,
              actuator_names[(i / 2) % actuators_]);
  }
  for (std::size_t s = 0; s < foot_x_.size(); ++s)
    if (foot_x_[s] == index) return "foot_x[" + std::to_string(s) + "]";
  return "x[" + std::to_string(index) + "]";
}

}  // namespace jumpopt::trajopt::detail
