// The plan's contact forces by the constrained dynamics, in the simulator's slip frame
// (include/jumpopt/trajopt/sequence_forces.hpp).
#include "jumpopt/trajopt/sequence_forces.hpp"

#include <limits>

namespace jumpopt::trajopt {

namespace {

/// Each phase's constraint rows, in the phases' order.
std::vector<ConstraintSet> phaseConstraints(const JumpTask& task) {
  std::vector<ConstraintSet> out;
  for (const ContactPhase& phase : task.phases) out.emplace_back(task.model, phase.contacts);
  return out;
}

/// knotDynamics with each phase's constraint rows given (phaseConstraints).
std::vector<Acceleration<double>> knotDynamics(const JumpTask& task, const SequencePlan& plan,
                                               const std::vector<ConstraintSet>& constraints) {
  const Model& model = task.model;
  std::vector<Acceleration<double>> out;
  out.reserve(plan.t.size());
  for (std::size_t k = 0; k < plan.t.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    out.push_back(forwardDynamics(model, DofVector<double>(plan.q.row(row).transpose()),
                                  DofVector<double>(plan.qd.row(row).transpose()),
                                  ActuatorVector<double>(plan.tau.row(row).transpose()),
                                  constraints[plan.phase[k]]));
  }
  return out;
}

}  // namespace

sim::Ground taskGround(const JumpTask& task) {
  sim::Ground ground;
  ground.slope = task.slope;
  ground.mu = task.friction_mu;
  ground.terrain = task.terrain;
  return ground;
}

std::vector<Acceleration<double>> knotDynamics(const JumpTask& task, const SequencePlan& plan) {
  return knotDynamics(task, plan, phaseConstraints(task));
}

FootForces footForces(const JumpTask& task, const ConstraintSet& contacts,
                      const Acceleration<double>& a) {
  const std::size_t feet = task.model.feet.size();
  FootForces out{std::vector<double>(feet, 0.0), std::vector<double>(feet, 0.0)};
  // The simulator's frame (simulator_events.cpp, the slip watch): the base plane's normal and
  // tangent for every foot, the force the world coordinates' rows x, z of the foot carry.
  const sim::Ground ground = taskGround(task);
  for (int foot : contacts.stanceFeet()) {
    Vec2<double> force(0.0, 0.0);
    for (int r = 0; r < contacts.size(); ++r) {
      const ConstraintRow& row = contacts.rows()[r];
      if (row.kind != ConstraintRow::Kind::FootContact || row.foot != foot) continue;
      force[row.axis == BodyAxis::X ? 0 : 1] = a.force[r];
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.normal[foot] = a.ok ? ground.normal().dot(force) : nan;
    out.tangential[foot] = a.ok ? ground.tangent().dot(force) : nan;
  }
  return out;
}

FootForces footForcesAt(const JumpTask& task, const ConstraintSet& contacts,
                        const DofVector<double>& q, const DofVector<double>& qd,
                        const ActuatorVector<double>& tau) {
  return footForces(task, contacts, forwardDynamics(task.model, q, qd, tau, contacts));
}

KnotContactForces knotContactForces(const JumpTask& task, const SequencePlan& plan) {
  const auto knots = static_cast<Eigen::Index>(plan.t.size());
  const auto feet = static_cast<Eigen::Index>(task.model.feet.size());
  KnotContactForces out{Eigen::MatrixXd::Zero(knots, feet), Eigen::MatrixXd::Zero(knots, feet)};
  // One set of rows per phase, for the dynamics and to map their forces to the feet.
  const std::vector<ConstraintSet> constraints = phaseConstraints(task);
  const std::vector<Acceleration<double>> dynamics = knotDynamics(task, plan, constraints);
  for (Eigen::Index k = 0; k < knots; ++k) {
    const FootForces f = footForces(task, constraints[plan.phase[static_cast<std::size_t>(k)]],
                                    dynamics[static_cast<std::size_t>(k)]);
    for (Eigen::Index i = 0; i < feet; ++i) {
      out.normal(k, i) = f.normal[i];
      out.tangential(k, i) = f.tangential[i];
    }
  }
  return out;
}

}  // namespace jumpopt::trajopt
