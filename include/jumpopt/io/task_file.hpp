#pragma once
/// @file
/// Task files: a jumping task in YAML. Every error is an InputError naming the file, the field
/// and what was expected, as for robot files. Example (examples/tasks/single_leg_max_height.yaml):
///
///     robot: ../../robots/single_dof_leg.yaml   # relative to the task file
///     knots: 15                                  # N
///     order: 5                                   # S (S >= N-1: one free torque per knot)
///     transcription: acceleration                # acceleration (default) | projected | paper
///     scheme: trapezoidal                        # trapezoidal (eq. 14, default) | hermite_simpson
///                                                # (midpoint dynamics and Simpson defects; with
///                                                # transcription: acceleration only)
///     objective: {body_height: 1.0}              # weights of eq. (11) and eq. (10) (com_height)
///     height_metric: body                        # body | com: h_max, goal_height, verification
///     goal_height: 0.8                           # optional: h_max = goal [m]
///     stance_feet: [foot]                        # default: every foot
///     feet: {foot: {x: 0.0775, free: true, bounds: [0.0, 0.3]}}   # foot x on the ground [m]
///     duration: {initial: 0.09, free: true, bounds: [0.03, 0.2]}  # stance duration T [s]
///     initial_body_height: {initial: 0.03, free: true, bounds: [0.03, 0.35]}  # z[1] [m]; its
///                                                # lower bound holds at every knot
///     initial_body_pitch: 0 deg                  # alpha[1] when alpha is free; default: held at
///                                                # the seed posture's (see JumpTask)
///     seed_posture: {hip: -1.0, knee: 2.7}       # coordinates seeding the inverse kinematics
///     guide_friction: 0.0                        # optional d_f [N] on the body's z rail
///     ground: {slope: 0 deg, mu: 0.8}            # β and the friction cone's μ (default: none)
///                                                # friction_margin: the plan's cone is
///                                                # μ (1 − margin), default 0.05; the
///                                                # simulation uses μ;
///                                                # lift_off_friction_margin (phases only):
///                                                # the margin at the last loaded knot before
///                                                # each lift-off, default 0 (the plain one);
///                                                # touch_down_speed, _tangential_speed,
///                                                # max_touch_down_speed (phases only): each
///                                                # landing foot's least approach, largest
///                                                # slide and largest approach [m/s];
///                                                # min_normal_force (phases only): the
///                                                # least normal force on each stance foot
///                                                # [N], >= 0, at every stance knot but its
///                                                # lift-off knot; default 0;
///                                                # joint_clearance: the body
///                                                # point and joints at least this high over
///                                                # the base plane at every knot [m], >= 0;
///                                                # default: no rows
///     torque_regularization: 0              # ε of a tie-break ε Σ c² on the torque
///                                                # coefficients (JumpTask; default 0: none)
///     continuous_torque: false                   # phases only: τ continuous across each
///                                                # lift-off and touch-down
///     flight_boundary_clearance: true            # phases only: false drops each foot's
///                                                # clearance row at a flight's first knot
///                                                # after its lift-off and last knot before
///                                                # its touch-down (other rows hold it down)
///     motor_envelope: paper                      # paper (eq. 17, default) | robot: each
///                                                # motor's `braking`, as the simulator
///     min_takeoff_velocity: 0.0                  # eq. (22) [m/s]
///     static_start: true                         # q̇[1] = 0
///     solver: {tolerance: 1e-8, max_iterations: 3000, hessian: exact, print_level: 0,
///              mu_init: 0.1,                   # IPOPT's cold-start barrier; 1e-3 suits a
///                                              # near-optimal default guess (max height)
///              primal_warm_start_mu_init: 1e-4, # the barrier when starting from a previous
///                                              # solution without its multipliers (--warm-start)
///              linear_solver_scaling: false}   # MUMPS's own scaling (off: faster here)
///     starts: 1                                  # multistart (the CLI's --starts overrides)
///     verification: {quintic_reference: true,    # phases only: the simulator's tracking run
///                    tracking_bandwidth: 4,      # (TaskVerification); default: off, 4, off
///                    feedback_within_cone: true}
///     gear_ratio: {hip: {initial: 24, free: true, bounds: [16.8, 31.2]}}   # γ per actuated joint
///     link_lengths: {femur: {initial: 0.2, free: true, bounds: [0.14, 0.26]}}  # [m]
///
/// Contact sequences (issue 21; include/jumpopt/trajopt/contact_phases.hpp). Instead of
/// `stance_feet`, `knots` and `duration` (errors beside it), a task may list its phases in order:
///
///     phases:
///       - {name: push, contacts: [foot], duration: 0.1, knots: 15}   # held T_phase [s]
///       - {name: flight, contacts: [], duration: {min: 0.1, max: 0.4}}  # free in [min, max],
///                                                # from the mean unless `initial` is given
///       - {name: land, contacts: [foot], duration: {initial: 0.2, free: true, bounds: [0.1, 0.3]},
///          knots: 10}                            # a design value, as the top-level duration
///
/// - `contacts`: the feet on the ground in that phase, [] for a flight; `name` (optional) labels
///   the phase in reports; `knots` its own N (default 15), Δt = T_phase / (N − 1).
/// - The first phase is a stance (its feet are the ones `feet:` places); two flights in a row
///   are one flight (an error). A foot lifts off where the next phase lacks it and touches down
///   where the next phase adds it.
/// - One phase is today's single stance ending at take-off, the same NLP as the file with that
///   phase's contacts, knots and duration at the top level. Sequences of two or more phases are
///   solved by trajopt::SequenceProblem (sequence_problem.hpp says what it covers); JumpProblem,
///   and so `jumpopt solve`, rejects them naming `phases`.
/// - `objective: {distance: w}`: a sequence's objective, w times the body's x at the last knot,
///   maximized (an error without phases).
/// - `phases[i].torque_margin: m` (in [0, 1), default 0): phase i's torques within (1 − m) of
///   the motor polyhedron at every knot. `final_stance: {static: true, torque_margin: m}` (top
///   level, a sequence ending in a stance): its last knot in equilibrium (the body's q̈ = 0) and
///   its torque within (1 − m) of the motors (the holding torque the simulator's hold keeps). `phases[i].touch_down_posture: {knee: [0.3, 180 deg]}`: bounds on the named joints
///   at the first knot of a phase that starts with a touch-down (an error on one that does not).
///
/// Terrain, keep-out boxes and landing targets of a sequence (issue 21; model/terrain.hpp,
/// examples/tasks/quadruped_onto_box.yaml, biped_over_keep_out.yaml):
///
///     terrain:
///       steps:                                   # flat tops on the base ground, in order of x
///         - {name: box, x: [0.3, 0.8], height: 0.3, mu: 0.8}   # [x0, x1], top [m]; μ optional
///       keep_out:                                # boxes no point of the robot may enter
///         - {name: hurdle, x: [0.2, 0.3], z: [0.0, 0.25]}      # [x0, x1], [z0, z1] [m]
///       smoothing: 0.005                         # the NLP's smooth riser width [m]
///     phases:
///       - {name: land, contacts: [front_left, front_right], surface: box, ...}
///     landing_targets:
///       - {point: body, at: end, x: 0.6, z: 0.5, tolerance: 0.02}   # a foot's name or body
///       - {point: front_left, at: land, x: 0.5}                     # at: a phase's name | end
///
/// - A step's μ defaults to none (no cone), as `ground.mu`; the base ground keeps `ground`'s
///   slope and μ. Steps must not overlap (they may touch); every x0 < x1 and z0 < z1; names are
///   unique and not `ground`, the base ground's name.
/// - `phases[i].surface`: where the feet that touch down at phase i's start land (the first
///   phase: where its feet stand), a step's name or `ground` (the default). Those feet are then
///   on its top within its [x0, x1], and their friction cone is its μ for as long as they stay.
///   An error on a phase that starts without a touch-down.
/// - `landing_targets`: the body's origin or a foot at the first knot of the phase `at` names
///   (its touch-down) or at the last knot (`end`), each of x and z given within `tolerance`
///   (default 0.01 m) of its value.
///
/// Design variables (examples/tasks/single_leg_design.yaml). Like `duration` and `feet`, each
/// value is a number (held there) or {initial, free, bounds}; a free one needs finite bounds
/// with lower > 0.
/// - `gear_ratio`: a map from actuated joint names to γ, or one value or {initial, free,
///   bounds} for every actuated joint (each joint then gets its own variable with that spec);
///   default: the robot file's γ, held. γ enters the motor polyhedron (eq. 17: joint torque limit
///   γ τ_max, joint speed limit ω_max / γ, slope γ² τ_max / (ω_max − ω_c)) and the electrical
///   energy's copper loss R (τ / γ k_t)². The model has no rotor inertia, so γ does not enter
///   M(q): a higher γ trades speed for torque and nothing else.
/// - `link_lengths`: a map from link names to lengths (default: the robot file's). A length
///   change scales the link geometrically by s = l / l₀: its length, its centre of mass and the
///   positions of the joints and feet attached to it scale by s; its mass stays, and its inertia
///   about the CoM scales by s² (the same mass distribution, stretched). The joint carrying the
///   link stays where it is on its parent.
/// The task's model is the robot at the initial design (so are the defaults derived from it, such
/// as a foot's x); `jumpopt solve` reports the optimized values and writes the optimized robot
/// to OUTDIR/robot.yaml.
#include <optional>
#include <string>

