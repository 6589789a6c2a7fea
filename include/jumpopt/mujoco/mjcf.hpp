#pragma once
/// @file
/// MJCF (MuJoCo's XML) of a jumpopt robot, for an independent replay of its plans in MuJoCo.
///
/// The mapping, checked by test MujocoMjcf.MassMatrixAndBiasMatchJumpopt against M(q) and
/// C(q, q̇):
///  - world: MuJoCo's x-z plane is jumpopt's plane (y into the page); gravity (0, 0, -g).
///  - body: one MuJoCo body carrying a slide along x, a slide along z and a hinge about +y, in
///    that order, each only for a Free coordinate (named as Model::coordinateNames(): "x", "z",
///    "alpha"). A Fixed or Guided coordinate has no MuJoCo joint: the body is placed at its
///    value (a guide holds it exactly; a soft MuJoCo equality would not). The Coulomb friction
///    of a free coordinate's rail (the paper's d_f) is the joint's `frictionloss`.
///  - joints: hinges about +y at the joint point. MuJoCo's positive rotation about +y turns x
///    toward -z, which is jumpopt's convention (rotate() in model/types.hpp), so angles map one
///    to one, without sign changes or offsets. The joints' limits are written as ranges but not
///    enforced (limited="false"), as jumpopt's simulator does not enforce them either.
///  - inertials: mass, centre of mass and the planar inertia I about y as given; the x and z
///    axes, which a planar motion never excites, get max(I/2, 1e-8) so that MuJoCo's triangle
///    inequality holds (and I itself at least 1e-8 when the model has 0, as the single-DOF
///    leg's body, whose pitch is fixed).
///  - feet: spheres of radius r at the foot points; the ground plane is lowered by r along its
///    normal, so a foot point touches it where jumpopt's point foot touches the ground.
///  - foot rails (the single-DOF leg's foot guide): a light carriage body (ContactSettings::rail_mass) that slides
///    along the rail's free axis (with the rail's friction as frictionloss) and along the held
///    axis, the latter held by a joint equality at the rail's position, and a `connect`
///    equality between the foot and the carriage.
///  - motors: `motor` actuators with gear γ and ctrlrange = forcerange = ±τ_max (motor side), so
///    the control is the motor torque and the joint gets γ times it. The speed–torque envelope
///    is not MuJoCo's to apply: the replay clamps each command with sim::clampToMotors().
///  - visual geoms (links as capsules, the body as a box) do not collide; only feet and ground do.

#include <array>
#include <limits>
#include <string>

#include "jumpopt/model/model.hpp"

namespace jumpopt::mujoco {

/// MuJoCo's contact and integration settings (docs/mujoco.md argues the values).
struct ContactSettings {
  double timestep = 1e-4;            ///< [s]
  std::string integrator = "Euler";  ///< MuJoCo's semi-implicit Euler, or "RK4"
  double time_constant = 0.002;      ///< solref[0] of foot contacts and equalities [s]
  double damping_ratio = 1.0;        ///< solref[1]
  /// solimp: impedance d0, d_width, width [m], midpoint, power.
  std::array<double, 5> solimp{0.99, 0.999, 0.001, 0.5, 2.0};
  /// The ground's Coulomb coefficient where the task has none (μ = ∞): high enough that no
  /// planned jump slips, so that the replay is comparable with the simulator's unbounded cone.
  double unbounded_friction = 5.0;
  double foot_radius = 0.001;  ///< [m]
  int noslip_iterations = 20;  ///< removes the soft friction cone's creep
  /// solimp of the foot rails' equalities: as hard as MuJoCo allows (0.9999). A soft constraint
  /// leaks (1 - d) of the unconstrained acceleration, which on a light carriage is large.
  std::array<double, 5> rail_solimp{0.9999, 0.9999, 0.001, 0.5, 2.0};
  /// A rail carriage's mass [kg]: 0.1 % of the single-DOF leg's; it moves with the foot in flight.
  double rail_mass = 1e-3;
};

struct MjcfOptions {
  double slope = 0.0;  ///< ground inclination [rad], rising toward +x (as sim::Ground)
  /// The ground's friction coefficient; infinity: ContactSettings::unbounded_friction.
  double mu = std::numeric_limits<double>::infinity();
  ContactSettings contact;
  /// The posture (jumpopt q) that places the foot rails at the feet; empty: all free
  /// coordinates and joint angles zero.
  DofVector<double> posture;
};

/// The robot as an MJCF document (written with tinyxml2). Throws std::invalid_argument for a
/// model that is not finalized.
std::string mjcfText(const Model& model, const MjcfOptions& options = {});

/// The name of a foot rail's carriage body and of its joints ("<foot>_rail", "_rail_x", ...).
std::string railBodyName(const Model& model, int foot);

}  // namespace jumpopt::mujoco
