#pragma once
/// @file
/// The result files a report reads, as plain data: a simulation (simulation.json, written by
/// files::simulationJson()), a grid search (search.json + search.csv, `jumpopt search`), an
/// optimizer solution (solution.json, `jumpopt solve`) and a parameter sweep (sweep.csv,
/// `jumpopt sweep`). Each loader throws InputError naming the file, the field and what was
/// expected; a missing optional field reads as NaN (numbers) or empty.

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/files/search_files.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/model/model.hpp"

namespace jumpopt::report {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// simulation.json and search.json (+ search.csv) are read by their formats' readers in files/;
// the report's code names their types as before.
using files::SearchData;
using files::SearchPoint;
using files::SimulationData;
using files::SimulationEvent;
using files::SimulationPhase;

/// solution.json (format "jumpopt-solution", version 1), the optimizer's result.
struct SolutionData {
  struct MotorLimits {
    double tau_peak = kNaN;   ///< joint-side peak torque [N m]
    double omega_c = kNaN;    ///< joint-side corner speed [rad/s]
    double omega_max = kNaN;  ///< joint-side no-load speed [rad/s]
    MotorBraking braking = MotorBraking::CurrentLimit;  ///< the simulated motor's
  };
  std::filesystem::path file;
  std::string robot;
  std::string status, message, objective_name;
  int iterations = -1;
  double solve_time_s = kNaN, objective = kNaN;
  double h_max_predicted = kNaN, h_max_simulated = kNaN, p = kNaN, z1 = kNaN, T = kNaN;
  std::vector<std::string> coordinates, actuators, constraint_rows;
  std::vector<double> t;
  std::map<std::string, std::vector<double>> q, qd, tau, force;
  std::map<std::string, MotorLimits> motors;
  /// motor_envelope: robot, the NLP's motor rows by each motor's braking (else eq. 17; see
  /// trajopt::MotorEnvelope).
  bool robot_motor_envelope = false;
};

/// sweep.csv: `# parameter: NAME`, then a header
/// value,status,objective,energy,eta,T,iterations,time_s,simulated_apex and one row per value.
struct SweepData {
  struct Row {
    double value = kNaN;
    std::string status;
    double objective = kNaN, energy = kNaN, eta = kNaN, T = kNaN;
    int iterations = -1;
    double time_s = kNaN, simulated_apex = kNaN;
    bool solved() const { return status == "solved"; }
  };
  std::filesystem::path file;
  std::string parameter;  ///< "goal_height", ...; "value" if the comment line is missing
  std::vector<Row> rows;
};

inline SimulationData loadSimulation(const std::filesystem::path& file) {
  return files::readSimulationJson(file);
}
/// Reads the CSVs named in it too.
inline SearchData loadSearch(const std::filesystem::path& file) {
  return files::readSearchJson(file);
}
SolutionData loadSolution(const std::filesystem::path& file);
SweepData loadSweep(const std::filesystem::path& file);

/// What a result folder holds, loaded. Files that are absent stay empty.
struct ResultFolder {
  std::filesystem::path dir;
  std::optional<SimulationData> simulation;
  std::optional<SearchData> search;
  std::optional<SolutionData> solution;
  std::optional<SweepData> sweep;
  bool empty() const { return !simulation && !search && !solution && !sweep; }
};

/// Loads every known result file in `dir`; throws InputError if `dir` is not a directory.
ResultFolder loadResultFolder(const std::filesystem::path& dir);

}  // namespace jumpopt::report
