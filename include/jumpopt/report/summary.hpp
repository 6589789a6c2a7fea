#pragma once
/// @file
/// The report's summary tables: what the task optimized, with the rows that say how well.
///
/// A solution's table has the columns of its task kind (taskKind()): a maximum-height jump shows
/// h_max, T, p and z[1]; a least-energy jump its energy; a cost-of-transport jump η of eq. (29);
/// a design its gear ratios and link lengths; a gait η of eq. (38), step length, speed, flight
/// time and landing error, planned (solution.json's `gait`) against simulated (the gait run in
/// simulation.json, measured by measureGaitCycles()). A grid search and a sweep have tables of
/// their own. Cells are plain text; summaryTablesHtml() escapes them.

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/report/results.hpp"

namespace jumpopt::report {

enum class TaskKind { MaxHeight, MinEnergy, CostOfTransport, Gait, Design, Feasibility };

/// "maximum height", "least energy", "least cost of transport", "gait", "design",
/// "feasibility".
const char* toString(TaskKind kind);

/// What a solution optimized: a gait if solution.json has a `gait` block, a design if it frees a
/// gear ratio or a link length, else the objective's leading term (summary.objective_name, as
/// files::objectiveName() writes it).
TaskKind taskKind(const SolutionData& solution);

/// The objective's name and equation for a kind, for a solution that records none.
std::string defaultObjectiveName(TaskKind kind);

/// A simulated multi-jump run, measured cycle by cycle from simulation.json's phases: a cycle's
/// landing is the start of a stance phase, its foot the stance's first foot.
struct GaitCycleMeasures {
  int cycles = 0;                  ///< steps measured (landings − 1)
  std::vector<double> landing_x;   ///< the stance foot's x at each landing [m]
  std::vector<double> steps;       ///< landing_x[k+1] − landing_x[k] [m] (signed)
  double mean_step = kNaN;         ///< [m] (signed)
  double speed = kNaN;             ///< (last − first landing x) / (their time difference) [m/s]
  double mean_flight_time = kNaN;  ///< of the flight phases between landings [s]
  double mean_stance_time = kNaN;  ///< [s]
  /// max_k | |steps[k]| − planned step |, the landing's distance from where the plan's step puts
  /// it from the previous foothold [m]; NaN without a planned step.
  double landing_error = kNaN;
  /// Eq. (38) of the first cycle: its stance's motor energy / (m g |step|), as the CLI's gait
  /// check reports it (the flight's PD work is not counted).
  double cost_of_transport = kNaN;
};

/// NaN fields where the run has fewer than two landings or the file lacks the data.
GaitCycleMeasures measureGaitCycles(const SimulationData& sim, const Model& model,
                                    double planned_step);

/// A table cell: its lines, each plain text (a line break inside a line is text, shown escaped
/// like every control character of a result file's text).
struct SummaryCell {
  std::vector<std::string> lines;
  SummaryCell() = default;
  SummaryCell(std::string line) : lines{std::move(line)} {}  // NOLINT: a one-line cell
  SummaryCell(const char* line) : lines{line} {}             // NOLINT
  SummaryCell(std::initializer_list<std::string> many) : lines(many) {}
  /// The lines joined by '\n' (for tests and logs).
  std::string text() const;
};

/// One table: a caption (what was optimized), column headers, rows of cells, and a legend below
/// it.
struct SummaryTable {
  std::string caption;
  std::vector<std::string> columns;
  std::vector<std::vector<SummaryCell>> rows;
  std::string legend;
};

/// The tables of a folder: the solution's (with its simulation) or the simulation's, then the
/// search's, the sweep's and the design study's. `model` (may be null) gives masses and foot positions.
std::vector<SummaryTable> summaryTables(const ResultFolder& folder, const Model* model);

/// The tables as HTML, every cell escaped (io::htmlText()).
std::string summaryTablesHtml(const std::vector<SummaryTable>& tables);

}  // namespace jumpopt::report
