#pragma once
/// @file
/// The report's static figures as gnuplot scripts (report.cpp renders them to SVG and PNG):
///  - snapshots: the robot at several instants of the stance, body and CoM paths (Figs. 4, 10);
///  - joint_angles, body_height, torque, ground_forces: time histories, simulation as lines and
///    the optimizer's knots as markers, the torque inside the motor limit of eq. (17) and the
///    ground reaction forces against the friction cone (Figs. 5, 11);
///  - speed_torque: the trajectory in the motor's speed-torque plane over the polyhedron (17);
///  - search_heatmap: h_max over (p, z1) with the optimum marked (Fig. 7);
///  - sweep: energy and eta against the swept parameter, minimum marked (Fig. 8);
///  - gait_paths: body, CoM and foot paths of a multi-jump run (Fig. 11a).
/// A figure is built only when its inputs are in the folder; what is left out, and why, goes to
/// `notes`.

#include <string>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/report/results.hpp"
#include "jumpopt/report/terrain.hpp"

namespace jumpopt::report {

struct Figure {
  std::string name;               ///< file stem: figures/NAME.svg, figures/NAME.png
  std::string title;              ///< heading in the report
  std::string caption;            ///< what it shows, in a sentence or two
  int width = 720, height = 480;  ///< SVG size [px]; the PNG is twice as large
  std::string data;               ///< gnuplot datablocks ($NAME << EOD ... EOD)
  std::string script;             ///< gnuplot commands (after the terminal is set), idempotent
  std::vector<std::string> axis_labels;  ///< the labels the figure carries (checked by tests)
};

/// The figures a folder's results allow. `model` (the robot, may be null) is needed to draw
/// the robot, the CoM and the motor limits (else the solution's `motors` are used).
/// `ground` (may be null: folderGround()) is the ground the x-z figures draw.
std::vector<Figure> buildFigures(const ResultFolder& folder, const Model* model,
                                 std::vector<std::string>& notes,
                                 const GroundProfile* ground = nullptr);

/// The ground of a folder (groundProfile()) over its simulated body x range and 5 m either side:
/// what the x-z figures and the animation draw.
GroundProfile folderGround(const ResultFolder& folder);

/// Eq. (17)'s joint-side limit polygon (θ̇ [rad/s], τ [N m]), closed (first vertex repeated).
std::vector<std::pair<double, double>> motorPolygon(const Motor& motor);
/// The envelope of a motor that brakes up to its current limit (MotorBraking::CurrentLimit, and
/// the NLP's rows with motor_envelope: robot) for |θ̇| ≤ ω_max/γ, closed.
std::vector<std::pair<double, double>> currentLimitBrakingPolygon(const Motor& motor);

}  // namespace jumpopt::report
