#include "jumpopt/sim/gait.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "jumpopt/model/dynamics.hpp"
#include "simulator_internal.hpp"

namespace jumpopt::sim {
namespace {

/// Indices in q of the actuated joints.
std::vector<int> actuatedIndices(const Model& model) {
  std::vector<int> out;
  for (int j : model.actuatedJoints()) out.push_back(model.joints[j].index);
  return out;
}

/// Indices in q that are not actuated joints (body coordinates, passive joints).
std::vector<int> otherIndices(const Model& model) {
  const std::vector<int> actuated = actuatedIndices(model);
  std::vector<int> out;
  for (int i = 0; i < model.dof(); ++i)
    if (std::find(actuated.begin(), actuated.end(), i) == actuated.end()) out.push_back(i);
  return out;
}

enum class Quantity { BodyPosition, Angle, BodyVelocity, AngularVelocity };

/// What a coordinate is, for the neighbourhood: body x and z are lengths, the rest angles.
bool isBodyTranslation(const Model& model, int index) {
  return index == model.bodyIndex(BodyAxis::X) || index == model.bodyIndex(BodyAxis::Z);
}

double tolerance(const GaitNeighbourhood& n, Quantity q) {
  switch (q) {
    case Quantity::BodyPosition:
      return n.body_position;
    case Quantity::Angle:
      return n.joint_angle;
    case Quantity::BodyVelocity:
      return n.body_velocity;
    case Quantity::AngularVelocity:
      return n.joint_velocity;
  }
  return 0.0;
}

struct NeighbourhoodCheck {
  double ratio = 0.0;  ///< largest error / tolerance
  std::string worst;   ///< "qd.knee off by 2.1 rad/s (tolerance 1.5 rad/s)"
};

NeighbourhoodCheck checkNeighbourhood(const Model& model, const GaitPlan& plan, const State& s,
                                      const GaitNeighbourhood& n) {
  NeighbourhoodCheck check;
  const std::vector<std::string> names = model.coordinateNames();
  auto consider = [&](double error, Quantity quantity, const std::string& name, const char* unit) {
    const double tol = tolerance(n, quantity);
    const double ratio = std::abs(error) / tol;
    if (!(ratio <= check.ratio)) {  // NaN counts as the worst
      check.ratio = std::isnan(ratio) ? std::numeric_limits<double>::infinity() : ratio;
      std::ostringstream out;
      out << name << " off by " << error << " " << unit << " (tolerance " << tol << " " << unit
          << ")";
      check.worst = out.str();
    }
  };
  for (int i = 0; i < model.dof(); ++i) {
    const bool translation = isBodyTranslation(model, i);
    if (i != model.bodyIndex(BodyAxis::X))
      consider(s.q[i] - plan.touchdown_posture[i],
               translation ? Quantity::BodyPosition : Quantity::Angle, "q." + names[i],
               translation ? "m" : "rad");
    consider(s.qd[i] - plan.post_impact_qd[i],
             translation ? Quantity::BodyVelocity : Quantity::AngularVelocity, "qd." + names[i],
             translation ? "m/s" : "rad/s");
  }
  return check;
}

Vec2<double> footPosition(const Model& model, const State& s, int foot) {
  const FrameKinematics<double> kin = forwardKinematics(model, s.q, s.qd);
  return pointPosition(kin, footPoint(model, foot));
}

/// Drops the zero-length stance phase a run ends with (the next run starts it again).
void dropTrailingPhase(SimulationResult& total) {
  if (total.phases.empty()) return;
  const int last = static_cast<int>(total.phases.size()) - 1;
  total.phases.pop_back();
  while (!total.history.empty() && total.history.back().phase == last) total.history.pop_back();
}

}  // namespace

State GaitPlan::initialState() const {
  State s;
  s.q = q.cols() > 0 ? DofVector<double>(q.col(0)) : touchdown_posture;
  s.qd = post_impact_qd;
  return s;
}

void GaitPlan::validate(const Model& model) const {
  const Eigen::Index n = model.dof(), na = model.actuatorCount();
  const Eigen::Index knots = knot_time.size();
  auto fail = [](const std::string& what) { throw std::invalid_argument("gait plan: " + what); };
  if (stance_feet.empty()) fail("no stance foot");
  for (int f : stance_feet)
    if (f < 0 || f >= static_cast<int>(model.feet.size())) fail("stance foot index out of range");
  if (knots < 2) fail("expected at least two knots");
  if (q.rows() != n || qd.rows() != n || q.cols() != knots || qd.cols() != knots)
    fail("q and qd must be " + std::to_string(n) + " x " + std::to_string(knots));
  if (tau_coefficients.size() == 0 && (tau.rows() != na || tau.cols() != knots))
    fail("tau must be " + std::to_string(na) + " x " + std::to_string(knots) +
         " without coefficients");
  if (tau_coefficients.size() > 0 && tau_coefficients.rows() != na)
    fail("tau_coefficients must have one row per actuator");
  for (Eigen::Index k = 1; k < knots; ++k)
    if (!(knot_time[k] > knot_time[k - 1])) fail("knot times must increase strictly");
  if (!(duration > 0)) fail("duration must be > 0");
  if (touchdown_posture.size() != n || post_impact_qd.size() != n)
    fail("touchdown_posture and post_impact_qd need one entry per coordinate");
  if (!q.allFinite() || !qd.allFinite() || !touchdown_posture.allFinite() ||
      !post_impact_qd.allFinite())
    fail("not finite");
}

Eigen::MatrixXd stanceJointInertia(const Model& model, const DofVector<double>& q,
                                   const std::vector<int>& stance_feet) {
  const int n = model.dof();
  const FrameKinematics<double> kin = forwardKinematics(model, q, DofVector<double>::Zero(n));
  const Eigen::MatrixXd mass = massMatrix(model, kin);
  const ConstraintSet constraints(model, stance_feet);
  const Eigen::MatrixXd jac = constraintJacobian(model, kin, constraints);
  const std::vector<int> theta = actuatedIndices(model), other = otherIndices(model);
  Eigen::MatrixXd j_theta(jac.rows(), theta.size()), j_other(jac.rows(), other.size());
  for (std::size_t k = 0; k < theta.size(); ++k) j_theta.col(k) = jac.col(theta[k]);
  for (std::size_t k = 0; k < other.size(); ++k) j_other.col(k) = jac.col(other[k]);
  // The held rows fix the other coordinates' rates: J_o ṙ = −J_θ θ̇ (least squares when the rows
  // do not determine them, exact for the paper's leg, whose foot rows are [I, J_θ]).
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(j_other);
  if (cod.rank() < j_other.rows() && cod.rank() < j_other.cols()) return {};
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, theta.size());
  const Eigen::MatrixXd dependent = -cod.solve(j_theta);
  for (std::size_t k = 0; k < other.size(); ++k) g.row(other[k]) = dependent.row(k);
  for (std::size_t k = 0; k < theta.size(); ++k) g(theta[k], k) = 1.0;
  return g.transpose() * mass * g;
}

