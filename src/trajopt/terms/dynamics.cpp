// The dynamics family: one term per knot (see dynamics.hpp).
#include "dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "families.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// The task's constants every dynamics term reads.
struct DynamicsConstants {
  double friction_smoothing = 1e-3;
  std::vector<std::pair<int, double>> coordinate_friction;  ///< (coordinate, Coulomb force)
  std::vector<double> position_target;  ///< constant part of h(q) = target, per row
  std::vector<int> position_foot;       ///< stance foot whose x a row depends on (-1 none)
  std::vector<double> position_foot_coefficient;  ///< ∂target/∂x_foot of that row
  std::vector<int> actuator_coordinate;           ///< q index of each actuator's joint
};

DynamicsConstants dynamicsConstants(const TermAssembly& assembly) {
  const JumpTask& task = assembly.task();
  const Model& model = task.model;
  const ConstraintSet& constraints = assembly.constraints();
  DynamicsConstants c;
  c.friction_smoothing = task.friction_smoothing;
  for (int a = 0; a < 3; ++a) {
    const BodyCoordinate& coordinate = model.body.coordinates[a];
    if (coordinate.mode == CoordinateMode::Free && coordinate.friction > 0.0)
      c.coordinate_friction.emplace_back(coordinate.index, coordinate.friction);
  }
  for (int j : model.actuatedJoints()) c.actuator_coordinate.push_back(model.joints[j].index);
  const int m = constraints.size();
  c.position_target.assign(m, 0.0);
  c.position_foot.assign(m, -1);
  c.position_foot_coefficient.assign(m, 0.0);
  const double tan_slope = std::tan(task.slope);
  for (int r = 0; r < m; ++r) {
    const ConstraintRow& row = constraints.rows()[r];
    if (row.kind == ConstraintRow::Kind::BodyGuide) {
      c.position_target[r] = model.body.coordinates[static_cast<int>(row.axis)].value;
      continue;
    }
    const auto stance = std::find(task.stance_feet.begin(), task.stance_feet.end(), row.foot);
    const int s = static_cast<int>(stance - task.stance_feet.begin());
    const DesignValue& x = task.foot_x[s];
    const double coefficient = row.axis == BodyAxis::X ? 1.0 : tan_slope;
    if (x.free) {
      c.position_foot[r] = s;
      c.position_foot_coefficient[r] = coefficient;
    } else {
      c.position_target[r] = coefficient * x.initial;
    }
  }
  return c;
}

class DynamicsTerm final : public TermOf<DynamicsTerm> {
 public:
  DynamicsTerm(TermShape shape, DynamicsRows rows, std::vector<DynamicsInput> inputs,
               int length_offset, DynamicsConstants constants)
      : TermOf(std::move(shape)),
        rows_(rows),
        inputs_(std::move(inputs)),
        length_offset_(length_offset),
        c_(std::move(constants)) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* G) const {
    const ModelTpl<S>& model = e.designedModel(length_offset_, u);
    const ConstraintSet& cs = e.constraints();
    const int n = model.dof();
    const int m = cs.size();
    const DofVector<S> q = segment(u, 0, n);
    const DofVector<S> v = segment(u, n, n);
    const auto kin = forwardKinematics(model, q, v);
    DofMatrix<S> mass;
    DofVector<S> nonlinear;
    massMatrixAndNonlinearEffects(model, kin, mass, nonlinear);
    const ConstraintMatrix<S> jac = constraintJacobian(model, kin, cs);
    for (int i = 0; i < n; ++i) f[rows_.dynamics + i] = nonlinear[i];
    for (const auto& [index, coulomb] : c_.coordinate_friction) {
      using std::tanh;
      f[rows_.dynamics + index] += coulomb * tanh(v[index] / c_.friction_smoothing);
    }
    if (rows_.acceleration >= 0) {
      const ConstraintVector<S> bias = constraintBiasAcceleration(model, kin, cs);
      for (int r = 0; r < m; ++r) f[rows_.acceleration + r] = bias[r];
    }
    if (rows_.position >= 0) {
      const ConstraintVector<S> h = constraintValues(model, kin, cs);
      for (int r = 0; r < m; ++r) f[rows_.position + r] = h[r] - c_.position_target[r];
    }
    if (rows_.velocity >= 0) {
      const ConstraintVector<S> hd = jac * v;
      for (int r = 0; r < m; ++r) f[rows_.velocity + r] = hd[r];
    }
    fillCoefficients(n, m, mass, jac, G);
  }

 private:
  /// G: M and J at q̈, −Jᵀ at d, −B at τ, the foot's x in the position rows.
  template <class S>
  void fillCoefficients(int n, int m, const DofMatrix<S>& mass, const ConstraintMatrix<S>& jac,
                        S* G) const {
    const int lin = linearCount();
    const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
    for (int j = 0; j < lin; ++j) {
      const DynamicsInput& input = inputs_[j];
      switch (input.kind) {
        case DynamicsInput::Kind::Acceleration:
          for (int i = 0; i < n; ++i) g(rows_.dynamics + i, j) = mass(i, input.index);
          if (rows_.acceleration >= 0)
            for (int r = 0; r < m; ++r) g(rows_.acceleration + r, j) = jac(r, input.index);
          break;
        case DynamicsInput::Kind::Force:
          for (int i = 0; i < n; ++i)
            g(rows_.dynamics + i, j) = jac(input.index, i) * -input.weight;
          break;
        case DynamicsInput::Kind::Torque:
          g(rows_.dynamics + c_.actuator_coordinate[input.index], j) = S(-input.weight);
          break;
        case DynamicsInput::Kind::FootX:
          if (rows_.position < 0) break;
          for (int r = 0; r < m; ++r)
            if (c_.position_foot[r] == input.index)
              g(rows_.position + r, j) = S(-c_.position_foot_coefficient[r]);
          break;
      }
    }
  }

  DynamicsRows rows_;
  std::vector<DynamicsInput> inputs_;
  int length_offset_ = -1;
  DynamicsConstants c_;
};

