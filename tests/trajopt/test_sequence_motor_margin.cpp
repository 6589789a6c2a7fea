// A sequence's torque headroom, final equilibrium and touch-down posture (issue 21):
// `phases[i].torque_margin` shrinks the motor polyhedron (eq. 17) at every knot of phase i,
// `final_stance.torque_margin` at the last knot of a final stance (the holding torque the
// simulator's hold keeps), `final_stance.static` puts that knot in equilibrium (q̈ = 0), and
// `phases[i].touch_down_posture` bounds the joints at a touch-down phase's first knot; and the
// reader's errors for these keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

/// The forward jump at 5 knots a phase (push, flight, land), no solve.
TaskFile smallForwardJump() {
  TaskFile file = loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) +
                               "/examples/tasks/two_dof_leg_forward_jump.yaml");
  file.task.order = 3;
  for (ContactPhase& phase : file.task.phases) phase.knots = 5;
  return file;
}

/// The index in model.joints of the joint named `name`, -1 if none.
int jointNamed(const Model& model, const std::string& name) {
  for (std::size_t j = 0; j < model.joints.size(); ++j)
    if (model.joints[j].name == name) return static_cast<int>(j);
  return -1;
}

/// γ τ_max of the hip's motor and the bound of its speed rows, b ω_max [N m].
struct HipLimits {
  double peak = 0.0, speed = 0.0;
};

HipLimits hipLimits(const Model& model) {
  const Motor& motor = *model.joints[model.actuatedJoints()[0]].motor;
  const double peak = motor.gear_ratio * motor.tau_max;
  return {peak, peak / (motor.omega_max - motor.omega_c) * motor.omega_max};
}

// Without margins every knot's rows are the motor's; with the landing's margin 0.3 its five
// knots' torque and speed rows are 0.7 of them; the final margin 0.2 alone shrinks the last
// knot's to 0.8 and no other (the rows' bounds are exact products: 1e-12 is rounding).
TEST(SequenceMotorMargin, ShrinksThePolyhedronWhereItIsAsked) {
  TaskFile file = smallForwardJump();
  const HipLimits hip = hipLimits(file.task.model);
  const auto expectShare = [&](SequenceProblem& problem, int k, double share) {
    const std::string at = "[" + std::to_string(k) + "].hip";
    EXPECT_NEAR(test::rowBounds(problem, "motor_torque" + at).y(), share * hip.peak, 1e-12) << at;
    EXPECT_NEAR(test::rowBounds(problem, "motor_torque" + at).x(), -share * hip.peak, 1e-12) << at;
    EXPECT_NEAR(test::rowBounds(problem, "motor_speed+" + at).y(), share * hip.speed, 1e-9) << at;
  };
  const PhaseKnots knots(file.task.phases);
  const int last = knots.totalKnots() - 1;
  {
    SequenceProblem plain(file.task);
    for (int k = 0; k <= last; ++k) expectShare(plain, k, 1.0);
  }
  file.task.phases[2].torque_margin = 0.3;
  {
    SequenceProblem landing(file.task);
    for (int k = 0; k <= last; ++k) expectShare(landing, k, knots.phaseOf(k) == 2 ? 0.7 : 1.0);
  }
  file.task.phases[2].torque_margin = 0.0;
  file.task.final_torque_margin = 0.2;
  SequenceProblem holding(file.task);
  for (int k = 0; k <= last; ++k) expectShare(holding, k, k == last ? 0.8 : 1.0);
}

// The knee's bounds at the landing's first knot (the touch-down posture) and nowhere else: the
// joint's limits [0, π] elsewhere, [0.4, 2.5] there.
TEST(SequenceMotorMargin, TheTouchDownPostureBoundsTheLandingsFirstKnot) {
  TaskFile file = smallForwardJump();
  const Model& model = file.task.model;
  const int knee = jointNamed(model, "knee");
  ASSERT_GE(knee, 0);
  file.task.phases[2].touch_down_joint_bounds.assign(model.joints.size(),
                                                     {std::nan(""), std::nan("")});
  file.task.phases[2].touch_down_joint_bounds[knee] = {0.4, 2.5};
  SequenceProblem problem(file.task);
  Eigen::VectorXd lower(problem.numVariables()), upper(problem.numVariables());
  problem.variableBounds(lower, upper);
  // The plan of the bounds themselves reads them off by knot (infinite ones set to 0).
  const auto finite = [](Eigen::VectorXd v) {
    for (double& x : v) x = std::isfinite(x) ? x : 0.0;
    return v;
  };
  const SequencePlan low = problem.plan(finite(lower));
  const SequencePlan high = problem.plan(finite(upper));
  const int column = model.joints[knee].index;
  const int touch_down = PhaseKnots(file.task.phases).firstKnot(2);
  for (int k = 0; k < low.q.rows(); ++k) {
    EXPECT_EQ(low.q(k, column), k == touch_down ? 0.4 : 0.0) << k;
    EXPECT_NEAR(high.q(k, column), k == touch_down ? 2.5 : M_PI, 1e-12) << k;
  }
}

