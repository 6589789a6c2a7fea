// A sequence's rotation goals and its objectives other than the distance (issue 21):
// - rotation: the body's pitch change over a phase, α(last knot) − α(first knot) = Δα, linear
//   rows (for a flight: from lift-off to touch-down, a backflip −2π);
// - time: + w Σ T_p over the free durations (held ones are constants);
// - heights: at every lift-off into a flight, −w (z + ż² / 2g) of the body (eq. 11) and
//   −w (z_c + ż_c² / 2g) of the CoM (eq. 10, the flight's apex exactly, since the CoM is a
//   projectile), with the vertical velocity held ≥ 0 there (the apex formula assumes the body
//   rises);
// - energy: eq. (13) over all phases, Σ_p h_p Σ_k w_k Σ_a (P⁺ + P⁻) with the trapezoid's w_k
//   (Hermite–Simpson: Simpson's on knots and midpoints) and the smooth split τ θ̇ = P⁺ − P⁻,
//   P⁺, P⁻ ≥ 0 (as EnergyModel::Mechanical in one stance).
#include <string>

#include "../terms/linear_rows.hpp"
#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// τ_a θ̇_a − P⁺ + P⁻ = 0 at a knot. τ_a = Σ weight_i c_i is linear in its variables, so the
/// product is G(u) w with u = (θ̇_a) alone: w = (c_0 … c_S, P⁺, P⁻), G = (weight_i θ̇_a, −1, 1).
class KnotPower final : public TermOf<KnotPower> {
 public:
  KnotPower(TermShape shape, std::vector<double> torque_weights)
      : TermOf(std::move(shape)), weights_(std::move(torque_weights)) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* u, S* /*f*/, S* G) const {
    const int count = static_cast<int>(weights_.size());
    for (int i = 0; i < count; ++i) G[i] = u[0] * weights_[i];
    G[count] = S(-1.0);
    G[count + 1] = S(1.0);
  }

 private:
  std::vector<double> weights_;
};

/// T_p Σ_j coefficient_j w_j into the objective: a phase's energy quadrature with a free
/// duration. u = (T_p); w = the phase's P⁺, P⁻.
class DurationTimesLinear final : public TermOf<DurationTimesLinear> {
 public:
  DurationTimesLinear(TermShape shape, std::vector<double> coefficients)
      : TermOf(std::move(shape)), coefficients_(std::move(coefficients)) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* u, S* /*f*/, S* G) const {
    for (std::size_t j = 0; j < coefficients_.size(); ++j) G[j] = u[0] * coefficients_[j];
  }

 private:
  std::vector<double> coefficients_;
};

/// −w (z + ż² / 2g) of the body (u = (z, ż)) or of the CoM (u = (q, q̇)) into the objective,
/// then the row ż ≥ 0 (the body's, or the CoM's).
class LiftOffApex final : public TermOf<LiftOffApex> {
 public:
  LiftOffApex(TermShape shape, bool com, double weight, double gravity)
      : TermOf(std::move(shape)), com_(com), weight_(weight), gravity_(gravity) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* /*G*/) const {
    S z = u[0], zd = u[1];
    if (com_) {
      const ModelTpl<S>& model = e.model();
      const int n = model.dof();
      const auto kin = forwardKinematics(model, segment(u, 0, n), segment(u, n, n));
      z = comPosition(model, kin).y();
      zd = comVelocity(model, kin).y();
    }
    f[0] = -weight_ * (z + zd * zd * (0.5 / gravity_));
    f[1] = zd;
  }

 private:
  bool com_ = false;
  double weight_ = 0.0, gravity_ = 9.81;
};

void addRotations(const JumpTask& task, const SequenceLayout& layout, LinearRowsBuilder& rows,
                  RowTable& table) {
  const int ia = task.model.bodyIndex(BodyAxis::Alpha);
  for (int p = 0; p < layout.knots().phaseCount(); ++p) {
    const std::optional<double>& rotation = task.phases[p].rotation;
    if (!rotation) continue;
    const int row = table.add("rotation[" + std::to_string(p) + "]", *rotation, *rotation);
    rows.add(row, {{layout.q(layout.knots().lastKnot(p), ia), 1.0},
                   {layout.q(layout.knots().firstKnot(p), ia), -1.0}});
  }
}

void addTime(const JumpTask& task, const SequenceLayout& layout, LinearRowsBuilder& rows) {
  if (task.objective.time == 0.0) return;
  Combination total;
  for (int p = 0; p < layout.knots().phaseCount(); ++p)
    if (layout.duration(p) >= 0) total.emplace_back(layout.duration(p), task.objective.time);
  if (!total.empty()) rows.add(kObjectiveRow, total);
}

