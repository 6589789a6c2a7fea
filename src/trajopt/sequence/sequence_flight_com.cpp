// A free flight's CoM rows (FlightCentreOfMass in sequence_terms.cpp) as a sum of one term per
// knot, for robots whose two knots have more jet directions (4 n + 1) than the largest jet
// (LargeJet, 24): the biped (n = 7) and the quadruped (n = 11). Each row is separable,
//   c_{k+1} − c_k − h/2 (ċ_k + ċ_{k+1}) = [c_{k+1} − h/2 ċ_{k+1}] + [−c_k − h/2 ċ_k],
//   ċ_{k+1} − ċ_k (+ g h)            = [ċ_{k+1}] + [−ċ_k + g h],
// so the two halves, each a function of one knot's (q, q̇[, T_p]) (2 n + 1 directions), add into
// the same rows (the evaluator sums the terms of a row): the same rows and exact derivatives, the
// Hessian's knot-to-knot block being zero in both forms.
#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// One knot's half of the four CoM rows: sign s = +1 for the interval's later knot, −1 for the
/// earlier one (which carries g h). u = (q, q̇[, T_p]).
class FlightComHalf final : public TermOf<FlightComHalf> {
 public:
  FlightComHalf(TermShape shape, DurationInput duration, int knots, double gravity, double sign)
      : TermOf(std::move(shape)),
        duration_(duration),
        knots_(knots),
        gravity_(gravity),
        sign_(sign) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* /*G*/) const {
    const ModelTpl<S>& model = e.model();
    const int n = model.dof();
    const auto kin = forwardKinematics(model, segment(u, 0, n), segment(u, n, n));
    const Vec2<S> c = comPosition(model, kin), v = comVelocity(model, kin);
    const S step = duration_.at(u) * (1.0 / (knots_ - 1));
    f[0] = sign_ * c.x() - v.x() * step * 0.5;
    f[1] = sign_ * c.y() - v.y() * step * 0.5;
    f[2] = sign_ * v.x();
    f[3] = sign_ * v.y();
    if (sign_ < 0) f[3] += step * gravity_;
  }

 private:
  DurationInput duration_;
  int knots_ = 2;
  double gravity_ = 9.81, sign_ = 1.0;
};

}  // namespace

bool flightComPerKnot(const SequenceLayout& layout) {
  return 4 * layout.dof() + 1 > LargeJet::kCapacity;
}

void addFlightComPerKnot(const JumpTask& task, const SequenceLayout& layout, int p, int k,
                         const std::vector<int>& rows, SequenceTerms& out) {
  const ContactPhase& phase = task.phases[p];
  for (const auto& [knot, sign] : {std::pair{k, -1.0}, std::pair{k + 1, 1.0}}) {
    TermShape half;
    half.rows = rows;
    for (int i = 0; i < layout.dof(); ++i) half.nonlinear.push_back(layout.q(knot, i));
    for (int i = 0; i < layout.dof(); ++i) half.nonlinear.push_back(layout.qd(knot, i));
    DurationInput duration;
    duration.held = phase.duration.initial;
    if (layout.duration(p) >= 0) {
      duration.input = static_cast<int>(half.nonlinear.size());
      half.nonlinear.push_back(layout.duration(p));
    }
    out.terms.push_back(std::make_unique<FlightComHalf>(std::move(half), duration, phase.knots,
                                                        task.model.gravity, sign));
  }
}

}  // namespace jumpopt::trajopt::detail
