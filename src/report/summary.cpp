// The summary tables: a solution's by its task kind (what it optimized, and how well, planned
// against simulated), a simulation's alone, a grid search's, a sweep's and a design study's.

#include "jumpopt/report/summary.hpp"

#include <cmath>

#include <fmt/format.h>

#include "jumpopt/io/escape.hpp"
#include "jumpopt/report/drawing.hpp"
#include "jumpopt/report/sequence.hpp"
#include "summary_cells.hpp"

namespace jumpopt::report {

using namespace summary_detail;

const char* toString(TaskKind kind) {
  switch (kind) {
    case TaskKind::MaxHeight:
      return "maximum height";
    case TaskKind::MinEnergy:
      return "least energy";
    case TaskKind::CostOfTransport:
      return "least cost of transport";
    case TaskKind::Gait:
      return "gait";
    case TaskKind::Design:
      return "design";
    case TaskKind::Feasibility:
      return "feasibility";
  }
  return "";
}

TaskKind taskKind(const SolutionData& s) {
  if (s.isGait()) return TaskKind::Gait;
  for (const auto* design : {&s.gear_ratio, &s.link_lengths})
    for (const auto& [name, value] : *design)
      if (value.free) return TaskKind::Design;
  const std::string& name = s.objective_name;
  if (name.rfind("0 (feasibility", 0) == 0) return TaskKind::Feasibility;
  // The leading term decides: the one named first (files::objectiveName()'s order).
  const std::pair<const char*, TaskKind> terms[] = {{"apex", TaskKind::MaxHeight},
                                                    {"cost of transport",
                                                     TaskKind::CostOfTransport},
                                                    {"energy", TaskKind::MinEnergy}};
  std::size_t first = std::string::npos;
  TaskKind kind = TaskKind::MaxHeight;  // a file that names no objective: the paper's jump
  for (const auto& [word, term] : terms) {
    const std::size_t at = name.find(word);
    if (at < first) first = at, kind = term;
  }
  return kind;
}

std::string defaultObjectiveName(TaskKind kind) {
  switch (kind) {
    case TaskKind::MaxHeight:
    case TaskKind::Design:
      return "-(body apex), eq. (11)";
    case TaskKind::MinEnergy:
      return "mechanical energy [J], eq. (13)";
    case TaskKind::CostOfTransport:
      return "cost of transport, eq. (29)";
    case TaskKind::Gait:
      return "cost of transport, eq. (38)";
    case TaskKind::Feasibility:
      return "0 (feasibility only)";
  }
  return "";
}

namespace {

SummaryTable searchTable(const SearchData& s) {
  SummaryTable t;
  t.caption = "Global search: the maximum-torque jump over a grid of (p, z[1]), refined.";
  t.columns = {"result", "status", "objective", "h_max", "T (stance)",
               "p",      "z[1]",   "evaluated", "time"};
  t.rows.push_back(
      {"global search (grid + refinement)",
       fmt::format("{} of {} points feasible", s.feasible, s.points.size()),
       "h_max, " + std::string(s.metric == "body" ? "body (eq. 11)" : "CoM (eq. 10)"),
       fmtOr(s.height(s.refined), "{:.4f}", " m"), ms(s.refined.take_off_time), cm(s.refined.p),
       cm(s.refined.z1), std::to_string(s.points.size()) + " simulations",
       fmtOr(s.grid_seconds + (std::isfinite(s.refine_seconds) ? s.refine_seconds : 0.0), "{:.2f}",
             " s")});
  return t;
}

SummaryTable sweepTable(const SweepData& s) {
  SummaryTable t;
  t.caption = "Sweep of " + s.parameter + ": one solve per value; the row is the least η.";
  t.columns = {"result",     "status",     "objective", "h_max simulated",
               "T (stance)", "iterations", "time"};
  int solved = 0;
  const files::SweepRow* best = nullptr;
  for (const auto& r : s.rows) {
    solved += r.solved();
    if (r.solved() && std::isfinite(r.eta) && (!best || r.eta < best->eta)) best = &r;
  }
  t.rows.push_back(
      {"sweep of " + s.parameter, fmt::format("{} of {} solved", solved, s.rows.size()),
       best ? fmt::format("min η = {:.4g} at {} = {:.4g}", best->eta, s.parameter, best->value)
            : "—",
       best ? fmtOr(best->simulated_apex, "{:.4f}", " m") : "—", best ? ms(best->T) : "—",
       best && best->iterations >= 0 ? std::to_string(best->iterations) : "—",
       best ? fmtOr(best->time_s, "{:.3g}", " s") : "—"});
  return t;
}

/// A design study's table: its size and its best design (figures_design_study.cpp draws it).
SummaryTable studyTable(const files::StudyTable& s) {
  SummaryTable t;
  t.caption = "Design study (" + s.kind + "): one solve per point; the row is the best design.";
  t.columns = {"result",          "status",     "objective",  "h_max predicted",
               "h_max simulated", "T (stance)", "iterations", "time"};
  int solved = 0;
  for (const auto& r : s.rows) solved += r.point.solved();
  const int b = files::bestStudyRow(s);
  const files::StudyRow* best = b >= 0 ? &s.rows[b] : nullptr;
  std::string at;
  for (std::size_t p = 0; best && p < s.parameters.size(); ++p)
    at += fmt::format("{}{} = {:.4g}", p ? ", " : "", s.parameters[p], best->values[p]);
  t.rows.push_back(
      {"design study (" + s.kind + ")", fmt::format("{} of {} solved", solved, s.rows.size()),
       best ? fmt::format("{:.6g} at {}", best->point.objective, at) : "—",
       best ? fmtOr(best->point.predicted_apex, "{:.4f}", " m") : "—",
       best ? fmtOr(best->point.simulated_apex, "{:.4f}", " m") : "—",
       best ? ms(best->point.T) : "—",
       best && best->point.iterations >= 0 ? std::to_string(best->point.iterations) : "—",
       best ? fmtOr(best->point.time_s, "{:.3g}", " s") : "—"});
  return t;
}

}  // namespace

std::vector<SummaryTable> summaryTables(const ResultFolder& folder, const Model* model) {
  std::vector<SummaryTable> tables;
  const SimulationData* sim = folder.simulation ? &*folder.simulation : nullptr;
  if (folder.sequence) tables.push_back(sequenceTable(*folder.sequence));
  if (folder.solution)
    tables.push_back(solutionTable(*folder.solution, sim, model));
  else if (sim && !folder.sequence)
    tables.push_back(simulationTable(*sim, model));
  if (folder.search) tables.push_back(searchTable(*folder.search));
  if (folder.sweep) tables.push_back(sweepTable(*folder.sweep));
  if (folder.study) tables.push_back(studyTable(*folder.study));
  return tables;
}

std::string SummaryCell::text() const {
  std::string out;
  for (const std::string& line : lines) out += (out.empty() ? "" : "\n") + line;
  return out;
}

std::string summaryTablesHtml(const std::vector<SummaryTable>& tables) {
  const auto cell = [](const SummaryCell& c) {
    std::string html;
    for (const std::string& line : c.lines)
      html += (html.empty() ? "" : "<br>") + io::htmlText(line);
    return html;
  };
  std::string html;
  for (const SummaryTable& t : tables) {
    html += "<p class=\"caption\">" + io::htmlText(t.caption) + "</p>\n";
    html += "<table class=\"summary\"><thead><tr>";
    for (const std::string& c : t.columns) html += "<th>" + io::htmlText(c) + "</th>";
    html += "</tr></thead><tbody>\n";
    for (const auto& row : t.rows) {
      html += "<tr>";
      for (std::size_t i = 0; i < row.size(); ++i)
        html += (i == 0 ? "<th>" : "<td>") + cell(row[i]) + (i == 0 ? "</th>" : "</td>");
      html += "</tr>\n";
    }
    html += "</tbody></table>\n";
    if (!t.legend.empty()) html += "<p class=\"legend\">" + io::htmlText(t.legend) + "</p>\n";
  }
  return html;
}

}  // namespace jumpopt::report