Eigen::MatrixXd flightJointInertia(const Model& model, const DofVector<double>& q) {
  const int n = model.dof();
  const FrameKinematics<double> kin = forwardKinematics(model, q, DofVector<double>::Zero(n));
  const Eigen::MatrixXd mass = massMatrix(model, kin);
  const std::vector<int> theta = actuatedIndices(model), other = otherIndices(model);
  Eigen::MatrixXd mtt(theta.size(), theta.size()), mto(theta.size(), other.size()),
      moo(other.size(), other.size());
  for (std::size_t a = 0; a < theta.size(); ++a) {
    for (std::size_t b = 0; b < theta.size(); ++b) mtt(a, b) = mass(theta[a], theta[b]);
    for (std::size_t b = 0; b < other.size(); ++b) mto(a, b) = mass(theta[a], other[b]);
  }
  for (std::size_t a = 0; a < other.size(); ++a)
    for (std::size_t b = 0; b < other.size(); ++b) moo(a, b) = mass(other[a], other[b]);
  if (other.empty()) return mtt;
  return mtt - mto * moo.llt().solve(mto.transpose());
}

GaitSimulationResult simulateGait(const Model& nominal, const GaitPlan& plan,
                                  const GaitSimulationOptions& options) {
  plan.validate(nominal);
  if (options.jumps < 1) throw std::invalid_argument("gait simulation: jumps must be at least 1");
  if (!(options.body_mass_scale > 0))
    throw std::invalid_argument("gait simulation: body_mass_scale must be > 0");
  Model model = nominal;
  model.body.mass *= options.body_mass_scale;
  const int na = model.actuatorCount();
  const std::vector<int> theta_index = actuatedIndices(model);
  GaitSimulationResult out;

  // Gains. The inertias are the nominal model's: the controller knows only the plan's robot.
  const double T = plan.duration;
  Eigen::VectorXd kp(na), kd(na), fkp(na), fkd(na);
  {
    const Eigen::MatrixXd stance =
        stanceJointInertia(nominal, plan.initialState().q, plan.stance_feet);
    const double w = options.tracking_bandwidth / T;
    for (int k = 0; k < na; ++k) {
      const double inertia = stance.size() ? stance(k, k) : 0.0;
      kp[k] = std::isnan(options.kp) ? inertia * w * w : options.kp;
      kd[k] = std::isnan(options.kd) ? 2.0 * options.tracking_damping * inertia * w : options.kd;
    }
    const Eigen::MatrixXd flight = flightJointInertia(nominal, plan.touchdown_posture);
    const double tf = plan.flight_time > 0 ? plan.flight_time : 0.3;
    const double wf = options.flight_bandwidth / tf;
    for (int k = 0; k < na; ++k) {
      fkp[k] = std::isnan(options.flight_kp) ? flight(k, k) * wf * wf : options.flight_kp;
      fkd[k] = std::isnan(options.flight_kd) ? 2.0 * flight(k, k) * wf : options.flight_kd;
    }
  }
  out.kp_per_joint = kp, out.kd_per_joint = kd, out.flight_kp_per_joint = fkp,
  out.flight_kd_per_joint = fkd;
  out.kp = kp[0], out.kd = kd[0], out.flight_kp = fkp[0], out.flight_kd = fkd[0];

  // Controllers.
  const std::vector<double> times(plan.knot_time.data(),
                                  plan.knot_time.data() + plan.knot_time.size());
  auto feedforward = [&]() -> std::unique_ptr<Controller> {
    // Held at τ(T) after T until the foot leaves: cutting it to zero presses the foot back down.
    if (plan.tau_coefficients.size() > 0)
      return std::make_unique<PolynomialTorque>(plan.tau_coefficients, T, false);
    return std::make_unique<SampledTorque>(times, plan.tau.transpose(), false);
  };
  Eigen::MatrixXd theta(na, plan.knot_time.size()), theta_dot(na, plan.knot_time.size());
  for (int k = 0; k < na; ++k) {
    theta.row(k) = plan.q.row(theta_index[k]);
    theta_dot.row(k) = plan.qd.row(theta_index[k]);
  }
  std::unique_ptr<Controller> stance;
  if (options.closed_loop)
    stance = std::make_unique<PlanTracking>(model, feedforward(), times, theta, theta_dot, kp, kd);
  else
    stance = feedforward();
  // The flight controller: joint PD toward the touch-down posture (JointPd's law, per-joint gains):
  // a constant reference with zero rate and no feed-forward.
  Eigen::MatrixXd posture(na, 2), rest = Eigen::MatrixXd::Zero(na, 2);
  if (options.flight_target.size() != 0 && options.flight_target.size() != na)
    throw std::invalid_argument("gait simulation: flight_target needs one angle per actuator");
  for (int k = 0; k < na; ++k)
    posture.row(k).setConstant(options.flight_target.size()
                                   ? options.flight_target[k]
                                   : plan.touchdown_posture[theta_index[k]]);
  const PlanTracking flight(model, std::make_unique<ZeroTorque>(model), {0.0, 1.0}, posture, rest,
                            fkp, fkd);

  SimulationOptions run_options = options.base;
  run_options.stop = StopAt::Touchdowns;
  run_options.jumps = 1;
  run_options.end_time = std::isnan(options.cycle_time_limit)
                             ? std::max(1.0, 4.0 * (T + std::max(plan.flight_time, 0.0)))
                             : options.cycle_time_limit;

  const int foot = plan.stance_feet.front();
  State state = plan.initialState();
  double time = 0.0;
  out.stop_reason = "completed";
  for (int cycle = 0; cycle < options.jumps; ++cycle) {
    // The cycle's run goes straight into the joined result (its times shifted to the cycle's
    // start), so that its history is written once rather than copied over.
    const std::size_t first_phase = out.simulation.phases.size();
    const std::size_t first_event = out.simulation.events.size();
    const double cycle_start = time;
    simulateAppend(out.simulation, cycle_start, model, state, plan.stance_feet, *stance, flight,
                   run_options);
    const SimulationResult& sim = out.simulation;
    const bool pulled = std::any_of(sim.events.begin() + first_event, sim.events.end(),
                                    [](const Event& e) { return e.kind == EventKind::Pull; });
    const bool flew =
        std::any_of(sim.phases.begin() + first_phase, sim.phases.end(),
                    [](const PhaseSummary& p) { return p.kind == PhaseKind::Flight; });
    const SimulationStatus status = sim.status;
    const std::string sim_message = sim.message;
    if (cycle == 0 && run_options.record_history && options.jumps > 1)  // the cycles are alike
      out.simulation.history.reserve(
          static_cast<std::size_t>(1.1 * options.jumps * sim.history.size()));
    const std::string where = "cycle " + std::to_string(cycle + 1) + ": ";
    if (status == SimulationStatus::Slipped) {
      out.stop_reason = "slip", out.message = where + sim_message;
      break;
    }
    if (pulled) {
      out.stop_reason = "pull";
      out.message = where + "a foot would pull on the ground";
      for (const Event& e : out.simulation.events)
        if (e.kind == EventKind::Pull)
          out.message = where + "pull at t = " + std::to_string(e.time) + " s: " + e.detail;
      break;
    }
    if (status == SimulationStatus::Collided) {
      out.stop_reason = "fall", out.message = where + sim_message;
      break;
    }
    if (status == SimulationStatus::TimeLimit) {
      out.stop_reason = flew ? "no touch-down" : "no take-off";
      out.message = where + sim_message;
      break;
    }
    if (status != SimulationStatus::Completed) {
      out.stop_reason = std::string("simulation failed (") + toString(status) + ")";
      out.message = where + sim_message;
      break;
    }
    // A completed run ends right after the touch-down: its last (empty) phase starts post-impact.
    const std::vector<PhaseSummary>& phases = out.simulation.phases;
    const PhaseSummary& last = phases.back();
    GaitCycle summary;
    summary.start_time = cycle_start;
    summary.touchdown = last.start;
    for (std::size_t p = first_phase; p + 1 < phases.size(); ++p) {
      const double energy = phases[p].motor_energy.sum();
      if (phases[p].kind == PhaseKind::Stance)
        summary.stance_duration += phases[p].duration(), summary.stance_energy += energy;
      else
        summary.flight_duration += phases[p].duration(), summary.flight_energy += energy;
    }
    summary.step = footPosition(model, last.start, foot).x() - footPosition(model, state, foot).x();
    const NeighbourhoodCheck check =
        checkNeighbourhood(model, plan, last.start, options.neighbourhood);
    summary.neighbourhood_ratio = check.ratio;
    out.cycles.push_back(summary);
    out.touchdown_states.push_back(last.start);
    time = last.start_time;
    state = last.start;
    if (check.ratio > 1.0) {
      out.stop_reason = "left the neighbourhood";
      std::ostringstream msg;
      msg << where << "at the touch-down at t = " << time << " s, " << check.worst;
      out.message = msg.str();
      break;
    }
    ++out.jumps_completed;
    if (cycle + 1 < options.jumps) dropTrailingPhase(out.simulation);
  }
  out.completed = out.jumps_completed == options.jumps;
  if (out.completed)
    out.message = std::to_string(out.jumps_completed) + " jumps within the neighbourhood";
  if (!out.cycles.empty()) {
    const GaitCycle& first = out.cycles.front();
    const double weight = model.totalMass() * model.gravity * std::abs(first.step);
    out.cost_of_transport_simulated = first.stance_energy / weight;
    out.cost_of_transport_with_flight = (first.stance_energy + first.flight_energy) / weight;
  }
  return out;
}

