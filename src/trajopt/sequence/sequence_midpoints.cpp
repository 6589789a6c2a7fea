// Hermite–Simpson for a contact sequence (issue 21, branch hs7): the compressed form the single
// stance uses (terms/hermite_simpson.cpp), per interval of every phase. The midpoint's q, q̇, q̈
// and d are variables (SequenceLayout); its dynamics and contact rows are a point of
// addSequenceDynamics, its path rows points of the rows' loops; here are the interval's Hermite
// rows for q_m, q̇_m and Simpson's defects, and the guess's midpoints.
#include <string>

#include "../terms/hermite_simpson_defect.hpp"
#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

void addHermiteSimpsonInterval(const JumpTask& task, const SequenceLayout& layout, int p, int k,
                               SequenceTerms& out) {
  const std::vector<std::string> names = task.model.coordinateNames();
  const ContactPhase& phase = task.phases[p];
  const int n = layout.dof();
  // Every coordinate's midpoint on the cubic; Simpson's rows for those the trapezoid had.
  std::vector<int> simpson(n, -1);
  int count = 0;
  for (const int i : defectCoordinates(task, layout, p)) simpson[i] = count++;
  TermShape shape;
  const std::string interval = "[" + std::to_string(k) + "].";
  for (const char* block : {"hermite_q", "hermite_qd"})
    for (int i = 0; i < n; ++i)
      shape.rows.push_back(out.rows.add(block + interval + names[i], 0, 0));
  for (const char* block : {"simpson_q", "simpson_qd"})
    for (int i = 0; i < n; ++i)
      if (simpson[i] >= 0) shape.rows.push_back(out.rows.add(block + interval + names[i], 0, 0));
  DurationInput duration;
  duration.held = phase.duration.initial;
  if (layout.duration(p) >= 0) {
    duration.input = 0;
    shape.nonlinear.push_back(layout.duration(p));
  }
  using Kind = DefectInput::Kind;
  const SequencePoint mid{k, true};
  std::vector<DefectInput> inputs;
  for (int i = 0; i < n; ++i) {
    const std::pair<int, Kind> states[] = {
        {layout.q(k, i), Kind::Q0},      {layout.q(k + 1, i), Kind::Q1},
        {layout.qd(k, i), Kind::V0},     {layout.qd(k + 1, i), Kind::V1},
        {layout.qdd(k, i), Kind::A0},    {layout.qdd(k + 1, i), Kind::A1},
        {layout.qAt(mid, i), Kind::QM},  {layout.qdAt(mid, i), Kind::VM},
        {layout.qddAt(mid, i), Kind::AM}};
    for (const auto& [variable, kind] : states) {
      shape.linear.push_back(variable);
      inputs.push_back({kind, i});
    }
  }
  out.terms.push_back(std::make_unique<HermiteSimpsonDefect>(std::move(shape), std::move(inputs),
                                                             duration, phase.knots,
                                                             std::move(simpson)));
}

void fillMidpoints(const JumpTask& task, const SequenceLayout& layout, Eigen::VectorXd& x) {
  const int n = layout.dof();
  for (const SequencePoint p : layout.points()) {
    if (!p.midpoint) continue;
    const int phase = layout.phaseOf(p), k = p.k;
    const double T = layout.duration(phase) >= 0 ? x[layout.duration(phase)]
                                                 : task.phases[phase].duration.initial;
    const double h = T / (task.phases[phase].knots - 1);
    for (int i = 0; i < n; ++i) {
      const double q0 = x[layout.q(k, i)], q1 = x[layout.q(k + 1, i)];
      const double v0 = x[layout.qd(k, i)], v1 = x[layout.qd(k + 1, i)];
      const double a0 = x[layout.qdd(k, i)], a1 = x[layout.qdd(k + 1, i)];
      x[layout.qAt(p, i)] = 0.5 * (q0 + q1) + h / 8.0 * (v0 - v1);
      x[layout.qdAt(p, i)] = 0.5 * (v0 + v1) + h / 8.0 * (a0 - a1);
      x[layout.qddAt(p, i)] = 0.5 * (a0 + a1);
    }
    for (int r = 0; r < layout.contacts(phase).size(); ++r)
      x[layout.forceAt(p, r)] = 0.5 * (x[layout.force(k, r)] + x[layout.force(k + 1, r)]);
  }
}

}  // namespace jumpopt::trajopt::detail
