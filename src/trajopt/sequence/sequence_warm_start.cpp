// A contact sequence's NLP point from a previous plan (a warm start): the plan keeps only q, q̇,
// τ at the knots and the durations, so what the NLP holds besides is rebuilt from the NLP's own
// rows at the plan, and a plan that solved those rows gives back the point it was read from.
#include "sequence_warm_start.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::trajopt::detail {

namespace {

void checkPlanShape(const SequenceLayout& layout, const SequencePlan& plan) {
  const PhaseKnots& knots = layout.knots();
  const auto fail = [](const std::string& what) {
    throw std::invalid_argument("SequenceProblem::initialGuessFrom: " + what);
  };
  const Eigen::Index count = knots.totalKnots();
  if (plan.q.rows() != count || plan.qd.rows() != count || plan.tau.rows() != count ||
      static_cast<Eigen::Index>(plan.t.size()) != count)
    fail("the plan has " + std::to_string(plan.q.rows()) + " knots, the task " +
         std::to_string(count));
  if (plan.q.cols() != layout.dof() || plan.qd.cols() != layout.dof())
    fail("the plan's q or q̇ has not the robot's " + std::to_string(layout.dof()) + " coordinates");
  if (plan.tau.cols() != layout.actuators())
    fail("the plan's τ has not the robot's " + std::to_string(layout.actuators()) + " actuators");
  if (static_cast<int>(plan.durations.size()) != knots.phaseCount())
    fail("the plan has " + std::to_string(plan.durations.size()) + " phases, the task " +
         std::to_string(knots.phaseCount()));
  for (int k = 0; k < count && !plan.phase.empty(); ++k)
    if (plan.phase.size() != static_cast<std::size_t>(count) || plan.phase[k] != knots.phaseOf(k))
      fail("knot " + std::to_string(k) + " is in another phase than the task's");
}

/// q̈ and d at knot k: M q̈ + C − B τ − Jᵀ d = 0 and J q̈ + J̇ q̇ = 0 (KnotDynamics' rows) solved
/// for them. A singular stance (forwardDynamics not ok) keeps zeros: the solver starts there.
void fillKnotDynamics(const Model& model, const SequenceLayout& layout, const SequencePlan& plan,
                      int k, Eigen::VectorXd& x) {
  const DofVector<double> q = plan.q.row(k).transpose(), qd = plan.qd.row(k).transpose();
  const ActuatorVector<double> tau = plan.tau.row(k).transpose();
  const ConstraintSet& contacts = layout.contactsAt(k);
  const Acceleration<double> a = forwardDynamics(model, q, qd, tau, contacts);
  if (!a.ok) return;
  for (int i = 0; i < model.dof(); ++i) x[layout.qdd(k, i)] = a.qdd[i];
  for (int r = 0; r < contacts.size(); ++r) x[layout.force(k, r)] = a.force[r];
}

/// Each phase's torque variables of actuator a fitted to the plan's τ at its knots, least
/// squares over torqueAt's combinations (one value per knot: the values themselves).
void fitTorques(const SequenceLayout& layout, const SequencePlan& plan, Eigen::VectorXd& x) {
  const PhaseKnots& knots = layout.knots();
  for (int p = 0; p < knots.phaseCount(); ++p)
    for (int a = 0; a < layout.actuators(); ++a) {
      std::map<int, int> column;  // variable → column of the fit
      for (int k = knots.firstKnot(p); k <= knots.lastKnot(p); ++k)
        for (const auto& [variable, weight] : layout.torqueAt(k, a))
          column.emplace(variable, static_cast<int>(column.size()));
      const int rows = knots.lastKnot(p) - knots.firstKnot(p) + 1;
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, static_cast<Eigen::Index>(column.size()));
      Eigen::VectorXd b(rows);
      for (int k = knots.firstKnot(p); k <= knots.lastKnot(p); ++k) {
        const int row = k - knots.firstKnot(p);
        for (const auto& [variable, weight] : layout.torqueAt(k, a))
          A(row, column.at(variable)) += weight;
        b[row] = plan.tau(k, a);
      }
      const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
      for (const auto& [variable, j] : column) x[variable] = c[j];
    }
}