CycleError oneCycleError(const Model& model, const GaitPlan& plan,
                         const GaitSimulationOptions& options) {
  GaitSimulationOptions one = options;
  one.jumps = 1;
  const double inf = std::numeric_limits<double>::infinity();
  one.neighbourhood = {inf, inf, inf, inf};
  const GaitSimulationResult result = simulateGait(model, plan, one);
  CycleError error;
  if (result.cycles.empty()) {
    error.message = result.stop_reason + ": " + result.message;
    return error;
  }
  const GaitCycle& cycle = result.cycles.front();
  const State start = plan.initialState();
  error.completed = true;
  error.cycle_time = cycle.stance_duration + cycle.flight_duration;
  error.position_error = cycle.touchdown.q - start.q;
  error.velocity_error = cycle.touchdown.qd - plan.post_impact_qd;
  const int x = model.bodyIndex(BodyAxis::X);
  error.max_position_error = 0.0;
  for (int i = 0; i < model.dof(); ++i)
    if (i != x)
      error.max_position_error =
          std::max(error.max_position_error, std::abs(error.position_error[i]));
  error.max_velocity_error = error.velocity_error.cwiseAbs().maxCoeff();
  if (x >= 0) {
    const double direction = plan.desired_velocity > 0   ? 1.0
                             : plan.desired_velocity < 0 ? -1.0
                                                         : 0.0;
    error.position_error[x] -= direction * plan.step_length;
    error.step_error = std::abs(error.position_error[x]);
  } else {
    error.step_error = 0.0;
  }
  return error;
}

