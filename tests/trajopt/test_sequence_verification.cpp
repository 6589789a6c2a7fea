// The simulator's check of a contact sequence (issue 21, verification): its building blocks
// without a solve (the absolute-time torque replay, the simulator's clock that does not restart,
// the boundary/event matching, the verdict), then a small forward jump solved and confirmed,
// and the same plan contradicted when its torque is too weak to lift off or its landing point
// is moved.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"
// The tracking run's view by contact is internal (src/trajopt/sequence/sequence_tracking.hpp).
#include "../../src/trajopt/sequence/sequence_tracking.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kSource = JUMPOPT_SOURCE_DIR;

/// Three phases, 3 + 3 + 2 knots: stance [0, 0.1], flight [0.1, 0.3], stance [0.3, 0.5].
std::vector<ContactPhase> hopPhases() {
  std::vector<ContactPhase> phases(3);
  phases[0].contacts = {0};
  phases[0].knots = 3;
  phases[1].knots = 3;
  phases[2].contacts = {0};
  phases[2].knots = 2;
  return phases;
}
const std::vector<double> kHopDurations = {0.1, 0.2, 0.2};

SequencePlan torquePlan() {
  SequencePlan plan;
  plan.durations = kHopDurations;
  plan.t = PhaseKnots(hopPhases()).knotTimes(plan.durations);  // 0 .05 .1 | .1 .2 .3 | .3 .5
  plan.tau.resize(8, 1);
  plan.tau << 1, 2, 3, 10, 20, 30, -1, -2;
  return plan;
}

TEST(SequenceVerification, TorqueIsReplayedByAbsoluteTimeWithAStepAtEachBoundary) {
  const SequencePlan plan = torquePlan();
  const auto torque = sequenceTorque(plan);
  const sim::State none;
  auto at = [&](double t) { return torque->torque(t, none)[0]; };
  // Linear within a phase (exact in binary up to rounding: 1e-12).
  EXPECT_NEAR(at(0.025), 1.5, 1e-12);
  EXPECT_NEAR(at(0.15), 15.0, 1e-12);
  // A boundary's two knots share its time: the later phase's torque from that time on.
  EXPECT_NEAR(at(0.1 - 1e-9), 3.0, 1e-6);
  EXPECT_NEAR(at(0.1), 10.0, 1e-12);
  EXPECT_NEAR(at(plan.t[6]), -1.0, 1e-12);  // 0.1 + 0.2 in binary: not the literal 0.3
  EXPECT_NEAR(at(0.4), -1.5, 1e-12);
  // Held after the end: the final stance's holding torque.
  EXPECT_NEAR(at(0.7), -2.0, 1e-12);
  // The boundary is a break, once: the simulator ends a step there.
  EXPECT_NEAR(torque->nextBreak(0.07), 0.1, 1e-15);
  EXPECT_NEAR(torque->nextBreak(0.1), 0.2, 1e-15);
}

/// The two-DOF leg dropped from 2 cm above the ground onto its foot: a flight of 64 ms, then a
/// stance.
/// The torque is a slow ramp τ = t (N m per s), small enough for the motors never to clamp it,
/// so the applied torque in the history shows the clock the controller was given.
sim::SimulationResult dropWithRamp(bool restart_clock) {
  const Model model = loadRobotFile(kSource + "/robots/two_dof_leg.yaml");
  DofVector<double> q = DofVector<double>::Zero(model.dof());
  q << 0.0, 0.0, -0.8, 1.8;  // x, z, hip, knee
  const DofVector<double> at_rest = DofVector<double>::Zero(model.dof());
  const double foot = pointPosition(forwardKinematics(model, q, at_rest), footPoint(model, 0)).y();
  q[1] = 0.02 - foot;
  Eigen::MatrixXd ramp(2, 2);
  ramp << 0.0, 0.0, 1.0, 1.0;
  const sim::SampledTorque torque({0.0, 1.0}, ramp);
  sim::SimulationOptions options;
  options.stop = sim::StopAt::Time;
  options.end_time = 0.08;  // 16 ms of stance: the weak ramp lets the leg fold (in 25 ms)
  options.restart_controller_clock = restart_clock;
  return sim::simulate(model, {q, at_rest}, {}, torque, torque, options);
}