/// The impulse of each touch-down: M(q⁺) (q̇⁺ − q̇⁻) = J(q⁺)ᵀ ξ (TouchDownImpact's rows), by least
/// squares, so a plan whose velocity jump the impact explains gives back its impulse.
void fillImpulses(const Model& model, const SequenceLayout& layout, const SequencePlan& plan,
                  Eigen::VectorXd& x) {
  const PhaseKnots& knots = layout.knots();
  const auto& boundaries = layout.boundaries();
  for (std::size_t b = 0; b < boundaries.size(); ++b) {
    if (boundaries[b].touch_down.empty()) continue;
    const int after = boundaries[b].before + 1;
    const int k_plus = knots.firstKnot(after), k_minus = knots.lastKnot(boundaries[b].before);
    const ConstraintSet& contacts = layout.contacts(after);
    const DofVector<double> q = plan.q.row(k_plus).transpose();
    const auto kin =
        forwardKinematics(model, q, DofVector<double>(DofVector<double>::Zero(q.size())));
    const Eigen::MatrixXd mass = massMatrix(model, kin);
    const Eigen::MatrixXd jac = constraintJacobian(model, kin, contacts);
    const Eigen::VectorXd jump = mass * (plan.qd.row(k_plus) - plan.qd.row(k_minus)).transpose();
    const Eigen::VectorXd xi = jac.transpose().colPivHouseholderQr().solve(jump);
    for (int r = 0; r < contacts.size(); ++r) x[layout.impulse(static_cast<int>(b), r)] = xi[r];
  }
}

/// The first phase's free feet x (ContactStart's rows: the row's value is the variable).
void fillFootX(const JumpTask& task, const SequenceLayout& layout, const SequencePlan& plan,
               Eigen::VectorXd& x) {
  const Model& model = task.model;
  const ConstraintSet& contacts = layout.contacts(0);
  const DofVector<double> q = plan.q.row(0).transpose();
  const auto kin =
      forwardKinematics(model, q, DofVector<double>(DofVector<double>::Zero(q.size())));
  const ConstraintVector<double> h = constraintValues(model, kin, contacts);
  for (int r = 0; r < contacts.size(); ++r) {
    const ConstraintRow& row = contacts.rows()[r];
    if (row.kind != ConstraintRow::Kind::FootContact || row.axis != BodyAxis::X) continue;
    const auto s = std::find(task.stance_feet.begin(), task.stance_feet.end(), row.foot) -
                   task.stance_feet.begin();
    if (s >= static_cast<long>(task.foot_x.size())) continue;
    if (const int v = layout.footX(static_cast<int>(s)); v >= 0) x[v] = h[r];
  }
}

/// P⁺ − P⁻ = τ θ̇ with the other one zero, at every knot (with an energy objective).
void fillPowerSplit(const Model& model, const SequenceLayout& layout, const SequencePlan& plan,
                    Eigen::VectorXd& x) {
  if (layout.power(0, 0, false) < 0) return;
  const std::vector<int> actuated = model.actuatedJoints();
  for (int k = 0; k < layout.knots().totalKnots(); ++k)
    for (int a = 0; a < layout.actuators(); ++a) {
      const double power = plan.tau(k, a) * plan.qd(k, model.joints[actuated[a]].index);
      x[layout.power(k, a, false)] = std::max(power, 0.0);
      x[layout.power(k, a, true)] = std::max(-power, 0.0);
    }
}

}  // namespace

Eigen::VectorXd sequenceWarmStart(const JumpTask& task, const SequenceLayout& layout,
                                  const SequencePlan& plan) {
  checkPlanShape(layout, plan);
  const Model& model = task.model;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(layout.variables());
  for (int k = 0; k < layout.knots().totalKnots(); ++k) {
    for (int i = 0; i < layout.dof(); ++i) {
      x[layout.q(k, i)] = plan.q(k, i);
      x[layout.qd(k, i)] = plan.qd(k, i);
    }
    fillKnotDynamics(model, layout, plan, k, x);
  }
  fitTorques(layout, plan, x);
  for (int p = 0; p < layout.knots().phaseCount(); ++p)
    if (const int v = layout.duration(p); v >= 0) x[v] = plan.durations[p];
  fillImpulses(model, layout, plan, x);
  fillFootX(task, layout, plan, x);
  fillPowerSplit(model, layout, plan, x);
  return x;
}

}  // namespace jumpopt::trajopt::detail
