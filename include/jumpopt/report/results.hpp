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

#include "jumpopt/files/search_files.hpp"
#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/study_files.hpp"
#include "jumpopt/files/sweep_files.hpp"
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

/// solution.json, read by its one reader (files::readSolutionJson).
using SolutionData = files::SolutionData;

/// sweep.csv, read by its one reader (files::readSweepCsv).
using SweepData = files::SweepTable;

/// mujoco.csv (`jumpopt validate`, jumpopt/mujoco/validate.hpp): the MuJoCo replay's history,
/// one column per name without its unit ("t", "q.z", "com.z").
using MujocoTrajectory = std::map<std::string, std::vector<double>>;

MujocoTrajectory loadMujocoTrajectory(const std::filesystem::path& file);

/// What a result folder holds, loaded. Files that are absent stay empty.
struct ResultFolder {
  std::filesystem::path dir;
  std::optional<SimulationData> simulation;
  std::optional<SearchData> search;
  std::optional<SolutionData> solution;
  std::optional<SweepData> sweep;
  std::optional<files::StudyTable> study;       ///< study.csv (files::readStudyCsv)
  std::optional<files::SequenceData> sequence;  ///< sequence.json (files::readSequenceJson)
  std::optional<MujocoTrajectory> mujoco;       ///< drawn with the others, not reported alone
  bool empty() const {
    return !simulation && !search && !solution && !sweep && !study && !sequence;
  }
};

/// Loads every known result file in `dir`; throws InputError if `dir` is not a directory.
ResultFolder loadResultFolder(const std::filesystem::path& dir);

}  // namespace jumpopt::report