TEST(SequenceVerification, SimulatorClockRunsThroughEventsWhenAsked) {
  for (const bool restart : {false, true}) {
    const sim::SimulationResult run = dropWithRamp(restart);
    ASSERT_TRUE(run.ok()) << run.message;
    ASSERT_GE(run.phases.size(), 2u);  // it touched down
    const double touchdown = run.phases[1].start_time;
    double largest = 0.0;  // |applied − t| after the touch-down
    for (const sim::Sample& s : run.history)
      if (s.time > touchdown) largest = std::max(largest, std::abs(s.tau[0] - s.time));
    // Without restarts the torque is the ramp's at the run's time (to rounding); with them the
    // stance clock starts at the touch-down, so the torque lags by its time, 64 ms.
    if (restart)
      EXPECT_NEAR(largest, touchdown, 1e-9);
    else
      EXPECT_LT(largest, 1e-12);
  }
}

sim::Event event(sim::EventKind kind, double time) { return {kind, time, 0, ""}; }

TEST(SequenceVerification, EventsAreMatchedToTheBoundariesInOrder) {
  const Model model = loadRobotFile(kSource + "/robots/two_dof_leg.yaml");
  const auto match = [&](const std::vector<sim::Event>& events) {
    return matchSequenceEvents(model, hopPhases(), kHopDurations, events);
  };
  // The plan's order, 1 ms and 4 ms late, with apexes between that do not count.
  const EventMatch ok =
      match({event(sim::EventKind::TakeOff, 0.101), event(sim::EventKind::Apex, 0.2),
             event(sim::EventKind::TouchDown, 0.304)});
  EXPECT_TRUE(ok.order_matches) << ok.mismatch;
  ASSERT_EQ(ok.events.size(), 2u);
  EXPECT_EQ(ok.events[0].boundary, 0);
  EXPECT_NEAR(ok.events[0].timeError(), 0.001, 1e-12);
  EXPECT_EQ(ok.events[1].kind, sim::EventKind::TouchDown);
  EXPECT_NEAR(ok.events[1].timeError(), 0.004, 1e-12);
  // No lift-off at all: the first boundary never happens.
  const EventMatch stays = match({});
  EXPECT_FALSE(stays.order_matches);
  EXPECT_NE(stays.mismatch.find("lift-off of foot 'foot' at t = 0.1000 s does not happen"),
            std::string::npos)
      << stays.mismatch;
  // A bounce after the landing: an event the plan does not have, reported with its time.
  const EventMatch bounce =
      match({event(sim::EventKind::TakeOff, 0.1), event(sim::EventKind::TouchDown, 0.3),
             event(sim::EventKind::TakeOff, 0.35), event(sim::EventKind::TouchDown, 0.4)});
  EXPECT_FALSE(bounce.order_matches);
  EXPECT_NE(bounce.mismatch.find("at t = 0.3500 s the simulation has a lift-off"),
            std::string::npos)
      << bounce.mismatch;
  ASSERT_EQ(bounce.events.size(), 4u);
  EXPECT_EQ(bounce.events[2].boundary, -1);
  EXPECT_NEAR(bounce.events[3].simulated_time, 0.4, 0);
}