/// The largest |q̈| of the plan's last knot by the constrained dynamics at its q, q̇ and τ.
double lastKnotAcceleration(const JumpTask& task, const SequencePlan& plan) {
  const Eigen::Index last = plan.q.rows() - 1;
  const Acceleration<double> a =
      forwardDynamics(task.model, DofVector<double>(plan.q.row(last).transpose()),
                      DofVector<double>(plan.qd.row(last).transpose()),
                      ActuatorVector<double>(plan.tau.row(last).transpose()),
                      ConstraintSet(task.model, task.phases.back().contacts));
  EXPECT_TRUE(a.ok);
  return a.qdd.cwiseAbs().maxCoeff();
}

// Long: two solves of the small forward jump (seconds each). Without the key the distance's
// optimum ends at q̇ = 0 still accelerating (checked above 1 m/s² or rad/s², so that the test
// fails if the bounds are ignored); with it the last knot's torque holds the leg still, to the
// solver's tolerance (1e-6 on the rows; 1e-4 is room on accelerations of ~10).
TEST(SequenceFinalStanceLong, TheStaticLastKnotIsAnEquilibrium) {
  for (const bool still : {false, true}) {
    TaskFile file = smallForwardJump();
    file.task.final_static = still;
    SequenceProblem problem(file.task);
    const SolveResult r = solveWithIpopt(problem, file.solver, file.ipopt);
    ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
    const double qdd = lastKnotAcceleration(file.task, problem.plan(r.x));
    std::printf("%s: last knot's largest |qdd| %.3g, %d iterations\n",
                still ? "static" : "at rest only", qdd, r.iterations);
    if (still)
      EXPECT_LT(qdd, 1e-4);
    else
      EXPECT_GT(qdd, 1.0);
  }
}

TEST(SequenceMotorMargin, DerivativesAreExactWithTheKeys) {
  TaskFile file = smallForwardJump();
  file.task.phases[2].torque_margin = 0.3;
  file.task.final_torque_margin = 0.5;
  file.task.final_static = true;
  SequenceProblem problem(file.task);
  test::expectExactDerivatives(problem, problem.guess(), 17);
}

TEST(SequenceMotorMargin, TheReaderNamesTheFieldAndWhatIsExpected) {
  const std::string robot = test::legRobotLine();
  const std::string landing = "phases:\n  - {contacts: [foot], duration: 0.1, knots: 5}\n"
                              "  - {contacts: [], duration: 0.2, knots: 5}\n"
                              "  - {contacts: [foot], duration: 0.1, knots: 5, ";
  const std::string goal = "}\nobjective: {distance: 1}\n";
  const TaskFile file =
      parseTaskFile(robot + landing + "torque_margin: 0.25, touch_down_posture: {knee: [0.3, 2]}" +
                        goal + "final_stance: {static: true, torque_margin: 0.1}\n",
                    "task.yaml", ".");
  EXPECT_EQ(file.task.phases[2].torque_margin, 0.25);
  EXPECT_EQ(file.task.phases[0].torque_margin, 0.0);
  const int knee = jointNamed(file.task.model, "knee");
  ASSERT_EQ(file.task.phases[2].touch_down_joint_bounds.size(), file.task.model.joints.size());
  EXPECT_EQ(file.task.phases[2].touch_down_joint_bounds[knee].first, 0.3);
  EXPECT_EQ(file.task.phases[2].touch_down_joint_bounds[knee].second, 2.0);
  EXPECT_TRUE(std::isnan(file.task.phases[2].touch_down_joint_bounds[1 - knee].first));
  EXPECT_EQ(file.task.final_torque_margin, 0.1);
  EXPECT_TRUE(file.task.final_static);
  const auto error = [&](const std::string& text) {
    return test::errorOf([&] { parseTaskFile(text, "task.yaml", "."); });
  };
  const auto expectIn = [](const std::string& message, const std::string& part) {
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  const std::string whole = error(robot + landing + "torque_margin: 1" + goal);
  expectIn(whole, "task.yaml");
  expectIn(whole, "phases[2].torque_margin");
  expectIn(whole, "[0, 1)");
  expectIn(error(robot + test::kLegJumpPhases + "final_stance: {torque_margin: -0.1}\n"),
           "final_stance.torque_margin");
  expectIn(error(robot + test::kLegJumpPhases + "final_stance: {static: maybe}\n"),
           "final_stance.static");
  const std::string flight_end =
      error(robot + "phases:\n  - {contacts: [foot], duration: 0.1, knots: 5}\n"
                    "  - {contacts: [], duration: 0.2, knots: 5}\n"
                    "objective: {distance: 1}\nfinal_stance: {static: true}\n");
  expectIn(flight_end, "final_stance");
  expectIn(flight_end, "final stance");
  const std::string joint = error(robot + landing + "touch_down_posture: {ankle: [0, 1]}" + goal);
  expectIn(joint, "phases[2].touch_down_posture");
  expectIn(joint, "no joint named 'ankle'");
  const std::string order = error(robot + landing + "touch_down_posture: {knee: [2, 1]}" + goal);
  expectIn(order, "lower <= upper");
  const std::string push = error(
      robot + "phases:\n  - {contacts: [foot], duration: 0.1, knots: 5, "
              "touch_down_posture: {knee: [0.3, 2]}}\n  - {contacts: [], duration: 0.2, knots: 5}\n"
              "  - {contacts: [foot], duration: 0.1, knots: 5}\nobjective: {distance: 1}\n");
  expectIn(push, "phases[0].touch_down_posture");
  expectIn(push, "no foot touches down");
}

}  // namespace
}  // namespace jumpopt::trajopt
