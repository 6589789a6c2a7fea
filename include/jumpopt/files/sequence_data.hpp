#pragma once
/// @file
/// A solved contact sequence's result files as plain data, and their readers: sequence.json
/// (format kSequenceJson: the summary, the phases, the starts and the knots with their phase)
/// and sequence_knots.csv (kSequenceKnotsCsv: the knots as a table, a `phase` column beside t).
/// The writer is files/sequence_files.hpp (it needs the optimizer's types); these readers do
/// not, so the report reads sequences without the optimizer. docs/formats.md documents both.
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "jumpopt/files/csv_table.hpp"
#include "jumpopt/files/format.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/model/terrain.hpp"

namespace jumpopt::files {

/// The formats of a sequence's files (files/format.hpp says how they are named and checked).
inline constexpr Format kSequenceJson{"jumpopt-sequence", 1};
/// Version 2 added the feet's contact forces (the f_n. and f_t. columns).
inline constexpr Format kSequenceKnotsCsv{"jumpopt-sequence-knots", 2};
/// sequence_knots.csv's force columns: "f_n.<foot> [N]" and "f_t.<foot> [N]", a pair per foot.
inline constexpr const char* kNormalForceColumn = "f_n.";
inline constexpr const char* kTangentialForceColumn = "f_t.";

/// One phase of the solved sequence.
struct SequencePhaseData {
  std::string name;                   ///< its label (trajopt::phaseLabel)
  std::vector<std::string> contacts;  ///< the feet in contact by name; empty: a flight
  double start_s = kNoValue;          ///< [s]
  double duration_s = kNoValue;       ///< T_p [s]
  int knots = 0;                      ///< N_p
  bool isFlight() const { return contacts.empty(); }
};

/// One start of the multistart.
struct SequenceStartData {
  double flight_speed = kNoValue;  ///< its guess's [m/s]
  std::string status;              ///< "solved" or the SolveStatus name
  int iterations = -1;
  double time_s = kNoValue;  ///< [s]
  double objective = kNoValue;
  double constraint_violation = kNoValue;
};

/// sequence.json (format "jumpopt-sequence", version 1).
struct SequenceData {
  std::filesystem::path file;
  std::string robot, task;
  /// summary: "solved", "contradicted" or the SolveStatus name; the solver's words; what the
  /// objective is; the simulator's verdict ("not run" until the sequence's verification runs).
  std::string status, message, solver_status, objective_name;
  std::string verification_status, verification_reason;
  int iterations = -1, best_start = -1, converged_starts = -1;
  int variables = -1, constraints = -1;  ///< transcription: the NLP's size
  double solve_time_s = kNoValue, objective = kNoValue, constraint_violation = kNoValue;
  double distance_m = kNoValue, flight_time_s = kNoValue, apex_m = kNoValue;
  double energy_J = kNoValue;
  /// ground: the base ground's slope β [rad] and μ (infinity: no cone), the steps and the
  /// keep-out boxes the sequence ran on (a file without `ground` reads as flat ground).
  double slope_rad = 0.0;
  double mu = std::numeric_limits<double>::infinity();
  Terrain terrain;
  std::vector<SequencePhaseData> phases;
  std::vector<SequenceStartData> starts;
  std::vector<std::string> coordinates, actuators;
  /// knots: their times [s], their phase (an index into `phases`), q, q̇ by coordinate and τ by
  /// actuator, one value per knot.
  std::vector<double> t;
  std::vector<int> phase;
  std::map<std::string, std::vector<double>> q, qd, tau;
};

/// Throws InputError naming the file, the field and what was expected.
SequenceData readSequenceJson(const std::filesystem::path& file);

/// sequence_knots.csv: a header t [s], phase, q.<coordinate>, qd.<coordinate>, tau.<actuator>
/// [N m], f_n.<foot> [N], f_t.<foot> [N] and one row per knot. Throws InputError naming the
/// file, the line and the column; a force column without its pair, in another unit than N, or
/// holding an infinity is an error naming its column.
CsvTable readSequenceKnotsCsv(const std::filesystem::path& file);

}  // namespace jumpopt::files
