#pragma once
/// @file
/// The paper's simulation-based global search for the highest jump of a single-leg robot
/// (Sec. IV-B, Fig. 7), its local refinement, and the calibration of the guide friction d_f.
///
/// A point of the search is a start posture: the stance foot on the ground at tangential
/// position p and the body at height z1, the other body coordinates at their guide or fixed
/// values, the joints from inverse kinematics, every velocity zero (the paper's static start).
/// From there the robot jumps with the paper's optimal strategy: every motor gives the largest
/// torque its speed–torque curve allows, in the direction that pushes the body up
/// (MaxTorque(pushDirections())), until the foot's normal force vanishes (take-off). The jump
/// height h_max is then the ballistic apex of the take-off state:
///  - HeightMetric::CentreOfMass: the centre of mass, z_c + ż_c² / (2 g_eff) (the paper's eq. 10; exact
///    without guide friction, since the guides push only horizontally in flight);
///  - HeightMetric::Body: the body, z + ż² / (2 g_eff) (eq. 11, the paper's Fig. 7 metric),
/// with g_eff = g + d_f / m_total for a rail friction d_f (Sec. IV-B: g → g + d_f / (M + 2m)).
///
/// The paper has one constant d_f for "the two linear guides" without saying how it is split.
/// calibrateGuideFriction() puts all of it on the body's vertical rail
/// (model.body.coordinates[Z].friction): it then opposes the body's motion in stance too, and
/// g_eff uses the same d_f (verticalGuideFriction() sums the body rail and the foot rails).
///
/// Postures are rejected (marked infeasible with a reason, never dropped) when the inverse
/// kinematics does not converge, a joint is outside its limits, a joint point (a knee) is below
/// the ground, or the simulation does not end in a take-off.

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/sim/height_metric.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::sim {

/// The values start, start + step, ..., up to stop inclusive (stop is included when it lies on
/// the grid to within 1e-9 step, as in MATLAB's start:step:stop).
struct GridRange {
  double start = 0.0;
  double stop = 0.0;
  double step = 1.0;

  /// Throws std::invalid_argument unless step > 0, stop ≥ start and all are finite.
  void validate(const std::string& name) const;
  int count() const;
  double at(int i) const { return start + i * step; }
};

struct JumpSearchOptions {
  int foot = 0;  ///< the stance foot (index in model.feet)
  /// Inverse-kinematics seed, one angle per joint in q order [rad]; it selects the branch. The
  /// default is the knee-up branch of the paper's single-DOF leg (single_dof_leg.yaml: hip
  /// -1.0 rad, femur pointing up-forward; knee +2.7 rad, folded back down to the foot).
  std::vector<double> joint_seed = {-1.0, 2.7};
  HeightMetric metric = HeightMetric::CentreOfMass;  ///< the paper's search: eq. (10)
  /// Integration settings; `stop` (TakeOff), `record_history` (false) and `end_time` (at most
  /// 1 s) are overridden.
  SimulationOptions simulation;
  int threads = 0;           ///< worker threads; 0: std::thread::hardware_concurrency()
  double resolution = 1e-4;  ///< refinement: final pattern step [m]
};

/// The outcome of one start posture.
struct JumpPoint {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double p = kNaN;   ///< foot position along the ground [m]
  double z1 = kNaN;  ///< initial body height [m]
  bool feasible = false;
  std::string reason;           ///< why it is infeasible (empty if feasible)
  double h_max_com = kNaN;      ///< ballistic CoM apex of the take-off state [m]
  double h_max_body = kNaN;     ///< ballistic body apex of the take-off state [m]
  double take_off_time = kNaN;  ///< T [s]
  double take_off_z = kNaN;     ///< body height at take-off [m]
  double take_off_zd = kNaN;    ///< body vertical velocity at take-off [m/s]
  int steps = 0;                ///< accepted integration steps
  int rhs_evaluations = 0;

  /// The selected metric's height; -infinity when infeasible (so that any feasible point wins).
  double height(HeightMetric metric) const;
};

/// The static start posture of a point, or why there is none.
struct StartPosture {
  bool ok = false;
  std::string reason;
  State state;
};
StartPosture startPosture(const Model& model, double p, double z1,
                          const JumpSearchOptions& options);

/// Simulates one start posture to take-off with maximum torque.
JumpPoint evaluateJump(const Model& model, double p, double z1, const JumpSearchOptions& options);

/// Called with (points done, total) from the calling thread, about every 0.1 s and at the end.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

/// Evaluates the points (p, z1) on `options.threads` workers; the result is in input order,
/// identical for any number of threads. The first exception of a worker is rethrown.
std::vector<JumpPoint> evaluateJumps(const Model& model,
                                     const std::vector<std::pair<double, double>>& points,
                                     const JumpSearchOptions& options,
                                     const ProgressCallback& progress = {});

struct SearchBounds {
  double p_min, p_max, z1_min, z1_max;
};

struct RefinedOptimum {
  JumpPoint point;
  int evaluations = 0;      ///< simulations run (revisited points are cached)
  double final_step = 0.0;  ///< the last pattern step that found no improvement [m]
};

/// Pattern search (the 8 neighbours at ±step in p and z1, clamped to the bounds; move to the
/// best improving one, else halve the step) from `start` until a step ≤ options.resolution
/// finds no improvement. Never leaves the bounds, never returns a worse point than `start`.
RefinedOptimum refineOptimum(const Model& model, const JumpPoint& start, double initial_step,
                             const SearchBounds& bounds, const JumpSearchOptions& options);

struct GridSearchResult {
  GridRange p, z1;
  /// All points, p-major: index = i_p * z1.count() + i_z1; infeasible ones included.
  std::vector<JumpPoint> points;
  int best = -1;           ///< index of the best feasible point, -1 if none
  RefinedOptimum refined;  ///< refinement of the best point (point.feasible false if none)
  double grid_seconds = 0.0;
  double refine_seconds = 0.0;

  int feasibleCount() const;
};

/// Evaluates the whole grid, then refines its best point within the grid's bounds (starting
/// with the larger grid step).
GridSearchResult gridSearch(const Model& model, const GridRange& p, const GridRange& z1,
                            const JumpSearchOptions& options,
                            const ProgressCallback& progress = {});

/// A copy of the model with all of the guide friction d_f on the body's vertical rail.
Model withBodyRailFriction(const Model& model, double friction);

struct FrictionCalibration {
  double friction = 0.0;                         ///< d_f [N]
  RefinedOptimum optimum;                        ///< the refined optimum at that d_f
  bool converged = false;                        ///< |h - target| ≤ tolerance
  int iterations = 0;                            ///< refined searches run
  std::vector<std::pair<double, double>> trace;  ///< (d_f, refined optimum height) per search
};

/// Bisection on d_f ≥ 0 (all on the body rail) for the refined optimum's height, in
/// `options.metric`, to equal `target` to `tolerance`. Each evaluation is a refined search
/// started from the previous optimum with `initial_step` (the optimum moves little with d_f;
/// calibrateToHeight() checks that with a whole grid). Throws std::invalid_argument if the
/// target is not below the optimum at d_f = 0.
FrictionCalibration calibrateGuideFriction(const Model& model, double target,
                                           const JumpPoint& start, double initial_step,
                                           const SearchBounds& bounds,
                                           const JumpSearchOptions& options,
                                           double tolerance = 1e-5);

struct HeightCalibration {
  FrictionCalibration calibration;
  GridSearchResult grid;  ///< the whole grid at the calibrated d_f
  int rounds = 0;         ///< grid + calibration rounds (more than 1 if the optimum moved)
};

/// The whole procedure: grid at d_f = 0 (or `frictionless`, if given), local calibration from
/// its refined optimum, a grid at the calibrated d_f to check that its optimum is still the one
/// calibrated (else calibrate again from the new optimum, up to 3 rounds).
HeightCalibration calibrateToHeight(const Model& model, const GridRange& p, const GridRange& z1,
                                    double target, const JumpSearchOptions& options,
                                    const GridSearchResult* frictionless = nullptr,
                                    double tolerance = 1e-5, const ProgressCallback& progress = {});

}  // namespace jumpopt::sim
