#pragma once
/// @file
/// Simulation results as files, each with its reader: the time history as CSV, and everything
/// (units, status, phases, take-off, apexes, energies, events and the history as arrays) as JSON.
///
/// # CSV (format "jumpopt-simulation-history", version 1)
/// The line csvFormatLine(kSimulationCsv), one header line of column names with units in
/// brackets, then one row per history sample:
///   t [s], phase, q.<coordinate> [m | rad], qd.<coordinate> [m/s | rad/s],
///   tau.<actuated joint> [N m], <foot>.fx [N], <foot>.fz [N] (per foot, zero in the air),
///   guide.body.<x|z|alpha> [N | N m] (per guided body coordinate), guide.<foot>.rail.<x|z> [N]
///   (per foot rail, zero while the foot is in stance), kinetic [J], potential [J], total [J].
/// Coordinate names come from Model::coordinateNames(); `phase` is the index into the JSON's
/// `phases`. Numbers are written in the shortest form that reads back to the same double (NaN as
/// "nan").
///
/// # JSON
/// An object with: `format` ("jumpopt-simulation"), `version` (1), `robot`, `units` (the unit of
/// every quantity key, and of every history column), `status`, `message`, `steps`,
/// `rhs_evaluations`, `coordinates`, `actuators`, `phases` (kind, stance feet, start and end
/// time, duration, start and end state, simulated apexes, motor energy ∫|τθ̇| dt and net work
/// ∫τθ̇ dt per actuator, guide friction work), `take_off` (null without one: time, state,
/// ballistic body and CoM apexes), `apex` (simulated body and CoM apexes over all flights,
/// ballistic apexes of the first take-off), `energy` (totals over the run), `events`, and
/// `history` (one array per CSV column, keyed by the column name without its unit). NaN (an
/// apex that did not happen) is written as null.

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::files {

/// A history column: its name (e.g. "q.hip") and unit (e.g. "rad"; empty for `phase`).
struct Column {
  std::string name;
  std::string unit;
};

/// The history columns of a model, in CSV order.
std::vector<Column> historyColumns(const Model& model);

/// The unit of a generalized coordinate: "m" for x and z, "rad" for alpha and joints.
std::string coordinateUnit(const Model& model, int index);

/// The stance phase that ended at the first take-off, or nullptr. Unlike
/// SimulationResult::firstStance() it also finds it when the run stopped at the take-off.
const sim::PhaseSummary* takeOffPhase(const sim::SimulationResult& result);

std::string simulationCsv(const Model& model, const sim::SimulationResult& result);
std::string simulationJson(const Model& model, const sim::SimulationResult& result);

/// Write the files atomically (writeFileAtomically()); throw std::runtime_error naming the path.
void writeSimulationCsv(const std::filesystem::path& path, const Model& model,
                        const sim::SimulationResult& result);
void writeSimulationJson(const std::filesystem::path& path, const Model& model,
                         const sim::SimulationResult& result);

/// A phase as simulation.json holds it.
struct SimulationPhase {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string kind;  ///< "stance" or "flight"
  double start_time = kNaN;
  double end_time = kNaN;
  std::vector<std::string> stance_feet;
  double body_apex_height = kNaN;
  double body_apex_time = kNaN;
  /// ∫|τθ̇|dt over the phase, summed over the actuators [J]; NaN when the file has none.
  double motor_energy = kNaN;
};

struct SimulationEvent {
  std::string kind;  ///< "take-off", "touch-down", ... (sim::toString(EventKind))
  double time = std::numeric_limits<double>::quiet_NaN();
};

/// What simulation.json holds, as read back; a missing optional field reads as NaN or empty.
struct SimulationData {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::filesystem::path file;
  std::string robot;
  std::string status, message;
  std::vector<std::string> coordinates, actuators;
  std::vector<SimulationPhase> phases;
  std::vector<SimulationEvent> events;
  double take_off_time = kNaN;        ///< first take-off [s]; NaN without one
  double ballistic_body_apex = kNaN;  ///< eq. (11) from the take-off state [m]
  double ballistic_com_apex = kNaN;   ///< eq. (10) [m]
  double body_apex = kNaN;            ///< simulated [m]
  double com_apex = kNaN;
  double vertical_guide_friction = kNaN;  ///< d_f [N]
  double ground_slope = kNaN;             ///< ground.slope [rad]
  std::optional<double> mu;               ///< ground friction coefficient, if the file records one
  std::map<std::string, double> motor_energy;  ///< ∫|τθ̇|dt per actuator [J]
  /// The history, one column per name as in the CSV without units ("t", "q.hip", "foot.fz").
  std::map<std::string, std::vector<double>> history;
  std::map<std::string, std::string> units;  ///< unit of each history column

  const std::vector<double>* column(const std::string& name) const;
  std::size_t samples() const;
  int stancePhaseCount() const;
};

/// Reads simulation.json. Throws InputError naming the file and the field: another format or
/// version, invalid JSON, a field of the wrong type, a history column missing or of the wrong
/// length.
SimulationData readSimulationJson(const std::filesystem::path& file);

/// simulation.csv as read back: its columns in order, and one array of values per column.
struct SimulationHistory {
  std::vector<Column> columns;
  std::vector<std::vector<double>> values;  ///< values[c][k]: column c at sample k
  /// The values of the column with this name (without its unit), or nullptr.
  const std::vector<double>* column(const std::string& name) const;
};

/// Reads simulation.csv. Throws InputError naming the file and the line: another format or
/// version (line 1), no header, a row of the wrong width, a field that is not a number.
SimulationHistory readSimulationCsv(const std::filesystem::path& file);

}  // namespace jumpopt::files