// A foot that re-touches 0.2 ms after its lift-off and leaves again (chatter) has not landed:
// the plan's touch-down is matched to the landing near its time, so the landing check measures
// that one, and the re-touch is reported as a contact the plan does not have. Fails if the
// re-touch is taken as the landing (its simulated time 0.1002 s, the landing measured from the
// lift-off point) or if the run passes as in order.
TEST(SequenceVerification, AReTouchAfterALiftOffIsNotTheLanding) {
  const Model model = loadRobotFile(kSource + "/robots/two_dof_leg.yaml");
  const EventMatch chatter = matchSequenceEvents(model, hopPhases(), kHopDurations,
                                                 {event(sim::EventKind::TakeOff, 0.1),
                                                  event(sim::EventKind::TouchDown, 0.1002),
                                                  event(sim::EventKind::TakeOff, 0.1004),
                                                  event(sim::EventKind::TouchDown, 0.301)});
  ASSERT_EQ(chatter.events.size(), 4u);
  EXPECT_EQ(chatter.events[0].simulated_time, 0.1);  // the plan's lift-off
  EXPECT_EQ(chatter.events[1].kind, sim::EventKind::TouchDown);
  EXPECT_EQ(chatter.events[1].simulated_time, 0.301);  // the plan's landing, not the re-touch
  EXPECT_EQ(chatter.events[2].boundary, -1);           // the re-touch and its lift-off: extra
  EXPECT_EQ(chatter.events[2].simulated_time, 0.1002);
  EXPECT_EQ(chatter.events[3].boundary, -1);
  EXPECT_EQ(chatter.events[3].kind, sim::EventKind::LiftOff);
  EXPECT_FALSE(chatter.order_matches);
  EXPECT_NE(chatter.mismatch.find("at t = 0.1002 s foot 'foot' re-touches the ground"),
            std::string::npos)
      << chatter.mismatch;
  EXPECT_NE(chatter.mismatch.find("before its landing at t = 0.3010 s (planned 0.3000 s)"),
            std::string::npos)
      << chatter.mismatch;
  // Twice: the landing is still the one near the plan's time.
  const EventMatch twice = matchSequenceEvents(
      model, hopPhases(), kHopDurations,
      {event(sim::EventKind::TakeOff, 0.1), event(sim::EventKind::TouchDown, 0.1002),
       event(sim::EventKind::TakeOff, 0.1004), event(sim::EventKind::TouchDown, 0.1006),
       event(sim::EventKind::TakeOff, 0.1008), event(sim::EventKind::TouchDown, 0.299)});
  ASSERT_EQ(twice.events.size(), 6u);
  EXPECT_EQ(twice.events[1].simulated_time, 0.299);
  for (std::size_t i = 2; i < 6; ++i) EXPECT_EQ(twice.events[i].boundary, -1) << i;
  // A bounce after the landing is not a re-touch: the landing is nearer the plan's time.
  const EventMatch bounce = matchSequenceEvents(model, hopPhases(), kHopDurations,
                                                {event(sim::EventKind::TakeOff, 0.1),
                                                 event(sim::EventKind::TouchDown, 0.3002),
                                                 event(sim::EventKind::TakeOff, 0.3004),
                                                 event(sim::EventKind::TouchDown, 0.3006)});
  EXPECT_EQ(bounce.events[1].simulated_time, 0.3002);
  EXPECT_EQ(bounce.mismatch.find("re-touches"), std::string::npos) << bounce.mismatch;
}

TEST(SequenceVerification, SimultaneousEventsMatchInEitherOrder) {
  const Model model = loadRobotFile(kSource + "/robots/biped.yaml");
  std::vector<ContactPhase> phases(3);
  phases[0].contacts = {0, 1};
  phases[1].contacts = {};
  phases[2].contacts = {0, 1};
  const std::vector<double> durations{0.1, 0.2, 0.2};
  auto foot_event = [](sim::EventKind kind, int foot, double t) {
    return sim::Event{kind, t, foot, ""};
  };
  const EventMatch swapped = matchSequenceEvents(model, phases, durations,
                                                 {foot_event(sim::EventKind::LiftOff, 1, 0.099),
                                                  foot_event(sim::EventKind::TakeOff, 0, 0.1),
                                                  foot_event(sim::EventKind::TouchDown, 1, 0.29),
                                                  foot_event(sim::EventKind::TouchDown, 0, 0.3)});
  EXPECT_TRUE(swapped.order_matches) << swapped.mismatch;
  // A foot that lands before the other has left: the second boundary's event in the first.
  const EventMatch early = matchSequenceEvents(model, phases, durations,
                                               {foot_event(sim::EventKind::LiftOff, 1, 0.1),
                                                foot_event(sim::EventKind::TouchDown, 1, 0.15),
                                                foot_event(sim::EventKind::TakeOff, 0, 0.2)});
  EXPECT_FALSE(early.order_matches);
  EXPECT_NE(early.mismatch.find("touch-down of foot 'right_foot'"), std::string::npos)
      << early.mismatch;
}

