#pragma once
/// @file
/// Robot description files (YAML): loading, validation and a human-readable summary.
///
/// # File format
///
/// A robot file describes one planar robot: a body, a tree of revolute joints each carrying one
/// link, point feet on links, and the guides that hold body coordinates or feet. Units are SI
/// (kg, m, s, rad, N). Fields marked "optional" may be left out; every other field is required.
/// Any other key is an error (misspelled keys are reported with the list of allowed keys).
///
/// @code{.yaml}
/// name: single_dof_leg             # required, any text
/// gravity: 9.81                    # optional, default 9.81 [m/s^2], acts along -z, > 0
/// body:                            # required
///   name: body                     # optional, default "body"
///   mass: 0.88                     # required [kg], >= 0
///   inertia: 0.0                   # optional, default 0, about the body CoM [kg m^2], >= 0
///   com: [0, 0]                    # optional, default [0, 0], in the body frame [m]
///   coordinates:                   # optional; each of x, z, alpha optional, default {mode: free}
///     x:     {mode: guided, value: 0.0}    # mode: free | guided | fixed (optional, default free)
///     z:     {mode: free, friction: 0.0}   # friction [N] (alpha: [N m]), free coordinates only
///     alpha: {mode: fixed, value: 0.0}     # value [m, or rad for alpha], guided/fixed only,
///                                          #   optional, default 0
/// joints:                          # optional list, default empty; any order (parents are sorted
///   - name: hip                    #   before children). name: required, unique
///     parent: body                 # required: the body's name (or "body"), or another joint's
///                                  #   link name
///     position: [0, 0]             # optional, joint point in the parent frame [m]; default
///                                  #   [0, 0] on the body, [parent link length, 0] on a link
///     limits: [-90 deg, 180 deg]   # optional [lower, upper] [rad], lower < upper;
///                                  #   default unlimited
///     motor:                       # optional: present = actuated joint, absent = passive
///       gear_ratio: 24             # required, > 0
///       tau_max: 0.42              # required, motor stall torque [N m], > 0
///       omega_c: 1755              # required, motor speed of the torque cut-off [rad/s], > 0
///       omega_max: 1910            # required, no-load motor speed [rad/s], > omega_c
///       torque_constant: 0.03      # optional k_t [N m/A] > 0 and the winding's R [ohm] > 0,
///       resistance: 0.5            #   both or neither (for energy_model: electrical)
///       braking: current_limit     # optional, the torque against the speed: current_limit
///                                  #   (default; up to gamma tau_max at any speed) or
///                                  #   mirrored (the driving curve, as eq. 17). The simulator
///                                  #   uses it, the NLP with motor_envelope: robot only
///     link:                        # required
///       name: femur                # required, unique among links and the body
///       mass: 0.085                # required [kg], >= 0
///       length: 0.2                # required [m], >= 0
///       com: [0.1, 0]              # optional, default [length / 2, 0], in the link frame [m]
///       inertia: 4.3e-4            # optional, default 0, about the link CoM [kg m^2], >= 0
/// feet:                            # optional list, default empty
///   - name: foot                   # required, unique
///     link: tibia                  # required: a link name, or the body's name (or "body")
///     position: [0.2, 0]           # optional, in the link frame [m]; default [link length, 0]
///                                  #   ([0, 0] on the body)
///     rail: {held: x, friction: 0} # optional guide rail on the foot: held x | z (required),
///                                  #   friction [N] along the rail (optional, default 0, >= 0)
/// @endcode
///
/// Numbers are plain YAML numbers (`24`, `0.2`, `4.3e-4`); infinities and NaN are rejected.
/// Angles (the joint limits and the value of the alpha coordinate) may also be given as a string
/// with a unit, `"90 deg"` or `"1.57 rad"` (the quotes are optional); degrees are converted to
/// radians. Other quantities take no unit suffix.
///
/// # Conventions
///
/// Generalized coordinates q = [x, z, alpha, theta_1 ... theta_n] without the Fixed body
/// coordinates (see model.hpp). Frame 0 is the body; the link of a joint is a frame whose x axis
/// points along the link. Angles are pitch about +y: a positive angle turns the x axis toward
/// -z (types.hpp, rotate()), so for a leg hanging from the body origin, hip angle theta_1 and knee
/// angle theta_2, the foot is at (x + l cos theta_1 + l cos(theta_1 + theta_2),
/// z - l sin theta_1 - l sin(theta_1 + theta_2)) as in the paper's eq. (24).
///
/// # Errors
///
/// Every problem throws jumpopt::InputError(file, field, message) where `field` is the path of
/// the offending field, e.g. `joints[1].link.mass`, `body.coordinates.alpha.mode`,
/// `feet[0].link` (list indices count from 0 in file order), and the message says what was
/// expected and, where the file has one, the line and column.

#include <string>

#include "jumpopt/input_error.hpp"
#include "jumpopt/model/model.hpp"

namespace jumpopt {

/// Reads, validates and finalizes a robot file. Throws InputError (with the path as the file)
/// for an unreadable file or any invalid content.
Model loadRobotFile(const std::string& path);

/// Parses robot YAML text; `file_label` names its origin in error messages. Returns a finalized
/// Model whose mass matrix has been checked (checkMassMatrix()). Throws InputError.
Model parseRobot(const std::string& yaml_text, const std::string& file_label);

/// A finalized model as robot-file YAML that parseRobot() reads back to the same model (every
/// number in the shortest form that reads back exactly; joints in the model's parents-first
/// order). `comment`
/// (may have several lines) becomes the file's leading comment. Written by `jumpopt solve` for
/// the optimized robot of a task with design variables.
std::string robotFileText(const Model& model, const std::string& comment = "");

/// A multi-line, human-readable summary of a finalized model: coordinates, actuators and their
/// limits, feet, guides, masses, and a sanity check at the reference posture (mass matrix
/// definiteness and condition number, centre of mass and foot positions).
std::string describeRobot(const Model& model);

}  // namespace jumpopt
