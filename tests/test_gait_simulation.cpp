// The periodic gait simulation (issue 7): the impact map, cycle counting, divergence criteria,
// closed- against open-loop stance control, the mass error, periodicity and the cost of transport,
// on the virtual-leg hopper's periodic plan (gait_test_plan.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/LU>

#include "gait_test_plan.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/gait.hpp"

namespace jumpopt::sim {
namespace {

const double kInf = std::numeric_limits<double>::infinity();

Model robot(const char* name) {
  return loadRobotFile(std::string(JUMPOPT_SOURCE_DIR) + "/robots/" + name + ".yaml");
}

/// The hopper plan, computed once (about 50 simulated cycles).
const GaitPlan& plan() {
  static const GaitPlan p = test::hopperPlan(robot("two_dof_leg"));
  return p;
}

GaitSimulationOptions hopperGaitOptions(bool closed_loop, double mass_scale = 1.0) {
  GaitSimulationOptions o;
  o.closed_loop = closed_loop;
  o.body_mass_scale = mass_scale;
  o.base.ground.mu = kInf;         // see test::hopperOptions()
  const test::HopperGains hopper;  // the flight PD the plan was made with
  o.flight_kp = hopper.flight_kp;
  o.flight_kd = hopper.flight_kd;
  o.flight_target = test::hopperPosture(robot("two_dof_leg"), hopper.touchdown_phi).tail(2);
  return o;
}

// Eq. (35): M (q̇⁺ − q̇⁻) = Jᵀ ξ and J q̇⁺ = 0. It conserves the generalized momentum along every
// motion the contact allows (N the null space of J: Nᵀ M (q̇⁺ − q̇⁻) = 0), for the free leg the
// change of linear momentum is ξ itself, and it never adds kinetic energy: ΔT = −½ Δq̇ᵀ M Δq̇ ≤ 0.
// Tolerances: the map is two Cholesky solves of matrices with condition numbers up to ~1e6 at
// these random postures, so 1e-9 relative to the momentum |M q̇⁻|; the energy inequality with
// 1e-12 relative slack (round-off of T itself).
TEST(GaitImpact, PlasticImpactMapOnRandomStates) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), speed(-5.0, 5.0);
  for (const char* name : {"single_dof_leg", "two_dof_leg"}) {
    const Model model = robot(name);
    const ConstraintSet contact(model, {0});
    int tested = 0;
    for (int trial = 0; trial < 200; ++trial) {
      DofVector<double> q(model.dof()), qd(model.dof());
      for (int i = 0; i < model.dof(); ++i) q[i] = angle(rng) * 0.3, qd[i] = speed(rng);
      const ImpactResult impact = plasticImpact(model, q, qd, contact);
      if (!impact.ok) continue;  // dependent rows (a stretched leg): no impact map
      ++tested;
      const FrameKinematics<double> kin = forwardKinematics(model, q, qd);
      const DofMatrix<double> mass = massMatrix(model, kin);
      const auto jac = constraintJacobian(model, kin, contact);
      const double scale = (mass * qd).norm() + 1.0;
      const DofVector<double> dp = mass * (impact.qd_plus - qd);
      EXPECT_LT((dp - jac.transpose() * impact.impulse).norm(), 1e-9 * scale) << name;
      EXPECT_LT((jac * impact.qd_plus).norm(), 1e-9 * (qd.norm() + 1.0)) << name;
      const Eigen::MatrixXd null = Eigen::MatrixXd(jac).fullPivLu().kernel();
      EXPECT_LT((null.transpose() * dp).norm(), 1e-9 * scale) << name;
      const FrameKinematics<double> after = forwardKinematics(model, q, impact.qd_plus);
      const double before_energy = kineticEnergy(model, kin),
                   after_energy = kineticEnergy(model, after);
      EXPECT_LE(after_energy, before_energy * (1 + 1e-12)) << name;
      if (std::string(name) == "two_dof_leg") {  // q = [x, z, ...]: rows x, z of M q̇ are m v_c
        const Vec2<double> dmv =
            model.totalMass() * (comVelocity(model, after) - comVelocity(model, kin));
        EXPECT_LT((dmv - impact.impulse.head(2)).norm(), 1e-9 * scale);
      }
    }
    EXPECT_GT(tested, 150) << name;
  }
}

