#include "jumpopt/sim/simulator.hpp"

#include "simulator_internal.hpp"
#include "simulator_run.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>
#include <cstring>
#include <string>

namespace jumpopt::sim {

Vec2<double> Ground::normal() const { return {-std::sin(slope), std::cos(slope)}; }
Vec2<double> Ground::tangent() const { return {std::cos(slope), std::sin(slope)}; }

const char* toString(EventKind kind) {
  switch (kind) {
    case EventKind::LiftOff:
      return "lift-off";
    case EventKind::TakeOff:
      return "take-off";
    case EventKind::TouchDown:
      return "touch-down";
    case EventKind::Apex:
      return "apex";
    case EventKind::ComApex:
      return "com-apex";
    case EventKind::Slip:
      return "slip";
    case EventKind::Pull:
      return "pull";
    case EventKind::FrictionReversal:
      return "friction-reversal";
    case EventKind::Stick:
      return "stick";
    case EventKind::Release:
      return "release";
    case EventKind::GroundCollision:
      return "ground-collision";
  }
  return "?";
}

const char* toString(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::Completed:
      return "completed";
    case SimulationStatus::Slipped:
      return "slipped";
    case SimulationStatus::Singular:
      return "singular";
    case SimulationStatus::StepFailure:
      return "step-failure";
    case SimulationStatus::TimeLimit:
      return "time-limit";
    case SimulationStatus::NotFinite:
      return "not-finite";
    case SimulationStatus::Collided:
      return "collided";
  }
  return "?";
}

const PhaseSummary* SimulationResult::firstStance() const {
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (phases[i].kind != PhaseKind::Stance) continue;
    if (i + 1 < phases.size() && phases[i + 1].kind == PhaseKind::Flight) return &phases[i];
    // A run stopped at take-off has no flight after its stance, but its last event says it.
    const bool last = i + 1 == phases.size();
    if (last && !events.empty() && events.back().kind == EventKind::TakeOff &&
        events.back().time == phases[i].end_time)
      return &phases[i];
  }
  return nullptr;
}

const PhaseSummary* SimulationResult::firstFlight() const {
  for (const auto& phase : phases)
    if (phase.kind == PhaseKind::Flight) return &phase;
  return nullptr;
}

double SimulationResult::bodyApex() const {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const auto& phase : phases)
    if (phase.kind == PhaseKind::Flight && !(phase.body_apex_height <= best))
      best = phase.body_apex_height;
  return best;
}

double SimulationResult::comApex() const {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const auto& phase : phases)
    if (phase.kind == PhaseKind::Flight && !(phase.com_apex_height <= best))
      best = phase.com_apex_height;
  return best;
}

double verticalGuideFriction(const Model& model) {
  double friction = model.body.coordinates[static_cast<int>(BodyAxis::Z)].friction;
  for (const auto& foot : model.feet)
    if (foot.rail && foot.rail->held == BodyAxis::X) friction += foot.rail->friction;
  return friction;
}

double ballisticComApex(const Model& model, const State& take_off) {
  const FrameKinematics<double> kin = forwardKinematics(model, take_off.q, take_off.qd);
  const double g = model.gravity + verticalGuideFriction(model) / model.totalMass();
  const double up = std::max(comVelocity(model, kin).y(), 0.0);
  return comPosition(model, kin).y() + up * up / (2.0 * g);
}

double ballisticBodyApex(const Model& model, const State& take_off) {
  const int z = model.bodyIndex(BodyAxis::Z);
  if (z < 0) return std::numeric_limits<double>::quiet_NaN();  // the body cannot move vertically
  const double g = model.gravity + verticalGuideFriction(model) / model.totalMass();
  const double up = std::max(take_off.qd[z], 0.0);
  return take_off.q[z] + up * up / (2.0 * g);
}

}  // namespace jumpopt::sim

