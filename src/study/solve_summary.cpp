#include "jumpopt/study/solve_summary.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "jumpopt/files/solution_files.hpp"
#include "jumpopt/trajopt/verification_verdict.hpp"

namespace jumpopt::study {

namespace {

using Lines = std::vector<SummaryLine>;

void addSolverLines(const trajopt::JumpTask& task, const trajopt::JumpSolution& s, Lines& out) {
  out.push_back(
      {"task", fmt::format("{} ({} knots, order {}, {}, {} variables, {} equalities)", task.name,
                           task.knots, task.order,
                           task.scheme == trajopt::Scheme::HermiteSimpson ? "Hermite-Simpson"
                                                                          : "trapezoidal",
                           s.counts.variables, s.counts.equalities)});
  out.push_back({"status", fmt::format("{} ({}), {} iterations, {:.1f} ms",
                                       files::statusWord(s.result), s.result.solver_status,
                                       s.result.iterations, 1e3 * s.result.wall_time)});
  if (!s.result.message.empty() && !s.result.success())
    out.push_back({"message", s.result.message});
  out.push_back({"objective", fmt::format("{:.6f}", s.result.objective)});
  out.push_back(
      {"h_max", fmt::format("{:.4f} m predicted ({})", s.predicted_apex,
                            task.height_metric == trajopt::HeightMetric::Body ? "body, eq. 11"
                                                                              : "CoM, eq. 10")});
}

void addDesignLines(const trajopt::JumpTask& task, const trajopt::JumpTrajectory& t, Lines& out) {
  const int iz = task.model.bodyIndex(BodyAxis::Z);
  for (std::size_t f = 0; f < t.foot_x.size(); ++f)
    out.push_back({"p", fmt::format("{:.2f} cm ({})", 100 * t.foot_x[f],
                                    task.model.feet[task.stance_feet[f]].name)});
  if (iz >= 0) out.push_back({"z[1]", fmt::format("{:.2f} cm", 100 * t.q(iz, 0))});
  out.push_back({"T", fmt::format("{:.1f} ms", 1e3 * t.duration)});
  for (std::size_t a = 0; a < task.gear_ratio.size() && a < t.gear_ratio.size(); ++a)
    out.push_back({"gamma", fmt::format("{:.3f} ({}{})", t.gear_ratio[a],
                                        task.model.joints[task.model.actuatedJoints()[a]].name,
                                        task.gear_ratio[a].free ? ", optimized" : "")});
  for (std::size_t i = 0; i < task.link_lengths.size() && i < t.link_length.size(); ++i)
    out.push_back(
        {"l", fmt::format("{:.2f} cm ({}{})", 100 * t.link_length[i], task.link_lengths[i].link,
                          task.link_lengths[i].length.free ? ", optimized" : "")});
}

void addEnergyLines(const trajopt::JumpTask& task, const trajopt::JumpTrajectory& t, Lines& out) {
  const int iz = task.model.bodyIndex(BodyAxis::Z);
  out.push_back(
      {"energy", fmt::format("{:.4f} J (eq. 13, |tau thetadot| on the knots)", t.energy)});
  if (!t.gait && iz >= 0 && task.objective.cost_of_transport != 0.0) {
    const double apex =
        task.height_metric == trajopt::HeightMetric::Body ? t.body_apex : t.com_apex;
    const double rise = apex - t.q(iz, 0);
    out.push_back(
        {"eta", fmt::format("{:.4f} (eq. 29, E / (m g (h_max - z[1])))",
                            t.energy / (task.model.totalMass() * task.model.gravity * rise))});
  }
  if (t.gait) {
    const auto& g = *t.gait;
    out.push_back(
        {"gait",
         fmt::format("flight {:.1f} ms, step {:.2f} cm, foot clearance {:.2f} cm, eta {:.4f} "
                     "(eq. 38)",
                     1e3 * g.flight_time, 100 * g.step_length, 100 * g.foot_clearance,
                     g.cost_of_transport)});
  }
}

/// The simulation's verdict on the plan: confirmed within the tolerances, or what contradicts it.
std::string verdictText(const trajopt::Verification& v) {
  if (!v.contradicted())
    return fmt::format("{} (the simulation confirms h_max within {:.0f} %)", toString(v.status),
                       100 * trajopt::kApexTolerance);
  return fmt::format("{}: {}", toString(v.status), v.reason);
}

void addStartsAndVerification(const trajopt::JumpSolution& s, Lines& out) {
  if (s.starts.size() > 1) {
    int reached = 0;
    for (const auto& st : s.starts)
      if (std::abs(st.objective - s.result.objective) <= 1e-4 * std::abs(s.result.objective))
        ++reached;
    double lo = 1e300, hi = -1e300;
    for (const auto& st : s.starts) lo = std::min(lo, st.apex), hi = std::max(hi, st.apex);
    out.push_back(
        {"starts", fmt::format("{}: best is start {}, {} reach it; h_max spread {:.4f}–{:.4f} m",
                               s.starts.size(), s.best_start, reached, lo, hi)});
  }
  if (s.verification.ran) {
    const auto& v = s.verification;
    out.push_back({"simulated",
                   fmt::format("{:.4f} m from the simulated take-off ({:+.2f} % predicted vs "
                               "simulated), stance {:.1f} ms, flight apex {:.4f} m ({})",
                               v.simulated_apex, 100 * v.relative_error(), 1e3 * v.simulated_stance,
                               v.simulated_flight_apex, sim::toString(v.simulation.status))});
    out.push_back({"verdict", verdictText(v)});
  }
}

/// The gait check: the periodicity of one cycle, then each body mass's runs.
void addGaitLines(const GaitCheck& check, Lines& out) {
  const sim::CycleError& cycle = check.one_cycle;
  out.push_back(
      {"periodic", fmt::format("one cycle from the planned post-impact state returns within {:.2g} "
                               "m/rad, {:.2g} m/s or rad/s, step {:.2g} m{}",
                               cycle.max_position_error, cycle.max_velocity_error, cycle.step_error,
                               cycle.completed ? "" : " (" + cycle.message + ")")});
  for (const GaitMassRun& run : check.runs) {
    const auto& c = run.closed_loop;
    const auto& o = run.open_loop;
    out.push_back(
        {"gait sim", fmt::format("body mass x{:.2f}: closed loop {} of {} jumps ({}), open loop {} "
                                 "({}: {})",
                                 run.body_mass_scale, c.jumps_completed, check.jumps, c.stop_reason,
                                 o.jumps_completed, o.stop_reason, o.message)});
    if (&run == &check.runs.front())
      out.push_back(
          {"", fmt::format("eta simulated {:.4f} (open loop {:.4f}) against {:.4f} planned",
                           c.cost_of_transport_simulated, o.cost_of_transport_simulated,
                           check.planned_cost_of_transport)});
  }
}

}  // namespace

std::vector<SummaryLine> summaryLines(const TaskFile& file, const VerifiedSolve& solve) {
  const trajopt::JumpTask& task = file.task;
  const trajopt::JumpSolution& s = solve.solution;
  Lines out;
  addSolverLines(task, s, out);
  addDesignLines(task, s.trajectory, out);
  addEnergyLines(task, s.trajectory, out);
  addStartsAndVerification(s, out);
  if (solve.gait) addGaitLines(*solve.gait, out);
  for (const std::string& w : s.warnings) out.push_back({"warning", w});
  return out;
}

}  // namespace jumpopt::study
