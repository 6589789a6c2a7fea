#pragma once
/// @file
/// The stance phase of a jump transcribed by direct collocation into one sparse NLP (paper
/// Sec. III), with exact first and second derivatives.
///
/// Structure. The NLP is a sum of small terms, each of the form rows = f(u) + G(u) w: u are a
/// few variables that enter nonlinearly (a knot's q and q̇, or T), w variables that enter
/// linearly with coefficients depending on u (q̈, d, τ's coefficients, slacks). A term is
/// evaluated in double for values, and in second-order jets seeded on u for derivatives: the
/// Jacobian is ∂f/∂u + Σ ∂G/∂u w and G, and the Hessian of the Lagrangian gets
/// Σ λ (∂²f/∂u² + Σ ∂²G/∂u² w) and the cross terms λ ∂G/∂u. Sparsity is found once by evaluating
/// every term at two random points (structural zeros stay exact zeros in jet arithmetic).
///
/// Terms, per knot k: dynamics M q̈ + C − Q_friction − B τ − Jᵀ d = 0 (n rows); kinematics at
/// acceleration level J q̈ + J̇ q̇ = 0, position h(q) = p and velocity J q̇ = 0 (m rows each);
/// motor polyhedron (eq. 17, 3 rows per actuator); friction cone (eq. 20) and unilateral
/// normal force. Per interval: the defects (eq. 14 or Hermite–Simpson). At take-off: zero contact
/// force (eq. 21), upward CoM velocity (eq. 22), the objective (eqs. 10, 11), the goal height.
///
/// Design variables (JumpTask::gear_ratio, link_lengths). A free γ makes the actuator's motor
/// rows a Motor term in u = (γ), w = (τ, θ̇), divided by γ / γ₀ so that the bounds stay constant,
/// and enters the electrical Power rows' copper loss. Free link lengths are extra jet directions
/// of every term that depends on the geometry (knots, slack defects, take-off, gait flight and
/// impact): the term rebuilds the scaled links' fields of a scratch model from its inputs. With
/// them a knot of the single leg has 2 n + 2 = 10 directions, so every term uses the 24-direction
/// jet (the jet type is chosen by the largest term).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "jumpopt/solve/nlp.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt::trajopt {

/// The optimized stance trajectory at the knots, read from a point of the NLP.
struct JumpTrajectory {
  Eigen::VectorXd time;   ///< t[k] [s]
  Eigen::MatrixXd q;      ///< n x N
  Eigen::MatrixXd qd;     ///< n x N
  Eigen::MatrixXd qdd;    ///< n x N
  Eigen::MatrixXd force;  ///< m x N, the constraint forces d (one row per constraint row)
  Eigen::MatrixXd tau;    ///< actuators x N
  /// τ(t) = Σ_i c_i (t / T)^i, actuators x (S + 1); empty when τ has one value per knot.
  Eigen::MatrixXd tau_coefficients;
  double duration = 0.0;       ///< T [s]
  std::vector<double> foot_x;  ///< stance feet positions [m]
  /// The design: γ per actuator (the motors' when held) and the lengths of the task's
  /// link_lengths, in their order (held ones at their value) [m].
  std::vector<double> gear_ratio;
  std::vector<double> link_length;
  double body_apex = 0.0;  ///< predicted by eq. (11) from the last knot [m]
  double com_apex = 0.0;   ///< predicted by eq. (10) from the last knot [m]
  /// Ẽ of eq. (13): the trapezoid rule of Σ |τ θ̇| over the knots [J].
  double energy = 0.0;
  /// The same for the positive electrical power τ θ̇ + R (τ / γ k_t)² (NaN without the motors'
  /// electrical constants) [J].
  double electrical_energy = 0.0;
  /// Gaits: the impact and the flight of the cycle.
  struct Gait {
    double touchdown_vertical_velocity = 0.0;  ///< ż⁻ [m/s]
    Eigen::VectorXd impulse;                   ///< ξ, one per constraint row [N s]
    double flight_time = 0.0;                  ///< [s]
    double step_length = 0.0;                  ///< |Δx| per cycle [m]
    /// The CoM's flight apex above its touch-down height: the clearance of the foot held in
    /// the touch-down posture [m].
    double foot_clearance = 0.0;
    double cost_of_transport = 0.0;  ///< η of eq. (38)
  };
  std::optional<Gait> gait;
  /// Hermite–Simpson: the intervals' midpoints, one column per interval (N − 1). q and q̇ are the
  /// Hermite interpolants the midpoint's dynamics and contact constraint hold at; τ is the
  /// polynomial at the midpoint's time, or with one τ per knot the mean of its two knots (linear
  /// interpolation, which the verification applies too).
  struct Midpoints {
    Eigen::VectorXd time;
    Eigen::MatrixXd q, qd, qdd, force, tau;
  };
  std::optional<Midpoints> midpoints;
};

/// Sizes of the transcription, for documentation and the consistency argument.
struct TranscriptionCounts {
  int variables = 0;
  int fixed_variables = 0;  ///< variables whose bounds are equal (held values)
  int equalities = 0;
  int inequalities = 0;
};

class JumpProblem final : public NlpProblem {
 public:
  /// Throws InputError for a task it cannot transcribe (no stance foot, N < 2, a
  /// foot without position, too many derivative directions).
  explicit JumpProblem(JumpTask task);
  ~JumpProblem() override;
  JumpProblem(JumpProblem&&) noexcept;

  const JumpTask& task() const;
  /// The default initial guess: a simulated maximum-torque push from the crouched posture,
  /// sampled at the knots (or, if that push does not take off, a straight-line interpolation).
  Eigen::VectorXd defaultInitialGuess() const;
  /// The initial guess from a previous trajectory (warm start); its knots are resampled.
  Eigen::VectorXd initialGuessFrom(const JumpTrajectory& previous) const;
  /// Sets the point DoInitialPoint() returns (by default defaultInitialGuess()).
  void setInitialPoint(Eigen::VectorXd x);

  JumpTrajectory trajectory(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  TranscriptionCounts counts() const;
  /// A human-readable name for variable i and for constraint row r ("q[3].hip", "dyn[2].z").
  std::string variableName(int i) const;
  std::string constraintName(int r) const;

 protected:
  int DoNumVariables() const override;
  int DoNumConstraints() const override;
  void DoVariableBounds(Ref lower, Ref upper) const override;
  void DoConstraintBounds(Ref lower, Ref upper) const override;
  void DoInitialPoint(Ref x) const override;
  double DoObjective(const ConstRef& x) override;
  void DoObjectiveGradient(const ConstRef& x, Ref gradient) override;
  void DoConstraints(const ConstRef& x, Ref g) override;
  SparsityPattern DoJacobianSparsity() const override;
  void DoJacobianValues(const ConstRef& x, Ref values) override;
  bool DoHasExactHessian() const override { return true; }
  SparsityPattern DoHessianSparsity() const override;
  void DoHessianValues(const ConstRef& x, double sigma_f, const ConstRef& lambda,
                       Ref values) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace jumpopt::trajopt