namespace jumpopt::sim::internal {

namespace {

namespace odeint = boost::numeric::odeint;
/// A step is shortened to end at a controller break only if it keeps at least this fraction of
/// its proposed size. A break near the start of a step is crossed instead: the shortened step
/// would cost a whole step's evaluations for a short advance, and a kink close to the step's
/// start spoils the error estimate less. Measured on the 50-jump gait benchmark (right-hand-side
/// evaluations, bench/bench_gait.cpp): 0 gave 129.0k at rtol 1e-8 and 65.5k at 1e-6, 0.25 130.0k
/// and 61.2k, 0.5 138.1k and 55.4k, never shortening (the old behaviour) 157.0k and 54.9k.
constexpr double kBreakFraction = 0.25;

using Stepper =
    odeint::runge_kutta_dopri5<OdeState, double, OdeState, double, odeint::vector_space_algebra>;

/// Below this sliding speed a rail whose friction can hold it sticks [m/s] (the stepping loop):
/// far below any speed of a jump (0.1–5 m/s), far above the speeds of the sliding mode it ends
/// (1e-9 m/s and less).
constexpr double kStickSpeed = 1e-6;

}  // namespace

const Evaluation& Run::evaluate(const OdeState& x, double t) const {
  // Bitwise comparison: any difference at all (even 0.0 against -0.0) recomputes.
  if (cache_.valid && cache_.t == t && cache_.x.size() == x.size() &&
      std::memcmp(cache_.x.data(), x.data(), sizeof(double) * x.size()) == 0)
    return cache_.e;
  ++evaluations_;
  cache_.valid = false;
  cache_.x = x;
  cache_.t = t;
  Evaluation& e = cache_.e;
  const State s = unpack(x);
  e.kin = forwardKinematics(model_, s.q, s.qd);
  // The controller is told the phase's feet, as a robot's contact sensors would tell it.
  e.tau = clampToMotors(model_, controller_->contactTorque(t - phase_start_, s, feet_down_), s.qd);
  e.friction = guideFrictionForces(model_, e.kin, constraints_);
  ConstraintVector<double> desired = ConstraintVector<double>::Zero(constraints_.size());
  if (options_.baumgarte_omega > 0 && constraints_.size() > 0) {
    const double w = options_.baumgarte_omega;
    desired = -2.0 * w * constraintVelocities(model_, e.kin, constraints_) -
              w * w * (constraintValues(model_, e.kin, constraints_) - targets_);
  }
  e.acc = forwardDynamics(model_, e.kin, e.tau, constraints_, e.friction, desired);
  cache_.valid = true;
  return e;
}

void Run::rhs(const OdeState& x, OdeState& dxdt, double t) const {
  const Evaluation& e = evaluate(x, t);
  dxdt.resize(state_size_);
  dxdt.head(n_) = x.segment(n_, n_);
  dxdt.segment(n_, n_) = e.acc.qdd;
  for (int k = 0; k < na_; ++k) {
    const double power = e.tau[k] * x[n_ + model_.joints[model_.actuatedJoints()[k]].index];
    dxdt[2 * n_ + k] = std::abs(power);
    dxdt[2 * n_ + na_ + k] = power;
  }
  dxdt[2 * n_ + 2 * na_] = e.friction.dot(x.segment(n_, n_));
}

template <class DenseStepper>
double Run::locate(const Watch& watch, double t0, double v0, double t1, double v1,
                   DenseStepper& stepper) const {
  // Illinois regula falsi: superlinear, and the bracket [t0, t1] always holds the root.
  OdeState x(state_size_);
  int side = 0;
  // 200 iterations bound the loop even where the tolerance is below the floating-point spacing
  // of t (bisection alone would reach 2^-200 of the step).
  for (int iteration = 0; iteration < 200 && t1 - t0 > options_.event_time_tolerance; ++iteration) {
    double t = (t0 * v1 - t1 * v0) / (v1 - v0);
    if (!(t > t0 && t < t1)) t = 0.5 * (t0 + t1);
    stepper.calc_state(t, x);
    const double v = watchValue(watch, x, evaluate(x, t));
    if ((v > 0) == (v0 > 0)) {
      t0 = t, v0 = v;
      if (side == -1) v1 *= 0.5;
      side = -1;
    } else {
      t1 = t, v1 = v;
      if (side == 1) v0 *= 0.5;
      side = 1;
    }
  }
  return t1;  // the first time known to be past the crossing
}

void Run::run(const State& initial, const std::vector<int>& initial_stance) {
  OdeState x = OdeState::Zero(state_size_);
  x.head(n_) = initial.q;
  x.segment(n_, n_) = initial.qd;
  {
    const FrameKinematics<double> kin = forwardKinematics(model_, initial.q, initial.qd);
    rail_positions_.clear();
    for (int foot = 0; foot < static_cast<int>(model_.feet.size()); ++foot)
      rail_positions_.push_back(pointPosition(kin, footPoint(model_, foot)));
  }
  double t = 0.0;
  startPhase(initial_stance.empty() ? PhaseKind::Flight : PhaseKind::Stance, initial_stance, t, x,
             {});
  record(t, x);
  if (!startsClearOfTheGround(x) || !settleAtPhaseStart(t, x)) {
    endPhase(t, x);
    result_.rhs_evaluations += evaluations_;
    return;
  }

  auto stepper = odeint::make_dense_output(options_.absolute_tolerance, options_.relative_tolerance,
                                           options_.max_step, Stepper());
  auto system = [this](const OdeState& s, OdeState& ds, double time) { rhs(s, ds, time); };
  stepper.initialize(x, t, options_.initial_step);
  std::vector<double> values = watchValues(x, t);
  const double end_time = options_.end_time;
  OdeState last = x;  // the latest state reached, to close the open phase with

  // A step that would cross a break of the controller (a kink of its torque law in time) is
  // shortened to end there; the step after it starts again from the size it would have had.
  double resume_step = 0.0;  // > 0: the step size to return to after a shortened step
  while (result_.ok()) {
    if (steps_ >= options_.max_steps) {
      fail(SimulationStatus::StepFailure,
           "step limit of " + std::to_string(options_.max_steps) + " reached");
      break;
    }
    if (options_.step_to_breaks) {
      const double now = stepper.current_time();
      double step = std::max(stepper.current_time_step(), resume_step);
      // A break within rounding of `now` is behind us (a step ended there, up to rounding).
      const double behind = 1e-12 + 16 * std::numeric_limits<double>::epsilon() * std::abs(now);
      const double next_break =
          phase_start_ + controller_->contactNextBreak(now + behind - phase_start_, feet_down_);
      resume_step = 0.0;
      if (next_break < now + step && next_break - now >= kBreakFraction * step) {
        resume_step = step;
        step = next_break - now;
      }
      // Re-initializing at the same (t, x) costs no evaluation: the cache holds it.
      if (step != stepper.current_time_step())
        stepper.initialize(OdeState(stepper.current_state()), now, step);
    }
    std::pair<double, double> interval;
    try {
      interval = stepper.do_step(system);
    } catch (const std::exception& e) {
      fail(SimulationStatus::StepFailure, std::string("integrator: ") + e.what());
      break;
    }
    ++steps_;
    const auto [t0, t1] = interval;
    const OdeState& x1 = stepper.current_state();
    if (!x1.allFinite()) {
      fail(SimulationStatus::NotFinite,
           "the state became NaN or infinite at t = " + std::to_string(t1));
      break;
    }
    const Evaluation& check = evaluate(x1, t1);  // usually the step's own last stage
    if (!check.acc.ok) {
      fail(SimulationStatus::Singular,
           "the constraint rows became dependent at t = " + std::to_string(t1));
      break;
    }
    std::vector<double> next(watches_.size());
    for (std::size_t i = 0; i < watches_.size(); ++i) next[i] = watchValue(watches_[i], x1, check);

    // Every sign change among the armed watches, located on the dense output.
    std::vector<std::pair<double, int>> crossings;  // (time, watch)
    for (std::size_t i = 0; i < watches_.size(); ++i) {
      Watch& watch = watches_[i];
      if (!watch.armed) {
        watch.armed = next[i] > 1e-9;
        continue;
      }
      const bool crossing = watch.kind == EventKind::FrictionReversal
                                ? (values[i] > 0) != (next[i] > 0) && values[i] != 0
                                : values[i] > 0 && next[i] <= 0;
      if (crossing) {
        crossings.emplace_back(locate(watch, t0, values[i], t1, next[i], stepper),
                               static_cast<int>(i));
      } else if (watch.kind == EventKind::FrictionReversal && std::abs(next[i]) < kStickSpeed &&
                 !stickingDetail(watch.foot, watch.axis, t1, x1).empty()) {
        // Coulomb friction's sliding mode: a rail that slows to rest without reversing (its
        // speed pinned at zero, the friction's sign flipping from step to step, because friction
        // can now hold it) would otherwise crawl on at nanometres per second until the step
        // limit. At rest and held, it sticks, as at a reversal.
        crossings.emplace_back(t1, static_cast<int>(i));
      }
    }
    std::sort(crossings.begin(), crossings.end());
    const double fire_time = crossings.empty() ? t1 : crossings.front().first;
    if (fire_time > end_time || (crossings.empty() && t1 >= end_time)) {
      OdeState xe(state_size_);
      t = std::min(end_time, t1);
      stepper.calc_state(t, xe);
      record(t, xe);
      last = xe;
      if (options_.stop != StopAt::Time)
        fail(SimulationStatus::TimeLimit,
             "no stop event before t = " + std::to_string(end_time) + " s");
      break;
    }
    if (crossings.empty()) {
      t = t1;
      record(t, x1);
      last = x1;
      values = std::move(next);
      continue;
    }
    // The watches that cross together (one function can drive two, e.g. the body's vertical
    // speed is both its apex and its rail's friction reversal): those that only record first,
    // then at most one that changes the phase or ends the run.
    std::vector<Watch> simultaneous;
    for (const auto& [time, index] : crossings)
      if (time <= fire_time + 10 * options_.event_time_tolerance)
        simultaneous.push_back(watches_[index]);
    std::stable_sort(simultaneous.begin(), simultaneous.end(), [](const Watch& a, const Watch& b) {
      auto recording = [](const Watch& w) {
        return w.kind == EventKind::Apex || w.kind == EventKind::ComApex;
      };
      return recording(a) && !recording(b);
    });
    OdeState xe(state_size_);
    stepper.calc_state(fire_time, xe);
    t = fire_time;
    record(t, xe);
    const std::size_t phases_before = result_.phases.size();
    bool go_on = true;
    for (const Watch& watch : simultaneous) {
      go_on = handleEvent(watch, t, xe);
      if (!go_on || result_.phases.size() != phases_before) break;
    }
    const bool stop_here =
        (options_.stop == StopAt::Touchdowns && touchdowns_after_flight_ >= options_.jumps) ||
        (options_.stop == StopAt::Apex && touchdowns_after_flight_ > 0);
    if (result_.phases.size() != phases_before) record(t, xe);  // the post-event state
    last = xe;
    if (!go_on || stop_here || !result_.ok()) break;
    if (result_.phases.size() != phases_before && !settleAtPhaseStart(t, xe)) {
      last = xe;
      break;
    }
    resume_step = 0.0;  // the new start sets its own step size
    stepper.initialize(xe, t,
                       std::clamp(stepper.current_time_step(), 1e-3 * options_.max_step,
                                  options_.max_step));
    values = watchValues(xe, t);
  }
  endPhase(t, last);
  result_.steps += steps_;
  result_.rhs_evaluations += evaluations_;
}

}  // namespace jumpopt::sim::internal

