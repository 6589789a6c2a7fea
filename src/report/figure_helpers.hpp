#pragma once
// Shared pieces of the report's figures (private to the report library): gnuplot text helpers
// (every string in a script is an io::gnuplotString(), the one gnuplot escaping),
// the samples of a run, the motors of its actuators, and the figure builders that figures.cpp
// assembles. The builders live by topic in figures_jump.cpp (a jump's time histories and its
// speed-torque plane), figures_motion.cpp (the robot and its paths in the x-z plane) and
// figures_studies.cpp (the global search and the sweep).

#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "jumpopt/io/escape.hpp"
#include "jumpopt/report/figures.hpp"
#include "jumpopt/report/terrain.hpp"
#include "jumpopt/report/timeline.hpp"

namespace jumpopt::report::figure_detail {

inline constexpr double kRad2Deg = 180.0 / 3.14159265358979323846;

/// A line colour of the palette, cycling.
const char* colour(std::size_t i);
/// A number for gnuplot ("?" when not finite).
std::string num(double v);

/// A datablock of rows; an empty row is a blank line (a break in a line plot).
class Block {
 public:
  explicit Block(std::string name) : name_(std::move(name)) {}
  void row(std::initializer_list<double> values) {
    bool first = true;
    for (double v : values) {
      if (!first) text_ += ' ';
      text_ += num(v);
      first = false;
    }
    text_ += '\n';
  }
  void row(const std::vector<double>& values) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i) text_ += ' ';
      text_ += num(values[i]);
    }
    text_ += '\n';
  }
  void gap() { text_ += '\n'; }
  std::string str() const { return "$" + name_ + " << EOD\n" + text_ + "EOD\n"; }

 private:
  std::string name_;
  std::string text_;
};

/// A history column of the simulation (null when absent).
const std::vector<double>* col(const SimulationData& sim, const std::string& name);
/// The posture (one value per coordinate) at time `at`, interpolated linearly.
std::vector<double> postureAt(const SimulationData& sim, double at);
/// Time range of the stance-focused plots (see figure_helpers.cpp).
std::pair<double, double> stanceWindow(const SimulationData* sim, const SolutionData* sol);
/// The phases within [t0, t1] [s] as shaded bands behind the plot (x in ms), each band labelled
/// at height `label_at` (graph coordinates) when it is wide enough for its label.
std::string phaseBands(const std::vector<PhaseInterval>& phases, double t0, double t1,
                       double label_at = 0.96);
/// Key entries (a filled box each) for the kinds of band phaseBands() draws in [t0, t1], to
/// append to a plot command ("" when none).
std::string phaseBandKeys(const std::vector<PhaseInterval>& phases, double t0, double t1);
/// The ground within [x0, x1] as filled polygons down to `bottom` and its keep-out boxes as
/// hatched rectangles: gnuplot objects 1 to 99, behind the plot.
std::string groundObjects(const GroundProfile& ground, double x0, double x1, double bottom);
/// Removes phaseBands' bands, and every arrow and label.
std::string clearMarks();
/// The joint-side motor of an actuator: the robot file's, else the solution's limits.
std::optional<Motor> motorFor(const Model* model, const SolutionData* sol, const std::string& name);
/// The coordinates that are joint angles (all but x and z).
std::vector<std::string> angleCoordinates(const std::vector<std::string>& coordinates);
/// Feet with force columns in the history ("foot.fx").
std::vector<std::string> forceFeet(const SimulationData& sim);
std::string multiplotLayout(int rows, int cols);

// --- the figure builders (an empty name: nothing to draw) ---------------------------------

// figures_motion.cpp
// `ground` is drawn under the robot and its paths.
Figure snapshots(const SimulationData& sim, const Model& model, const GroundProfile& ground);
Figure gaitPaths(const SimulationData& sim, const Model* model, const GroundProfile& ground);

// figures_jump.cpp
// `phases` shade the time plots; a run with more stances than kDetailCycles is drawn twice, its
// first cycles and the whole run.
inline constexpr int kDetailCycles = 3;
Figure jointAngles(const SimulationData* sim, const SolutionData* sol,
                   const std::vector<PhaseInterval>& phases);
Figure bodyHeight(const SimulationData* sim, const SolutionData* sol, const Model* model,
                  const MujocoTrajectory* mujoco, const std::vector<PhaseInterval>& phases);
Figure torque(const SimulationData* sim, const SolutionData* sol, const Model* model,
              const std::vector<PhaseInterval>& phases, std::vector<std::string>& notes);
Figure groundForces(const SimulationData* sim, const SolutionData* sol,
                    const std::vector<PhaseInterval>& phases, std::vector<std::string>& notes);
Figure speedTorque(const SimulationData* sim, const SolutionData* sol, const Model* model);

// figures_studies.cpp
Figure searchHeatmap(const SearchData& search);
Figure sweepFigure(const SweepData& sweep);
/// figures_design_study.cpp: a design study's heat map, slice and Pareto front.
std::vector<Figure> designStudyFigures(const files::StudyTable& study,
                                       std::vector<std::string>& notes);

}  // namespace jumpopt::report::figure_detail