TEST(GaitPlanTracking, HermiteReferenceIsExactForCubicsAndFeedbackVanishesOnTheReference) {
  const Model model = robot("two_dof_leg");
  const std::vector<double> t = {0.0, 0.03, 0.05, 0.1};
  Eigen::MatrixXd theta(2, 4), rate(2, 4);
  auto f = [](double s) { return 1.0 + 2.0 * s - 30.0 * s * s + 100.0 * s * s * s; };
  auto df = [](double s) { return 2.0 - 60.0 * s + 300.0 * s * s; };
  for (int k = 0; k < 4; ++k) theta.col(k) << f(t[k]), -f(t[k]), rate.col(k) << df(t[k]), -df(t[k]);
  Eigen::MatrixXd ff(1, 2);
  ff << 0.7, -0.4;
  const PlanTracking tracking(model, std::make_unique<SampledTorque>(std::vector<double>{0.0}, ff),
                              t, theta, rate, Eigen::Vector2d(50, 20), Eigen::Vector2d(2, 1));
  ActuatorVector<double> ref(2), ref_rate(2);
  for (double s : {0.0, 0.01, 0.04, 0.077, 0.1}) {
    tracking.reference(s, ref, ref_rate);
    EXPECT_NEAR(ref[0], f(s), 1e-12);
    EXPECT_NEAR(ref_rate[1], -df(s), 1e-10);
    State on{DofVector<double>::Zero(4), DofVector<double>::Zero(4)};
    on.q.tail(2) = ref;
    on.qd.tail(2) = ref_rate;
    const ActuatorVector<double> tau = tracking.torque(s, on);
    EXPECT_NEAR(tau[0], 0.7, 1e-9);
    EXPECT_NEAR(tau[1], -0.4, 1e-9);
  }
  tracking.reference(0.5, ref, ref_rate);  // past T: held at the last knot
  EXPECT_NEAR(ref[0], f(0.1), 1e-12);
  EXPECT_NEAR(ref_rate[0], df(0.1), 1e-12);
}

// The test plan itself: a hop with stance and flight of plausible lengths.
TEST(GaitSimulation, HopperPlanIsAHop) {
  const GaitPlan& p = plan();
  EXPECT_GT(p.duration, 0.05);
  EXPECT_LT(p.duration, 0.15);
  EXPECT_GT(p.flight_time, 0.1);
  EXPECT_GT(p.knot_time.size(), 20);
  EXPECT_LT(p.step_length, 0.01);  // nearly in place
}

// Periodicity: one cycle from the planned post-impact state returns to it. The plan is the
// hopper's fixed point to 1e-8; what differs in the replay is the stance torque, linear between
// the ~90 history samples of the plan (about 1 ms apart) instead of the hopper's law. Closed loop,
// the tracking corrects most of that: 1e-5 rad and m, 1e-3 rad/s and m/s (against joint rates of
// 5-10 rad/s), 1e-5 s. Open loop, 10 times more.
TEST(GaitSimulation, OneCycleReturnsToThePlannedPostImpactState) {
  const Model model = robot("two_dof_leg");
  const CycleError closed = oneCycleError(model, plan(), hopperGaitOptions(true));
  ASSERT_TRUE(closed.completed) << closed.message;
  EXPECT_LT(closed.max_position_error, 1e-5);
  EXPECT_LT(closed.max_velocity_error, 1e-3);
  EXPECT_LT(closed.step_error, 1e-5);
  const CycleError open = oneCycleError(model, plan(), hopperGaitOptions(false));
  ASSERT_TRUE(open.completed) << open.message;
  EXPECT_LT(open.max_position_error, 1e-4);
  EXPECT_LT(open.max_velocity_error, 1e-2);
  EXPECT_LT(open.step_error, 1e-4);
  EXPECT_NEAR(closed.cycle_time, plan().duration + plan().flight_time, 1e-5);
  std::printf(
      "one-cycle error closed: %.2g rad/m, %.2g rad/s, step %.2g m; open: %.2g, %.2g, %.2g\n",
      closed.max_position_error, closed.max_velocity_error, closed.step_error,
      open.max_position_error, open.max_velocity_error, open.step_error);
}