namespace jumpopt::sim {

namespace {

void validate(const Model& model, const State& initial, const Controller& stance,
              const Controller& flight, const SimulationOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("simulation option ") + name +
                                  " must be a positive number");
  };
  positive(o.relative_tolerance, "relative_tolerance");
  positive(o.absolute_tolerance, "absolute_tolerance");
  positive(o.event_time_tolerance, "event_time_tolerance");
  positive(o.initial_step, "initial_step");
  positive(o.max_step, "max_step");
  positive(o.end_time, "end_time");
  if (o.jumps < 1) throw std::invalid_argument("simulation option jumps must be at least 1");
  if (o.max_steps < 1)
    throw std::invalid_argument("simulation option max_steps must be at least 1");
  if (!(o.baumgarte_omega >= 0))
    throw std::invalid_argument("simulation option baumgarte_omega must be >= 0");
  if (initial.q.size() != model.dof() || initial.qd.size() != model.dof())
    throw std::invalid_argument("the initial state has " + std::to_string(initial.q.size()) +
                                " coordinates; the robot has " + std::to_string(model.dof()));
  if (!initial.q.allFinite() || !initial.qd.allFinite())
    throw std::invalid_argument("the initial state is not finite");
  for (const Controller* controller : {&stance, &flight})
    if (controller->torque(0.0, initial).size() != model.actuatorCount())
      throw std::invalid_argument("controller '" + controller->describe() + "' gives " +
                                  std::to_string(controller->torque(0.0, initial).size()) +
                                  " torques; the robot has " +
                                  std::to_string(model.actuatorCount()) + " actuators");
}

}  // namespace

