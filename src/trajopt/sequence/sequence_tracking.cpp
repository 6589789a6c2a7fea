#include "sequence_tracking.hpp"

#include "sequence_stance_feedback.hpp"

#include "jumpopt/trajopt/sequence_forces.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace jumpopt::trajopt::detail {

namespace {

/// Just before a boundary: its two knots share a time and the plan's law takes the later one's
/// there. 1 ns of the earlier phase's last interval moves its linear law by ~1e-7 of a step.
constexpr double kBeforeBoundary = 1e-9;

/// The most feet whose every subset the cone bound prepares rows for (256 sets); the robots
/// have at most 4.
constexpr int kMaxConeFeet = 8;

}  // namespace

Eigen::MatrixXd knotJointAccelerations(const JumpTask& task, const SequencePlan& plan) {
  const Model& model = task.model;
  const auto knots = static_cast<Eigen::Index>(plan.t.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(model.actuatorCount(), knots);
  const std::vector<Acceleration<double>> dynamics = knotDynamics(task, plan);
  for (Eigen::Index k = 0; k < knots; ++k) {
    const Acceleration<double>& a = dynamics[static_cast<std::size_t>(k)];
    // A singular stance (a straight leg) keeps the cubic's zero: no better estimate there.
    if (!a.ok) continue;
    for (int j = 0; j < model.actuatorCount(); ++j)
      out(j, k) = a.qdd[model.joints[model.actuatedJoints()[j]].index];
  }
  return out;
}

ContactView::ContactView(const sim::Controller& law, const JumpTask& task, const SequencePlan& plan,
                         StanceFeedback stance)
    : law_(&law), stance_(stance), model_(&task.model) {
  if (!stance_.feedforward) stance_ = {};
  double start = 0.0;
  for (std::size_t p = 0; p < plan.durations.size(); ++p) {
    const auto& contacts = task.phases[p].contacts;
    spans_.push_back({start, start + plan.durations[p], sim::FootSet::of(contacts)});
    start += plan.durations[p];
    // The stance's constraint set serves only the feedback without squeeze.
    if (stance_.without_squeeze && !contacts.empty()) {
      spans_.back().stance = static_cast<int>(stances_.size());
      stances_.emplace_back(task.model, contacts);
    }
  }
  if (!spans_.empty()) spans_.back().end = std::numeric_limits<double>::infinity();
  if (stance_.cone_ground) buildFeetSets(task.model);
}

void ContactView::buildFeetSets(const Model& model) {
  const int feet = static_cast<int>(model.feet.size());
  if (feet > kMaxConeFeet)
    throw std::invalid_argument("the feedback within the friction cones handles at most " +
                                std::to_string(kMaxConeFeet) + " feet, the robot has " +
                                std::to_string(feet));
  feet_sets_.resize(std::size_t{1} << feet);
  for (std::uint32_t bits = 1; bits < feet_sets_.size(); ++bits) {
    std::vector<int> down;
    for (int f = 0; f < feet; ++f)
      if ((bits >> f) & 1U) down.push_back(f);
    // A set with more rows than the dynamics hold is one the simulator cannot hold down either.
    try {
      feet_sets_[bits] = ConstraintSet(model, down);
    } catch (const std::invalid_argument&) {
    }
  }
}

int ContactView::spanAt(double time) const {
  const auto it = std::find_if(spans_.begin(), spans_.end(),
                               [time](const Span& span) { return time < span.end; });
  return static_cast<int>(it - spans_.begin());
}

ContactView::Neighbours ContactView::neighbours(int here, sim::FootSet feet_down) const {
  const bool exact = std::any_of(spans_.begin(), spans_.end(),
                                 [feet_down](const Span& span) { return span.feet == feet_down; });
  const auto candidate = [&](const Span& span) {
    return exact ? span.feet == feet_down : span.feet.empty() == feet_down.empty();
  };
  Neighbours out;
  out.here = candidate(spans_[here]);
  for (int p = here - 1; p >= 0 && out.before < 0; --p)
    if (candidate(spans_[p])) out.before = p;
  for (int p = here + 1; p < static_cast<int>(spans_.size()) && out.after < 0; ++p)
    if (candidate(spans_[p])) out.after = p;
  return out;
}

double ContactView::planTime(double time, sim::FootSet feet_down) const {
  if (spans_.empty()) return time;
  const int here = spanAt(time);
  const Neighbours n = neighbours(here, feet_down);
  if (n.here || (n.before < 0 && n.after < 0)) return time;
  const double before = n.before < 0 ? 0.0 : spans_[n.before].end;
  const double after = n.after < 0 ? 0.0 : spans_[n.after].start;
  // Nearer the earlier phase's end: its last knot; from the middle on, the later one's first.
  if (n.after < 0 || (n.before >= 0 && time < 0.5 * (before + after)))
    return before - kBeforeBoundary;
  return after;
}

ActuatorVector<double> ContactView::torque(double time, const sim::State& state) const {
  return law_->torque(time, state);
}

ActuatorVector<double> ContactView::contactTorque(double time, const sim::State& state,
                                                  sim::FootSet feet_down) const {
  const double plan_time = planTime(time, feet_down);
  const ActuatorVector<double> tau = law_->torque(plan_time, state);
  if (!stance_.feedforward || spans_.empty() || feet_down.empty()) return tau;
  const Span& span = spans_[std::min<int>(spanAt(plan_time), static_cast<int>(spans_.size()) - 1)];
  const bool squeeze = span.stance >= 0 && span.feet == feet_down;
  if (!squeeze && !stance_.cone_ground) return tau;
  const ActuatorVector<double> feedforward = stance_.feedforward->torque(plan_time, state);
  ActuatorVector<double> feedback = tau - feedforward;
  if (squeeze) feedback = withoutInternalForce(*model_, stances_[span.stance], state.q, feedback);
  if (!stance_.cone_ground) return feedforward + feedback;
  const ConstraintSet& down = feet_sets_[feet_down.bits()];
  if (down.stanceFeet().empty()) return feedforward + feedback;
  return feedbackWithinCone(*model_, down, *stance_.cone_ground, state, feedforward, feedback)
      .torque;
}

std::string ContactView::describe() const { return law_->describe() + ", phases by contact set"; }

double ContactView::nextBreak(double time) const { return law_->nextBreak(time); }

double ContactView::contactNextBreak(double time, sim::FootSet feet_down) const {
  if (spans_.empty()) return law_->nextBreak(time);
  const int here = spanAt(time);
  const Neighbours n = neighbours(here, feet_down);
  // In a span of its own law the view follows the plan's clock; elsewhere it holds one time,
  // until the middle between the two phases it chooses from, or until the span ends (where
  // the view's choice is made anew).
  const double end = spans_[here].end;
  if (n.here || (n.before < 0 && n.after < 0)) return std::min(law_->nextBreak(time), end);
  if (n.before >= 0 && n.after >= 0) {
    const double middle = 0.5 * (spans_[n.before].end + spans_[n.after].start);
    if (time < middle) return std::min(middle, end);
  }
  return end;
}

}  // namespace jumpopt::trajopt::detail
