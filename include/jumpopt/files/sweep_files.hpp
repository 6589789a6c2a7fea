#pragma once
/// @file
/// The sweep's files: sweep.csv (one row per finished point) and sweep_summary.json (counts,
/// failures, the least cost of transport), each with its reader next to its writer.
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace jumpopt::files {

inline constexpr double kSweepNaN = std::numeric_limits<double>::quiet_NaN();

/// One point of a sweep: what sweep.csv holds about it.
struct SweepRow {
  int index = -1;  ///< 0-based position in the unsharded run order
  double value = kSweepNaN;
  /// "solved", a SolveStatus name ("IterationLimit", "Infeasible", ...), "contradicted" when
  /// the solver succeeded but the open-loop simulation contradicts the plan (the reason is in
  /// `message`; trajopt/verification_verdict.hpp), or "invalid" when the parameter value or
  /// the task it made was rejected (InputError).
  std::string status;
  double objective = kSweepNaN;
  double energy = kSweepNaN;  ///< Ẽ, eq. (13) on the knots [J]
  double eta = kSweepNaN;     ///< η, eq. (29) [-]
  double T = kSweepNaN;       ///< stance duration [s]
  int iterations = -1;
  double time_s = kSweepNaN;  ///< wall time of the point, every solve it took included [s]
  double simulated_apex =
      kSweepNaN;  ///< the verification's apex (eq. 10 or 11 at its take-off) [m]
  double predicted_apex = kSweepNaN;    ///< the NLP's [m]
  double simulated_energy = kSweepNaN;  ///< ∫|τ θ̇| of the simulated stance [J]
  std::string start;                    ///< toString(SweepStart)
  std::string message;                  ///< why it failed (empty when solved)
  bool solved() const { return status == "solved"; }
};

/// sweep.csv (format kSweepCsv): its first line is csvFormatLine(kSweepCsv), then the comment
/// lines `# parameter: NAME`, `# task: FINGERPRINT` and `# points: COUNT`; the header
/// value,status,objective,energy,eta,T,iterations,time_s,simulated_apex,index,predicted_apex,
/// simulated_energy,start,message and one row per finished point, sorted by index. Numbers are
/// written in the shortest form that reads back to the same double; NaN as "nan".
struct SweepTable {
  std::string parameter;
  std::string task_fingerprint;  ///< identifies the task, the overrides and the values
  int points = 0;                ///< points of the whole (unsharded) sweep; 0 if unknown
  std::vector<SweepRow> rows;
};
std::string sweepCsvText(const SweepTable& table);
/// Throws InputError naming the file and line for anything it cannot read.
SweepTable parseSweepCsv(const std::string& text, const std::string& file_label);
SweepTable readSweepCsv(const std::filesystem::path& file);

/// The most efficient point: the solved row of least η, and a refined estimate from the parabola
/// through it and its two grid neighbours (when both are solved and the minimum is interior; the
/// vertex is kept inside the neighbours' interval). No re-solve: the parabola is exact to
/// O(step³) for a smooth η, and it costs nothing.
struct SweepMinimum {
  bool found = false;
  int index = -1;
  double value = kSweepNaN;  ///< grid point
  double eta = kSweepNaN;
  bool refined = false;  ///< false: at an end of the range or a neighbour failed
  double refined_value = kSweepNaN;
  double refined_eta = kSweepNaN;
  std::string note;
};
SweepMinimum findMinimumEta(const std::vector<SweepRow>& rows);

/// sweep_summary.json (format kSweepSummaryJson): what a person or a script wants to know of a
/// sweep without reading its rows.
struct SweepSummary {
  std::string parameter;
  std::string task_fingerprint;
  int points = 0;    ///< of the whole sweep
  int finished = 0;  ///< rows
  int solved = 0;
  int missing = 0;  ///< points without a row (an unfinished or sharded run)
  struct Failure {
    int index = -1;
    double value = kSweepNaN;
    std::string status, message;
  };
  std::vector<Failure> failed;
  /// Ẽ never decreasing with the value over the solved points; empty without energies.
  std::optional<bool> energy_increasing_in_value;
  /// max |Ẽ_sim − Ẽ| / |Ẽ| over the solved points; empty without energies.
  std::optional<double> energy_vs_simulation_max_relative_difference;
  /// The least η (trajopt::findMinimumEta): on the grid, and refined by a parabola.
  bool has_min_eta = false;
  int min_eta_index = -1;
  double min_eta_value = kSweepNaN, min_eta = kSweepNaN;
  bool min_eta_refined = false;
  double min_eta_refined_value = kSweepNaN, min_eta_refined_eta = kSweepNaN;
  std::string min_eta_note;  ///< how it was found, or why there is none
  std::string csv;           ///< the path of the sweep.csv it summarizes
};
/// The summary of a table (its least η by trajopt::findMinimumEta); `csv` is recorded.
SweepSummary summarizeSweep(const SweepTable& table, const std::filesystem::path& csv);
std::string sweepSummaryJsonText(const SweepSummary& summary);
/// Throws InputError naming the file and the field.
SweepSummary readSweepSummary(const std::filesystem::path& file);

}  // namespace jumpopt::files
