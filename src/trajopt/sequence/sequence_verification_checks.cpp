// What a simulated run of a sequence plan shows against the plan: its events matched to the
// plan's boundaries, and the verdict from the measures (sequence_verification.cpp measures).
#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"

namespace jumpopt::trajopt {

namespace {

/// A take-off is the last foot's lift-off: the plan's boundaries do not tell them apart.
bool isLiftOff(sim::EventKind kind) {
  return kind == sim::EventKind::LiftOff || kind == sim::EventKind::TakeOff;
}

std::string footName(const Model& model, int foot) {
  return foot >= 0 && foot < static_cast<int>(model.feet.size()) ? model.feet[foot].name
                                                                 : std::to_string(foot);
}

std::string eventText(const Model& model, sim::EventKind kind, int foot) {
  return fmt::format("{} of foot '{}'", isLiftOff(kind) ? "lift-off" : "touch-down",
                     footName(model, foot));
}

/// The plan's events, boundary by boundary (lift-offs first, then touch-downs, by foot).
std::vector<MatchedEvent> plannedEvents(const std::vector<ContactPhase>& phases,
                                        const std::vector<double>& durations) {
  const std::vector<double> starts = phaseStartTimes(durations);
  std::vector<MatchedEvent> out;
  for (const PhaseBoundary& b : phaseBoundaries(phases)) {
    const double t = starts[b.before + 1];
    for (int foot : b.lift_off) out.push_back({sim::EventKind::LiftOff, foot, b.before, t});
    for (int foot : b.touch_down) out.push_back({sim::EventKind::TouchDown, foot, b.before, t});
  }
  return out;
}

/// Where the foot of the touch-down simulated[i], due at the plan's `planned_time`, lands: a foot
/// can re-touch the ground just after its lift-off and leave it again (chatter, within a
/// millisecond) before the landing the plan has. Along the foot's own events from i (touch-down,
/// lift-off, touch-down, ...), the touch-down nearest the planned time; i when none is nearer. A
/// bounce after the landing stays a bounce: the landing is the nearer.
std::size_t nearestLanding(const std::vector<sim::Event>& simulated, std::size_t i,
                           double planned_time) {
  const int foot = simulated[i].foot;
  const auto distance = [&](std::size_t j) { return std::abs(simulated[j].time - planned_time); };
  std::size_t best = i;
  bool lifted = false;
  for (std::size_t j = i + 1; j < simulated.size(); ++j) {
    const sim::Event& e = simulated[j];
    if (e.foot != foot || (!isLiftOff(e.kind) && e.kind != sim::EventKind::TouchDown)) continue;
    if (isLiftOff(e.kind) == lifted) break;  // not the alternation of one foot's contact
    lifted = isLiftOff(e.kind);
    if (lifted) continue;
    // Times ascend: past a touch-down no nearer than the best, every later one is farther.
    if (!(distance(j) < distance(best))) break;
    best = j;
  }
  return best;
}

std::string retouchText(const Model& model, const sim::Event& retouch, double landing,
                        double planned_landing) {
  return fmt::format(
      "at t = {:.4f} s foot '{}' re-touches the ground and leaves it again, a contact the plan "
      "does not have, before its landing at t = {:.4f} s (planned {:.4f} s)",
      retouch.time, footName(model, retouch.foot), landing, planned_landing);
}

}  // namespace

EventMatch matchSequenceEvents(const Model& model, const std::vector<ContactPhase>& phases,
                               const std::vector<double>& durations,
                               const std::vector<sim::Event>& simulated) {
  EventMatch out;
  out.events = plannedEvents(phases, durations);
  const std::size_t planned = out.events.size();
  std::size_t group = 0;  // first planned event of the boundary being matched
  bool matching = true;   // until the first departure from the plan's order
  // A premature re-touch's touch-down and lift-off, seen from its touch-down (nearestLanding).
  std::vector<bool> retouch(simulated.size(), false);
  const auto extra = [&](sim::EventKind kind, const sim::Event& e) {
    out.events.push_back({kind, e.foot, -1, std::numeric_limits<double>::quiet_NaN(), e.time});
  };
  for (std::size_t index = 0; index < simulated.size(); ++index) {
    const sim::Event& e = simulated[index];
    if (!isLiftOff(e.kind) && e.kind != sim::EventKind::TouchDown) continue;
    const sim::EventKind kind = isLiftOff(e.kind) ? sim::EventKind::LiftOff : e.kind;
    if (retouch[index]) {
      extra(kind, e);
      continue;
    }
    // An event of the current boundary not yet seen matches, in any order within it; all else
    // (an event of a later boundary, one the plan does not have) departs from the plan's order.
    std::size_t match = planned;
    if (matching)
      for (std::size_t i = group;
           i < planned && out.events[i].boundary == out.events[group].boundary; ++i)
        if (out.events[i].kind == kind && out.events[i].foot == e.foot &&
            std::isnan(out.events[i].simulated_time)) {
          match = i;
          break;
        }
    if (match != planned && kind == sim::EventKind::TouchDown) {
      // A re-touch before the landing is a contact the plan does not have, reported as one;
      // the landing it precedes is the plan's, so the landing check measures that one.
      const std::size_t landing = nearestLanding(simulated, index, out.events[match].planned_time);
      if (landing != index) {
        if (out.mismatch.empty())
          out.mismatch =
              retouchText(model, e, simulated[landing].time, out.events[match].planned_time);
        for (std::size_t j = index; j < landing; ++j) retouch[j] = simulated[j].foot == e.foot;
        extra(kind, e);
        continue;
      }
    }
    if (match == planned) {
      if (out.mismatch.empty())
        out.mismatch =
            fmt::format("at t = {:.4f} s the simulation has a {}, where the plan has {}", e.time,
                        eventText(model, kind, e.foot),
                        group < planned ? fmt::format("the {} at t = {:.4f} s",
                                                      eventText(model, out.events[group].kind,
                                                                out.events[group].foot),
                                                      out.events[group].planned_time)
                                        : std::string("no more events"));
      matching = false;
      extra(kind, e);
      continue;
    }
    out.events[match].simulated_time = e.time;
    // The boundary is complete: the next one's events are due.
    while (group < planned && !std::isnan(out.events[group].simulated_time)) ++group;
  }
  if (out.mismatch.empty() && group < planned)
    out.mismatch = fmt::format("the plan's {} at t = {:.4f} s does not happen in the simulation",
                               eventText(model, out.events[group].kind, out.events[group].foot),
                               out.events[group].planned_time);
  out.order_matches = out.mismatch.empty();
  return out;
}

VerificationVerdict judgeSequenceRun(const SequenceRun& run, const SequenceTolerances& tol) {
  VerificationVerdict out;
  out.status = VerificationStatus::Contradicted;
  const sim::SimulationResult& s = run.simulation;
  if (!s.ok()) {
    out.reason = s.status == sim::SimulationStatus::Slipped
                     ? "slip: " + s.message
                     : fmt::format("simulation {}: {}", sim::toString(s.status), s.message);
    return out;
  }
  if (!run.events.order_matches) {
    out.reason = "contact order: " + run.events.mismatch;
    return out;
  }
  for (const LandingCheck& l : run.landings) {
    if (!(l.error <= tol.landing)) {
      out.reason = fmt::format(
          "landing: foot {} touches down {:.4f} m from the plan's point (tolerance {:.3f} m)",
          l.foot, l.error, tol.landing);
      return out;
    }
    if (std::isfinite(l.planned_pitch) && !(l.rotation_error_deg <= tol.rotation_deg)) {
      out.reason =
          fmt::format("rotation: the body pitch at touch-down is {:.2f} deg from the plan's "
                      "(tolerance {:.1f} deg)",
                      l.rotation_error_deg, tol.rotation_deg);
      return out;
    }
  }
  if (!run.slips.empty()) {
    out.reason = fmt::format("slip: foot {} at t = {:.4f} s", run.slips.front().foot,
                             run.slips.front().time);
    return out;
  }
  const FinalStance& f = run.final_stance;
  if (f.checked && !f.holds(tol.rest_speed)) {
    out.reason =
        !f.feet_on_ground ? std::string("final stance: the feet do not stay on the ground")
        : !(f.max_speed <= tol.rest_speed)
            ? fmt::format("final stance: not at rest, |q'| up to {:.4f} (tolerance {:.3f})",
                          f.max_speed, tol.rest_speed)
            : std::string("final stance: the motors cannot give the holding torque");
    return out;
  }
  out.status = VerificationStatus::Verified;
  return out;
}

std::string describe(const SequenceRun& run) {
  std::ostringstream out;
  out << run.name << ": " << toString(run.verdict.status);
  if (!run.verdict.reason.empty()) out << " (" << run.verdict.reason << ")";
  out << "\n";
  for (const MatchedEvent& e : run.events.events)
    out << fmt::format("  {} foot {} boundary {}: planned {:.4f} s, simulated {:.4f} s\n",
                       isLiftOff(e.kind) ? "lift-off  " : "touch-down", e.foot, e.boundary,
                       e.planned_time, e.simulated_time);
  for (const LandingCheck& l : run.landings)
    out << fmt::format(
        "  landing foot {} boundary {}: ({:.4f}, {:.4f}) m vs planned ({:.4f}, {:.4f}) m, "
        "error {:.4f} m, pitch error {:.3f} deg\n",
        l.foot, l.boundary, l.simulated_point.x(), l.simulated_point.y(), l.planned_point.x(),
        l.planned_point.y(), l.error, l.rotation_error_deg);
  for (const sim::Event& e : run.slips)
    out << fmt::format("  slip foot {} at {:.4f} s: {}\n", e.foot, e.time, e.detail);
  if (run.final_stance.checked)
    out << fmt::format("  final stance: feet {}, max |q'| {:.2e}, torque {}\n",
                       run.final_stance.feet_on_ground ? "down" : "not down",
                       run.final_stance.max_speed,
                       run.final_stance.torque_within_motors ? "within the motors" : "clamped");
  out << fmt::format("  body apex {:.4f} m (planned {:.4f} m)\n", run.body_apex,
                     run.planned_body_apex);
  return out.str();
}

}  // namespace jumpopt::trajopt
