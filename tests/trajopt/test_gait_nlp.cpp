// The periodic gait of the two-DOF leg (paper Sec. V): the NLP's own gait constraints hold at its
// solution, and the open-loop stance simulated from the planned post-impact state takes off as
// planned.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include <iostream>
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/gait.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt {
namespace {

// WithoutFlightBoundsTheOptimumDegeneratesAndIsReported takes the path to one of the unbounded
// problem's local optima, which depends on MUMPS's pivots and so on the BLAS's rounding: with
// MUMPS's scaling on, some of its products reach the size that goes to OpenBLAS
// (src/solve/ipopt/blas_dispatch.cpp), and from there IPOPT finds the short hop instead. The
// file's solves therefore keep the reference BLAS (read at the first large product).
const bool kReferenceBlas = setenv("JUMPOPT_OPENBLAS", "", 1) == 0;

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
  // Eqs. (33)–(34) for the CoM, which is a projectile in flight whatever the leg does.
  const auto com = [&](int k) {
    const auto kin =
        forwardKinematics(model, DofVector<double>(t.q.col(k)), DofVector<double>(t.qd.col(k)));
    return std::make_pair(comPosition(model, kin), comVelocity(model, kin));
  };
  const auto [c_end, cd_end] = com(last);
  const auto [c_start, cd_start] = com(0);
  (void)cd_start;
  EXPECT_NEAR(cd_end.x(), file.task.gait.desired_velocity, 1e-6);
  const double g0 = model.gravity;
  EXPECT_NEAR(g.touchdown_vertical_velocity * g.touchdown_vertical_velocity -
                  cd_end.y() * cd_end.y(),
              2 * g0 * (c_end.y() - c_start.y()), 1e-6);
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
  EXPECT_NEAR(s.verification.simulated_apex, s.verification.predicted_apex,
              0.01 * s.verification.predicted_apex);
}

}  // namespace
}  // namespace jumpopt

namespace jumpopt {
namespace {

TEST(GaitNlp, PlanIsPeriodicAndClosedLoopKeepsHopping) {
  const TaskFile file = gaitTask();
  const auto s = trajopt::solveJump(file.task);
  ASSERT_TRUE(s.success());
  const sim::GaitPlan plan = trajopt::gaitPlan(file.task, s.trajectory);
  sim::GaitSimulationOptions options;
  options.tracking_bandwidth = 1.0;  // see kGaitTracking in solve_command.cpp
  // Periodicity: one cycle from the planned post-impact state returns to it. The bounds are the
  // N = 15 collocation's accuracy (about 1 % of the stance stroke and of the touch-down speed);
  // the paper's body-projectile flight misses them by 0.3 m/s, the CoM-exact one keeps within.
  const auto cycle = sim::oneCycleError(file.task.model, plan, options);
  ASSERT_TRUE(cycle.completed) << cycle.message;
  EXPECT_LT(cycle.max_position_error, 0.005);
  EXPECT_LT(cycle.max_velocity_error, 0.05);
  EXPECT_LT(cycle.step_error, 0.01);
  for (double scale : {1.0, 1.05, 0.95}) {
    options.body_mass_scale = scale;
    const auto closed = sim::simulateGait(file.task.model, plan, options);
    EXPECT_TRUE(closed.completed) << "mass x" << scale << ": " << closed.stop_reason << ": "
                                  << closed.message;
  }
  options.body_mass_scale = 1.0;
  options.closed_loop = false;
  const auto open = sim::simulateGait(file.task.model, plan, options);
  EXPECT_GE(open.jumps_completed, 1);
  EXPECT_FALSE(open.completed);  // open loop diverges, as the paper found (after about 4 jumps)
}

TEST(GaitNlp, SimulatedCostOfTransportMatchesThePlanAtThirtyKnots) {
  TaskFile file = gaitTask();
  file.task.knots = 30;
  const auto s = trajopt::solveJump(file.task);
  ASSERT_TRUE(s.success());
  const sim::GaitPlan plan = trajopt::gaitPlan(file.task, s.trajectory);
  sim::GaitSimulationOptions options;
  options.closed_loop = false;  // the plan's torque alone: the energy the NLP counts
  options.jumps = 1;
  const auto r = sim::simulateGait(file.task.model, plan, options);
  ASSERT_FALSE(r.cycles.empty()) << r.message;
  EXPECT_NEAR(r.cost_of_transport_simulated, plan.cost_of_transport, 0.02 * plan.cost_of_transport);
}

TEST(GaitNlp, WithoutFlightBoundsTheOptimumDegeneratesAndIsReported) {
  // The paper's constraints alone: nothing forces a hop, and the cost of transport falls by
  // shuffling on a locked leg. The solution must say so.
  ASSERT_TRUE(kReferenceBlas);
  TaskFile file = gaitTask();
  file.task.gait.min_flight_time = 0.0;
  file.task.gait.min_foot_clearance = 0.0;
  trajopt::JumpSolveOptions options;
  options.verify = false;
  // The unbounded problem has local optima: from the default guess IPOPT reaches the shuffle
  // (η ≈ 0.080) with MUMPS's scaling on, and a short hop (η ≈ 0.17, flight 90 ms) with it off
  // (different pivots, different path). The test is about the warning, so it takes the path
  // that reaches the degenerate optimum.
  IpoptOptions scaled;
  scaled.linear_solver_scaling = true;
  options.nlp_solver = std::make_shared<const IpoptNlpSolver>(scaled);
  const auto s = trajopt::solveJump(file.task, options);
  ASSERT_TRUE(s.success()) << s.result.message;
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings[0].find("degenerate gait"), std::string::npos) << s.warnings[0];
  EXPECT_LT(s.trajectory.gait->flight_time, 0.02);
  // The bounded task's optimum is a real hop and carries no such warning.
  options.nlp_solver = std::make_shared<const IpoptNlpSolver>();  // scaling off
  const auto hop = trajopt::solveJump(gaitTask().task, options);
  ASSERT_TRUE(hop.success());
  EXPECT_TRUE(hop.warnings.empty()) << hop.warnings[0];
}

}  // namespace
}  // namespace jumpopt
