#pragma once
/// @file
/// The planar robot description: a body, a tree of revolute joints each carrying one link, point
/// feet on links, and the guides that hold body coordinates or feet.
///
/// Generalized coordinates q = [x, z, alpha, theta_1 ... theta_n], leaving out every body coordinate
/// whose mode is Fixed (the paper's legs have no alpha; its single-DOF leg keeps x in q and holds it
/// by a guide, eq. 24). Joint angles follow the joints' order after finalize(), which puts every
/// parent before its children.
///
/// Frames: frame 0 is the body (origin at the body point (x, z), pitch alpha); frame j + 1 is the
/// link of joint j (origin at the joint, x axis along the link, pitch = parent pitch + theta_j).
/// The numeric parameters that enter the dynamics are of type Scalar so that they can themselves
/// be differentiated (link length or mass as a decision variable); cast<Other>() converts them.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "jumpopt/model/types.hpp"

namespace jumpopt {

/// The three body coordinates, in the order they take in q.
enum class BodyAxis { X = 0, Z = 1, Alpha = 2 };
inline constexpr std::array<const char*, 3> kBodyAxisNames = {"x", "z", "alpha"};

/// How a body coordinate behaves.
enum class CoordinateMode {
  Free,    ///< in q, unconstrained
  Guided,  ///< in q and held at `value` by a guide: a constraint row with its own reaction force
  Fixed    ///< not in q at all: the coordinate is the constant `value` (the paper's legs, alpha)
};

struct BodyCoordinate {
  CoordinateMode mode = CoordinateMode::Free;
  double value = 0.0;     ///< position of a Guided or Fixed coordinate [m or rad]
  double friction = 0.0;  ///< constant Coulomb force [N] (torque [N m] for alpha) of the guide
                          ///< rail along this coordinate, opposing its motion (paper's d_f)
  int index = -1;         ///< index in q; -1 when Fixed
};

/// What a motor can give when its torque opposes its speed (the braking quadrants of the
/// speed-torque plane). The simulator uses it; the NLP keeps the paper's eq. (17), which mirrors
/// the driving curve into the braking quadrants (a subset of either model), unless the task's
/// motor_envelope is `robot`.
enum class MotorBraking {
  /// Up to the peak torque at any speed: the back EMF then adds to the driver's voltage, so the
  /// current limit bounds the torque (a four-quadrant driver, as BLDC drivers are).
  CurrentLimit,
  /// The driving curve mirrored (eq. 17 read as the plant): braking torque falls to zero at the
  /// no-load speed like the driving torque does.
  Mirrored,
};

/// The robot file's (and solution.json's) name of a braking model: current_limit | mirrored.
inline const char* motorBrakingName(MotorBraking braking) {
  return braking == MotorBraking::CurrentLimit ? "current_limit" : "mirrored";
}

/// A joint torque interval [lower, upper] [N m].
struct TorqueRange {
  double lower = 0.0;
  double upper = 0.0;
};

/// A BLDC motor with a gearbox, with the speed-torque curve of the paper's Fig. 2.
/// Torque and speed are on the motor side; the joint sees gear_ratio times the torque and
/// 1/gear_ratio times the speed.
struct Motor {
  double gear_ratio = 1.0;  ///< gamma [-]
  double tau_max = 0.0;     ///< stall torque of the motor [N m]
  double omega_c = 0.0;     ///< motor speed up to which the full torque is available [rad/s]
  double omega_max = 0.0;   ///< no-load motor speed, where the torque falls to zero [rad/s]
  /// Optional (0: unknown): torque constant k_t [N m/A] and winding resistance R [ohm], for the
  /// electrical energy (copper loss R i², i = τ / (γ k_t) for a joint torque τ).
  double torque_constant = 0.0;
  double resistance = 0.0;
  MotorBraking braking = MotorBraking::CurrentLimit;

  bool hasElectricalModel() const { return torque_constant > 0.0 && resistance > 0.0; }
  /// Copper loss per squared joint torque, R / (γ k_t)² [W / (N m)²].
  double copperLossCoefficient() const {
    return resistance / ((gear_ratio * torque_constant) * (gear_ratio * torque_constant));
  }

