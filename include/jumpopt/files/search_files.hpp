#pragma once
/// @file
/// A grid search's result files (study/search.hpp, `jumpopt search`), each with its reader:
///
/// # search.csv (format "jumpopt-search-grid", version 1)
/// The line csvFormatLine(kSearchCsv), a header line, then one row per grid point, p-major,
/// infeasible points included:
///   p [m], z1 [m], feasible (1 or 0), h_max_com [m], h_max_body [m], T [s], takeoff.z [m],
///   takeoff.zd [m/s], steps, reason (quoted when it holds a comma).
/// A number that does not exist (the apex of an infeasible point) is an empty field; the others
/// are in their shortest round-trip form. search_calibrated.csv, the grid at the calibrated d_f,
/// has the same format.
///
/// # search.json (format "jumpopt-search", version 1)
/// An object with `format`, `version`, `robot`, `robot_file`, `metric` ("com" or "body"),
/// `units`, `relative_tolerance`, `resolution`, `threads`, `joint_seed`, `friction_placement`,
/// `search` (the grid: friction, the name of its CSV, the p and z1 ranges {start, stop, step,
/// count}, point and feasible counts, grid and refinement seconds, the best grid point, the
/// refined optimum and its evaluations and final step) and, after a calibration, `calibration`
/// (target, metric, friction, converged, iterations, rounds, optimum, trace [[d_f, height]...],
/// grid: the check grid at that d_f, as `search`). A point is {p, z1, feasible, reason,
/// h_max_com, h_max_body, take_off_time, take_off_z, take_off_zd, steps}; NaN is null.
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "jumpopt/sim/grid_search.hpp"
#include "jumpopt/study/search.hpp"

namespace jumpopt::files {

/// One grid point as the files hold it: a row of search.csv or a point of search.json.
struct SearchPoint {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double p = kNaN, z1 = kNaN;
  bool feasible = false;
  double h_com = kNaN, h_body = kNaN, take_off_time = kNaN;
  double take_off_z = kNaN, take_off_zd = kNaN;
  int steps = -1;
  std::string reason;
};

/// The calibration part of search.json.
struct SearchCalibrationData {
  double target = SearchPoint::kNaN;
  double friction = SearchPoint::kNaN;  ///< the calibrated d_f [N]
  bool converged = false;
  int iterations = 0, rounds = 0;
  SearchPoint optimum;
  std::vector<std::pair<double, double>> trace;  ///< (d_f, height)
  double check_friction = SearchPoint::kNaN;     ///< the check grid's d_f (its `friction`)
  SearchPoint check_refined;                     ///< the check grid's refined optimum
  std::vector<SearchPoint> check_points;         ///< its CSV (search_calibrated.csv)
};

/// search.json and the grid CSVs it names.
struct SearchData {
  std::filesystem::path file;
  std::string robot, robot_file;
  std::string metric;  ///< "com" (eq. 10) or "body" (eq. 11)
  double relative_tolerance = SearchPoint::kNaN, resolution = SearchPoint::kNaN;
  int threads = 0;
  std::vector<double> joint_seed;
  double friction = SearchPoint::kNaN;
  sim::GridRange p, z1;
  double grid_seconds = SearchPoint::kNaN, refine_seconds = SearchPoint::kNaN;
  int feasible = 0;
  SearchPoint best;     ///< best grid point (NaN, infeasible when the grid has none)
  SearchPoint refined;  ///< refined optimum
  int refine_evaluations = 0;
  double refine_final_step = SearchPoint::kNaN;
  std::vector<SearchPoint> points;  ///< search.csv
  std::optional<SearchCalibrationData> calibration;
  double height(const SearchPoint& point) const {
    return metric == "body" ? point.h_body : point.h_com;
  }
};

/// search.csv's text for a grid.
std::string searchCsv(const sim::GridSearchResult& grid);
/// Reads a search.csv (any file of its format). Throws InputError naming the file: another
/// format or version (line 1), a missing column, a row of the wrong width, a field that is not
/// a number, no points.
std::vector<SearchPoint> readSearchCsv(const std::filesystem::path& file);

/// search.json's text.
std::string searchJson(const study::SearchSetup& setup, const study::SearchResult& result);
/// Reads search.json and the CSVs it names (beside it). Throws InputError naming the file and
/// the field: another format or version, a field of the wrong type, an unreadable CSV.
SearchData readSearchJson(const std::filesystem::path& file);

/// Writes DIR (created if missing): search.csv, search_calibrated.csv after a calibration,
/// search.json, and robot.yaml (copyRobotFile() of setup.robot_file, if it names one). Each file
/// atomically; std::runtime_error naming a file that cannot be written.
void writeSearchFolder(const std::filesystem::path& dir, const study::SearchSetup& setup,
                       const study::SearchResult& result);

}  // namespace jumpopt::files
