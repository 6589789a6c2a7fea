#include "initial_guess.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/QR>

#include "jumpopt/input_error.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/controllers.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// Position and velocity of the robot's CoM at one knot.
struct ComState {
  Vec2<double> position, velocity;
};
ComState comAt(const Model& model, const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd, int k) {
  const auto kin =
      forwardKinematics(model, DofVector<double>(q.col(k)), DofVector<double>(qd.col(k)));
  return {comPosition(model, kin), comVelocity(model, kin)};
}

/// Knot samples of a stance trajectory, one column per knot.
struct KnotSamples {
  double duration = 0.0;
  std::vector<double> foot_x;
  std::vector<double> gear_ratio, link_length;  ///< empty: the task's initial values
  Eigen::MatrixXd q, qd, qdd, force, tau;
};

/// Least-squares coefficients c (rows: items, cols: order + 1) of Σ_i c_i s^i through the
/// columns of `values` at the knots' phases.
Eigen::MatrixXd fitPolynomial(const Layout& layout, const Eigen::MatrixXd& values) {
  const int knots = layout.knots();
  const int terms = layout.order() + 1;
  Eigen::MatrixXd basis(knots, terms);
  for (int k = 0; k < knots; ++k)
    for (int i = 0; i < terms; ++i) basis(k, i) = std::pow(layout.knotPhase(k), i);
  return basis.completeOrthogonalDecomposition().solve(values.transpose()).transpose();
}

double combine(const Eigen::Ref<const Eigen::VectorXd>& x, const Combination& c) {
  double value = 0.0;
  for (const auto& [var, weight] : c) value += weight * x[var];
  return value;
}

/// Hermite–Simpson midpoints consistent with the knots already in x: q_m and q̇_m the Hermite
/// interpolants, τ_m from the layout, q̈_m and d_m from the constrained forward dynamics there (the
/// knots' means where that fails).
void fillMidpoints(const JumpTask& task, const Layout& layout, Eigen::VectorXd& x) {
  const Model& model = task.model;
  const ConstraintSet constraints(model, task.stance_feet);
  const int n = layout.dof();
  const double duration = layout.duration() >= 0 ? x[layout.duration()] : task.duration.initial;
  const double h = duration / (layout.knots() - 1);
  for (int k = 0; k + 1 < layout.knots(); ++k) {
    DofVector<double> q(n), qd(n);
    for (int i = 0; i < n; ++i) {
      q[i] = 0.5 * (x[layout.q(k, i)] + x[layout.q(k + 1, i)]) +
             h / 8 * (x[layout.qd(k, i)] - x[layout.qd(k + 1, i)]);
      qd[i] = 0.5 * (x[layout.qd(k, i)] + x[layout.qd(k + 1, i)]) +
              h / 8 * (x[layout.qdd(k, i)] - x[layout.qdd(k + 1, i)]);
      x[layout.midQ(k, i)] = q[i];
      x[layout.midQd(k, i)] = qd[i];
      x[layout.midQdd(k, i)] = 0.5 * (x[layout.qdd(k, i)] + x[layout.qdd(k + 1, i)]);
    }
    for (int r = 0; r < layout.rows(); ++r)
      x[layout.midForce(k, r)] = 0.5 * (x[layout.force(k, r)] + x[layout.force(k + 1, r)]);
    ActuatorVector<double> tau(layout.actuators());
    for (int a = 0; a < layout.actuators(); ++a) tau[a] = combine(x, layout.torqueAtMidpoint(k, a));
    if (layout.hasPowerSplit())
      for (int a = 0; a < layout.actuators(); ++a) {
        const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
        double power = tau[a] * qd[joint.index];
        if (task.energy_model == EnergyModel::Electrical)
          power += joint.motor->copperLossCoefficient() * tau[a] * tau[a];
        x[layout.powerPlusMid(k, a)] = std::max(power, 0.0);
        x[layout.powerMinusMid(k, a)] = std::max(-power, 0.0);
      }
    const auto acc = forwardDynamics(model, q, qd, tau, constraints);
    if (!acc.ok) continue;
    for (int i = 0; i < n; ++i) x[layout.midQdd(k, i)] = acc.qdd[i];
    for (int r = 0; r < layout.rows(); ++r) x[layout.midForce(k, r)] = acc.force[r];
  }
}

