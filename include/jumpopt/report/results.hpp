#pragma once
/// @file
/// The result files a report reads, as plain data: a simulation (simulation.json, written by
/// files::simulationJson()), a grid search (search.json + search.csv, `jumpopt search`), an
/// optimizer solution (solution.json, `jumpopt solve`) and a parameter sweep (sweep.csv,
/// `jumpopt sweep`, read by files::readSweepCsv). Each loader throws InputError naming the file, the field and what was
/// expected; a missing optional field reads as NaN (numbers) or empty.

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/model/model.hpp"

namespace jumpopt::report {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SimulationPhase {
  std::string kind;  ///< "stance" or "flight"
  double start_time = kNaN;
  double end_time = kNaN;
  std::vector<std::string> stance_feet;
  double body_apex_height = kNaN;
  double body_apex_time = kNaN;
};

struct SimulationEvent {
  std::string kind;  ///< "take_off", "touch_down", ... (sim::toString(EventKind))
  double time = kNaN;
};

/// simulation.json (format "jumpopt-simulation", version 1).
struct SimulationData {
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
  std::optional<double> mu;  ///< ground friction coefficient, if the file records one
  std::map<std::string, double> motor_energy;  ///< ∫|τθ̇|dt per actuator [J]
  /// The history, one column per name as in the CSV without units ("t", "q.hip", "foot.fz").
  std::map<std::string, std::vector<double>> history;
  std::map<std::string, std::string> units;  ///< unit of each history column

  const std::vector<double>* column(const std::string& name) const;
  std::size_t samples() const;
  int stancePhaseCount() const;
};

/// One grid point of search.csv.
struct SearchPoint {
  double p = kNaN, z1 = kNaN;
  bool feasible = false;
  double h_com = kNaN, h_body = kNaN, take_off_time = kNaN;
};

/// search.json (format "jumpopt-search") and its search.csv.
struct SearchData {
  std::filesystem::path file;
  std::string robot;
  std::string metric;  ///< "com" (eq. 10) or "body" (eq. 11)
  double friction = kNaN;
  double grid_seconds = kNaN, refine_seconds = kNaN;
  int feasible = 0;
  SearchPoint best;     ///< best grid point
  SearchPoint refined;  ///< refined optimum
  std::vector<SearchPoint> points;
  double height(const SearchPoint& point) const { return metric == "body" ? point.h_body : point.h_com; }
};

/// solution.json, read by its one reader (files::readSolutionJson).
using SolutionData = files::SolutionData;

/// sweep.csv, read by its one reader (files::readSweepCsv).
using SweepData = files::SweepTable;

/// mujoco.csv (`jumpopt validate`, jumpopt/mujoco/validate.hpp): the MuJoCo replay's history,
/// one column per name without its unit ("t", "q.z", "com.z").
using MujocoTrajectory = std::map<std::string, std::vector<double>>;

SimulationData loadSimulation(const std::filesystem::path& file);
MujocoTrajectory loadMujocoTrajectory(const std::filesystem::path& file);
SearchData loadSearch(const std::filesystem::path& file);  ///< reads the CSV named in it too

/// What a result folder holds, loaded. Files that are absent stay empty.
struct ResultFolder {
  std::filesystem::path dir;
  std::optional<SimulationData> simulation;
  std::optional<SearchData> search;
  std::optional<SolutionData> solution;
  std::optional<SweepData> sweep;
  std::optional<MujocoTrajectory> mujoco;  ///< drawn with the others, not reported alone
  bool empty() const { return !simulation && !search && !solution && !sweep; }
};

/// Loads every known result file in `dir`; throws InputError if `dir` is not a directory.
ResultFolder loadResultFolder(const std::filesystem::path& dir);

}  // namespace jumpopt::report