#include "jumpopt/solve/ipopt_options.hpp"
#include "jumpopt/solve/solver_options.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt {

/// The `verification:` section of a sequence's task file: how the simulator's tracking run
/// follows the plan (trajopt::SequenceVerificationOptions; a key left out keeps its default
/// there). The checker's tolerances and its hold are no keys: a task cannot loosen what
/// confirms its plan.
struct TaskVerification {
  std::optional<bool> quintic_reference;     ///< the joint reference through the accelerations
  std::optional<double> tracking_bandwidth;  ///< ω T_0 of the tracking gains [-], > 0
  std::optional<bool> feedback_within_cone;  ///< stance feedback scaled into the friction cones
};

/// A task file's contents: the task and how to solve it.
struct TaskFile {
  trajopt::JumpTask task;
  std::string robot_path;  ///< resolved robot file path
  /// The `solver:` section's solver-independent keys (tolerance, constraint_tolerance,
  /// max_iterations, hessian, print_level, max_wall_time)...
  SolverOptions solver;
  /// ...and its IPOPT keys (mu_strategy, mu_init, primal_warm_start_mu_init,
  /// linear_solver_scaling): the task is solved with IPOPT.
  IpoptOptions ipopt;
  int starts = 1;
  /// The simulator's tracking run of a sequence (`verification:`).
  TaskVerification verification;
};

/// How the file asks its task to be solved: its solver options, IPOPT with its IpoptOptions,
/// its starts; the other JumpSolveOptions at their defaults.
trajopt::JumpSolveOptions solveOptions(const TaskFile& file);

TaskFile loadTaskFile(const std::string& path);
/// `base_directory` resolves a relative robot path.
TaskFile parseTaskFile(const std::string& yaml_text, const std::string& file_label,
                       const std::string& base_directory);

}  // namespace jumpopt