/// Σ Δt (P⁺ + P⁻) by the trapezoid on the knots' power split in x: the initial value of an
/// energy variable (the rows tie it to the scheme's own rule).
double knotEnergy(const Layout& layout, const Eigen::VectorXd& x, double duration) {
  const int last = layout.knots() - 1;
  double energy = 0.0;
  for (int k = 0; k <= last; ++k)
    for (int a = 0; a < layout.actuators(); ++a)
      energy += ((k == 0 || k == last) ? 0.5 : 1.0) * duration / last *
                (x[layout.powerPlus(k, a)] + x[layout.powerMinus(k, a)]);
  return energy;
}

Eigen::VectorXd pack(const JumpTask& task, const Layout& layout, const KnotSamples& s) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(layout.variables());
  const int n = layout.dof();
  for (int k = 0; k < layout.knots(); ++k)
    for (int i = 0; i < n; ++i) {
      x[layout.q(k, i)] = s.q(i, k);
      x[layout.qd(k, i)] = s.qd(i, k);
      x[layout.qdd(k, i)] = s.qdd(i, k);
    }
  // d and τ: one value per knot, or the least-squares polynomial through the samples.
  const auto packSignal = [&](const Eigen::MatrixXd& samples, bool per_knot, auto knot_index,
                              auto coefficient_index) {
    const Eigen::MatrixXd values = per_knot ? samples : fitPolynomial(layout, samples);
    for (int j = 0; j < values.cols(); ++j)
      for (int r = 0; r < values.rows(); ++r)
        x[per_knot ? knot_index(j, r) : coefficient_index(j, r)] = values(r, j);
  };
  packSignal(
      s.force, layout.forcePerKnot(), [&](int k, int r) { return layout.force(k, r); },
      [&](int i, int r) { return layout.forceCoefficient(i, r); });
  packSignal(
      s.tau, layout.torquePerKnot(), [&](int k, int a) { return layout.torqueAtKnot(k, a); },
      [&](int i, int a) { return layout.torqueCoefficient(i, a); });
  if (layout.duration() >= 0)
    x[layout.duration()] = std::clamp(s.duration, task.duration.lower, task.duration.upper);
  if (layout.hasPowerSplit()) {
    const Model& model = task.model;
    for (int k = 0; k < layout.knots(); ++k)
      for (int a = 0; a < layout.actuators(); ++a) {
        const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
        const double tau = s.tau(a, k);
        double power = tau * s.qd(joint.index, k);
        if (task.energy_model == EnergyModel::Electrical)
          power += joint.motor->copperLossCoefficient() * tau * tau;
        x[layout.powerPlus(k, a)] = std::max(power, 0.0);
        x[layout.powerMinus(k, a)] = std::max(-power, 0.0);
      }
  }
  for (std::size_t f = 0; f < task.foot_x.size(); ++f)
    if (const int var = layout.footX(static_cast<int>(f)); var >= 0) x[var] = s.foot_x[f];
  for (int a = 0; a < layout.actuators(); ++a)
    if (const int var = layout.gearRatio(a); var >= 0) {
      const DesignValue& g = task.gear_ratio[a];
      x[var] =
          std::clamp(s.gear_ratio.size() == task.gear_ratio.size() ? s.gear_ratio[a] : g.initial,
                     g.lower, g.upper);
    }
  for (std::size_t i = 0; i < task.link_lengths.size(); ++i)
    if (const int var = layout.linkLength(static_cast<int>(i)); var >= 0) {
      const DesignValue& l = task.link_lengths[i].length;
      x[var] = std::clamp(s.link_length.size() == task.link_lengths.size() ? s.link_length[i]
                                                                           : l.initial,
                          l.lower, l.upper);
    }
  if (layout.hasJumpCostOfTransport()) {  // eq. (29)'s Ẽ and h_max at the guess (the trapezoid)
    const int last = layout.knots() - 1;
    x[layout.stanceEnergy()] = knotEnergy(layout, x, s.duration);
    const sim::State take_off{s.q.col(last), s.qd.col(last)};
    x[layout.heightVariable()] = task.height_metric == HeightMetric::CentreOfMass
                                     ? sim::ballisticComApex(task.model, take_off)
                                     : sim::ballisticBodyApex(task.model, take_off);
  }
  if (layout.isGait()) {
    const Model& model = task.model;
    const int last = layout.knots() - 1;
    const double g = model.gravity;
    const ComState end = comAt(model, s.q, s.qd, last);
    const Vec2<double> c_end = end.position, cd_end = end.velocity;
    const Vec2<double> c_start = comAt(model, s.q, s.qd, 0).position;
    const double drop = c_end.y() - c_start.y();
    const double zd_minus = -std::sqrt(std::max(cd_end.y() * cd_end.y() + 2 * g * drop, 0.0));
    x[layout.touchdownVelocity()] = zd_minus;
    x[layout.cycleEnergy()] = knotEnergy(layout, x, s.duration);
    const double vd = task.gait.desired_velocity;
    const double direction = vd < 0 ? -1.0 : 1.0;
    const double step = direction * (c_end.x() - c_start.x() + vd * (cd_end.y() - zd_minus) / g);
    x[layout.stepLength()] = std::max(step, 1e-3);
  }
  if (layout.hasMidpoints()) fillMidpoints(task, layout, x);
  return x;
}