TEST(SequenceVerification, VerdictNamesTheFirstFailedCheck) {
  SequenceRun run;
  run.events.order_matches = true;
  LandingCheck landing;  // points unused by the verdict
  landing.foot = 0;
  landing.error = 0.019;
  landing.planned_pitch = 0.0;
  landing.rotation_error_deg = 4.9;
  run.landings = {landing};
  run.final_stance.checked = true;
  run.final_stance.feet_on_ground = true;
  run.final_stance.max_speed = 0.01;
  run.final_stance.torque_within_motors = true;
  const SequenceTolerances tolerances;
  EXPECT_EQ(judgeSequenceRun(run, tolerances).status, VerificationStatus::Verified);
  auto reason = [&](SequenceRun r) {
    const VerificationVerdict v = judgeSequenceRun(r, tolerances);
    EXPECT_EQ(v.status, VerificationStatus::Contradicted);
    return v.reason;
  };
  SequenceRun far = run;
  far.landings[0].error = 0.021;
  EXPECT_EQ(reason(far).rfind("landing:", 0), 0u) << reason(far);
  SequenceRun turned = run;
  turned.landings[0].rotation_error_deg = 5.1;
  EXPECT_EQ(reason(turned).rfind("rotation:", 0), 0u) << reason(turned);
  SequenceRun moving = run;
  moving.final_stance.max_speed = 0.06;
  EXPECT_EQ(reason(moving).rfind("final stance: not at rest", 0), 0u) << reason(moving);
  SequenceRun order = run;
  order.events.order_matches = false;
  order.events.mismatch = "x";
  EXPECT_EQ(reason(order), "contact order: x");
  SequenceRun slipped = run;
  slipped.slips = {sim::Event{sim::EventKind::Slip, 0.3, 0, ""}};
  EXPECT_EQ(reason(slipped).rfind("slip:", 0), 0u);
}

/// A hop made by the simulator itself, for a plan that is known to be physical without a
/// solve: joint PD toward an extended posture pushes the leg off (stiff, lightly damped); from
/// `settle` on, PD toward the crouched start posture with damping absorbs the landing. The
/// torque law is smooth between its one break (`settle`), so the plan's linear replay between
/// the simulator's samples (≤ 5 ms apart) is close to it.
class HopController final : public sim::Controller {
 public:
  HopController(double settle, double push_kp, double settle_kd)
      : settle_(settle), push_kp_(push_kp), settle_kd_(settle_kd) {}
  ActuatorVector<double> torque(double t, const sim::State& s) const override {
    const bool push = t < settle_;
    const double target[2] = {push ? 1.3 : 1.0, push ? 0.6 : 1.2};  // hip, knee [rad]
    const double kp = push ? push_kp_ : 40.0, kd = push ? 0.5 : settle_kd_;
    ActuatorVector<double> tau(2);
    for (int k = 0; k < 2; ++k) tau[k] = kp * (target[k] - s.q[2 + k]) - kd * s.qd[2 + k];
    return tau;
  }
  std::string describe() const override { return "hop PD"; }
  double nextBreak(double t) const override {
    return t < settle_ ? settle_ : std::numeric_limits<double>::infinity();
  }

 private:
  double settle_, push_kp_, settle_kd_;
};

/// The simulated hop as a plan: each simulated phase a phase of the task, its knots the phase's
/// start, the history samples inside it and its end, the torque the motors gave at each.
struct MadeHop {
  JumpTask task;
  SequencePlan plan;
  double take_off = 0.0;
};

