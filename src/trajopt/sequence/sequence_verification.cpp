// A sequence plan simulated open loop and with joint tracking, and measured against the plan
// (sequence_verification_checks.cpp matches the events and judges).
#include "jumpopt/trajopt/sequence_verification.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/gait.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_forces.hpp"
#include "sequence_tracking.hpp"

namespace jumpopt::trajopt {

namespace {

constexpr double kPi = 3.14159265358979323846;

void checkPlan(const JumpTask& task, const SequencePlan& plan) {
  const Model& model = task.model;
  const PhaseKnots knots(task.phases);
  const auto n = static_cast<Eigen::Index>(plan.t.size());
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("verifySequence: the plan " + what);
  };
  if (plan.durations.size() != task.phases.size())
    fail("has " + std::to_string(plan.durations.size()) + " durations for " +
         std::to_string(task.phases.size()) + " phases");
  if (n != knots.totalKnots() || plan.q.rows() != n || plan.qd.rows() != n ||
      plan.tau.rows() != n || static_cast<Eigen::Index>(plan.phase.size()) != n)
    fail("does not have the sequence's " + std::to_string(knots.totalKnots()) + " knots");
  if (plan.q.cols() != model.dof() || plan.qd.cols() != model.dof() ||
      plan.tau.cols() != model.actuatorCount())
    fail("does not fit the robot's coordinates and actuators");
  if (!std::is_sorted(plan.t.begin(), plan.t.end()) || !(plan.t.back() > plan.t.front()))
    fail("has knot times that decrease or do not advance");
}

/// The actuated joints' rows of q (or q̇) over the knots: actuators x knots.
Eigen::MatrixXd jointRows(const Model& model, const Eigen::MatrixXd& knots_by_dof) {
  Eigen::MatrixXd out(model.actuatorCount(), knots_by_dof.rows());
  for (int a = 0; a < model.actuatorCount(); ++a)
    out.row(a) = knots_by_dof.col(model.joints[model.actuatedJoints()[a]].index).transpose();
  return out;
}

Eigen::Vector2d footAt(const Model& model, const DofVector<double>& q, int foot) {
  const DofVector<double> at_rest = DofVector<double>::Zero(model.dof());
  const auto kin = forwardKinematics(model, q, at_rest);
  return pointPosition(kin, footPoint(model, foot));
}

/// The state the simulation had at an event's time: the phase that starts there begins with it
/// (q is continuous across an event, so the foot's point is the same before and after).
const sim::State* stateAt(const sim::SimulationResult& s, double time) {
  for (const sim::PhaseSummary& p : s.phases)
    if (p.start_time >= time - 1e-12) return &p.start;
  return s.phases.empty() ? nullptr : &s.phases.back().end;
}

std::vector<LandingCheck> landings(const JumpTask& task, const SequencePlan& plan,
                                   const SequenceRun& run) {
  const Model& model = task.model;
  const PhaseKnots knots(task.phases);
  const int alpha = model.bodyIndex(BodyAxis::Alpha);
  std::vector<LandingCheck> out;
  for (const MatchedEvent& e : run.events.events) {
    if (e.kind != sim::EventKind::TouchDown || e.boundary < 0 || std::isnan(e.simulated_time))
      continue;
    const sim::State* state = stateAt(run.simulation, e.simulated_time);
    if (!state) continue;
    const DofVector<double> planned = plan.q.row(knots.firstKnot(e.boundary + 1)).transpose();
    LandingCheck l;
    l.boundary = e.boundary;
    l.foot = e.foot;
    l.planned_time = e.planned_time;
    l.simulated_time = e.simulated_time;
    l.planned_point = footAt(model, planned, e.foot);
    l.simulated_point = footAt(model, state->q, e.foot);
    l.error = (l.simulated_point - l.planned_point).norm();
    if (alpha >= 0) {
      l.planned_pitch = planned[alpha];
      l.simulated_pitch = state->q[alpha];
      l.rotation_error_deg = std::abs(l.simulated_pitch - l.planned_pitch) * 180.0 / kPi;
    }
    out.push_back(l);
  }
  return out;
}

/// Slips that stop the run; a cone left while the foot unloads to lift off is a lift-off (the
/// simulator records it as a slip event followed by the foot's lift-off at the same time).
std::vector<sim::Event> slips(const sim::SimulationResult& s) {
  std::vector<sim::Event> out;
  for (const sim::Event& e : s.events) {
    if (e.kind != sim::EventKind::Slip) continue;
    const bool lifted = std::any_of(s.events.begin(), s.events.end(), [&](const sim::Event& o) {
      return (o.kind == sim::EventKind::LiftOff || o.kind == sim::EventKind::TakeOff) &&
             o.foot == e.foot && o.time == e.time;
    });
    if (!lifted) out.push_back(e);
  }
  return out;
}

FinalStance finalStance(const JumpTask& task, const sim::SimulationResult& s,
                        const sim::Controller& controller) {
  FinalStance out;
  std::vector<int> last = task.phases.back().contacts;
  out.checked = !last.empty();
  if (!out.checked || s.phases.empty()) return out;
  const sim::PhaseSummary& end = s.phases.back();
  std::vector<int> down = end.stance_feet;
  std::sort(last.begin(), last.end());
  std::sort(down.begin(), down.end());
  out.feet_on_ground = s.ok() && end.kind == sim::PhaseKind::Stance && down == last;
  out.max_speed = end.end.qd.cwiseAbs().maxCoeff();
  // The controller's clock is the run's (no restarts), so its request at the end is the one
  // the motors had to meet there.
  const ActuatorVector<double> request =
      controller.contactTorque(end.end_time, end.end, sim::FootSet::of(end.stance_feet));
  const ActuatorVector<double> given = sim::clampToMotors(task.model, request, end.end.qd);
  out.torque_within_motors =
      ((request - given).cwiseAbs().array() <= 1e-9 * (1.0 + request.cwiseAbs().array())).all();
  return out;
}

double plannedBodyApex(const JumpTask& task, const SequencePlan& plan) {
  const int z = task.model.bodyIndex(BodyAxis::Z);
  double apex = std::numeric_limits<double>::quiet_NaN();
  if (z < 0) return apex;
  for (std::size_t k = 0; k < plan.phase.size(); ++k)
    if (task.phases[plan.phase[k]].contacts.empty())
      apex = std::isnan(apex) ? plan.q(k, z) : std::max(apex, plan.q(k, z));
  return apex;
}

SequenceRun simulateRun(const JumpTask& task, const SequencePlan& plan,
                        const SequenceVerificationOptions& options, const sim::Controller& stance,
                        const sim::Controller& flight, std::string name) {
  sim::SimulationOptions o = options.base;
  o.stop = sim::StopAt::Time;
  o.end_time = plan.t.back() - plan.t.front() + options.hold_time;
  o.ground = taskGround(task);
  o.restart_controller_clock = false;
  const sim::State start{plan.q.row(0).transpose(), plan.qd.row(0).transpose()};
  SequenceRun run;
  run.name = std::move(name);
  run.simulation =
      sim::simulate(task.model, start, task.phases.front().contacts, stance, flight, o);
  run.events = matchSequenceEvents(task.model, task.phases, plan.durations, run.simulation.events);
  run.landings = landings(task, plan, run);
  run.slips = slips(run.simulation);
  run.final_stance = finalStance(task, run.simulation, stance);
  run.body_apex = run.simulation.bodyApex();
  run.planned_body_apex = plannedBodyApex(task, plan);
  run.verdict = judgeSequenceRun(run, options.tolerances);
  return run;
}

/// The times of the knots from the sequence's start (the simulation's t = 0).
std::vector<double> runTimes(const SequencePlan& plan) {
  std::vector<double> out(plan.t);
  for (double& t : out) t -= plan.t.front();
  return out;
}

}  // namespace

