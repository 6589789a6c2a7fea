#pragma once
/// @file
/// Simulation results as files: the time history as CSV, and everything (units, status, phases,
/// take-off, apexes, energies, events and the history as arrays) as JSON.
///
/// # CSV
/// One header line of column names with units in brackets, then one row per history sample:
///   t [s], phase, q.<coordinate> [m | rad], qd.<coordinate> [m/s | rad/s],
///   tau.<actuated joint> [N m], <foot>.fx [N], <foot>.fz [N] (per foot, zero in the air),
///   guide.body.<x|z|alpha> [N | N m] (per guided body coordinate), guide.<foot>.rail.<x|z> [N]
///   (per foot rail, zero while the foot is in stance), kinetic [J], potential [J], total [J].
/// Coordinate names come from Model::coordinateNames(); `phase` is the index into the JSON's
/// `phases`. Numbers are written in the shortest form that reads back to the same double.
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
#include <string>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::files {

/// A history column: its name (e.g. "q.hip") and unit (e.g. "rad"; empty for `phase`).
struct Column {
  std::string name;
  std::string unit;
  /// "q.hip [rad]", or the bare name without a unit.
  std::string header() const { return unit.empty() ? name : name + " [" + unit + "]"; }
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

}  // namespace jumpopt::files