/// The simulated hop with the given gains; `run` empty unless it is push, flight and landing
/// at rest (|q̇| < 1e-2 at the end).
sim::SimulationResult hopRun(const Model& model, const DofVector<double>& q, double push_kp,
                             double settle_kd, double& settle) {
  sim::SimulationOptions options;
  options.restart_controller_clock = false;
  options.stop = sim::StopAt::TakeOff;
  const HopController push(std::numeric_limits<double>::infinity(), push_kp, settle_kd);
  const DofVector<double> at_rest = DofVector<double>::Zero(4);
  const sim::SimulationResult first = sim::simulate(model, {q, at_rest}, {0}, push, push, options);
  if (!first.ok() || first.phases.size() != 1) {
    std::printf("hop kp %g kd %g: push %s, %zu phases\n", push_kp, settle_kd, first.message.c_str(),
                first.phases.size());
    return {};
  }
  settle = first.phases.back().end_time + 0.01;
  const HopController controller(settle, push_kp, settle_kd);
  options.stop = sim::StopAt::Time;
  options.end_time = settle + 0.9;
  sim::SimulationResult run =
      sim::simulate(model, {q, at_rest}, {0}, controller, controller, options);
  const double speed = run.phases.empty() ? 0.0 : run.phases.back().end.qd.cwiseAbs().maxCoeff();
  if (!run.ok() || run.phases.size() != 3 || !(speed < 1e-2)) {
    std::printf("hop kp %g kd %g: %s, %zu phases, end speed %g\n", push_kp, settle_kd,
                run.message.c_str(), run.phases.size(), speed);
    return {};
  }
  return run;
}

MadeHop makeHop() {
  MadeHop hop;
  hop.task = loadTaskFile(kSource + "/examples/tasks/two_dof_leg_forward_jump.yaml").task;
  // The PD push is not shaped to stay in a friction cone (its foot pushes sideways as hard as
  // down): the hop's ground has no friction limit. Slips are the verdict test's.
  hop.task.friction_mu = std::numeric_limits<double>::infinity();
  const Model& model = hop.task.model;
  DofVector<double> q(4);
  q << 0.0, 0.0, 1.0, 1.2;  // the foot 0.33 m below the hip, the knee bent
  const DofVector<double> at_rest = DofVector<double>::Zero(4);
  q[1] = -pointPosition(forwardKinematics(model, q, at_rest), footPoint(model, 0)).y();
  // Gains that make a clean hop (found by trying a few: kp 60 with these settle gains does not
  // come to rest within 0.9 s, |q̇| 0.04-0.5 at the end).
  double settle = 0.0;
  const double push_kp = 40.0, settle_kd = 4.0;
  const sim::SimulationResult run = hopRun(model, q, push_kp, settle_kd, settle);
  EXPECT_EQ(run.phases.size(), 3u) << "the hop is not push, flight and landing at rest";
  hop.take_off = settle - 0.01;
  const HopController controller(settle, push_kp, settle_kd);
  std::vector<double> t;
  std::vector<DofVector<double>> qs, qds;
  for (std::size_t p = 0; p < run.phases.size() && p < hop.task.phases.size(); ++p) {
    const sim::PhaseSummary& phase = run.phases[p];
    const std::size_t before = t.size();
    auto add = [&](double time, const sim::State& state) {
      t.push_back(time);
      qs.push_back(state.q);
      qds.push_back(state.qd);
      hop.plan.phase.push_back(static_cast<int>(p));
    };
    add(phase.start_time, phase.start);
    for (const sim::Sample& sample : run.history)
      if (sample.phase == static_cast<int>(p) && sample.time > phase.start_time + 1e-9 &&
          sample.time < phase.end_time - 1e-9)
        add(sample.time, {sample.q, sample.qd});
    add(phase.end_time, phase.end);
    hop.task.phases[p].knots = static_cast<int>(t.size() - before);
    hop.plan.durations.push_back(phase.duration());
  }
  const auto n = static_cast<Eigen::Index>(t.size());
  hop.plan.t = t;
  hop.plan.q.resize(n, 4);
  hop.plan.qd.resize(n, 4);
  hop.plan.tau.resize(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) {
    hop.plan.q.row(k) = qs[k].transpose();
    hop.plan.qd.row(k) = qds[k].transpose();
    const sim::State state{qs[k], qds[k]};
    hop.plan.tau.row(k) =
        sim::clampToMotors(model, controller.torque(t[k], state), qds[k]).transpose();
  }
  return hop;
}