SimulationResult simulate(const Model& model, const State& initial,
                          const std::vector<int>& initial_stance, const Controller& stance,
                          const Controller& flight, const SimulationOptions& options) {
  validate(model, initial, stance, flight, options);
  SimulationResult result;
  internal::Run(model, stance, flight, options, result).run(initial, initial_stance);
  return result;
}

void simulateAppend(SimulationResult& into, double time_offset, const Model& model,
                    const State& initial, const std::vector<int>& initial_stance,
                    const Controller& stance, const Controller& flight,
                    const SimulationOptions& options) {
  validate(model, initial, stance, flight, options);
  const std::size_t phases = into.phases.size(), events = into.events.size(),
                    samples = into.history.size();
  internal::Run(model, stance, flight, options, into).run(initial, initial_stance);
  if (time_offset == 0.0) return;
  for (std::size_t i = phases; i < into.phases.size(); ++i) {
    PhaseSummary& p = into.phases[i];
    p.start_time += time_offset;
    p.end_time += time_offset;
    p.body_apex_time += time_offset;
  }
  for (std::size_t i = events; i < into.events.size(); ++i) into.events[i].time += time_offset;
  for (std::size_t i = samples; i < into.history.size(); ++i) into.history[i].time += time_offset;
}

}  // namespace jumpopt::sim
