// A free flight's CoM rows, one term per knot (sequence_terms.hpp). The rows of interval k,
//   c_{k+1} − c_k − h/2 (ċ_k + ċ_{k+1}) = 0,  ẋ_c,k+1 − ẋ_c,k = 0,  ż_c,k+1 − ż_c,k + g h = 0,
// are sums of one function of knot k and one of knot k + 1, so each knot's term adds its share
// to the rows of the intervals it bounds (the evaluator sums terms into shared rows). A term then
// has 2 n jet directions, as a knot's dynamics, instead of 4 n + 1 for a whole interval: the
// two-DOF leg's sequence runs in the 8-direction jet, the biped's and the quadruped's fit the
// 24-direction one at all. With a free T_p, h enters linearly: T_p is a linear input whose
// coefficient is the knot's CoM velocity (and g for the ż row).
#include <string>

#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// Knot k's share of the CoM rows of the interval it ends (k − 1, k) and of the one it starts
/// (k, k + 1), in that order, four rows each (x, z, ẋ, ż). u = (q_k, q̇_k); w = (T_p) when free.
class FlightComKnot final : public TermOf<FlightComKnot> {
 public:
  FlightComKnot(TermShape shape, bool ends, bool starts, double held_step, bool free_duration,
                int knots, double gravity)
      : TermOf(std::move(shape)),
        ends_(ends),
        starts_(starts),
        held_step_(held_step),
        free_duration_(free_duration),
        per_duration_(1.0 / (knots - 1)),
        gravity_(gravity) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* G) const {
    const ModelTpl<S>& model = e.model();
    const int n = model.dof();
    const auto kin = forwardKinematics(model, segment(u, 0, n), segment(u, n, n));
    const Vec2<S> c = comPosition(model, kin), v = comVelocity(model, kin);
    int row = 0;
    for (const double sign : {1.0, -1.0}) {  // + the interval it ends, − the one it starts
      if ((sign > 0 && !ends_) || (sign < 0 && !starts_)) continue;
      // The position rows: ± c − h/2 v, the velocity rows: ± ċ, and + g h in the one it starts.
      for (int axis = 0; axis < 2; ++axis) {
        f[row + axis] = sign * c[axis];
        f[row + 2 + axis] = sign * v[axis];
        if (free_duration_)
          G[row + axis] = v[axis] * (-0.5 * per_duration_);
        else
          f[row + axis] -= v[axis] * (0.5 * held_step_);
      }
      if (sign < 0) {
        if (free_duration_)
          G[row + 3] = S(gravity_ * per_duration_);
        else
          f[row + 3] += S(gravity_ * held_step_);
      }
      row += 4;
    }
  }

 private:
  bool ends_ = false, starts_ = false;
  double held_step_ = 0.0;  ///< h when T_p is held [s]
  bool free_duration_ = false;
  double per_duration_ = 1.0;  ///< h / T_p = 1 / (N_p − 1)
  double gravity_ = 9.81;
};

void appendKnotState(const SequenceLayout& layout, int k, std::vector<int>& out) {
  for (int i = 0; i < layout.dof(); ++i) out.push_back(layout.q(k, i));
  for (int i = 0; i < layout.dof(); ++i) out.push_back(layout.qd(k, i));
}

}  // namespace

void addFlightCentreOfMass(const JumpTask& task, const SequenceLayout& layout, int p,
                           SequenceTerms& out) {
  const PhaseKnots& knots = layout.knots();
  const int first = knots.firstKnot(p), last = knots.lastKnot(p);
  const ContactPhase& phase = task.phases[p];
  // The rows of each interval, in the order the whole-interval term had them.
  std::vector<int> rows;
  for (int k = first; k < last; ++k)
    for (const char* name : {"flight_com.x", "flight_com.z", "flight_com.xd", "flight_com.zd"})
      rows.push_back(out.rows.add(std::string(name) + "[" + std::to_string(k) + "]", 0, 0));
  const bool free_duration = layout.duration(p) >= 0;
  const double held_step = phase.duration.initial / (phase.knots - 1);
  for (int k = first; k <= last; ++k) {
    TermShape shape;
    const bool ends = k > first, starts = k < last;
    const int interval = k - first;  // the one it starts; interval − 1 the one it ends
    if (ends)
      for (int r = 0; r < 4; ++r) shape.rows.push_back(rows[4 * (interval - 1) + r]);
    if (starts)
      for (int r = 0; r < 4; ++r) shape.rows.push_back(rows[4 * interval + r]);
    appendKnotState(layout, k, shape.nonlinear);
    if (free_duration) shape.linear.push_back(layout.duration(p));
    out.terms.push_back(std::make_unique<FlightComKnot>(std::move(shape), ends, starts, held_step,
                                                        free_duration, phase.knots,
                                                        task.model.gravity));
  }
}

}  // namespace jumpopt::trajopt::detail
