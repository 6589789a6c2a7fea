// The periodic gait of the two-DOF leg (paper Sec. V): the NLP's own gait constraints hold at its
// solution, and the open-loop stance simulated from the planned post-impact state takes off as
// planned.
#include <gtest/gtest.h>

#include <cmath>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt {
namespace {

TaskFile gaitTask() {
  return loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/two_dof_leg_gait.yaml");
}

TEST(GaitNlp, SolutionIsAHopWithThePlannedImpactAndFlight) {
  const TaskFile file = gaitTask();
  const auto s = trajopt::solveJump(file.task);
  ASSERT_TRUE(s.success()) << s.result.message;
  ASSERT_TRUE(s.trajectory.gait.has_value());
  const auto& g = *s.trajectory.gait;
  const auto& t = s.trajectory;
  const Model& model = file.task.model;
  const int last = static_cast<int>(t.time.size()) - 1;
  // The task's bounds: a real flight and a step in the direction of v_d.
  EXPECT_GE(g.flight_time, file.task.gait.min_flight_time - 1e-6);
  EXPECT_NEAR(t.qd(0, last), file.task.gait.desired_velocity, 1e-8);  // eq. (33)
  // Eq. (34): the touch-down vertical velocity from the take-off one by energy conservation.
  const double g0 = model.gravity;
  EXPECT_NEAR(g.touchdown_vertical_velocity * g.touchdown_vertical_velocity - t.qd(1, last) * t.qd(1, last),
              2 * g0 * (t.q(1, last) - t.q(1, 0)), 1e-6);
  // Eq. (35): M (q̇⁺ − q̇⁻) = Jᵀ ξ with q̇⁻ = (v_d, ż⁻, 0, 0), and the impact dissipates energy.
  DofVector<double> qd_minus = DofVector<double>::Zero(model.dof());
  qd_minus[0] = file.task.gait.desired_velocity;
  qd_minus[1] = g.touchdown_vertical_velocity;
  const DofVector<double> q0 = t.q.col(0);
  const DofVector<double> qd_plus = t.qd.col(0);
  const auto kin = forwardKinematics(model, q0, qd_plus);
  const DofMatrix<double> mass = massMatrix(model, kin);
  const ConstraintSet cs(model, file.task.stance_feet);
  const ConstraintMatrix<double> jac = constraintJacobian(model, kin, cs);
  const Eigen::VectorXd residual = mass * (qd_plus - qd_minus) - jac.transpose() * g.impulse;
  EXPECT_LT(residual.norm(), 1e-6);
  EXPECT_LT(0.5 * qd_plus.dot(mass * qd_plus), 0.5 * qd_minus.dot(mass * qd_minus));
  // η of eq. (38) from the trajectory's own energy and step.
  EXPECT_NEAR(g.cost_of_transport, s.result.objective, 1e-4 * s.result.objective);
  // The stance, simulated open-loop from the planned post-impact state, takes off as planned.
  ASSERT_TRUE(s.verification.simulation.ok()) << s.verification.simulation.message;
  EXPECT_NEAR(s.verification.simulated_stance, t.duration, 0.002 * t.duration);
  EXPECT_NEAR(s.verification.simulated_apex, s.verification.predicted_apex, 0.01 * s.verification.predicted_apex);
}

}  // namespace
}  // namespace jumpopt
