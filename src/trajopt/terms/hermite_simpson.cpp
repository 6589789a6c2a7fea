// Hermite–Simpson collocation (compressed form's equations, with the midpoint state as
// variables): per interval, the dynamics and J q̈ + J̇ q̇ = 0 at the midpoint (a dynamics term on
// the midpoint's variables, τ from Layout::torqueAtMidpoint), then the Hermite interpolation and
// Simpson defect rows. Carrying q_m and q̇_m as variables tied by linear rows is the same NLP
// with q_m and q̇_m eliminated, but keeps the midpoint term at 2n jet directions: in terms of
// the knots it would need 6n + 1 (25 for the single leg, LargeJet holds 24).
#include <string>

#include "dynamics.hpp"
#include "families.hpp"
#include "interval_states.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// The rows of interval k → k + 1, h = T / (N − 1), n each:
///   q_m − (q_k + q_{k+1}) / 2 − h/8 (q̇_k − q̇_{k+1}) = 0        (the Hermite midpoint state)
///   q̇_m − (q̇_k + q̇_{k+1}) / 2 − h/8 (q̈_k − q̈_{k+1}) = 0
///   q_{k+1} − q_k − h/6 (q̇_k + 4 q̇_m + q̇_{k+1}) = 0             (the Simpson defects)
///   q̇_{k+1} − q̇_k − h/6 (q̈_k + 4 q̈_m + q̈_{k+1}) = 0
/// Every variable enters linearly; only T (the nonlinear input, if free) multiplies some.
class HermiteSimpsonDefect final : public TermOf<HermiteSimpsonDefect> {
 public:
  HermiteSimpsonDefect(TermShape shape, std::vector<DefectInput> inputs, DurationInput duration,
                       int knots)
      : TermOf(std::move(shape)), inputs_(std::move(inputs)), duration_(duration), knots_(knots) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* /*f*/, S* G) const {
    const int n = e.model().dof();
    const int lin = linearCount();
    const S step = duration_.at(u) * (1.0 / (knots_ - 1));
    const S eighth = step * 0.125;
    const S sixth = step * (1.0 / 6.0);
    const int interp_q = 0, interp_v = n, defect_q = 2 * n, defect_v = 3 * n;
    const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
    using K = DefectInput::Kind;
    for (int j = 0; j < lin; ++j) {
      const DefectInput& input = inputs_[j];
      const int i = input.index;
      switch (input.kind) {
        case K::Q0:
        case K::Q1:
          g(interp_q + i, j) = S(-0.5);
          g(defect_q + i, j) = S(input.kind == K::Q1 ? 1.0 : -1.0);
          break;
        case K::V0:
        case K::V1:
          g(interp_q + i, j) = input.kind == K::V0 ? -eighth : eighth;
          g(interp_v + i, j) = S(-0.5);
          g(defect_q + i, j) = -sixth;
          g(defect_v + i, j) = S(input.kind == K::V1 ? 1.0 : -1.0);
          break;
        case K::A0:
        case K::A1:
          g(interp_v + i, j) = input.kind == K::A0 ? -eighth : eighth;
          g(defect_v + i, j) = -sixth;
          break;
        case K::QM:
          g(interp_q + i, j) = S(1.0);
          break;
        case K::VM:
          g(interp_v + i, j) = S(1.0);
          g(defect_q + i, j) = sixth * -4.0;
          break;
        case K::AM:
          g(defect_v + i, j) = sixth * -4.0;
          break;
        default:
          break;
      }
    }
  }

 private:
  std::vector<DefectInput> inputs_;
  DurationInput duration_;
  int knots_ = 2;
};

/// The midpoint's dynamics term of interval k.
void addMidpointDynamics(TermAssembly& assembly, int k) {
  const Layout& layout = assembly.layout();
  const int n = layout.dof();
  const int m = layout.rows();
  const std::string at = "[" + std::to_string(k) + ".5].";
  TermShape shape;
  DynamicsRows rows;
  rows.acceleration = n;
  for (int i = 0; i < n; ++i)
    shape.rows.push_back(assembly.addRow("dynamics" + at + assembly.coordinateNames()[i], 0, 0));
  for (int r = 0; r < m; ++r)
    shape.rows.push_back(assembly.addRow("acceleration" + at + assembly.rowLabels()[r], 0, 0));
  for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.midQ(k, i));
  for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.midQd(k, i));
  // The midpoint's dynamics depend on the geometry as the knots' do.
  const int length_offset = assembly.addLengthInputs(shape.nonlinear);
  std::vector<DynamicsInput> inputs;
  using Kind = DynamicsInput::Kind;
  for (int i = 0; i < n; ++i) {
    shape.linear.push_back(layout.midQdd(k, i));
    inputs.push_back({Kind::Acceleration, i, 1.0});
  }
  for (int r = 0; r < m; ++r) {
    shape.linear.push_back(layout.midForce(k, r));
    inputs.push_back({Kind::Force, r, 1.0});
  }
  for (int a = 0; a < layout.actuators(); ++a)
    for (const auto& [var, weight] : layout.torqueAtMidpoint(k, a)) {
      shape.linear.push_back(var);
      inputs.push_back({Kind::Torque, a, weight});
    }
  assembly.add(
      makeDynamicsTerm(assembly, std::move(shape), rows, std::move(inputs), length_offset));
}

void addDefect(TermAssembly& assembly, int k) {
  const Layout& layout = assembly.layout();
  const int n = layout.dof();
  TermShape shape;
  const std::string interval = "[" + std::to_string(k) + "].";
  for (const char* block : {"hermite_q", "hermite_qd", "simpson_q", "simpson_qd"})
    for (int i = 0; i < n; ++i)
      shape.rows.push_back(assembly.addRow(block + interval + assembly.coordinateNames()[i], 0, 0));
  const DurationInput duration = assembly.addDurationInput(shape.nonlinear);
  std::vector<DefectInput> inputs;
  addIntervalStates(layout, k, shape.linear, inputs);
  using Kind = DefectInput::Kind;
  for (int i = 0; i < n; ++i) {
    const std::pair<int, Kind> midpoint[] = {{layout.midQ(k, i), Kind::QM},
                                             {layout.midQd(k, i), Kind::VM},
                                             {layout.midQdd(k, i), Kind::AM}};
    for (const auto& [var, kind] : midpoint) {
      shape.linear.push_back(var);
      inputs.push_back({kind, i});
    }
  }
  assembly.add(std::make_unique<HermiteSimpsonDefect>(std::move(shape), std::move(inputs), duration,
                                                      layout.knots()));
}

}  // namespace

void addHermiteSimpsonTerms(TermAssembly& assembly) {
  if (assembly.task().scheme != Scheme::HermiteSimpson) return;
  for (int k = 0; k + 1 < assembly.layout().knots(); ++k) {
    addMidpointDynamics(assembly, k);
    addDefect(assembly, k);
  }
}

}  // namespace jumpopt::trajopt::detail
