#pragma once
// Where every decision variable and constraint row of a JumpProblem lives (internal).
#include <string>
#include <utility>
#include <vector>

#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt::trajopt::detail {

/// A linear combination of variables: Σ weight · x[index].
using Combination = std::vector<std::pair<int, double>>;

/// Where the path constraints of Sec. III-C (motor polyhedron, friction cone, normal force) and
/// the power balance hold: at the knots, and with Hermite–Simpson at the intervals' midpoints
/// too (linear rows in the midpoint's τ, q̇ and d, as at the knots).
struct PathPoint {
  int k = 0;
  bool midpoint = false;  ///< the midpoint of interval k → k + 1
};

/// The variable vector, in this order: per knot q, q̇, q̈ and (per-knot forces) d; per interval
/// the projection slacks of the q and q̇ defects; τ (coefficients or per-knot values); the
/// polynomial coefficients of d (Paper); T; the stance feet's x; the power split; the gait's
/// variables (or a jump's Ẽ and h_max for eq. 29); then the free design values: gear ratios, then link lengths; last, for
/// Hermite–Simpson, per interval the midpoint's q, q̇, q̈ and d, then (with a power split) the
/// midpoints' P⁺ and P⁻.
class Layout {
 public:
  Layout(const JumpTask& task, const ConstraintSet& constraints);

  int variables() const { return size_; }
  int dof() const { return n_; }
  int rows() const { return m_; }
  int knots() const { return knots_; }
  int actuators() const { return actuators_; }
  int order() const { return order_; }
  bool hasSlacks() const { return slack_q_ >= 0; }
  bool forcePerKnot() const { return force_per_knot_; }
  bool torquePerKnot() const { return torque_per_knot_; }

  int q(int k, int i) const { return q_ + k * stride_ + i; }
  int qd(int k, int i) const { return q_ + k * stride_ + n_ + i; }
  int qdd(int k, int i) const { return q_ + k * stride_ + 2 * n_ + i; }
  /// A per-knot force variable (forcePerKnot() only).
  int force(int k, int r) const { return q_ + k * stride_ + 3 * n_ + r; }
  int slackQ(int k, int r) const { return slack_q_ + k * 2 * m_ + r; }
  int slackQd(int k, int r) const { return slack_q_ + k * 2 * m_ + m_ + r; }
  int torqueCoefficient(int i, int a) const { return torque_ + i * actuators_ + a; }
  int torqueAtKnot(int k, int a) const { return torque_ + k * actuators_ + a; }
  int forceCoefficient(int i, int r) const { return force_poly_ + i * m_ + r; }
  int duration() const { return duration_; }  ///< -1 when T is held
  bool hasPowerSplit() const { return power_ >= 0; }
  /// P⁺ and P⁻ of actuator a at knot k (the smooth energy: τ θ̇ = P⁺ − P⁻).
  int powerPlus(int k, int a) const { return power_ + (k * actuators_ + a) * 2; }
  int powerMinus(int k, int a) const { return power_ + (k * actuators_ + a) * 2 + 1; }
  bool isGait() const { return gait_ >= 0; }
  /// Gait variables: ż⁻, the impact impulse ξ_r, the cycle's energy Ẽ and step length |Δx|.
  int touchdownVelocity() const { return gait_; }
  int impulse(int r) const { return gait_ + 1 + r; }
  int cycleEnergy() const { return gait_ + 1 + m_; }
  int stepLength() const { return gait_ + 2 + m_; }
  /// Eq. (29) for a jump (objective.cost_of_transport without a gait): the stance's energy Ẽ
  /// and h_max as variables.
  bool hasJumpCostOfTransport() const { return jump_cot_ >= 0; }
  int stanceEnergy() const { return jump_cot_; }
  int heightVariable() const { return jump_cot_ + 1; }
  int footX(int s) const { return foot_x_.empty() ? -1 : foot_x_[s]; }
  /// γ of actuator a, -1 when held.
  int gearRatio(int a) const { return gear_.empty() ? -1 : gear_[a]; }
  /// Length of the task's link_lengths[i], -1 when held.
  int linkLength(int i) const { return length_.empty() ? -1 : length_[i]; }
  /// The free link lengths' variables, in the order of task.link_lengths.
  const std::vector<int>& freeLinkLengths() const { return free_lengths_; }