// Controller::nextBreak: the next kink in time strictly after the given phase time.
TEST(GaitPlanTracking, BreaksAreTheKnotsOfTheTorqueLaws) {
  const Model model = robot("two_dof_leg");
  const SampledTorque sampled({0.0, 0.1, 0.2}, Eigen::MatrixXd::Zero(3, 2));
  EXPECT_EQ(sampled.nextBreak(-1.0), 0.0);
  EXPECT_EQ(sampled.nextBreak(0.05), 0.1);
  EXPECT_EQ(sampled.nextBreak(0.1), 0.2);  // a break at the given time is behind
  EXPECT_EQ(sampled.nextBreak(0.2), kInf);
  const PolynomialTorque polynomial(Eigen::MatrixXd::Ones(2, 3), 0.3);
  EXPECT_EQ(polynomial.nextBreak(0.1), 0.3);
  EXPECT_EQ(polynomial.nextBreak(0.3), kInf);
  EXPECT_EQ(JointPd(model, Eigen::VectorXd::Zero(2), 1.0, 0.1).nextBreak(0.1), kInf);
  const PlanTracking tracking(model, std::make_unique<SampledTorque>(sampled), {0.0, 0.15, 0.3},
                              Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(2, 3),
                              Eigen::VectorXd::Ones(2), Eigen::VectorXd::Ones(2));
  EXPECT_EQ(tracking.nextBreak(0.05), 0.1);   // the feed-forward's
  EXPECT_EQ(tracking.nextBreak(0.12), 0.15);  // its own knot
  EXPECT_EQ(tracking.nextBreak(0.25), 0.3);
  EXPECT_EQ(tracking.nextBreak(0.3), kInf);
}