const MadeHop& madeHop() {
  static const MadeHop hop = makeHop();
  return hop;
}

TEST(SequenceVerification, SimulatedHopIsConfirmedWithTracking) {
  const MadeHop& hop = madeHop();
  const SequenceVerification v = verifySequence(hop.task, hop.plan);
  std::printf("%s%s", describe(v.open_loop).c_str(), describe(v.tracking).c_str());
  EXPECT_EQ(v.status, VerificationStatus::Verified) << v.reason;
  ASSERT_EQ(v.tracking.landings.size(), 1u);
  EXPECT_LT(v.tracking.landings[0].error, 0.02);
  EXPECT_TRUE(v.tracking.slips.empty());
  EXPECT_TRUE(v.tracking.final_stance.holds(0.05));
}

TEST(SequenceVerification, WeakerTorqueLandsEarlyAndIsContradicted) {
  const MadeHop& hop = madeHop();
  // A third of the torque still lifts the 1 kg leg off (the push is clamped at the motors'
  // 10 N m, a third of it still exceeds what the weight needs), but the flight is short: the
  // foot touches down some 0.3 s before the plan's 0.43 s and 14 cm short. The early contact
  // is matched to the plan's touch-down and reported with its time, not a crash.
  SequencePlan weak = hop.plan;
  weak.tau *= 0.3;
  const SequenceVerification v = verifySequence(hop.task, weak);
  std::printf("%s%s", describe(v.open_loop).c_str(), describe(v.tracking).c_str());
  EXPECT_EQ(v.status, VerificationStatus::Contradicted);
  EXPECT_EQ(v.open_loop.verdict.status, VerificationStatus::Contradicted);
  ASSERT_GE(v.open_loop.events.events.size(), 2u);
  const MatchedEvent& touchdown = v.open_loop.events.events[1];
  EXPECT_EQ(touchdown.kind, sim::EventKind::TouchDown);
  EXPECT_EQ(touchdown.boundary, 1);
  EXPECT_LT(touchdown.timeError(), -0.1);  // measured −0.30 s
  ASSERT_EQ(v.open_loop.landings.size(), 1u);
  EXPECT_GT(v.open_loop.landings[0].error, 0.05);  // measured 0.14 m
}

TEST(SequenceVerification, MovedLandingPointIsContradicted) {
  const MadeHop& hop = madeHop();
  // The plan's landing 5 cm further: the robot lands where its torque takes it, 5 cm from the
  // plan's point, more than twice the 2 cm tolerance, whatever the tracking's few mm.
  SequencePlan moved = hop.plan;
  const int ix = hop.task.model.bodyIndex(BodyAxis::X);
  const PhaseKnots knots(hop.task.phases);
  for (int k = knots.firstKnot(2); k < knots.totalKnots(); ++k) moved.q(k, ix) += 0.05;
  const SequenceVerification v = verifySequence(hop.task, moved);
  EXPECT_EQ(v.status, VerificationStatus::Contradicted);
  EXPECT_EQ(v.reason.rfind("landing:", 0), 0u) << v.reason;
}