/// q̈ and d at a knot from the constrained forward dynamics (eq. 28).
void completeKnot(const Model& model, const ConstraintSet& constraints, KnotSamples& s, int k) {
  const DofVector<double> q = s.q.col(k);
  const DofVector<double> qd = s.qd.col(k);
  const ActuatorVector<double> tau = s.tau.col(k);
  const auto acc = forwardDynamics(model, q, qd, tau, constraints);
  if (!acc.ok) return;
  s.qdd.col(k) = acc.qdd;
  s.force.col(k) = acc.force;
}

KnotSamples emptySamples(const Layout& layout, const Model& model) {
  KnotSamples s;
  const int knots = layout.knots();
  s.q.setZero(model.dof(), knots);
  s.qd.setZero(model.dof(), knots);
  s.qdd.setZero(model.dof(), knots);
  s.force.setZero(layout.rows(), knots);
  s.tau.setZero(model.actuatorCount(), knots);
  return s;
}

/// Linear interpolation of the simulation history at time t (within the first stance).
void sampleHistory(const sim::SimulationResult& result, double t, KnotSamples& s, int k) {
  const auto& h = result.history;
  std::size_t i = 1;
  while (i + 1 < h.size() && h[i].time < t) ++i;
  const auto& a = h[i - 1];
  const auto& b = h[i];
  const double w = b.time > a.time ? std::clamp((t - a.time) / (b.time - a.time), 0.0, 1.0) : 0.0;
  s.q.col(k) = (1 - w) * a.q + w * b.q;
  s.qd.col(k) = (1 - w) * a.qd + w * b.qd;
  s.tau.col(k) = (1 - w) * a.tau + w * b.tau;
}

std::vector<double> footPositions(const JumpTask& task) {
  std::vector<double> out;
  for (const auto& x : task.foot_x) out.push_back(x.initial);
  return out;
}

}  // namespace

DofVector<double> crouchedPosture(const JumpTask& task) {
  DofVector<double> q = task.seed_posture;
  if (const int iz = task.model.bodyIndex(BodyAxis::Z); iz >= 0)
    q[iz] = task.initial_body_height.initial;
  if (const int ia = task.model.bodyIndex(BodyAxis::Alpha);
      ia >= 0 &&
      task.model.body.coordinates[static_cast<int>(BodyAxis::Alpha)].mode == CoordinateMode::Free)
    q[ia] = task.initial_body_pitch.initial;
  std::vector<Vec2<double>> targets;
  for (const auto& x : task.foot_x)
    targets.emplace_back(x.initial, x.initial * std::tan(task.slope));
  if (!sim::solveStancePosture(task.model, task.stance_feet, targets, q))
    throw InputError(
        "", "initial_posture",
        "no posture puts the stance feet at their initial x on the ground with the "
        "body at its initial height (check feet.x, initial_body_height, seed_posture)");
  return q;
}

Eigen::VectorXd defaultInitialGuess(const JumpTask& task, const ConstraintSet& constraints,
                                    const Layout& layout) {
  const Model& model = task.model;
  const DofVector<double> q0 = crouchedPosture(task);
  sim::State start{q0, DofVector<double>::Zero(model.dof())};
  KnotSamples s = emptySamples(layout, model);
  s.foot_x = footPositions(task);

  const sim::MaxTorque push(model, sim::pushDirections(model, start, task.stance_feet));
  const sim::ZeroTorque flight(model);
  sim::SimulationOptions options;
  options.stop = sim::StopAt::TakeOff;
  options.ground.slope = task.slope;
  options.end_time = task.duration.upper;
  options.max_step = 1e-3;
  const sim::SimulationResult result =
      sim::simulate(model, start, task.stance_feet, push, flight, options);
  const sim::PhaseSummary* stance = result.firstStance();
  if (stance != nullptr && result.history.size() >= 2) {
    // The push lasts from the start (in stance) to the take-off: feet that lift off earlier end
    // stance phases before firstStance(), the last one.
    const double push_duration = stance->end_time - result.phases.front().start_time;
    s.duration = task.duration.free ? push_duration : task.duration.initial;
    for (int k = 0; k < layout.knots(); ++k) {
      sampleHistory(result, std::min(layout.knotPhase(k) * s.duration, push_duration), s, k);
      completeKnot(model, constraints, s, k);
    }
  } else {
    s.duration = task.duration.initial;
    for (int k = 0; k < layout.knots(); ++k) {
      s.q.col(k) = q0;
      completeKnot(model, constraints, s, k);
    }
  }
  return pack(task, layout, s);
}

