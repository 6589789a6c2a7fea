#pragma once
// Shared by the summary tables (private to the report library): number cells with their units,
// and the tables of a solution (by its task kind) and of a simulation alone.

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "jumpopt/report/summary.hpp"

namespace jumpopt::report::summary_detail {

/// A number with its unit, or "—" when the file has none.
inline std::string fmtOr(double v, const char* format_spec, const char* unit = "") {
  if (!std::isfinite(v)) return "—";
  return fmt::format(fmt::runtime(format_spec), v) + unit;
}
inline std::string ms(double seconds) { return fmtOr(1e3 * seconds, "{:.1f}", " ms"); }
inline std::string cm(double metres) { return fmtOr(1e2 * metres, "{:.2f}", " cm"); }

/// The solution's NLP row and its simulation's row, with the columns of its task kind.
SummaryTable solutionTable(const SolutionData& sol, const SimulationData* sim, const Model* model);
/// A simulation without a solution (`jumpopt simulate`): its heights and its start.
SummaryTable simulationTable(const SimulationData& sim, const Model* model);

}  // namespace jumpopt::report::summary_detail
