#include "jumpopt/trajopt/contact_phases.hpp"

#include <algorithm>
#include <cassert>
#include <sstream>

#include "jumpopt/input_error.hpp"

namespace jumpopt::trajopt {

namespace {

bool inContact(const ContactPhase& phase, int foot) {
  return std::find(phase.contacts.begin(), phase.contacts.end(), foot) != phase.contacts.end();
}

/// The feet of `from` that `to` does not have, in ascending order (model.feet's).
std::vector<int> feetLeaving(const ContactPhase& from, const ContactPhase& to) {
  std::vector<int> out;
  for (int foot : from.contacts)
    if (!inContact(to, foot)) out.push_back(foot);
  std::sort(out.begin(), out.end());
  return out;
}

/// A number as a reader writes it: "0.25", "1", "-0.01".
std::string numberText(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

/// A margin kept free of the motors' limits: the plan uses (1 − margin) of them.
void checkMotorMargin(double margin, const std::string& field) {
  if (!(margin >= 0.0 && margin < 1.0))
    throw InputError("", field,
                     "expected a fraction of the motors' limits in [0, 1) (the plan uses 1 - "
                     "margin), got " +
                         numberText(margin));
}

/// Each foot of the model at most once; "contacts[1]" names the entry (the file's list order).
void checkContacts(const Model& model, const ContactPhase& phase, const std::string& field) {
  std::vector<bool> listed(model.feet.size(), false);
  for (std::size_t i = 0; i < phase.contacts.size(); ++i) {
    const int foot = phase.contacts[i];
    const std::string entry = field + ".contacts[" + std::to_string(i) + "]";
    if (foot < 0 || foot >= static_cast<int>(model.feet.size()))
      throw InputError("", entry,
                       "foot index " + std::to_string(foot) + " is not a foot of the robot");
    if (listed[foot])
      throw InputError("", entry, "foot '" + model.feet[foot].name + "' listed twice");
    listed[foot] = true;
  }
}

/// At most one [lower, upper] per joint (NaN: not bounded), each named by its joint.
void checkTouchDownPosture(const Model& model, const ContactPhase& phase,
                           const std::string& field) {
  const auto& bounds = phase.touch_down_joint_bounds;
  if (bounds.size() > model.joints.size())
    throw InputError("", field + ".touch_down_posture",
                     "expected at most one [lower, upper] per joint of the robot");
  for (std::size_t j = 0; j < bounds.size(); ++j)
    if (bounds[j].first > bounds[j].second)
      throw InputError("", field + ".touch_down_posture." + model.joints[j].name,
                       "expected [lower, upper] with lower <= upper, got [" +
                           numberText(bounds[j].first) + ", " + numberText(bounds[j].second) + "]");
}

void checkPhase(const Model& model, const ContactPhase& phase, const std::string& field) {
  if (phase.knots < 2)
    throw InputError("", field + ".knots",
                     "expected at least 2 knots, got " + std::to_string(phase.knots));
  const DesignValue& t = phase.duration;
  if (!(t.initial > 0.0) || (t.free && !(t.lower > 0.0 && t.lower <= t.initial &&
                                         t.initial <= t.upper && t.upper < kInfinity)))
    throw InputError("", field + ".duration",
                     "expected a positive duration, free within finite bounds 0 < lower <= upper");
  checkContacts(model, phase, field);
  checkMotorMargin(phase.torque_margin, field + ".torque_margin");
  checkTouchDownPosture(model, phase, field);
}

/// A support margin needs a final stance with a back foot and a front foot.
void checkFinalSupport(const JumpTask& task) {
  const double margin = task.final_support_margin;
  if (!(margin >= 0.0 && margin < kInfinity))
    throw InputError("", "final_stance.support_margin",
                     "expected a distance >= 0 in m, got " + numberText(margin));
  if (margin == 0.0) return;
  if (task.phases.back().isFlight())
    throw InputError("", "final_stance.support_margin",
                     "the CoM inside a final stance's feet: the sequence ends in a flight");
  if (task.phases.back().contacts.size() < 2)
    throw InputError("", "final_stance.support_margin",
                     "the CoM between the final stance's back and front feet needs two feet in "
                     "it; it has one foot, a point with no interval to be inside");
}

}  // namespace

void checkSequence(const JumpTask& task) {
  const std::vector<ContactPhase>& phases = task.phases;
  if (phases.empty()) return;
  if (phases.size() == 1)
    throw InputError("", "phases",
                     "a one-phase sequence is the single stance: give it as stance_feet, knots and "
                     "duration");
  if (phases.size() > static_cast<std::size_t>(kMaxSequencePhases))
    throw InputError("", "phases",
                     "expected at most " + std::to_string(kMaxSequencePhases) + " phases, got " +
                         std::to_string(phases.size()));
  long total_knots = 0;
  for (const ContactPhase& phase : phases) total_knots += phase.knots;
  if (total_knots > kMaxSequenceKnots)
    throw InputError("", "phases",
                     "expected at most " + std::to_string(kMaxSequenceKnots) +
                         " knots over all phases, got " + std::to_string(total_knots));
  for (std::size_t p = 0; p < phases.size(); ++p) {
    const std::string field = "phases[" + std::to_string(p) + "]";
    checkPhase(task.model, phases[p], field);
    if (p > 0 && phases[p].isFlight() && phases[p - 1].isFlight())
      throw InputError("", field, "two flights in a row: make them one phase");
    if (!phases[p].touch_down_joint_bounds.empty() && !startsWithTouchDown(phases, p))
      throw InputError(
          "", field + ".touch_down_posture",
          "no foot touches down at this phase's start: there is no touch-down posture");
  }
  if (phases.front().isFlight())
    throw InputError("", "phases[0]",
                     "a sequence starts on the ground: the first phase needs a "
                     "foot in contact");
  checkMotorMargin(task.final_torque_margin, "final_stance.torque_margin");
  if ((task.final_torque_margin > 0.0 || task.final_static) && phases.back().isFlight())
    throw InputError("", "final_stance",
                     "the last knot of a final stance: the sequence ends in a flight");
  checkFinalSupport(task);
  if (task.stance_feet != phases.front().contacts)
    throw InputError("", "stance_feet",
                     "with phases, the first phase's contacts " +
                         contactNames(task.model, phases.front().contacts));
}

std::vector<PhaseBoundary> phaseBoundaries(const std::vector<ContactPhase>& phases) {
  std::vector<PhaseBoundary> out;
  for (std::size_t p = 0; p + 1 < phases.size(); ++p) {
    PhaseBoundary boundary;
    boundary.before = static_cast<int>(p);
    boundary.lift_off = feetLeaving(phases[p], phases[p + 1]);
    boundary.touch_down = feetLeaving(phases[p + 1], phases[p]);
    out.push_back(std::move(boundary));
  }
  return out;
}

PhaseKnots::PhaseKnots(const std::vector<ContactPhase>& phases) {
  first_.push_back(0);
  for (const ContactPhase& phase : phases) {
    assert(phase.knots >= 2);  // the task file and JumpProblem reject fewer
    first_.push_back(first_.back() + phase.knots);
  }
}

int PhaseKnots::phaseOf(int knot) const {
  assert(knot >= 0 && knot < totalKnots());
  // first_ ascends strictly: the phase is the last whose first knot is at or before `knot`.
  const auto after = std::upper_bound(first_.begin(), first_.end(), knot);
  return static_cast<int>(after - first_.begin()) - 1;
}

std::vector<double> PhaseKnots::knotTimes(const std::vector<double>& durations) const {
  assert(static_cast<int>(durations.size()) == phaseCount());
  const std::vector<double> starts = phaseStartTimes(durations);
  std::vector<double> out;
  for (int p = 0; p < phaseCount(); ++p) {
    const int knots = first_[p + 1] - first_[p];
    const double step = durations[p] / (knots - 1);
    for (int k = 0; k < knots; ++k) out.push_back(starts[p] + k * step);
    out.back() = starts[p + 1];  // the phase's end exactly, as its successor's start
  }
  return out;
}

std::vector<double> phaseStartTimes(const std::vector<double>& durations) {
  std::vector<double> out{0.0};
  for (double duration : durations) out.push_back(out.back() + duration);
  return out;
}

std::string phaseLabel(const std::vector<ContactPhase>& phases, int phase) {
  const std::string& name = phases.at(phase).name;
  return name.empty() ? "phase " + std::to_string(phase + 1) : name;
}

std::string contactNames(const Model& model, const std::vector<int>& contacts) {
  std::string out = "[";
  for (std::size_t i = 0; i < contacts.size(); ++i)
    out += (i == 0 ? "" : ", ") + model.feet.at(contacts[i]).name;
  return out + "]";
}

}  // namespace jumpopt::trajopt