void addHeights(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  const Model& model = task.model;
  const int iz = model.bodyIndex(BodyAxis::Z);
  for (int p = 1; p < layout.knots().phaseCount(); ++p) {
    if (!task.phases[p].isFlight()) continue;
    const int k = layout.knots().firstKnot(p);
    for (const bool com : {false, true}) {
      const double weight = com ? task.objective.com_height : task.objective.body_height;
      if (weight == 0.0) continue;
      TermShape shape;
      shape.rows = {kObjectiveRow, out.rows.add(std::string(com ? "liftoff_com_zd" : "liftoff_zd") +
                                                    "[" + std::to_string(k) + "]",
                                                0.0, kInfinity)};
      if (com) {
        for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.q(k, i));
        for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.qd(k, i));
      } else {
        shape.nonlinear = {layout.q(k, iz), layout.qd(k, iz)};
      }
      out.terms.push_back(
          std::make_unique<LiftOffApex>(std::move(shape), com, weight, model.gravity));
    }
  }
}

void addPowerBalance(const JumpTask& task, const SequenceLayout& layout, SequencePoint p,
                     SequenceTerms& out) {
  const Model& model = task.model;
  for (int a = 0; a < layout.actuators(); ++a) {
    const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
    TermShape shape;
    shape.rows = {out.rows.add("power[" + SequenceLayout::label(p) + "]." + joint.name, 0.0, 0.0)};
    shape.nonlinear = {layout.qdAt(p, joint.index)};
    std::vector<double> weights;
    for (const auto& [variable, weight] : layout.torqueAt(p, a)) {
      shape.linear.push_back(variable);
      weights.push_back(weight);
    }
    shape.linear.push_back(layout.powerAt(p, a, false));
    shape.linear.push_back(layout.powerAt(p, a, true));
    out.terms.push_back(std::make_unique<KnotPower>(std::move(shape), std::move(weights)));
  }
}

/// The weight of point p in its phase's ∫ P dt in units of h_p: the trapezoid's on the knots, or
/// with Hermite–Simpson Simpson's rule on knots and midpoints, h/6 (P_k + 4 P_m + P_k+1), the rule
/// the dynamics are integrated with (as Layout::quadratureWeight in one stance: the knots'
/// trapezoid with Simpson's dynamics would let power move to where it is not counted).
double quadratureWeight(const SequenceLayout& layout, SequencePoint p) {
  const PhaseKnots& knots = layout.knots();
  const int phase = layout.phaseOf(p);
  const bool end = p.k == knots.firstKnot(phase) || p.k == knots.lastKnot(phase);
  if (!layout.hasMidpoints()) return end ? 0.5 : 1.0;
  if (p.midpoint) return 2.0 / 3.0;
  return end ? 1.0 / 6.0 : 1.0 / 3.0;
}

/// Phase p's Σ_k w_k Σ_a (P⁺ + P⁻) times h_p: linear with a held T_p, else a product with it.
void addEnergyQuadrature(const JumpTask& task, const SequenceLayout& layout, int p,
                         LinearRowsBuilder& rows, SequenceTerms& out) {
  const PhaseKnots& knots = layout.knots();
  const int first = knots.firstKnot(p), last = knots.lastKnot(p);
  const double per_duration = task.objective.energy / (task.phases[p].knots - 1);
  const bool free_duration = layout.duration(p) >= 0;
  const double step = free_duration ? 1.0 : task.phases[p].duration.initial;
  Combination sum;
  for (const SequencePoint point : layout.points()) {
    if (point.k < first || point.k > last) continue;
    const double w = quadratureWeight(layout, point) * per_duration * step;
    for (int a = 0; a < layout.actuators(); ++a)
      for (const bool minus : {false, true}) sum.emplace_back(layout.powerAt(point, a, minus), w);
  }
  if (!free_duration) {
    rows.add(kObjectiveRow, sum);
    return;
  }
  TermShape shape;
  shape.rows = {kObjectiveRow};
  shape.nonlinear = {layout.duration(p)};
  std::vector<double> coefficients;
  for (const auto& [variable, weight] : sum) {
    shape.linear.push_back(variable);
    coefficients.push_back(weight);
  }
  out.terms.push_back(
      std::make_unique<DurationTimesLinear>(std::move(shape), std::move(coefficients)));
}

}  // namespace

void addSequenceGoals(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  LinearRowsBuilder rows;
  addRotations(task, layout, rows, out.rows);
  addTime(task, layout, rows);
  addHeights(task, layout, out);
  if (task.objective.energy != 0.0) {
    for (const SequencePoint p : layout.points()) addPowerBalance(task, layout, p, out);
    for (int p = 0; p < layout.knots().phaseCount(); ++p)
      addEnergyQuadrature(task, layout, p, rows, out);
  }
  if (!rows.empty()) out.terms.push_back(rows.finish());
}

double guessPitch(const JumpTask& task, int phase, double s) {
  double pitch = 0.0;
  for (int p = 0; p < phase; ++p) pitch += task.phases[p].rotation.value_or(0.0);
  return pitch + s * task.phases[phase].rotation.value_or(0.0);
}

void boundSequenceGoals(const SequenceLayout& layout, Eigen::VectorXd& lower) {
  for (const SequencePoint p : layout.points())
    for (int a = 0; a < layout.actuators(); ++a)
      for (const bool minus : {false, true})
        if (const int v = layout.powerAt(p, a, minus); v >= 0) lower[v] = 0.0;
}

}  // namespace jumpopt::trajopt::detail
