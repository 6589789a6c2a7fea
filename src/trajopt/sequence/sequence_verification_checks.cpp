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

std::string eventText(const Model& model, sim::EventKind kind, int foot) {
  const std::string name = foot >= 0 && foot < static_cast<int>(model.feet.size())
                               ? model.feet[foot].name
                               : std::to_string(foot);
  return fmt::format("{} of foot '{}'", isLiftOff(kind) ? "lift-off" : "touch-down", name);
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

}  // namespace

EventMatch matchSequenceEvents(const Model& model, const std::vector<ContactPhase>& phases,
                               const std::vector<double>& durations,
                               const std::vector<sim::Event>& simulated) {
  EventMatch out;
  out.events = plannedEvents(phases, durations);
  const std::size_t planned = out.events.size();
  std::size_t group = 0;  // first planned event of the boundary being matched
  for (const sim::Event& e : simulated) {
    if (!isLiftOff(e.kind) && e.kind != sim::EventKind::TouchDown) continue;
    const sim::EventKind kind = isLiftOff(e.kind) ? sim::EventKind::LiftOff : e.kind;
    // An event of the current boundary not yet seen matches, in any order within it; all else
    // (an event of a later boundary, one the plan does not have) departs from the plan's order.
    std::size_t match = planned;
    if (out.mismatch.empty())
      for (std::size_t i = group;
           i < planned && out.events[i].boundary == out.events[group].boundary; ++i)
        if (out.events[i].kind == kind && out.events[i].foot == e.foot &&
            std::isnan(out.events[i].simulated_time)) {
          match = i;
          break;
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
      out.events.push_back({kind, e.foot, -1, std::numeric_limits<double>::quiet_NaN(), e.time});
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