/// The rows of knot k: the dynamics, J q̈ + J̇ q̇ = 0 (all but the paper's transcription), and
/// h(q) = p, J q̇ = 0 (at the first knot, or at every knot but with the acceleration-level one).
DynamicsRows addKnotRows(TermAssembly& assembly, int k, std::vector<int>& rows) {
  const JumpTask& task = assembly.task();
  const int n = assembly.layout().dof();
  const int m = assembly.layout().rows();
  const auto& coordinates = assembly.coordinateNames();
  const auto& labels = assembly.rowLabels();
  const bool acceleration_rows = task.transcription != Transcription::Paper;
  const bool kinematic_rows = k == 0 || task.transcription != Transcription::AccelerationLevel;
  const std::string at = "[" + std::to_string(k) + "].";
  DynamicsRows out;
  for (int i = 0; i < n; ++i)
    rows.push_back(assembly.addRow("dynamics" + at + coordinates[i], 0, 0));
  int local = n;
  if (acceleration_rows) {
    out.acceleration = local;
    for (int r = 0; r < m; ++r)
      rows.push_back(assembly.addRow("acceleration" + at + labels[r], 0, 0));
    local += m;
  }
  if (kinematic_rows) {
    out.position = local;
    for (int r = 0; r < m; ++r) rows.push_back(assembly.addRow("position" + at + labels[r], 0, 0));
    local += m;
    out.velocity = local;
    for (int r = 0; r < m; ++r) rows.push_back(assembly.addRow("velocity" + at + labels[r], 0, 0));
  }
  return out;
}

}  // namespace

std::unique_ptr<Term> makeDynamicsTerm(const TermAssembly& assembly, TermShape shape,
                                       DynamicsRows rows, std::vector<DynamicsInput> inputs,
                                       int length_offset) {
  return std::make_unique<DynamicsTerm>(std::move(shape), rows, std::move(inputs), length_offset,
                                        dynamicsConstants(assembly));
}

void addDynamicsTerms(TermAssembly& assembly) {
  const Layout& layout = assembly.layout();
  const int n = layout.dof();
  const int m = layout.rows();
  using Kind = DynamicsInput::Kind;
  for (int k = 0; k < layout.knots(); ++k) {
    TermShape shape;
    const DynamicsRows rows = addKnotRows(assembly, k, shape.rows);
    for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.q(k, i));
    for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.qd(k, i));
    const int length_offset = assembly.addLengthInputs(shape.nonlinear);
    std::vector<DynamicsInput> inputs;
    const auto add = [&](int var, Kind kind, int index, double weight) {
      shape.linear.push_back(var);
      inputs.push_back({kind, index, weight});
    };
    for (int i = 0; i < n; ++i) add(layout.qdd(k, i), Kind::Acceleration, i, 1.0);
    for (int r = 0; r < m; ++r)
      for (const auto& [var, weight] : layout.forceAt(k, r)) add(var, Kind::Force, r, weight);
    for (int a = 0; a < layout.actuators(); ++a)
      for (const auto& [var, weight] : layout.torqueAt(k, a)) add(var, Kind::Torque, a, weight);
    for (int s = 0; s < static_cast<int>(assembly.task().stance_feet.size()); ++s)
      if (layout.footX(s) >= 0) add(layout.footX(s), Kind::FootX, s, 1.0);
    assembly.add(
        makeDynamicsTerm(assembly, std::move(shape), rows, std::move(inputs), length_offset));
  }
}

}  // namespace jumpopt::trajopt::detail