Eigen::VectorXd guessFromTrajectory(const JumpTask& task, const ConstraintSet& constraints,
                                    const Layout& layout, const JumpTrajectory& previous) {
  (void)constraints;
  const Model& model = task.model;
  KnotSamples s = emptySamples(layout, model);
  s.duration = task.duration.free ? previous.duration : task.duration.initial;
  s.foot_x = previous.foot_x.size() == task.foot_x.size() ? previous.foot_x : footPositions(task);
  s.gear_ratio = previous.gear_ratio;
  s.link_length = previous.link_length;
  const int old_knots = static_cast<int>(previous.time.size());
  const bool same_shape = previous.q.rows() == model.dof() &&
                          previous.force.rows() == layout.rows() &&
                          previous.tau.rows() == model.actuatorCount() && old_knots >= 2;
  if (!same_shape)
    throw InputError("", "initial_guess", "the previous result is for another robot or stance");
  for (int k = 0; k < layout.knots(); ++k) {
    const double position = layout.knotPhase(k) * (old_knots - 1);
    const int i = std::min(static_cast<int>(position), old_knots - 2);
    const double w = position - i;
    const auto blend = [&](const Eigen::MatrixXd& m) {
      return ((1 - w) * m.col(i) + w * m.col(i + 1)).eval();
    };
    s.q.col(k) = blend(previous.q);
    s.qd.col(k) = blend(previous.qd);
    s.qdd.col(k) = blend(previous.qdd);
    s.force.col(k) = blend(previous.force);
    s.tau.col(k) = blend(previous.tau);
  }
  Eigen::VectorXd x = pack(task, layout, s);
  if (!layout.torquePerKnot() && previous.tau_coefficients.cols() == layout.order() + 1) {
    for (int i = 0; i <= layout.order(); ++i)
      for (int a = 0; a < layout.actuators(); ++a)
        x[layout.torqueCoefficient(i, a)] = previous.tau_coefficients(a, i);
    if (layout.hasMidpoints())
      fillMidpoints(task, layout, x);  // τ_m from the coefficients just set
  }
  return x;
}

namespace {
/// Sizes the sampled fields (time, q, q̇, q̈, force, τ) of a trajectory or its midpoints for
/// `count` samples.
template <class Samples>
void resizeSamples(Samples& s, const Layout& layout, int count) {
  s.time.resize(count);
  for (Eigen::MatrixXd* m : {&s.q, &s.qd, &s.qdd}) m->resize(layout.dof(), count);
  s.force.resize(layout.rows(), count);
  s.tau.resize(layout.actuators(), count);
}
}  // namespace

