#include "sequence_tracking.hpp"

#include <algorithm>
#include <limits>

namespace jumpopt::trajopt::detail {

namespace {

/// Just before a boundary: its two knots share a time and the plan's law takes the later one's
/// there. 1 ns of the earlier phase's last interval moves its linear law by ~1e-7 of a step.
constexpr double kBeforeBoundary = 1e-9;

}  // namespace

ContactView::ContactView(const sim::Controller& law, const JumpTask& task, const SequencePlan& plan,
                         bool stance)
    : law_(&law), stance_(stance) {
  double start = 0.0;
  for (std::size_t p = 0; p < plan.durations.size(); ++p) {
    const bool flight = task.phases[p].contacts.empty();
    spans_.push_back({start, start + plan.durations[p], flight != stance});
    start += plan.durations[p];
  }
}

double ContactView::planTime(double time) const {
  for (std::size_t p = 0; p < spans_.size(); ++p) {
    const Span& span = spans_[p];
    if (span.own || time < span.start || time > span.end) continue;
    const bool has_before = p > 0 && spans_[p - 1].own;
    const bool has_after = p + 1 < spans_.size() && spans_[p + 1].own;
    const bool nearer_start = time < 0.5 * (span.start + span.end);
    if (has_before && (nearer_start || !has_after)) return span.start - kBeforeBoundary;
    if (has_after) return span.end;
    return time;  // no phase of this kind beside it: the plan's own law
  }
  return time;
}

ActuatorVector<double> ContactView::torque(double time, const sim::State& state) const {
  return law_->torque(planTime(time), state);
}

std::string ContactView::describe() const {
  return law_->describe() + (stance_ ? ", stance phases by contact" : ", flights by contact");
}

double ContactView::nextBreak(double time) const {
  for (const Span& span : spans_) {
    if (time < span.start || time >= span.end) continue;
    if (span.own) return std::min(law_->nextBreak(time), span.end);
    const double middle = 0.5 * (span.start + span.end);
    return time < middle ? middle : span.end;
  }
  return law_->nextBreak(time);
}

}  // namespace jumpopt::trajopt::detail