GaitPlan gaitPlanFromSimulation(const Model& model, const SimulationResult& cycle) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("gait plan from a simulation: " + what);
  };
  if (cycle.phases.size() < 3 || cycle.phases[0].kind != PhaseKind::Stance ||
      cycle.phases[1].kind != PhaseKind::Flight || cycle.phases[2].kind != PhaseKind::Stance)
    fail("expected stance, flight, stance");
  const PhaseSummary& stance = cycle.phases[0];
  const PhaseSummary& flight = cycle.phases[1];
  std::vector<const Sample*> samples;
  for (const Sample& s : cycle.history)
    if (s.phase == 0 && (samples.empty() || s.time > samples.back()->time + 1e-12))
      samples.push_back(&s);
  if (samples.size() < 2) fail("the stance has fewer than two history samples");
  const auto knots = static_cast<Eigen::Index>(samples.size());
  GaitPlan plan;
  plan.stance_feet = stance.stance_feet;
  plan.knot_time.resize(knots);
  plan.q.resize(model.dof(), knots);
  plan.qd.resize(model.dof(), knots);
  plan.tau.resize(model.actuatorCount(), knots);
  for (Eigen::Index k = 0; k < knots; ++k) {
    plan.knot_time[k] = samples[k]->time - stance.start_time;
    plan.q.col(k) = samples[k]->q;
    plan.qd.col(k) = samples[k]->qd;
    plan.tau.col(k) = samples[k]->tau;
  }
  plan.duration = plan.knot_time[knots - 1];
  plan.touchdown_posture = stance.start.q;
  plan.post_impact_qd = stance.start.qd;
  plan.flight_time = flight.duration();
  const int foot = plan.stance_feet.front();
  const double step = footPosition(model, cycle.phases[2].start, foot).x() -
                      footPosition(model, stance.start, foot).x();
  plan.step_length = std::abs(step);
  const int x = model.bodyIndex(BodyAxis::X);
  plan.desired_velocity = x >= 0 && flight.duration() > 0
                              ? (flight.end.q[x] - flight.start.q[x]) / flight.duration()
                              : 0.0;
  plan.cost_of_transport =
      stance.motor_energy.sum() / (model.totalMass() * model.gravity * plan.step_length);
  return plan;
}

}  // namespace jumpopt::sim