TEST(SequenceVerification, FootThroughAKeepOutBoxIsACollision) {
  const MadeHop& hop = madeHop();
  const Model& model = hop.task.model;
  const PhaseKnots knots(hop.task.phases);
  // A 2 cm box around the foot at the flight's middle knot, floating clear of the ground: the
  // hop's foot passes through it, far from where it stands and lands. The NLP's clearance rows
  // hold at the knots only, so this check of the whole simulated path is the simulator's.
  const int k = (knots.firstKnot(1) + knots.lastKnot(1)) / 2;
  const auto kin = forwardKinematics(model, DofVector<double>(hop.plan.q.row(k).transpose()),
                                     DofVector<double>(hop.plan.qd.row(k).transpose()));
  const Vec2<double> foot = pointPosition(kin, footPoint(model, 0));
  ASSERT_GT(foot.y(), 0.03) << "the hop's foot is too low mid-flight for a floating box";
  JumpTask boxed = hop.task;
  boxed.terrain.keep_out.push_back(
      {"wall", foot.x() - 0.01, foot.y() - 0.01, foot.x() + 0.01, foot.y() + 0.01});
  const SequenceVerification v = verifySequence(boxed, hop.plan);
  std::printf("%s%s", describe(v.open_loop).c_str(), describe(v.tracking).c_str());
  EXPECT_EQ(v.status, VerificationStatus::Contradicted);
  EXPECT_EQ(v.tracking.simulation.status, sim::SimulationStatus::Collided);
  EXPECT_NE(v.reason.find("keep-out box 'wall'"), std::string::npos) << v.reason;
  // The same box 20 cm behind the hop: nothing enters it, and the plan is confirmed as without.
  boxed.terrain.keep_out[0].x0 -= 0.2;
  boxed.terrain.keep_out[0].x1 -= 0.2;
  const SequenceVerification clear = verifySequence(boxed, hop.plan);
  EXPECT_EQ(clear.status, VerificationStatus::Verified) << clear.reason;
}

// The shipped example's plan is checked by SequenceNlpLong.TwoDofLegJumpsForwardLandsAndComesToRest
// (test_sequence_nlp.cpp), so the suite solves it once.

/// A law whose torque is the time it is asked at: what a view passes on.
class ClockLaw final : public sim::Controller {
 public:
  ActuatorVector<double> torque(double time, const sim::State&) const override {
    return ActuatorVector<double>::Constant(1, time);
  }
  std::string describe() const override { return "clock"; }
  double nextBreak(double time) const override { return time + 1.0; }
};

// Push [0, 0.1], flight [0.1, 0.3], landing [0.3, 0.5]: with the plan's feet down the view
// applies the plan's law, and elsewhere the law of the nearer boundary's side with those feet
// (a touch-down before the plan's meets the landing's first knot, a late lift-off the push's
// last: just before the boundary, whose two knots share its time).
TEST(SequenceContactView, EachKindOfPhaseMeetsItsOwnSideOfABoundary) {
  JumpTask task;
  task.phases.resize(3);
  task.phases[0].contacts = {0};
  task.phases[2].contacts = {0};
  SequencePlan plan;
  plan.durations = {0.1, 0.2, 0.2};
  const ClockLaw law;
  const detail::ContactView view(law, task, plan);
  const sim::State any;
  const sim::FootSet down = sim::FootSet().insert(0), up;
  const auto at = [&](sim::FootSet feet, double t) { return view.contactTorque(t, any, feet)[0]; };
  EXPECT_EQ(at(down, 0.05), 0.05);
  EXPECT_EQ(at(down, 0.4), 0.4);
  EXPECT_EQ(at(down, 0.6), 0.6);  // held after the plan's end, as the law is
  // Still in stance after the planned lift-off: the push's last knot, not the flight's first.
  EXPECT_LT(at(down, 0.1), 0.1);
  EXPECT_NEAR(at(down, 0.15), 0.1, 1e-8);
  // Down before the planned touch-down: the landing's first knot.
  EXPECT_DOUBLE_EQ(at(down, 0.25), 0.3);  // the spans are sums of durations
  EXPECT_DOUBLE_EQ(at(down, 0.3), 0.3);
  EXPECT_EQ(at(up, 0.2), 0.2);
  EXPECT_EQ(at(up, 0.05), 0.1);          // off before the planned lift-off: the flight's first
  EXPECT_NEAR(at(up, 0.33), 0.3, 1e-8);  // still in the air: the flight's last knot
  EXPECT_LT(at(up, 0.33), 0.3);
  EXPECT_EQ(view.torque(0.33, any)[0], 0.33);  // told no feet: the plan's clock
  // Integration steps end where the view's law is not smooth: the mid-phase switch and the
  // boundaries, and the law's own breaks in its phases.
  EXPECT_EQ(view.contactNextBreak(0.12, down), 0.2);
  EXPECT_DOUBLE_EQ(view.contactNextBreak(0.2, down), 0.3);
  EXPECT_EQ(view.contactNextBreak(0.05, down), 0.1);
}