std::unique_ptr<sim::Controller> sequenceTorque(const SequencePlan& plan) {
  // Held after the end: the last knot's torque is the final stance's holding torque.
  return std::make_unique<sim::SampledTorque>(runTimes(plan), plan.tau, false);
}

SequenceVerification verifySequence(const JumpTask& task, const SequencePlan& plan,
                                    const SequenceVerificationOptions& options) {
  checkPlan(task, plan);
  const Model& model = task.model;
  const int na = model.actuatorCount();
  SequenceVerification out;
  out.kp.resize(na);
  out.kd.resize(na);
  const Eigen::MatrixXd inertia =
      sim::stanceJointInertia(model, plan.q.row(0).transpose(), task.phases.front().contacts);
  const double w = options.tracking_bandwidth / plan.durations.front();
  for (int a = 0; a < na; ++a) {
    const double i = inertia.size() ? inertia(a, a) : 0.0;
    out.kp[a] = std::isnan(options.kp) ? i * w * w : options.kp;
    out.kd[a] = std::isnan(options.kd) ? 2.0 * options.tracking_damping * i * w : options.kd;
  }
  // Open loop: the plan's torque by the clock, in flight and in stance alike.
  const std::unique_ptr<sim::Controller> open_loop = sequenceTorque(plan);
  out.open_loop = simulateRun(task, plan, options, *open_loop, *open_loop, "open loop");
  // Tracking: the plan's torque and joint reference, its phases seen by the feet down, as a
  // robot's controller switches on contact detection (sequence_tracking.hpp says why).
  const sim::PlanTracking tracking(model, sequenceTorque(plan), runTimes(plan),
                                   jointRows(model, plan.q), jointRows(model, plan.qd), out.kp,
                                   out.kd,
                                   options.quintic_reference
                                       ? detail::knotJointAccelerations(task, plan)
                                       : Eigen::MatrixXd());
  // The squeeze-free feedback and the feedback within the cones need the feed-forward torque
  // on its own; without them none is built.
  const bool split = options.stance_feedback_without_squeeze || options.feedback_within_cone;
  const std::unique_ptr<sim::Controller> feedforward = split ? sequenceTorque(plan) : nullptr;
  const sim::Ground ground = taskGround(task);
  const detail::ContactView by_contact(tracking, task, plan,
                                       {feedforward.get(), options.stance_feedback_without_squeeze,
                                        options.feedback_within_cone ? &ground : nullptr});
  out.tracking = simulateRun(task, plan, options, by_contact, by_contact, "tracking");
  out.status = out.tracking.verdict.status;
  out.reason = out.tracking.verdict.reason;
  return out;
}

}  // namespace jumpopt::trajopt
