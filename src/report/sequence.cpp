// A sequence's plan in the report: as a solution for the figures, as bands, as a table.
#include "jumpopt/report/sequence.hpp"

#include <fmt/format.h>

#include "summary_cells.hpp"

namespace jumpopt::report {

using summary_detail::fmtOr;
using summary_detail::ms;

SolutionData sequenceAsSolution(const files::SequenceData& s) {
  SolutionData out;
  out.file = s.file;
  out.robot = s.robot;
  out.task = s.task;
  out.status = s.status;
  out.message = s.message;
  out.solver_status = s.solver_status;
  out.objective_name = s.objective_name;
  out.verification_status = s.verification_status;
  out.verification_reason = s.verification_reason;
  out.iterations = s.iterations;
  out.solve_time_s = s.solve_time_s;
  out.objective = s.objective;
  out.energy = s.energy_J;
  out.coordinates = s.coordinates;
  out.actuators = s.actuators;
  out.t = s.t;
  out.q = s.q;
  out.qd = s.qd;
  out.tau = s.tau;
  return out;
}

std::optional<SolutionData> sequencePlanOf(const ResultFolder& folder) {
  if (folder.solution || !folder.sequence) return std::nullopt;
  return sequenceAsSolution(*folder.sequence);
}

namespace {

std::string feetText(const files::SequencePhaseData& p) {
  if (p.isFlight()) return "flight";
  std::string out;
  for (const std::string& foot : p.contacts) out += (out.empty() ? "" : ", ") + foot;
  return out;
}

}  // namespace

std::vector<PhaseInterval> sequencePhaseIntervals(const files::SequenceData& s) {
  std::vector<PhaseInterval> out;
  for (const files::SequencePhaseData& p : s.phases) {
    const std::string kind = p.isFlight() ? "flight" : "stance";
    const std::string label = p.name == kind ? kind : p.name + " (" + feetText(p) + ")";
    out.push_back({p.start_s, p.start_s + p.duration_s, kind, label});
  }
  return out;
}

SummaryTable sequenceTable(const files::SequenceData& s) {
  SummaryTable t;
  t.caption = (s.task.empty() ? std::string("Task") : "Task '" + s.task + "'") + ": sequence of " +
              std::to_string(s.phases.size()) + " phases, optimizing " +
              (s.objective_name.empty() ? std::string("(not recorded)") : s.objective_name) + ".";
  t.columns = {"result",    "status", "objective",  "distance", "flight time",
               "body apex", "energy", "iterations", "time",     "starts converged"};
  const std::string starts = s.converged_starts >= 0
                                 ? fmt::format("{} of {}", s.converged_starts, s.starts.size())
                                 : std::string("—");
  t.rows.push_back({"planned sequence (NLP)", s.status, fmtOr(s.objective, "{:.6g}"),
                    fmtOr(s.distance_m, "{:.4f}", " m"), ms(s.flight_time_s),
                    fmtOr(s.apex_m, "{:.4f}", " m"), fmtOr(s.energy_J, "{:.3f}", " J"),
                    s.iterations >= 0 ? std::to_string(s.iterations) : "—",
                    fmtOr(s.solve_time_s, "{:.3g}", " s"), starts});
  for (std::size_t p = 0; p < s.phases.size(); ++p) {
    const files::SequencePhaseData& phase = s.phases[p];
    t.rows.push_back({fmt::format("phase {}: {}", p + 1, phase.name), feetText(phase),
                      "from " + ms(phase.start_s), ms(phase.duration_s),
                      std::to_string(phase.knots) + " knots", "", "", "", "", ""});
  }
  t.legend = "Distance: the body's x at the last knot minus at the first. Body apex: its highest "
             "z at the knots. Energy: the integral of |tau thetadot| over the knots (eq. 13). "
             "Simulator's verdict: " +
             (s.verification_status.empty() ? std::string("not recorded") : s.verification_status) +
             (s.verification_reason.empty() ? "" : " (" + s.verification_reason + ")") + ".";
  return t;
}

}  // namespace jumpopt::report
