#pragma once
/// @file
/// The files of a design study (study/design_study.hpp): study.csv, one row per finished point,
/// and study_summary.json, the counts, the best design and the Pareto front. study.csv has its
/// reader next to its writer; the Pareto front of two columns is marked in its `pareto` column.
#include <filesystem>
#include <string>
#include <vector>

#include "jumpopt/files/format.hpp"
#include "jumpopt/files/sweep_files.hpp"

namespace jumpopt::files {

inline constexpr Format kStudyCsv{"jumpopt-study", 1};
inline constexpr Format kStudySummaryJson{"jumpopt-study-summary", 1};

/// A point's starts (a multistart where the task has `starts` > 1): how far apart their optima
/// are. Over the starts that converged; NaN where none did.
struct StartSpread {
  int starts = 0;     ///< solved from (0: not solved, an invalid point)
  int converged = 0;  ///< of them, the solver succeeded
  double objective_min = kSweepNaN, objective_max = kSweepNaN;
  double apex_min = kSweepNaN, apex_max = kSweepNaN;  ///< the NLP's predicted apex [m]
};

/// One point of a study: its parameters and what sweep.csv records of a point.
struct StudyRow {
  std::vector<double> values;  ///< by StudyTable::parameters
  /// The solve's outcome (point.index: the point's 0-based place in the run order; point.value
  /// is unused, NaN).
  SweepRow point;
  /// "verified", "contradicted" or "not run" (trajopt::toString(VerificationStatus)).
  std::string verification = "not run";
  StartSpread spread;
  bool pareto = false;  ///< on the Pareto front of StudyTable::pareto
};

/// study.csv (format kStudyCsv): the format line; comment lines `# kind: grid|sample|list`,
/// `# task: FINGERPRINT`, `# points: COUNT`, `# pareto: COL:max|min,COL:max|min` (empty: none);
/// the header index, one column per parameter, status, verification, objective, energy, eta, T,
/// predicted_apex, simulated_apex, simulated_energy, iterations, time_s, starts,
/// starts_converged, objective_min, objective_max, apex_min, apex_max, pareto (0 or 1), start,
/// message; one row per finished point, sorted by index. Numbers in their shortest round-trip
/// form, NaN as "nan".
struct StudyTable {
  std::string kind;  ///< study::toString(StudyKind)
  std::vector<std::string> parameters;
  std::string task_fingerprint;
  int points = 0;  ///< of the whole study
  std::string pareto;
  std::vector<StudyRow> rows;
};
std::string studyCsvText(const StudyTable& table);
/// Throws InputError naming the file, the line and the column.
StudyTable parseStudyCsv(const std::string& text, const std::string& file_label);
StudyTable readStudyCsv(const std::filesystem::path& file);

/// The number in column `name` of a row (a parameter or a numeric column of study.csv); NaN if
/// the table has no such column.
double studyColumn(const StudyTable& table, const StudyRow& row, const std::string& name);

/// Two columns and their directions: "COL1:max,COL2:min".
struct ParetoSpec {
  std::string first, second;
  bool first_max = true, second_max = true;
  bool empty() const { return first.empty(); }
  std::string text() const;
};
/// Parses the text, checking the columns against the table's (InputError naming `--pareto`,
/// listing the numeric columns). An empty text is an empty spec.
ParetoSpec parseParetoSpec(const std::string& text, const StudyTable& table);

/// Marks the rows on the front: solved rows with finite values in both columns that no other
/// such row dominates (as good in both, better in one). Clears every mark for an empty spec.
void markPareto(StudyTable& table, const ParetoSpec& spec);

/// Joins shard tables of one study: the kind, parameters, task fingerprint and point count must
/// match (InputError naming `labels[i]`); a point in two tables must have the same values and
/// status. Rows sorted by index.
StudyTable mergeStudyTables(const std::vector<StudyTable>& tables,
                            const std::vector<std::string>& labels);

/// study_summary.json (format kStudySummaryJson): counts, the failed points, the best design
/// (the solved point of least objective: the value `jumpopt solve` minimizes), the point of the
/// highest simulated apex, the least η, and the Pareto front's indices.
std::string studySummaryJsonText(const StudyTable& table, const std::filesystem::path& csv);

/// The index into table.rows of the solved row of least objective; -1 without one.
int bestStudyRow(const StudyTable& table);

}  // namespace jumpopt::files