// The quadruped's sequence: crouch on four feet [0, 0.2], rear push [0.2, 0.3], flight
// [0.3, 0.5], front landing [0.5, 0.6], settle on four feet [0.6, 0.9]. The law for the feet
// actually down is that of the nearest phase with exactly those feet, not of the plan's phase
// of the same kind (the rear push's law, computed for the rear pair alone, would load a front
// foot still down past the crouch's end outside its cone).
TEST(SequenceContactView, TheFeetDownChooseThePhaseWithThoseFeet) {
  JumpTask task;
  task.phases.resize(5);
  task.phases[0].contacts = {0, 1, 2, 3};
  task.phases[1].contacts = {2, 3};
  task.phases[3].contacts = {0, 1};
  task.phases[4].contacts = {0, 1, 2, 3};
  SequencePlan plan;
  plan.durations = {0.2, 0.1, 0.2, 0.1, 0.3};
  const ClockLaw law;
  const detail::ContactView view(law, task, plan);
  const sim::State any;
  const auto feet = [](std::vector<int> f) { return sim::FootSet::of(f); };
  const auto at = [&](sim::FootSet down, double t) { return view.contactTorque(t, any, down)[0]; };
  const sim::FootSet all = feet({0, 1, 2, 3}), rear = feet({2, 3}), front = feet({0, 1});
  // The front pair still down after the crouch's planned end: the crouch's last knot.
  EXPECT_NEAR(at(all, 0.22), 0.2, 1e-8);
  EXPECT_LT(at(all, 0.22), 0.2);
  EXPECT_NEAR(at(all, 0.35), 0.2, 1e-8);    // nearer the crouch's end than the settle's start
  EXPECT_DOUBLE_EQ(at(all, 0.45), 0.6);     // and from the middle on, the settle's first knot
  EXPECT_DOUBLE_EQ(at(all, 0.55), 0.6);     // the rear pair down early
  EXPECT_EQ(at(rear, 0.25), 0.25);          // the plan's own feet
  EXPECT_NEAR(at(rear, 0.32), 0.3, 1e-8);   // the rear pair still down in the planned flight
  EXPECT_DOUBLE_EQ(at(front, 0.45), 0.5);   // the front pair down early
  EXPECT_NEAR(at(front, 0.62), 0.6, 1e-8);  // the rear pair late: the front landing's last knot
  // A set no phase has (one front foot down): the nearest stance, the plan's own in a stance.
  EXPECT_EQ(at(feet({0}), 0.55), 0.55);
  EXPECT_DOUBLE_EQ(at(feet({0}), 0.45), 0.5);
  EXPECT_NEAR(at(feet({0}), 0.32), 0.3, 1e-8);
  EXPECT_EQ(at(sim::FootSet(), 0.4), 0.4);
  // The breaks: the middle between the crouch's end and the settle's start (0.4), the ends of
  // the spans the view passes through, the law's own breaks where it follows the plan.
  EXPECT_DOUBLE_EQ(view.contactNextBreak(0.22, all), 0.3);
  EXPECT_DOUBLE_EQ(view.contactNextBreak(0.35, all), 0.4);
  EXPECT_DOUBLE_EQ(view.contactNextBreak(0.45, all), 0.5);
  EXPECT_EQ(view.contactNextBreak(0.1, all), 0.2);
  EXPECT_DOUBLE_EQ(view.contactNextBreak(0.7, all), 1.7);  // the law's: time + 1
  // Between a time and its next break the view's plan time is one value.
  for (double t : {0.21, 0.31, 0.36, 0.41, 0.52}) {
    const double next = view.contactNextBreak(t, all);
    EXPECT_EQ(at(all, t), at(all, 0.5 * (t + next))) << t;
    EXPECT_EQ(at(all, t), at(all, next - 1e-6)) << t;
  }
}

}  // namespace
}  // namespace jumpopt::trajopt
