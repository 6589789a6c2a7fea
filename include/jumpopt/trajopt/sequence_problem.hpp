#pragma once
/// @file
/// A contact sequence (JumpTask::phases, issue 21) transcribed into one sparse NLP with exact
/// derivatives, as JumpProblem does for one stance, from the same kind of terms (docs/method.md,
/// "Contact sequences"). Per knot q, q̇, q̈, τ and its phase's contact forces d, with that phase's
/// dynamics (a flight: no contact forces, the full floating-base dynamics under the motors'
/// torques, so the legs move in the air); per phase the trapezoidal defects with its own
/// Δt = T_p / (N_p − 1) (in a free flight the body's x and z rows written for the CoM, a
/// projectile at the knots exactly); across each boundary q continuous, q̇ too unless a foot touches down;
/// a lift-off foot's force zero at its phase's last knot; a touch-down foot on the ground at the
/// next phase's first knot with the plastic impact of eq. (35), its impulse ξ as variables.
///
/// What it covers so far: flat ground (slope 0), the trapezoidal scheme, per phase a torque
/// polynomial of order S = min(task `order`, N_p − 1) in t / T_p (S = N_p − 1: one value per
/// knot; a polynomial keeps the optimizer from exciting the flight's joints knot by knot, where
/// the trapezoid rule's error pays for distance), the motor polyhedron with the motors' own γ, the joint limits and the least body height at
/// every knot, the feet in the air above the ground at every knot, a static start and (when the
/// last phase is a stance) a final stance at rest, q̇ = 0 at the last knot; a phase's body
/// rotation (ContactPhase::rotation). Objectives: the distance (the body's x at the last knot),
/// the heights at each lift-off into a flight, the energy (eq. 13 over all phases), the time
/// (Σ T_p), and the torque tie-break. On terrain (JumpTask::terrain, sequence_terrain.cpp):
/// touch-downs on a step's top within its interval, each surface's friction cone, the robot above
/// the steps and keep-out boxes at every knot, and landing targets. The simulator's check of a
/// plan: sequence_verification.hpp.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "jumpopt/solve/nlp.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt::trajopt {

/// The knots of a solved (or guessed) sequence, in PhaseKnots' numbering.
struct SequencePlan {
  std::vector<int> phase;         ///< phase of each knot
  std::vector<double> t;          ///< time of each knot [s]
  Eigen::MatrixXd q, qd;          ///< knots x dof
  Eigen::MatrixXd tau;            ///< knots x actuators [N m]
  std::vector<double> durations;  ///< T_p per phase [s]
};

/// How a guess from the phases is shaped (SequenceProblem::guess); multistart varies it.
struct SequenceGuessOptions {
  /// The key postures from the phases (guess(options)'s doc); false: the seed posture held with
  /// the body a projectile over each flight, the default while the key postures' guess does not
  /// converge on the forward jump (docs/method.md, "Contact sequences").
  bool key_postures = false;
  double flight_speed = 0.5;       ///< the body's forward speed over each flight [m/s]
  double flight_time_scale = 1.0;  ///< each free flight's initial duration times this, in bounds
  /// Amplitude of a smooth random curve added to every joint angle over time [rad]; 0: none.
  double perturbation = 0.0;
  unsigned seed = 0;  ///< of that curve
};

/// `count` multistart guesses from `seed`: the default first, then four other flight speeds and
/// durations, then those five again with random perturbations.
std::vector<SequenceGuessOptions> multistartGuesses(int count, unsigned seed = 1);

class SequenceProblem final : public NlpProblem {
 public:
  /// Throws InputError for a task it cannot transcribe, naming the field.
  explicit SequenceProblem(JumpTask task);
  ~SequenceProblem() override;
  SequenceProblem(SequenceProblem&&) noexcept;

  const JumpTask& task() const;
  /// A guess from the phases (docs/method.md, "Contact sequences"): crouched at rest at the
  /// start, extended at each lift-off, tucked in each flight with the CoM on its parabola and
  /// the rotation spread linearly, the landing posture at touch-down, the weight on the stance
  /// feet; within the variables' bounds.
  Eigen::VectorXd guess(const SequenceGuessOptions& options) const;
  /// The guess with the default options but the flight speed [m/s].
  Eigen::VectorXd guess(double flight_speed = 0.5) const;
  /// The point of a previous plan of this task's phases and knot counts (a warm start), within
  /// the variables' bounds: q, q̇, τ and the durations as the plan has them, the rest rebuilt
  /// from the NLP's rows at the plan (sequence_warm_start.hpp), so that a solved plan gives back
  /// its optimum. Throws std::invalid_argument for a plan of other knots, phases or columns
  /// (files::readSequenceWarmStart checks a result file against the task first).
  Eigen::VectorXd initialGuessFrom(const SequencePlan& plan) const;
  void setInitialPoint(Eigen::VectorXd x);
  SequencePlan plan(const Eigen::Ref<const Eigen::VectorXd>& x) const;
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