  /// Hermite–Simpson: the midpoint of interval k (between knots k and k + 1) has its own q, q̇,
  /// q̈ and d variables, in the knots' order (hasMidpoints() only).
  bool hasMidpoints() const { return midpoint_ >= 0; }
  int midQ(int k, int i) const { return midpoint_ + k * stride_ + i; }
  int midQd(int k, int i) const { return midpoint_ + k * stride_ + n_ + i; }
  int midQdd(int k, int i) const { return midpoint_ + k * stride_ + 2 * n_ + i; }
  int midForce(int k, int r) const { return midpoint_ + k * stride_ + 3 * n_ + r; }
  /// P⁺ and P⁻ of actuator a at the midpoint of interval k (hasMidpoints() and hasPowerSplit()).
  int powerPlusMid(int k, int a) const { return mid_power_ + (k * actuators_ + a) * 2; }
  int powerMinusMid(int k, int a) const { return mid_power_ + (k * actuators_ + a) * 2 + 1; }
  /// Normalized time of the midpoint of interval k.
  double midpointPhase(int k) const { return (k + 0.5) / (knots_ - 1); }
  /// τ_a at the midpoint of interval k: the polynomial at midpointPhase(k), or with one τ per knot
  /// the mean of the two knots' values (what the verification's linear interpolation applies).
  Combination torqueAtMidpoint(int k, int a) const;

  /// The weight of knot k (or of the midpoint of interval k) in ∫ P dt, in units of
  /// Δt = T / (N − 1): the trapezoid rule on the knots, or with Hermite–Simpson Simpson's rule on
  /// knots and midpoints (Δt/6 (P_k + 4 P_m + P_k+1) per interval), the rule the dynamics are
  /// integrated with. The knots' trapezoid with Simpson dynamics would let the optimizer move
  /// power between knots where it is not counted.
  double quadratureWeight(int k, bool midpoint) const {
    const bool end = k == 0 || k == knots_ - 1;
    if (!hasMidpoints()) return end ? 0.5 : 1.0;
    if (midpoint) return 2.0 / 3.0;
    return end ? 1.0 / 6.0 : 1.0 / 3.0;
  }
  /// Normalized time s = t / T of knot k.
  double knotPhase(int k) const { return static_cast<double>(k) / (knots_ - 1); }
  /// τ_a at knot k as a combination of variables.
  Combination torqueAt(int k, int a) const;
  /// d_r at knot k as a combination of variables.
  Combination forceAt(int k, int r) const;

  /// The knots, then with Hermite–Simpson the midpoints.
  std::vector<PathPoint> pathPoints() const;
  Combination torqueAt(PathPoint p, int a) const {
    return p.midpoint ? torqueAtMidpoint(p.k, a) : torqueAt(p.k, a);
  }
  Combination forceAt(PathPoint p, int r) const {
    return p.midpoint ? Combination{{midForce(p.k, r), 1.0}} : forceAt(p.k, r);
  }
  int qdAt(PathPoint p, int i) const { return p.midpoint ? midQd(p.k, i) : qd(p.k, i); }
  int powerPlusAt(PathPoint p, int a) const {
    return p.midpoint ? powerPlusMid(p.k, a) : powerPlus(p.k, a);
  }
  int powerMinusAt(PathPoint p, int a) const {
    return p.midpoint ? powerMinusMid(p.k, a) : powerMinus(p.k, a);
  }
  double quadratureWeight(PathPoint p) const { return quadratureWeight(p.k, p.midpoint); }

  std::string name(int index, const std::vector<std::string>& coordinates,
                   const std::vector<std::string>& actuators,
                   const std::vector<std::string>& rows) const;

 private:
  int n_ = 0, m_ = 0, knots_ = 0, actuators_ = 0, order_ = 0;
  bool torque_per_knot_ = false;
  bool force_per_knot_ = false;
  int stride_ = 0;
  int q_ = 0, slack_q_ = -1, torque_ = 0, force_poly_ = -1, duration_ = -1, power_ = -1, gait_ = -1;
  int midpoint_ = -1;
  int jump_cot_ = -1;
  int mid_power_ = -1;
  std::vector<int> foot_x_;
  std::vector<int> gear_, length_, free_lengths_;
  std::vector<std::string> length_names_;
  int design_ = -1;  ///< first design variable (gear ratios, link lengths), -1 if none
  int size_ = 0;
};

}  // namespace jumpopt::trajopt::detail
