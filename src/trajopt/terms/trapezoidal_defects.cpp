// The trapezoidal defects (eq. 14), with the projection slacks of the consistent transcription:
// per interval k → k + 1, h = T / (N − 1),
//   q_{k+1} − q_k − h/2 (q̇_k + q̇_{k+1}) − J(q_{k+1})ᵀ slack_q = 0,
//   q̇_{k+1} − q̇_k − h/2 (q̈_k + q̈_{k+1}) − J(q_{k+1})ᵀ slack_q̇ = 0.
#include <string>

#include "families.hpp"
#include "interval_states.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// u = (q[k+1] and the free link lengths, with slacks; then T if free); w = the interval's
/// states, then the slacks.
class TrapezoidalDefect final : public TermOf<TrapezoidalDefect> {
 public:
  TrapezoidalDefect(TermShape shape, std::vector<DefectInput> inputs, bool slack, int length_offset,
                    DurationInput duration, int knots)
      : TermOf(std::move(shape)),
        inputs_(std::move(inputs)),
        slack_(slack),
        length_offset_(length_offset),
        duration_(duration),
        knots_(knots) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* /*f*/, S* G) const {
    const ModelTpl<S>& model = e.designedModel(length_offset_, u);
    const int n = model.dof();
    const int lin = linearCount();
    const S half_step = duration_.at(u) * (0.5 / (knots_ - 1));
    ConstraintMatrix<S> jac;
    if (slack_) {
      const DofVector<S> q = segment(u, 0, n);
      const auto kin = forwardKinematics(model, q, DofVector<S>(DofVector<S>::Zero(n)));
      jac = constraintJacobian(model, kin, e.constraints());
    }
    const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
    using Kind = DefectInput::Kind;
    for (int j = 0; j < lin; ++j) {
      const DefectInput& input = inputs_[j];
      const int i = input.index;
      switch (input.kind) {
        case Kind::Q1:
          g(i, j) = S(1.0);
          break;
        case Kind::Q0:
          g(i, j) = S(-1.0);
          break;
        case Kind::V0:
        case Kind::V1:
          g(i, j) = -half_step;
          if (input.kind == Kind::V1)
            g(n + i, j) = S(1.0);
          else
            g(n + i, j) = S(-1.0);
          break;
        case Kind::A0:
        case Kind::A1:
          g(n + i, j) = -half_step;
          break;
        case Kind::SlackQ:
          for (int c = 0; c < n; ++c) g(c, j) = -jac(i, c);
          break;
        case Kind::SlackV:
          for (int c = 0; c < n; ++c) g(n + c, j) = -jac(i, c);
          break;
        default:
          break;
      }
    }
  }

 private:
  std::vector<DefectInput> inputs_;
  bool slack_ = false;
  int length_offset_ = -1;
  DurationInput duration_;
  int knots_ = 2;
};

}  // namespace

void addTrapezoidalDefectTerms(TermAssembly& assembly) {
  if (assembly.task().scheme == Scheme::HermiteSimpson) return;
  const Layout& layout = assembly.layout();
  const int n = layout.dof();
  const int m = layout.rows();
  const auto& coordinates = assembly.coordinateNames();
  for (int k = 0; k + 1 < layout.knots(); ++k) {
    TermShape shape;
    const std::string at = "[" + std::to_string(k) + "].";
    for (int i = 0; i < n; ++i)
      shape.rows.push_back(assembly.addRow("defect_q" + at + coordinates[i], 0, 0));
    for (int i = 0; i < n; ++i)
      shape.rows.push_back(assembly.addRow("defect_qd" + at + coordinates[i], 0, 0));
    const bool slack = layout.hasSlacks();
    int length_offset = -1;
    if (slack) {
      for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.q(k + 1, i));
      // J(q[k+1]) of the slack; before T, which stays the last input.
      length_offset = assembly.addLengthInputs(shape.nonlinear);
    }
    const DurationInput duration = assembly.addDurationInput(shape.nonlinear);
    std::vector<DefectInput> inputs;
    addIntervalStates(layout, k, shape.linear, inputs);
    if (slack)
      for (int r = 0; r < m; ++r) {
        shape.linear.insert(shape.linear.end(), {layout.slackQ(k, r), layout.slackQd(k, r)});
        inputs.push_back({DefectInput::Kind::SlackQ, r});
        inputs.push_back({DefectInput::Kind::SlackV, r});
      }
    assembly.add(std::make_unique<TrapezoidalDefect>(std::move(shape), std::move(inputs), slack,
                                                     length_offset, duration, layout.knots()));
  }
}

}  // namespace jumpopt::trajopt::detail
