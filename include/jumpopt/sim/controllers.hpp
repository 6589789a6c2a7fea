#pragma once
/// @file
/// Torque laws for the simulator, and the motor envelope every torque is clamped to.
///
/// A controller maps the time since the start of its phase and the robot's state to the torques
/// it asks of the actuated joints. The simulator always clamps that request to what the motor can
/// give at the joint's current speed (paper Fig. 2 and eq. 17): |τ| ≤ γ τ_max and
/// |τ| ≤ b (ω_max − γ |θ̇|), b = γ τ_max / (ω_max − ω_c). Controllers must not allocate: they are
/// called at every stage of every integration step.

#include <cassert>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "jumpopt/model/model.hpp"

namespace jumpopt::sim {

struct State {
  DofVector<double> q;
  DofVector<double> qd;
};

/// The largest torque magnitude each actuator can give in the direction of its joint's speed
/// (the driving curve of Fig. 2).
ActuatorVector<double> motorTorqueLimits(const Model& model, const DofVector<double>& qd);
/// Clamps requested torques into the motors' speed–torque envelope, the braking quadrants as
/// each motor's `braking` says.
ActuatorVector<double> clampToMotors(const Model& model, const ActuatorVector<double>& tau,
                                     const DofVector<double>& qd);

/// The feet in stance, as the simulator sees them: bit f for foot f (Model::feet's order). One
/// word, so that the simulator can hand it to a controller at every evaluation without
/// allocating.
class FootSet {
 public:
  /// Feet a set can hold (indices 0 .. kCapacity - 1).
  static constexpr int kCapacity = 32;
  /// No foot down: a flight.
  constexpr FootSet() = default;
  /// The set of `feet` (indices into Model::feet, each below kCapacity).
  template <class Feet>
  static FootSet of(const Feet& feet) {
    FootSet out;
    for (const int foot : feet) out.insert(foot);
    return out;
  }
  FootSet& insert(int foot) {
    assert(foot >= 0 && foot < kCapacity);
    bits_ |= std::uint32_t{1} << foot;
    return *this;
  }
  constexpr bool contains(int foot) const {
    return foot >= 0 && foot < kCapacity && ((bits_ >> foot) & 1U) != 0;
  }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr std::uint32_t bits() const { return bits_; }
  friend constexpr bool operator==(FootSet, FootSet) = default;

 private:
  std::uint32_t bits_ = 0;
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Requested torques (before the motor clamp) at `phase_time` seconds into the phase.
  virtual ActuatorVector<double> torque(double phase_time, const State& state) const = 0;
  /// One line for reports, for example "max torque (+1, -1)".
  virtual std::string describe() const = 0;
  /// The first phase time after `phase_time` at which the torque law is not smooth in time (a
  /// knot of a piecewise interpolant, the end of a polynomial's span), or +infinity if there is
  /// none. The simulator ends an integration step there rather than stepping across: a
  /// Runge–Kutta error estimate assumes a smooth right-hand side, so a step across a kink fails
  /// its error test and is retried smaller, a whole step's evaluations lost per kink. Kinks that
  /// depend on the state (the motor clamp) are not breaks.
  virtual double nextBreak(double /*phase_time*/) const {
    return std::numeric_limits<double>::infinity();
  }
  /// The torque request told which feet are down: the simulator calls this one, with the current
  /// phase's stance feet (empty in flight), as a robot's controller knows its contact sensors.
  /// A law that switches on contact detection rather than on the clock overrides it (and
  /// contactNextBreak); the default ignores the feet and asks torque().
  virtual ActuatorVector<double> contactTorque(double phase_time, const State& state,
                                               FootSet /*feet_down*/) const {
    return torque(phase_time, state);
  }
  /// nextBreak() of contactTorque() with these feet down (the simulator's step ends there); the
  /// default is nextBreak().
  virtual double contactNextBreak(double phase_time, FootSet /*feet_down*/) const {
    return nextBreak(phase_time);
  }
};

/// All motors off.
class ZeroTorque final : public Controller {
 public:
  explicit ZeroTorque(const Model& model) : actuators_(model.actuatorCount()) {}
  ActuatorVector<double> torque(double, const State&) const override {
    return ActuatorVector<double>::Zero(actuators_);
  }
  std::string describe() const override { return "zero torque"; }

 private:
  int actuators_;
};

/// The paper's maximum-torque strategy (Sec. IV-B): each motor gives at every instant the largest
/// torque its speed–torque curve allows, with a fixed sign per actuator (the push direction).
class MaxTorque final : public Controller {
 public:
  /// `directions`: +1 or -1 per actuator.
  MaxTorque(const Model& model, std::vector<double> directions);
  ActuatorVector<double> torque(double phase_time, const State& state) const override;
  std::string describe() const override;

