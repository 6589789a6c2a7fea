#pragma once
// Where the variables of a contact sequence's NLP live (internal; issue 21, step 2).
//
// Per knot of the sequence (PhaseKnots' numbering) q, q̇, q̈ and the contact forces d of its
// phase's ConstraintSet (none in a flight without guides); then per phase its torque, a
// polynomial of order S = min(task.order, N_p − 1) in t / T_p (S = N_p − 1: one value per knot);
// then each phase's T when free; then per touch-down boundary the impulse ξ of the later phase's
// ConstraintSet; then the first phase's free foot positions; then, with an energy objective, the
// power split P⁺, P⁻ per knot and actuator; last, with Hermite–Simpson, per interval of every
// phase the midpoint's q, q̇, q̈ and d (its phase's set), then with an energy objective the
// midpoints' P⁺, P⁻.
#include <string>
#include <vector>

#include "../layout.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt::trajopt::detail {

/// Where a sequence's path rows hold: a knot, or with Hermite–Simpson the midpoint of the
/// interval k → k + 1 inside k's phase (sequence_midpoints.cpp).
struct SequencePoint {
  int k = 0;
  bool midpoint = false;
};

class SequenceLayout {
 public:
  /// `contacts[p]` is phase p's ConstraintSet; all three are referenced, not copied.
  SequenceLayout(const JumpTask& task, const std::vector<ConstraintSet>& contacts);

  int variables() const { return size_; }
  int dof() const { return n_; }
  int actuators() const { return actuators_; }
  const PhaseKnots& knots() const { return knots_; }
  const std::vector<PhaseBoundary>& boundaries() const { return boundaries_; }
  /// Phase p's contact constraints.
  const ConstraintSet& contacts(int phase) const { return (*contacts_)[phase]; }
  /// The ConstraintSet of knot k's phase.
  const ConstraintSet& contactsAt(int k) const { return contacts(knots_.phaseOf(k)); }

  int q(int k, int i) const { return knot_[k] + i; }
  int qd(int k, int i) const { return knot_[k] + n_ + i; }
  int qdd(int k, int i) const { return knot_[k] + 2 * n_ + i; }
  /// d_r at knot k, r a row of contactsAt(k).
  int force(int k, int r) const { return knot_[k] + 3 * n_ + r; }
  /// τ_a at knot k as a combination of variables: Σ c_i (t / T_p)^i, or the knot's own value.
  Combination torqueAt(int k, int a) const;
  /// Every torque variable (coefficient or per-knot value), for the tie-break ε Σ c².
  const std::vector<int>& torqueVariables() const { return torque_variables_; }
  /// T of phase p, -1 when held.
  int duration(int p) const { return duration_[p]; }
  /// ξ_r of boundary b (a touch-down), r a row of the later phase's set; -1 without a touch-down.
  int impulse(int b, int r) const { return impulse_[b] < 0 ? -1 : impulse_[b] + r; }
  /// x of the first phase's stance foot s (task.foot_x[s]), -1 when held.
  int footX(int s) const { return foot_x_[s]; }
  /// With an energy objective, P⁺ (`minus` false) or P⁻ of actuator a at knot k, τ θ̇ = P⁺ − P⁻
  /// (sequence_goals.cpp); -1 without.
  int power(int k, int a, bool minus) const {
    return power_ < 0 ? -1 : power_ + (k * actuators_ + a) * 2 + (minus ? 1 : 0);
  }

  /// Hermite–Simpson (task.scheme): every interval has midpoint variables.
  bool hasMidpoints() const { return !midpoint_.empty(); }
  /// The knots, then with Hermite–Simpson the intervals' midpoints (in knot order).
  std::vector<SequencePoint> points() const;
  /// The phase of point p (a midpoint's is its interval's).
  int phaseOf(SequencePoint p) const { return knots_.phaseOf(p.k); }
  int qAt(SequencePoint p, int i) const { return p.midpoint ? midpoint_[p.k] + i : q(p.k, i); }
  int qdAt(SequencePoint p, int i) const {
    return p.midpoint ? midpoint_[p.k] + n_ + i : qd(p.k, i);
  }
  int qddAt(SequencePoint p, int i) const {
    return p.midpoint ? midpoint_[p.k] + 2 * n_ + i : qdd(p.k, i);
  }
  int forceAt(SequencePoint p, int r) const {
    return p.midpoint ? midpoint_[p.k] + 3 * n_ + r : force(p.k, r);
  }
  /// τ_a at p; at a midpoint the mean of its two knots' τ, the linear interpolation the
  /// verification replays between knots.
  Combination torqueAt(SequencePoint p, int a) const;
  /// P⁺ or P⁻ of actuator a at p (-1 without an energy objective).
  int powerAt(SequencePoint p, int a, bool minus) const;
  /// "k" for a knot, "k.5" for a midpoint: the index in a row's name.
  static std::string label(SequencePoint p) {
    return std::to_string(p.k) + (p.midpoint ? ".5" : "");
  }

 private:
  void placeMidpoints(const JumpTask& task, int& next);

  int n_ = 0, actuators_ = 0;
  PhaseKnots knots_;
  std::vector<PhaseBoundary> boundaries_;
  const std::vector<ConstraintSet>* contacts_;
  std::vector<int> knot_, duration_, impulse_, foot_x_;
  std::vector<int> torque_, order_;  ///< per phase: first torque variable, S_p
  std::vector<int> torque_variables_;
  int power_ = -1;  ///< first P⁺, -1 without an energy objective
  /// Hermite–Simpson: per knot the first variable of the midpoint of the interval it starts (-1
  /// for a phase's last knot), and its interval's number among all intervals; empty without.
  std::vector<int> midpoint_, interval_;
  int midpoint_power_ = -1;  ///< the midpoints' first P⁺, -1 without
  int size_ = 0;
};

}  // namespace jumpopt::trajopt::detail