  double jointTorqueLimit() const { return gear_ratio * tau_max; }
  double jointSpeedLimit() const { return omega_max / gear_ratio; }
  /// Slope of the falling part of the curve at the joint: torque lost per joint speed
  /// [N m s/rad]. This is gamma * b with b = gamma tau_max / (omega_max - omega_c) (paper eq. 17
  /// with the sign of b corrected, see shared/seed/NOTES.md).
  double jointTorqueSlope() const {
    return gear_ratio * gear_ratio * tau_max / (omega_max - omega_c);
  }
  /// Largest joint torque the motor can give at a joint speed, in the direction of that speed
  /// (Fig. 2, first quadrant, mirrored for negative speeds). Zero beyond the maximum speed.
  double maxJointTorqueAt(double joint_speed) const;
  /// The joint torques the motor can give at a joint speed: maxJointTorqueAt() in the direction
  /// of the speed and, against it, what `braking` allows.
  TorqueRange jointTorqueRangeAt(double joint_speed) const;
};

template <class Scalar>
struct Link {
  std::string name;
  Scalar mass{0.0};    ///< [kg]
  Scalar length{0.0};  ///< from the joint to the link's far end along its x axis [m]
  Vec2<Scalar> com{Vec2<Scalar>::Zero()};  ///< centre of mass in the link frame [m]
  Scalar inertia{0.0};                     ///< about the centre of mass [kg m^2]
};

template <class Scalar>
struct Joint {
  std::string name;
  int parent_frame = 0;                         ///< 0 = body, j + 1 = the link of joint j
  Vec2<Scalar> position{Vec2<Scalar>::Zero()};  ///< joint point in the parent frame [m]
  std::optional<Motor> motor;  ///< present for an actuated joint, absent for a passive one
  double lower_limit = -1e9;   ///< [rad]
  double upper_limit = 1e9;    ///< [rad]
  Link<Scalar> link;
  int index = -1;  ///< index in q

  bool actuated() const { return motor.has_value(); }
};

/// A guide rail on a foot: holds one world coordinate of the foot (for example the vertical rail
/// of the paper's single-DOF leg holds the foot's x), with Coulomb friction along the other one.
struct FootRail {
  BodyAxis held = BodyAxis::X;  ///< X or Z
  double friction = 0.0;        ///< [N], opposing the foot's motion along the rail
};

template <class Scalar>
struct Foot {
  std::string name;
  int frame = 1;                                ///< frame of the link carrying the foot
  Vec2<Scalar> position{Vec2<Scalar>::Zero()};  ///< in that frame [m]
  std::optional<FootRail> rail;
};

template <class Scalar>
struct Body {
  std::string name = "body";
  Scalar mass{0.0};
  Scalar inertia{0.0};                     ///< about the body's centre of mass [kg m^2]
  Vec2<Scalar> com{Vec2<Scalar>::Zero()};  ///< in the body frame [m]
  std::array<BodyCoordinate, 3> coordinates{};
};

template <class Scalar>
class ModelTpl {
 public:
  std::string name;
  Scalar gravity{9.81};  ///< magnitude of gravity, acting along -z [m/s^2]
  Body<Scalar> body;
  std::vector<Joint<Scalar>> joints;
  std::vector<Foot<Scalar>> feet;

  /// Orders joints parents-first, assigns coordinate indices and checks the topology.
  /// Throws InputError (a std::invalid_argument) whose field names the offending element by its
  /// index before sorting, e.g. "joints[1].parent". Call after filling the fields.
  void finalize();

  int dof() const { return dof_; }
  int frameCount() const { return static_cast<int>(joints.size()) + 1; }
  int actuatorCount() const { return static_cast<int>(actuated_joints_.size()); }
  /// Joint indices of the actuated joints, in the order of the torque vector tau.
  const std::vector<int>& actuatedJoints() const { return actuated_joints_; }
  /// The parent frame of a frame (-1 for the body).
  int parentFrame(int frame) const { return frame == 0 ? -1 : joints[frame - 1].parent_frame; }
  /// Index in q of the angle that rotates `frame` relative to its parent (-1 if none).
  int angleIndex(int frame) const;
  /// Names of the generalized coordinates in q order ("x", "z", "alpha", joint names).
  std::vector<std::string> coordinateNames() const;
  /// Name of a frame: the body's name or the link's.
  const std::string& frameName(int frame) const {
    return frame == 0 ? body.name : joints[frame - 1].link.name;
  }
  /// Frame index of a link (or "body"), -1 if no such name.
  int findFrame(const std::string& link_name) const;
  /// Index of a foot, -1 if no such name.
  int findFoot(const std::string& foot_name) const;
  /// Index in q of a body coordinate, -1 when Fixed.
  int bodyIndex(BodyAxis axis) const { return body.coordinates[static_cast<int>(axis)].index; }

  Scalar totalMass() const;

  template <class Other>
  ModelTpl<Other> cast() const;

 private:
  int dof_ = 0;
  std::vector<int> actuated_joints_;
};

using Model = ModelTpl<double>;

}  // namespace jumpopt

#include "jumpopt/model/model_impl.hpp"
