// Hermite–Simpson collocation (compressed form's equations, with the midpoint state as
// variables): per interval, the dynamics and J q̈ + J̇ q̇ = 0 at the midpoint (a dynamics term on
// the midpoint's variables, τ from Layout::torqueAtMidpoint), then the Hermite interpolation and
// Simpson defect rows. Carrying q_m and q̇_m as variables tied by linear rows is the same NLP
// with q_m and q̇_m eliminated, but keeps the midpoint term at 2n jet directions: in terms of
// the knots it would need 6n + 1 (25 for the single leg, LargeJet holds 24).
#include <string>

#include "dynamics.hpp"
#include "families.hpp"
#include "hermite_simpson_defect.hpp"
#include "interval_states.hpp"

namespace jumpopt::trajopt::detail {

namespace {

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