JumpTrajectory extractTrajectory(const JumpTask& task, const ConstraintSet& constraints,
                                 const Layout& layout, const Eigen::Ref<const Eigen::VectorXd>& x) {
  (void)constraints;
  JumpTrajectory t;
  // The design at x, and the model with it: the energy's copper loss and the apexes depend on it.
  for (int a = 0; a < layout.actuators(); ++a) {
    const int var = layout.gearRatio(a);
    t.gear_ratio.push_back(
        var >= 0 ? x[var] : task.model.joints[task.model.actuatedJoints()[a]].motor->gear_ratio);
  }
  for (std::size_t i = 0; i < task.link_lengths.size(); ++i) {
    const int var = layout.linkLength(static_cast<int>(i));
    t.link_length.push_back(var >= 0 ? x[var] : task.link_lengths[i].length.initial);
  }
  const Model model = applyDesign(task.model, task, t.gear_ratio, t.link_length);
  const int knots = layout.knots();
  const int n = layout.dof();
  t.duration = layout.duration() >= 0 ? x[layout.duration()] : task.duration.initial;
  resizeSamples(t, layout, knots);
  const auto combine = [&x](const Combination& c) {
    double value = 0.0;
    for (const auto& [var, weight] : c) value += weight * x[var];
    return value;
  };
  for (int k = 0; k < knots; ++k) {
    t.time[k] = layout.knotPhase(k) * t.duration;
    for (int i = 0; i < n; ++i) {
      t.q(i, k) = x[layout.q(k, i)];
      t.qd(i, k) = x[layout.qd(k, i)];
      t.qdd(i, k) = x[layout.qdd(k, i)];
    }
    for (int r = 0; r < layout.rows(); ++r) t.force(r, k) = combine(layout.forceAt(k, r));
    for (int a = 0; a < layout.actuators(); ++a) t.tau(a, k) = combine(layout.torqueAt(k, a));
  }
  if (!layout.torquePerKnot()) {
    t.tau_coefficients.resize(layout.actuators(), layout.order() + 1);
    for (int i = 0; i <= layout.order(); ++i)
      for (int a = 0; a < layout.actuators(); ++a)
        t.tau_coefficients(a, i) = x[layout.torqueCoefficient(i, a)];
  }
  for (std::size_t f = 0; f < task.foot_x.size(); ++f) {
    const int var = layout.footX(static_cast<int>(f));
    t.foot_x.push_back(var >= 0 ? x[var] : task.foot_x[f].initial);
  }
  if (layout.hasMidpoints()) {
    JumpTrajectory::Midpoints mid;
    const int intervals = knots - 1;
    resizeSamples(mid, layout, intervals);
    for (int k = 0; k < intervals; ++k) {
      mid.time[k] = layout.midpointPhase(k) * t.duration;
      for (int i = 0; i < n; ++i) {
        mid.q(i, k) = x[layout.midQ(k, i)];
        mid.qd(i, k) = x[layout.midQd(k, i)];
        mid.qdd(i, k) = x[layout.midQdd(k, i)];
      }
      for (int r = 0; r < layout.rows(); ++r) mid.force(r, k) = x[layout.midForce(k, r)];
      for (int a = 0; a < layout.actuators(); ++a)
        mid.tau(a, k) = combine(layout.torqueAtMidpoint(k, a));
    }
    t.midpoints = std::move(mid);
  }
  // Eq. (13) by the rule the NLP integrates with: the trapezoid on the knots, or Simpson's rule
  // on knots and midpoints (Hermite–Simpson).
  t.energy = 0.0;
  t.electrical_energy = 0.0;
  const double step = t.duration / (knots - 1);
  const auto addEnergy = [&](const Eigen::MatrixXd& tau_at, const Eigen::MatrixXd& qd_at,
                             int column, double weight) {
    for (int a = 0; a < layout.actuators(); ++a) {
      const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
      const double tau = tau_at(a, column);
      const double power = tau * qd_at(joint.index, column);
      t.energy += weight * std::abs(power);
      if (joint.motor->hasElectricalModel())
        t.electrical_energy +=
            weight * std::max(0.0, power + joint.motor->copperLossCoefficient() * tau * tau);
      else
        t.electrical_energy = std::numeric_limits<double>::quiet_NaN();
    }
  };
  for (int k = 0; k < knots; ++k)
    addEnergy(t.tau, t.qd, k, layout.quadratureWeight(k, false) * step);
  if (t.midpoints)
    for (int k = 0; k + 1 < knots; ++k)
      addEnergy(t.midpoints->tau, t.midpoints->qd, k, layout.quadratureWeight(k, true) * step);
  if (layout.isGait()) {
    JumpTrajectory::Gait g;
    const double gravity = model.gravity;
    const ComState end = comAt(model, t.q, t.qd, knots - 1);
    const Vec2<double> c_end = end.position, cd_end = end.velocity;
    const Vec2<double> c_start = comAt(model, t.q, t.qd, 0).position;
    g.touchdown_vertical_velocity = x[layout.touchdownVelocity()];
    g.impulse.resize(layout.rows());
    for (int r = 0; r < layout.rows(); ++r) g.impulse[r] = x[layout.impulse(r)];
    g.flight_time = (cd_end.y() - g.touchdown_vertical_velocity) / gravity;
    g.step_length = std::abs(c_end.x() - c_start.x() + task.gait.desired_velocity * g.flight_time);
    // The CoM's apex above its touch-down height: the foot's clearance in the touch-down posture.
    const double rise = std::max(cd_end.y(), 0.0);
    g.foot_clearance = c_end.y() + rise * rise / (2 * gravity) - c_start.y();
    g.cost_of_transport = t.energy / (model.totalMass() * gravity * g.step_length);
    t.gait = g;
  }
  const sim::State take_off{t.q.col(knots - 1), t.qd.col(knots - 1)};
  t.com_apex = sim::ballisticComApex(model, take_off);
  t.body_apex =
      model.bodyIndex(BodyAxis::Z) >= 0 ? sim::ballisticBodyApex(model, take_off) : t.com_apex;
  return t;
}

}  // namespace jumpopt::trajopt::detail
