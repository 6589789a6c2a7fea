#pragma once
/// @file
/// The grid search workflow: what `jumpopt search` runs, as library calls. The paper's Fig. 7
/// search over the start posture (p, z1) with maximum torque (sim::gridSearch), its local
/// refinement, and optionally the calibration of the guide friction d_f, all on the body's
/// vertical rail, to a target height (sim::calibrateToHeight). files::writeSearchFolder() writes
/// the result files (files/search_files.hpp).
///
///     study::SearchSetup setup;
///     setup.robot = loadRobotFile("robots/single_dof_leg.yaml");
///     setup.metric = sim::HeightMetric::Body;
///     const study::SearchResult result = study::runSearch(setup);
///     // result.grid.refined.point.h_max_body, result.grid.refined.point.p, ...
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/sim/grid_search.hpp"

namespace jumpopt::study {

/// A search's inputs. Errors name these members as fields ("p", "friction", "joint_seed", ...).
struct SearchSetup {
  Model robot;             ///< without the guide friction: runSearch puts d_f on its body rail
  std::string robot_file;  ///< where `robot` came from (search.json, robot.yaml); may be empty
  sim::GridRange p{0.0, 0.2, 0.0025};     ///< foot positions [m], stop included
  sim::GridRange z1{0.03, 0.30, 0.0025};  ///< initial body heights [m]; start bounds the refinement
  sim::HeightMetric metric = sim::HeightMetric::CentreOfMass;
  double friction = 0.0;               ///< d_f [N], all on the body's vertical rail
  std::optional<double> calibrate_to;  ///< find the d_f whose optimum is this height [m]
  int threads = 0;                     ///< worker threads; 0: all cores
  double rtol = 1e-8;                  ///< relative tolerance of the integrator
  double resolution = 1e-4;            ///< final step of the local refinement [m]
  /// Inverse-kinematics seed, one angle per joint [rad]; empty: the single leg's default
  /// (sim::JumpSearchOptions::joint_seed).
  std::vector<double> joint_seed;
};

/// The d_f calibration of a search (SearchSetup::calibrate_to).
struct SearchCalibration {
  double target = 0.0;  ///< the height calibrated to [m]
  sim::HeightCalibration result;
};

struct SearchResult {
  Model model;  ///< the robot searched: SearchSetup::robot with d_f on the body rail
  /// The options every point was simulated with (metric, seed, tolerances, threads).
  sim::JumpSearchOptions options;
  int threads = 1;  ///< the worker threads used (SearchSetup::threads resolved)
  sim::GridSearchResult grid;
  std::optional<SearchCalibration> calibration;  ///< when asked for and the grid has an optimum
  bool feasible() const { return grid.best >= 0; }
};

/// Throws InputError unless the setup can be searched: a foot, a free body z (both named as
/// fields of the robot file), a seed with one angle per joint, d_f ≥ 0, threads ≥ 0,
/// 0 < rtol < 1, resolution > 0, calibrate_to > 0 and valid ranges.
void validate(const SearchSetup& setup);

/// The worker threads a search of this setup uses: setup.threads, or all cores for 0.
int threadCount(const SearchSetup& setup);

/// The grid at d_f = setup.friction and the refinement of its best point; no calibration.
/// Validates first.
SearchResult searchGrid(const SearchSetup& setup, const sim::ProgressCallback& progress = {});

/// Calibrates d_f to setup.calibrate_to from a feasible grid (searchGrid()'s result), storing
/// it in result.calibration; `progress` follows the check grid at the calibrated d_f. Throws
/// std::invalid_argument without calibrate_to or without a feasible grid point.
void calibrateSearch(const SearchSetup& setup, SearchResult& result,
                     const sim::ProgressCallback& progress = {});

/// searchGrid(), then calibrateSearch() when setup.calibrate_to is set and the grid has a
/// feasible point.
SearchResult runSearch(const SearchSetup& setup, const sim::ProgressCallback& grid_progress = {},
                       const sim::ProgressCallback& check_progress = {});

/// A point on one line, as `jumpopt search` prints it: "h_max 2.0690 m (body metric; com
/// 1.7060 m, body 2.0690 m) at p = 7.70 cm, z1 = 3.00 cm, T = 92.3 ms", or "none (REASON)".
std::string pointText(const sim::JumpPoint& point, sim::HeightMetric metric);

/// The grid's outcome as lines: the feasible count and the speed, then, when there is an
/// optimum, the best grid point and the refined optimum.
std::string gridSummary(const SearchResult& result);

/// The calibration's outcome as lines (empty without one): d_f, the optimum there, the check.
std::string calibrationSummary(const SearchResult& result);

}  // namespace jumpopt::study