 private:
  const Model* model_;
  std::vector<double> directions_;
};

/// The push direction of each actuator for a maximum-torque jump: the sign of the torque that
/// accelerates the body (or, without a body z coordinate, the centre of mass) upward at the
/// given stance state, each actuator tested alone.
std::vector<double> pushDirections(const Model& model, const State& stance_state,
                                   const std::vector<int>& stance_feet);

/// Open-loop torque from samples, linear between them; after the last sample the last value is
/// held (or zero, as chosen), before the first the first value.
class SampledTorque final : public Controller {
 public:
  /// `values`: one row per sample time, one column per actuator. Times non-decreasing; a time
  /// given twice is a step, the later row's value from that time on.
  SampledTorque(std::vector<double> times, Eigen::MatrixXd values, bool zero_after_end = false);
  ActuatorVector<double> torque(double phase_time, const State& state) const override;
  std::string describe() const override;
  /// The next sample time (the interpolant has a kink at every sample).
  double nextBreak(double phase_time) const override;

 private:
  std::vector<double> times_;
  Eigen::MatrixXd values_;
  bool zero_after_end_;
};

/// Open-loop polynomial torque τ_k(t) = Σ_i c_{k,i} (t / T)^i for t in [0, T] (time scaled by the
/// stance duration T to keep the basis well conditioned); after T it is zero or held at τ(T).
class PolynomialTorque final : public Controller {
 public:
  /// `coefficients`: one row per actuator, one column per power 0..S.
  PolynomialTorque(Eigen::MatrixXd coefficients, double duration, bool zero_after_end = true);
  ActuatorVector<double> torque(double phase_time, const State& state) const override;
  std::string describe() const override;
  /// T, where the polynomial ends (held or cut to zero).
  double nextBreak(double phase_time) const override;

 private:
  Eigen::MatrixXd coefficients_;
  double duration_;
  bool zero_after_end_;
};

/// Joint PD control of the actuated joints toward a target posture (the paper's flight
/// controller): τ = feedforward + K_p (θ* − θ) − K_d θ̇.
class JointPd final : public Controller {
 public:
  JointPd(const Model& model, Eigen::VectorXd target, double kp, double kd);
  ActuatorVector<double> torque(double phase_time, const State& state) const override;
  std::string describe() const override;

 private:
  const Model* model_;
  Eigen::VectorXd target_;
  double kp_;
  double kd_;
};

/// Stance tracking of a planned trajectory (beyond the paper, issue 7): the plan's torque as
/// feed-forward plus joint PD on the planned joint trajectory,
///   τ = τ_ff(t) + K_p (θ_plan(t) − θ) + K_d (θ̇_plan(t) − θ̇),
/// θ_plan the cubic Hermite interpolant of the knots' (θ, θ̇) (C¹, exact for the knots' own
/// velocities, unlike linear interpolation of θ). Time indexing, with t clipped to the plan's
/// [t_0, T]: the phase clock restarts at touch-down, where the plan starts; past T (a late
/// lift-off) the reference stays at the plan's last knot, so the joints are pulled back to the
/// take-off posture rather than driven on toward a stretched leg. (Indexing by the body height
/// instead would not be monotone: after a touch-down the leg first yields, then pushes.) The
/// simulator clamps the sum to the motor envelope like every other request.
class PlanTracking final : public Controller {
 public:
  /// `feedforward`: the planned torque law (owned). `knot_time`: non-decreasing (a time given
  /// twice is a step of the reference, the later knot's from that time on), the last two
  /// distinct. `theta`,
  /// `theta_dot`: actuators x knots (the actuated joints' rows of the plan). `kp`, `kd`: one gain
  /// per actuator.
  /// `theta_ddot` (optional, actuators x knots): the knots' joint accelerations; with them the
  /// reference is the quintic Hermite interpolant (C², exact for the knots' accelerations too),
  /// which follows a plan whose acceleration changes much within one interval (the backflip's
  /// last push interval, where the joints' acceleration falls to zero by lift-off: the cubic's
  /// rate lagged the plan's by 0.09 rad/s, 0.8 N m through the knees' K_d).
  PlanTracking(const Model& model, std::unique_ptr<Controller> feedforward,
               std::vector<double> knot_time, Eigen::MatrixXd theta, Eigen::MatrixXd theta_dot,
               Eigen::VectorXd kp, Eigen::VectorXd kd, Eigen::MatrixXd theta_ddot = {});
  ActuatorVector<double> torque(double phase_time, const State& state) const override;
  std::string describe() const override;
  /// The feed-forward's next break or the next knot (the Hermite reference is only C¹ there).
  double nextBreak(double phase_time) const override;
  /// The reference joint angles and rates at `phase_time` (clipped to the knots' span).
  void reference(double phase_time, ActuatorVector<double>& theta,
                 ActuatorVector<double>& theta_dot) const;

 private:
  /// reference() on the knot interval ending at knot `i`, of length `h`, at its fraction `s`.
  void quinticReference(Eigen::Index i, double h, double s, ActuatorVector<double>& theta,
                        ActuatorVector<double>& theta_dot) const;

  const Model* model_;
  std::unique_ptr<Controller> feedforward_;
  std::vector<double> time_;
  Eigen::MatrixXd theta_;
  Eigen::MatrixXd theta_dot_;
  Eigen::MatrixXd theta_ddot_;  ///< empty: the cubic reference
  Eigen::VectorXd kp_;
  Eigen::VectorXd kd_;
};

}  // namespace jumpopt::sim