// Ending the steps at the plan's knots (step_to_breaks, the default) instead of crossing them
// changes the discretization, not the solution: both are rtol-1e-8 solutions of the same ODE, and
// ending at the kinks is the more accurate one. Against an rtol-1e-10 reference the cycle's
// post-impact state is within 1e-6 either way (measured: 2.5e-7 rad/s crossing, 3.5e-8 ending at
// the knots; rtol 1e-8 on joint rates of 5-10 rad/s over the ~300 steps of a cycle), and the
// steps that no longer cross a kink no longer fail their error test: fewer evaluations (2.6k
// against 3.2k for the cycle, 130k against 157k for the 50 jumps).
TEST(GaitSimulation, StepsEndingAtThePlanKnotsGiveTheSameCycleWithFewerEvaluations) {
  const Model model = robot("two_dof_leg");
  GaitSimulationOptions crossing = hopperGaitOptions(true);
  crossing.jumps = 1;
  crossing.base.relative_tolerance = 1e-8;  // the simulator's default (the gait's is 1e-6)
  crossing.base.absolute_tolerance = 1e-10;
  crossing.base.step_to_breaks = false;
  GaitSimulationOptions ending = crossing;
  ending.base.step_to_breaks = true;
  GaitSimulationOptions tight = ending;
  tight.base.relative_tolerance = 1e-10;
  tight.base.absolute_tolerance = 1e-12;
  const GaitSimulationResult a = simulateGait(model, plan(), crossing);
  const GaitSimulationResult b = simulateGait(model, plan(), ending);
  const GaitSimulationResult reference = simulateGait(model, plan(), tight);
  ASSERT_TRUE(a.completed && b.completed && reference.completed) << a.message << " / " << b.message;
  const State& r = reference.touchdown_states.front();
  for (const GaitSimulationResult* run : {&a, &b}) {
    const State& s = run->touchdown_states.front();
    EXPECT_LT((s.q - r.q).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_LT((s.qd - r.qd).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_NEAR(run->cycles.front().stance_duration, reference.cycles.front().stance_duration,
                1e-7);
  }
  EXPECT_LT(b.simulation.rhs_evaluations, a.simulation.rhs_evaluations);
  std::printf(
      "one cycle: %d evaluations crossing the knots (%.2g rad/s off the reference), %d ending "
      "steps at them (%.2g rad/s)\n",
      a.simulation.rhs_evaluations, (a.touchdown_states.front().qd - r.qd).cwiseAbs().maxCoeff(),
      b.simulation.rhs_evaluations, (b.touchdown_states.front().qd - r.qd).cwiseAbs().maxCoeff());
}

// The goal: 50 jumps closed-loop; open-loop the replayed torque diverges within a few.
TEST(GaitSimulation, ClosedLoopCompletesFiftyJumpsOpenLoopDiverges) {
  const Model model = robot("two_dof_leg");
  const GaitSimulationResult closed = simulateGait(model, plan(), hopperGaitOptions(true));
  EXPECT_TRUE(closed.completed) << closed.stop_reason << ": " << closed.message;
  EXPECT_EQ(closed.jumps_completed, 50);
  EXPECT_EQ(closed.touchdown_states.size(), 50u);
  const GaitSimulationResult open = simulateGait(model, plan(), hopperGaitOptions(false));
  EXPECT_LT(open.jumps_completed, 20) << open.message;
  EXPECT_NE(open.stop_reason, "completed");
  EXPECT_FALSE(open.message.empty());
}

// A 5 % body mass error: the tracking still completes the 50 jumps; open loop does not get far.
TEST(GaitSimulation, ClosedLoopToleratesFivePercentBodyMassError) {
  const Model model = robot("two_dof_leg");
  for (double scale : {0.95, 1.05}) {
    const GaitSimulationResult closed = simulateGait(model, plan(), hopperGaitOptions(true, scale));
    EXPECT_TRUE(closed.completed) << scale << ": " << closed.message;
    const GaitSimulationResult open = simulateGait(model, plan(), hopperGaitOptions(false, scale));
    EXPECT_LT(open.jumps_completed, closed.jumps_completed) << scale;
  }
}

// Divergence is detected and named: a plan whose touch-down posture is not the one the flight
// PD lands in (its knee 0.3 rad off) leaves the neighbourhood at the first touch-down; a ground
// with little friction makes the stance slip; a neighbourhood tighter than the open-loop replay
// error is left.
TEST(GaitSimulation, DivergenceIsDetectedAndNamed) {
  const Model model = robot("two_dof_leg");
  GaitPlan wrong = plan();
  wrong.touchdown_posture[3] += 0.3;  // the knee
  const GaitSimulationResult left = simulateGait(model, wrong, hopperGaitOptions(true));
  EXPECT_EQ(left.jumps_completed, 0);
  EXPECT_EQ(left.stop_reason, "left the neighbourhood");
  EXPECT_NE(left.message.find("q.knee off by -0.29"), std::string::npos) << left.message;
  EXPECT_NE(left.message.find("tolerance 0.1 rad"), std::string::npos) << left.message;
  ASSERT_EQ(left.cycles.size(), 1u);
  EXPECT_GT(left.cycles[0].neighbourhood_ratio, 1.0);

  GaitSimulationOptions icy = hopperGaitOptions(true);
  icy.base.ground.mu = 0.05;
  const GaitSimulationResult slipped = simulateGait(model, plan(), icy);
  EXPECT_EQ(slipped.stop_reason, "slip");
  EXPECT_EQ(slipped.jumps_completed, 0);
  EXPECT_NE(slipped.message.find("friction cone"), std::string::npos) << slipped.message;

  GaitSimulationOptions tight = hopperGaitOptions(false);
  tight.neighbourhood.joint_velocity = 1e-6;  // open loop misses the plan by more than this
  const GaitSimulationResult strict = simulateGait(model, plan(), tight);
  EXPECT_EQ(strict.stop_reason, "left the neighbourhood");
}

// Eq. (38) from the simulated cycle against the plan's: the hopper's plan takes η from the
// cycle it was made of, so the replay must match it within the 2 % (the step is short,
// 2-3 mm, which makes η sensitive: a 2 % error is 50 µm of step).
TEST(GaitSimulation, CostOfTransportMatchesThePlan) {
  const Model model = robot("two_dof_leg");
  const GaitSimulationResult closed = simulateGait(model, plan(), hopperGaitOptions(true));
  ASSERT_FALSE(closed.cycles.empty());
  EXPECT_NEAR(closed.cost_of_transport_simulated / plan().cost_of_transport, 1.0, 0.02);
  EXPECT_GT(closed.cost_of_transport_with_flight, closed.cost_of_transport_simulated);
}

// The joined run is one consistent SimulationResult: stance and flight alternate, time runs on,
// the history's phase indices are valid, and it is written as simulation.json like any run.
TEST(GaitSimulation, JoinedRunIsOneConsistentSimulation) {
  const Model model = robot("two_dof_leg");
  GaitSimulationOptions o = hopperGaitOptions(true);
  o.jumps = 5;
  const GaitSimulationResult r = simulateGait(model, plan(), o);
  ASSERT_TRUE(r.completed) << r.message;
  const auto& phases = r.simulation.phases;
  ASSERT_EQ(phases.size(), 11u);  // 5 × (stance, flight) and the last touch-down's stance
  for (std::size_t p = 0; p < phases.size(); ++p) {
    EXPECT_EQ(phases[p].kind, p % 2 == 0 ? PhaseKind::Stance : PhaseKind::Flight) << p;
    if (p > 0) {
      EXPECT_DOUBLE_EQ(phases[p].start_time, phases[p - 1].end_time) << p;
    }
  }
  double last = -1.0;
  for (const Sample& s : r.simulation.history) {
    EXPECT_GE(s.time, last);
    last = s.time;
    EXPECT_GE(s.phase, 0);
    EXPECT_LT(s.phase, static_cast<int>(phases.size()));
  }
  int touchdowns = 0;
  for (const Event& e : r.simulation.events) touchdowns += e.kind == EventKind::TouchDown;
  EXPECT_EQ(touchdowns, 5);
  const std::string json = files::simulationJson(model, r.simulation);
  EXPECT_NE(json.find("\"phases\""), std::string::npos);
}

TEST(GaitSimulation, RejectsPlansThatDoNotFit) {
  const Model model = robot("two_dof_leg");
  GaitPlan bad = plan();
  bad.q.conservativeResize(3, Eigen::NoChange);
  EXPECT_THROW(simulateGait(model, bad), std::invalid_argument);
  bad = plan();
  bad.knot_time[1] = bad.knot_time[0];
  EXPECT_THROW(simulateGait(model, bad), std::invalid_argument);
  bad = plan();
  bad.duration = 0;
  EXPECT_THROW(simulateGait(model, bad), std::invalid_argument);
}

// The gait run's default tolerance (rtol 1e-6, GaitSimulationOptions::defaultBase) against an
// rtol-1e-11 reference over the 50 closed-loop cycles. Measured: touch-down angles and heights
// within 1.5e-8, rates within 4.4e-7, the simulated η within 1.3e-5 (relative). The bounds are
// 100 times those and still 1e-4 of the smallest neighbourhood entry (0.02 m) and of the 2 % η
// check: what the run decides (jump counts, divergence, η) cannot depend on the tolerance.
TEST(GaitSimulation, DefaultToleranceIsFarFinerThanWhatTheRunDecides) {
  const Model model = robot("two_dof_leg");
  const GaitSimulationOptions by_default = hopperGaitOptions(true);
  ASSERT_EQ(by_default.base.relative_tolerance, 1e-6);
  GaitSimulationOptions tight = by_default;
  tight.base.relative_tolerance = 1e-11;
  tight.base.absolute_tolerance = 1e-13;
  const GaitSimulationResult s = simulateGait(model, plan(), by_default);
  const GaitSimulationResult r = simulateGait(model, plan(), tight);
  ASSERT_TRUE(s.completed && r.completed) << s.message << " / " << r.message;
  ASSERT_EQ(s.touchdown_states.size(), r.touchdown_states.size());
  double position = 0.0, rate = 0.0;
  for (std::size_t k = 0; k < r.touchdown_states.size(); ++k) {
    // x is not compared (the step is; it accumulates along the run), as in the neighbourhood
    const DofVector<double> dq = s.touchdown_states[k].q - r.touchdown_states[k].q;
    position = std::max(position, dq.tail(dq.size() - 1).cwiseAbs().maxCoeff());
    rate =
        std::max(rate, (s.touchdown_states[k].qd - r.touchdown_states[k].qd).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(position, 1.5e-6);
  EXPECT_LT(rate, 4.4e-5);
  EXPECT_NEAR(s.cost_of_transport_simulated, r.cost_of_transport_simulated,
              1.3e-3 * r.cost_of_transport_simulated);
  EXPECT_LT(s.simulation.rhs_evaluations, r.simulation.rhs_evaluations);
}

}  // namespace
}  // namespace jumpopt::sim
