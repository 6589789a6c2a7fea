#pragma once
// A periodic hopping gait of the paper's two-DOF leg without the gait NLP, for the gait tests and
// benchmark: the limit cycle of a "virtual leg" hopper (HopperStance: a radial spring pre-loaded
// at touch-down puts energy in, the plastic impact and the damping take it out; in flight a joint
// PD returns the leg to the touch-down posture, foot under the hip). Iterating the cycle map from
// a guess converges to its fixed point (the map is contracting for these gains), and that cycle,
// simulated with its history, is a GaitPlan that is periodic to the iteration's tolerance under
// the hopper's own feedback law; the plan's torque replayed open-loop is not stable (as the
// paper's open-loop gait is not): the tests' case for closed-loop tracking.

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/gait.hpp"

namespace jumpopt::test {

/// q = [x, z, hip, knee] with the foot on the ground right under the hip, the knee bent by 2φ.
inline DofVector<double> hopperPosture(const Model& model, double phi) {
  const double l = model.joints[0].link.length;
  DofVector<double> q(4);
  q << 0.0, 2.0 * l * std::cos(phi), M_PI / 2 - phi, 2.0 * phi;
  return q;
}

/// The stance law of a "virtual leg" hopper: a radial spring-damper on the hip-foot distance L
/// (rest length L0, pre-loaded at touch-down: the energy that the impact takes out) and a leg
/// angle controller that tilts the ground force by δ = kψ (π/2 − ψ) − dψ ψ̇ (|δ| ≤ 0.5), ψ the
/// hip-foot line's angle: the hip torque is F L δ, so it vanishes with the spring force at lift-off.
/// For the two-DOF leg with equal links: L = 2 l cos(θ₂/2), ψ = θ₁ + θ₂/2.
class HopperStance final : public sim::Controller {
 public:
  HopperStance(const Model& model, double rest_length, double k, double c, double k_psi,
               double d_psi)
      : l_(model.joints[0].link.length),
        rest_(rest_length),
        k_(k),
        c_(c),
        k_psi_(k_psi),
        d_psi_(d_psi) {}
  ActuatorVector<double> torque(double, const sim::State& s) const override {
    const double t1 = s.q[2], t2 = s.q[3], w1 = s.qd[2], w2 = s.qd[3];
    const double length = 2 * l_ * std::cos(t2 / 2), rate = -l_ * std::sin(t2 / 2) * w2;
    const double psi = t1 + t2 / 2, psi_rate = w1 + w2 / 2;
    const double force = k_ * (rest_ - length) - c_ * rate;
    const double tilt = std::clamp(k_psi_ * (M_PI / 2 - psi) - d_psi_ * psi_rate, -0.5, 0.5);
    const double leg_torque = force * length * tilt;
    ActuatorVector<double> tau(2);
    tau << leg_torque, -l_ * std::sin(t2 / 2) * force + leg_torque / 2;
    return tau;
  }
  std::string describe() const override { return "virtual-leg hopper"; }

 private:
  double l_, rest_, k_, c_, k_psi_, d_psi_;
};

struct HopperGains {
  double touchdown_phi = 0.6;  ///< half knee bend at touch-down [rad] (L = 0.33 m)
  double rest_length = 0.36;   ///< L0 [m]
  double stiffness = 1000.0;   ///< [N/m]: sqrt(k/m) = 31 rad/s, a stance of about 0.1 s
  double damping = 5.0;        ///< [N s/m]
  double k_psi = 3.0, d_psi = 0.3;
  double flight_kp = 3.0, flight_kd = 0.15;
  double touchdown_speed = 1.5;  ///< first guess of −ż⁻ [m/s]
};

/// μ = ∞: near its lift-off the hopper's ground force leaves any cone (0.04 N normal with equal
/// tangential force at μ = 1): the leg links' acceleration keeps a tangential force while the
/// spring force vanishes. The gait simulations of this plan use μ = ∞ too.
inline sim::SimulationOptions hopperOptions() {
  sim::SimulationOptions o;
  o.stop = sim::StopAt::Touchdowns;
  o.jumps = 1;
  o.end_time = 3.0;
  o.ground.mu = std::numeric_limits<double>::infinity();
  return o;
}

/// The fixed point's cycle (stance, flight, touch-down) with history. Throws if it does not converge.
inline sim::SimulationResult hopperCycle(const Model& model, const HopperGains& g = {}) {
  using namespace sim;
  const DofVector<double> touchdown = hopperPosture(model, g.touchdown_phi);
  const HopperStance stance(model, g.rest_length, g.stiffness, g.damping, g.k_psi, g.d_psi);
  const JointPd flight(model, touchdown.tail(2), g.flight_kp, g.flight_kd);
  DofVector<double> qd_minus = DofVector<double>::Zero(4);
  qd_minus[1] = -g.touchdown_speed;
  State state{touchdown,
              plasticImpact(model, touchdown, qd_minus, ConstraintSet(model, {0})).qd_plus};
  SimulationOptions options = hopperOptions();
  options.record_history = false;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const SimulationResult run = simulate(model, state, {0}, stance, flight, options);
    if (!run.ok()) throw std::runtime_error("hopper cycle: " + run.message);
    State next = run.phases.back().start;
    next.q[0] = 0.0;  // the gait translates: compare and restart at x = 0
    const double change = std::max((next.q - state.q).cwiseAbs().maxCoeff(),
                                   (next.qd - state.qd).cwiseAbs().maxCoeff());
    state = next;
    if (change < 1e-8) {  // the integration noise floor at rtol 1e-8 is ~1e-10
      options.record_history = true;
      return simulate(model, state, {0}, stance, flight, options);
    }
  }
  throw std::runtime_error("hopper cycle: no fixed point in 200 cycles");
}

inline sim::GaitPlan hopperPlan(const Model& model, const HopperGains& g = {}) {
  return sim::gaitPlanFromSimulation(model, hopperCycle(model, g));
}

}  // namespace jumpopt::test
