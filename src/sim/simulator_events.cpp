#include "simulator_run.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

// Event detection and handling: the watched functions whose sign changes are the events, and
// what each event does to the run (lift-off, slip, touch-down, apex, stick and release).

namespace jumpopt::sim::internal {

bool Run::unloadedFoot(int foot, const Evaluation& e) const {
  // Below 5 % of the robot's weight the friction available is too small to matter: a foot that
  // leaves the cone there is unloading (both forces vanish, their ratio need not), and the slide
  // would last a fraction of a millisecond before the lift-off the normal force is heading to.
  const auto& feet = constraints_.stanceFeet();
  const int row = 2 * static_cast<int>(std::find(feet.begin(), feet.end(), foot) - feet.begin());
  const Vec2<double> force(e.acc.force[row], e.acc.force[row + 1]);
  return options_.ground.normal().dot(force) <= 0.05 * model_.totalMass() * model_.gravity;
}

double Run::watchValue(const Watch& watch, const OdeState& x, const Evaluation& e) const {
  const Ground& ground = options_.ground;
  switch (watch.kind) {
    case EventKind::LiftOff:
    case EventKind::Slip: {
      const int row = 2 * static_cast<int>(std::find(constraints_.stanceFeet().begin(),
                                                     constraints_.stanceFeet().end(), watch.foot) -
                                           constraints_.stanceFeet().begin());
      const Vec2<double> force(e.acc.force[row], e.acc.force[row + 1]);
      if (watch.kind == EventKind::LiftOff) return ground.groundComponents(force).y();
      return ground.frictionConeMargin(pointPosition(e.kin, footPoint(model_, watch.foot)), force);
    }
    case EventKind::TouchDown:
      return ground.heightAbove(pointPosition(e.kin, footPoint(model_, watch.foot)));
    case EventKind::Apex: {
      const int z = model_.bodyIndex(BodyAxis::Z);
      return z >= 0 ? x[n_ + z] : comVelocity(model_, e.kin).y();
    }
    case EventKind::ComApex:
      return comVelocity(model_, e.kin).y();
    case EventKind::FrictionReversal: {
      if (watch.foot < 0) return x[n_ + model_.bodyIndex(watch.axis)];
      return pointVelocity(e.kin, footPoint(model_, watch.foot))[static_cast<int>(watch.axis)];
    }
    case EventKind::Release: {
      const double friction = watch.foot < 0
                                  ? model_.body.coordinates[static_cast<int>(watch.axis)].friction
                                  : model_.feet[watch.foot].rail->friction;
      return friction - std::abs(e.acc.force[watch.row]);
    }
    case EventKind::GroundCollision:
      return collisionClearance(watch, e);
    case EventKind::TakeOff:
    case EventKind::Pull:
    case EventKind::Stick:
      break;
  }
  return 1.0;
}

std::vector<double> Run::watchValues(const OdeState& x, double t) const {
  const Evaluation& e = evaluate(x, t);
  std::vector<double> values(watches_.size());
  for (std::size_t i = 0; i < watches_.size(); ++i) values[i] = watchValue(watches_[i], x, e);
  return values;
}

std::string Run::forceDetail(const Evaluation& e, int foot) const {
  const auto& feet = constraints_.stanceFeet();
  const auto it = std::find(feet.begin(), feet.end(), foot);
  if (it == feet.end()) return "";
  const int row = 2 * static_cast<int>(it - feet.begin());
  const Vec2<double> force(e.acc.force[row], e.acc.force[row + 1]);
  std::ostringstream out;
  out << "normal force " << options_.ground.normal().dot(force) << " N, tangential "
      << options_.ground.tangent().dot(force) << " N";
  return out.str();
}

bool Run::settleAtPhaseStart(double t, OdeState& x) {
  for (int guard = 0; guard < 64; ++guard) {
    const std::vector<double> values = watchValues(x, t);
    int offender = -1;
    for (std::size_t i = 0; i < watches_.size() && offender < 0; ++i)
      if ((watches_[i].kind == EventKind::LiftOff || watches_[i].kind == EventKind::Slip) &&
          values[i] < 0)
        offender = static_cast<int>(i);
    // A sliding rail at rest (|v| below rounding) that its friction can hold sticks now: its
    // reversal watch would never see a sign change.
    for (std::size_t i = 0; i < watches_.size() && offender < 0; ++i)
      if (watches_[i].kind == EventKind::FrictionReversal && std::abs(values[i]) < 1e-12 &&
          !stickingDetail(watches_[i].foot, watches_[i].axis, t, x).empty())
        offender = static_cast<int>(i);
    if (offender < 0) return true;
    const Watch watch = watches_[offender];
    if (watch.kind == EventKind::LiftOff)
      result_.events.push_back(
          {EventKind::Pull, t, watch.foot,
           "would pull on the ground: " + forceDetail(evaluate(x, t), watch.foot)});
    if (!handleEvent(watch, t, x)) return false;
  }
  return true;
}

bool Run::handleEvent(const Watch& watch, double t, OdeState& x) {
  Watch handled = watch;
  if (watch.kind == EventKind::Slip && unloadedFoot(watch.foot, evaluate(x, t))) {
    // The cone is left as the foot unloads to lift off (normal and tangential force both
    // vanishing, their ratio not): the foot leaves rather than slides.
    result_.events.push_back(
        {EventKind::Slip, t, watch.foot,
         "at lift-off (" + forceDetail(evaluate(x, t), watch.foot) + "): the foot leaves"});
    handled.kind = EventKind::LiftOff;
  }
  switch (handled.kind) {
    case EventKind::LiftOff: {
      // Feet whose normal force is zero at the same instant (a symmetric robot) lift together,
      // rather than through a zero-length stance phase.
      const Evaluation& e = evaluate(x, t);
      const double weight = model_.totalMass() * model_.gravity;
      std::vector<int> stance;
      std::vector<int> lifted;
      for (std::size_t k = 0; k < constraints_.stanceFeet().size(); ++k) {
        const int foot = constraints_.stanceFeet()[k];
        const Vec2<double> force(e.acc.force[2 * k], e.acc.force[2 * k + 1]);
        const bool zero = std::abs(options_.ground.normal().dot(force)) <= 1e-9 * weight;
        (foot == watch.foot || zero ? lifted : stance).push_back(foot);
      }
      for (int foot : lifted)
        result_.events.push_back({stance.empty() ? EventKind::TakeOff : EventKind::LiftOff, t, foot,
                                  forceDetail(e, foot)});
      endPhase(t, x);
      if (stance.empty() && options_.stop == StopAt::TakeOff) {
        endPhase(t, x);
        return false;
      }
      startPhase(stance.empty() ? PhaseKind::Flight : PhaseKind::Stance, stance, t, x, lifted);
      return true;
    }
    case EventKind::Slip: {
      const std::string detail = forceDetail(evaluate(x, t), watch.foot);
      result_.events.push_back({EventKind::Slip, t, watch.foot, detail});
      fail(SimulationStatus::Slipped,
           "foot '" + model_.feet[watch.foot].name + "' leaves the friction cone: " + detail);
      return false;
    }
    case EventKind::TouchDown:
      return touchDown(watch.foot, t, x);
    case EventKind::Apex: {
      PhaseSummary& phase = result_.phases.back();
      const int z = model_.bodyIndex(BodyAxis::Z);
      const FrameKinematics<double> k = forwardKinematics(model_, unpack(x).q, unpack(x).qd);
      const double height = z >= 0 ? x[z] : comPosition(model_, k).y();
      if (!(phase.body_apex_height >= height)) {
        phase.body_apex_height = height;
        phase.body_apex_time = t;
      }
      result_.events.push_back(
          {EventKind::Apex, t, -1, "body height " + std::to_string(height) + " m"});
      return options_.stop != StopAt::Apex || std::isnan(phase.com_apex_height);
    }
    case EventKind::ComApex: {
      const FrameKinematics<double> k = forwardKinematics(model_, unpack(x).q, unpack(x).qd);
      const double height = comPosition(model_, k).y();
      PhaseSummary& phase = result_.phases.back();
      if (!(phase.com_apex_height >= height)) phase.com_apex_height = height;
      result_.events.push_back(
          {EventKind::ComApex, t, -1, "CoM height " + std::to_string(height) + " m"});
      return options_.stop != StopAt::Apex || std::isnan(phase.body_apex_height);
    }
    case EventKind::FrictionReversal: {
      result_.events.push_back({EventKind::FrictionReversal, t, watch.foot, ""});
      const std::string holding = stickingDetail(watch.foot, watch.axis, t, x);
      if (holding.empty()) return true;
      result_.events.push_back({EventKind::Stick, t, watch.foot, holding});
      stuck_.push_back(stuckRow(watch.foot, watch.axis));
      restartPhase(t, x);
      return true;
    }
    case EventKind::Release: {
      std::ostringstream detail;
      detail << "reaction " << std::abs(evaluate(x, t).acc.force[watch.row])
             << " N exceeds the friction";
      result_.events.push_back({EventKind::Release, t, watch.foot, detail.str()});
      const ConstraintRow held = stuckRow(watch.foot, watch.axis);
      stuck_.erase(std::remove_if(stuck_.begin(), stuck_.end(),
                                  [&](const ConstraintRow& r) { return sameRow(r, held); }),
                   stuck_.end());
      restartPhase(t, x);
      return true;
    }
    case EventKind::GroundCollision: {
      const std::string what = watch.foot_point ? "foot '" + model_.feet[watch.foot].name + "'"
                               : watch.foot == 0
                                   ? "the body point"
                                   : "joint '" + model_.joints[watch.foot - 1].name + "'";
      const std::string where = collisionDetail(watch, evaluate(x, t));
      result_.events.push_back({EventKind::GroundCollision, t, watch.foot, what + " " + where});
      fail(SimulationStatus::Collided,
           what + " " + where + " at t = " + std::to_string(t) +
               (watch.foot_point ? " s" : " s (only feet may touch it)"));
      return false;
    }
    case EventKind::TakeOff:
    case EventKind::Pull:
    case EventKind::Stick:
      break;
  }
  return true;
}

void Run::restartPhase(double t, OdeState& x) {
  const PhaseKind kind = kind_;
  const std::vector<int> stance = constraints_.stanceFeet();
  endPhase(t, x);
  startPhase(kind, stance, t, x, {});
}

std::string Run::stickingDetail(int foot, BodyAxis axis, double t, const OdeState& x) const {
  // At rest on the rail, the rail sticks if the rest of the forces, acting alone, would
  // accelerate it by less than friction can resist: |a₀| ≤ f · (acceleration per newton).
  const State s = unpack(x);
  const FrameKinematics<double> kin = forwardKinematics(model_, s.q, s.qd);
  const ActuatorVector<double> tau =
      clampToMotors(model_, controller_->contactTorque(t - phase_start_, s, feet_down_), s.qd);
  DofVector<double> direction =
      DofVector<double>::Zero(n_);  // the rail's generalized force per newton
  double friction = 0.0;
  std::function<double(const Acceleration<double>&)> sliding;
  if (foot < 0) {
    const int index = model_.bodyIndex(axis);
    direction[index] = 1.0;
    friction = model_.body.coordinates[static_cast<int>(axis)].friction;
    sliding = [index](const Acceleration<double>& a) { return a.qdd[index]; };
  } else {
    const int along = static_cast<int>(axis);
    const FramePoint<double> point = footPoint(model_, foot);
    const PointJacobian<double> jac = pointJacobian(model_, kin, point);
    direction = jac.row(along).transpose();
    friction = model_.feet[foot].rail->friction;
    const Vec2<double> bias = pointBiasAcceleration(model_, kin, point);
    sliding = [jac, bias, along](const Acceleration<double>& a) {
      return (jac * a.qdd)[along] + bias[along];
    };
  }
  // The other rails' friction stays; this rail's own term is what is being decided.
  DofVector<double> others = guideFrictionForces(model_, kin, constraints_);
  const double v = direction.dot(s.qd);
  if (v != 0.0) others += friction * (v > 0 ? 1.0 : -1.0) * direction;
  const double free_acceleration = sliding(forwardDynamics(model_, kin, tau, constraints_, others));
  const double per_newton = sliding(forwardDynamics(model_, kin, tau, constraints_,
                                                    DofVector<double>(others + direction))) -
                            free_acceleration;
  if (std::abs(free_acceleration) > friction * per_newton) return "";
  const std::string rail =
      foot < 0 ? std::string("the body's ") + kBodyAxisNames[static_cast<int>(axis)] + " rail"
               : "the rail of foot '" + model_.feet[foot].name + "'";
  std::ostringstream out;
  out << "the friction of " << rail << " (" << friction << " N) holds it at rest (the other forces "
      << "would accelerate it at " << free_acceleration << ")";
  return out.str();
}

}  // namespace jumpopt::sim::internal
