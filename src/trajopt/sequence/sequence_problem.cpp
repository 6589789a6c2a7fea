// SequenceProblem: a contact sequence's NLP from its terms (sequence_terms.hpp), its variables'
// bounds, a guess from the phases and the derivative evaluator, answering NlpProblem's callbacks
// from caches as JumpProblem does.
#include "jumpopt/trajopt/sequence_problem.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "jumpopt/input_error.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "sequence_guess.hpp"
#include "sequence_terms.hpp"
#include "sequence_warm_start.hpp"

namespace jumpopt::trajopt {

namespace {

/// Limits stored as ±1e9 in the model mean "none".
double boundOrInfinity(double value) {
  return std::abs(value) >= 1e8 ? std::copysign(kInfinity, value) : value;
}

/// seqflip: the objectives and rotations a sequence takes.
void checkGoalsSupported(const JumpTask& task) {
  const Model& model = task.model;
  const ObjectiveWeights& w = task.objective;
  if (w.cost_of_transport != 0.0)
    throw InputError("", "objective.cost_of_transport", "a sequence has no cost of transport");
  if (w.energy != 0.0 && task.energy_model != EnergyModel::Mechanical)
    throw InputError("", "energy_model",
                     "a sequence's energy is the mechanical one of eq. (13) so far");
  const bool flies = std::any_of(task.phases.begin(), task.phases.end(),
                                 [](const ContactPhase& p) { return p.isFlight(); });
  if ((w.body_height != 0.0 || w.com_height != 0.0) && !flies)
    throw InputError("", "objective",
                     "a height is measured at a lift-off into a flight: no flight");
  if (w.body_height != 0.0 && model.bodyIndex(BodyAxis::Z) < 0)
    throw InputError("", "objective.body_height", "the body's z is not a coordinate");
  const bool pitches =
      model.bodyIndex(BodyAxis::Alpha) >= 0 &&
      model.body.coordinates[static_cast<int>(BodyAxis::Alpha)].mode == CoordinateMode::Free;
  for (std::size_t p = 0; p < task.phases.size(); ++p)
    if (task.phases[p].rotation && !pitches)
      throw InputError("", "phases[" + std::to_string(p) + "].rotation",
                       "the body's pitch alpha is not a free coordinate");
}

/// What the transcription does not cover yet is an error naming the field, not a silent change.
void checkSupported(const JumpTask& task) {
  if (!task.isSequence())
    throw InputError("", "phases", "expected a sequence of two or more phases");
  checkSequence(task);
  detail::checkSequenceTerrain(task);
  const auto reject = [](bool unsupported, const char* field, const char* message) {
    if (unsupported) throw InputError("", field, message);
  };
  reject(task.transcription != Transcription::AccelerationLevel, "transcription",
         "a sequence is transcribed at acceleration level (the default) only");
  reject(task.gait.enabled, "gait", "a gait is its own sequence: it takes no phases");
  reject(task.goal_height.has_value(), "goal_height", "a sequence has no goal height so far");
  checkGoalsSupported(task);
  reject(task.hasFreeGearRatio() || task.hasFreeLinkLength(), "gear_ratio",
         "a sequence has no design variables so far");
  reject(task.objective.distance != 0.0 && task.model.bodyIndex(BodyAxis::X) < 0,
         "objective.distance", "the body's x is not a coordinate: there is no distance");
  for (int a = 0; a < 3; ++a)
    reject(task.model.body.coordinates[a].friction > 0.0, "guide_friction",
           "a sequence has no guide friction so far");
}

}  // namespace

struct SequenceProblem::Impl {
  JumpTask task;
  std::vector<ConstraintSet> contacts;
  ConstraintSet none;  ///< the evaluator's: every term holds its own phase's set
  detail::SequenceLayout layout;
  detail::SequenceTerms terms;
  std::optional<detail::TermEvaluator> evaluator;
  Eigen::VectorXd lower, upper, initial;

  Eigen::VectorXd value_x, g;
  double f = 0.0;
  detail::ValueWorkspace value_workspace;
  Eigen::VectorXd derivative_x, jacobian, gradient;
  std::vector<double> hessian;

  explicit Impl(JumpTask t)
      : task((checkSupported(t), std::move(t))),
        contacts(phaseContacts(task)),
        layout(task, contacts),
        terms(detail::sequenceTerms(task, layout)) {
    evaluator.emplace(terms.terms, task.model, none, std::vector<detail::LinkScaling>{},
                      layout.variables());
    bound();
  }

  static std::vector<ConstraintSet> phaseContacts(const JumpTask& task) {
    std::vector<ConstraintSet> out;
    for (const ContactPhase& phase : task.phases) out.emplace_back(task.model, phase.contacts);
    return out;
  }
  void bound();
  Eigen::VectorXd heldPostureGuess(double flight_speed) const;
  double heldFlightAdvance(int phase, const DofVector<double>& posture, double forward,
                           double flight_speed) const;
  void boundStates();
  void boundMidpoints();
  void boundTouchDownPostures();
  void boundStillBody(int k);
  void boundForces();
  int rowCount() const { return terms.rows.size(); }
  double durationOf(int p, const Eigen::Ref<const Eigen::VectorXd>& x) const {
    return layout.duration(p) >= 0 ? x[layout.duration(p)] : task.phases[p].duration.initial;
  }

  void ensureValues(const Eigen::VectorXd& x) {
    if (value_x.size() == x.size() && value_x == x) return;
    evaluator->values(x, value_workspace, rowCount(), f, g);
    value_x = x;
  }
  void ensureDerivatives(const Eigen::VectorXd& x) {
    if (derivative_x.size() == x.size() && derivative_x == x) return;
    evaluator->derivatives(x, jacobian, gradient, hessian);
    derivative_x = x;
  }
};

void SequenceProblem::Impl::bound() {
  lower = Eigen::VectorXd::Constant(layout.variables(), -kInfinity);
  upper = Eigen::VectorXd::Constant(layout.variables(), kInfinity);
  boundStates();
  boundForces();
  detail::boundSequenceGoals(layout, lower);
  for (int p = 0; p < layout.knots().phaseCount(); ++p)
    if (const int v = layout.duration(p); v >= 0) {
      lower[v] = task.phases[p].duration.lower;
      upper[v] = task.phases[p].duration.upper;
    }
  for (std::size_t s = 0; s < task.foot_x.size(); ++s)
    if (const int v = layout.footX(static_cast<int>(s)); v >= 0) {
      lower[v] = task.foot_x[s].lower;
      upper[v] = task.foot_x[s].upper;
    }
}

/// Joint limits and the least body height at every knot (as JumpProblem's), the first knot's
/// height and pitch, a static start and a final stance at rest (and, with final_static, in
/// equilibrium: q̈ = 0 too).
void SequenceProblem::Impl::boundStates() {
  const Model& model = task.model;
  const int knots = layout.knots().totalKnots();
  for (int k = 0; k < knots; ++k)
    for (const auto& joint : model.joints) {
      lower[layout.q(k, joint.index)] = boundOrInfinity(joint.lower_limit);
      upper[layout.q(k, joint.index)] = boundOrInfinity(joint.upper_limit);
    }
  if (const int iz = model.bodyIndex(BodyAxis::Z); iz >= 0) {
    const DesignValue& z1 = task.initial_body_height;
    for (int k = 1; k < knots; ++k) lower[layout.q(k, iz)] = z1.lower;
    lower[layout.q(0, iz)] = z1.free ? z1.lower : z1.initial;
    upper[layout.q(0, iz)] = z1.free ? z1.upper : z1.initial;
  }
  const int ia = model.bodyIndex(BodyAxis::Alpha);
  if (ia >= 0 &&
      model.body.coordinates[static_cast<int>(BodyAxis::Alpha)].mode == CoordinateMode::Free) {
    const DesignValue& a1 = task.initial_body_pitch;
    lower[layout.q(0, ia)] = a1.free ? boundOrInfinity(a1.lower) : a1.initial;
    upper[layout.q(0, ia)] = a1.free ? boundOrInfinity(a1.upper) : a1.initial;
  }
  boundMidpoints();
  boundTouchDownPostures();
  const bool final_stance = !task.phases.back().isFlight();
  if (final_stance && task.final_static) boundStillBody(knots - 1);
  for (int i = 0; i < layout.dof(); ++i) {
    if (task.static_start) lower[layout.qd(0, i)] = upper[layout.qd(0, i)] = 0.0;
    if (final_stance) lower[layout.qd(knots - 1, i)] = upper[layout.qd(knots - 1, i)] = 0.0;
  }
}

/// The knots' joint limits and least body height at the Hermite–Simpson midpoints too (as the
/// single stance's boundMidpoints).
void SequenceProblem::Impl::boundMidpoints() {
  const Model& model = task.model;
  const int iz = model.bodyIndex(BodyAxis::Z);
  for (const detail::SequencePoint p : layout.points()) {
    if (!p.midpoint) continue;
    for (const auto& joint : model.joints) {
      lower[layout.qAt(p, joint.index)] = boundOrInfinity(joint.lower_limit);
      upper[layout.qAt(p, joint.index)] = boundOrInfinity(joint.upper_limit);
    }
    if (iz >= 0) lower[layout.qAt(p, iz)] = task.initial_body_height.lower;
  }
}

/// The body's accelerations zero at knot k (JumpTask::final_static): with q̇ = 0 there and the
/// stance feet held by their rows, the legs in contact are still too, so k's torque holds the
/// robot. Not every q̈: with q̇ = q̈ = 0 held, the contact rows J q̈ + J̇ q̇ = 0 are 0 = 0 in the
/// free variables, and IPOPT ran into its 3000 iterations on the forward jump with them.
void SequenceProblem::Impl::boundStillBody(int k) {
  for (const BodyAxis axis : {BodyAxis::X, BodyAxis::Z, BodyAxis::Alpha}) {
    const int i = task.model.bodyIndex(axis);
    const bool free = task.model.body.coordinates[static_cast<int>(axis)].mode ==
                      CoordinateMode::Free;  // a guided one is held by its own row
    if (i >= 0 && free) lower[layout.qdd(k, i)] = upper[layout.qdd(k, i)] = 0.0;
  }
}

/// Each phase's touch-down posture (ContactPhase::touch_down_joint_bounds) at its first knot,
/// within the joint limits already set there.
void SequenceProblem::Impl::boundTouchDownPostures() {
  const Model& model = task.model;
  for (int p = 0; p < layout.knots().phaseCount(); ++p) {
    const auto& bounds = task.phases[p].touch_down_joint_bounds;
    for (std::size_t j = 0; j < bounds.size() && j < model.joints.size(); ++j) {
      const int v = layout.q(layout.knots().firstKnot(p), model.joints[j].index);
      if (!std::isnan(bounds[j].first)) lower[v] = std::max(lower[v], bounds[j].first);
      if (!std::isnan(bounds[j].second)) upper[v] = std::min(upper[v], bounds[j].second);
    }
  }
}

/// A lifting foot's force zero at its phase's last knot; the normal impulse
/// of a touch-down pushing, not pulling.
void SequenceProblem::Impl::boundForces() {
  const auto& boundaries = layout.boundaries();
  for (std::size_t b = 0; b < boundaries.size(); ++b) {
    const int before = boundaries[b].before;
    const int last = layout.knots().lastKnot(before);
    const auto& rows = layout.contacts(before).rows();
    for (int r = 0; r < static_cast<int>(rows.size()); ++r)
      for (int foot : boundaries[b].lift_off)
        if (rows[r].kind == ConstraintRow::Kind::FootContact && rows[r].foot == foot)
          lower[layout.force(last, r)] = upper[layout.force(last, r)] = 0.0;
    if (boundaries[b].touch_down.empty()) continue;
    const auto& after = layout.contacts(before + 1).rows();
    for (int r = 0; r < static_cast<int>(after.size()); ++r)
      if (after[r].kind == ConstraintRow::Kind::FootContact && after[r].axis == BodyAxis::Z)
        lower[layout.impulse(static_cast<int>(b), r)] = 0.0;
  }
}

// --- SequenceProblem --------------------------------------------------------------------------

SequenceProblem::SequenceProblem(JumpTask task) : impl_(std::make_unique<Impl>(std::move(task))) {
  impl_->initial = guess();
}
SequenceProblem::~SequenceProblem() = default;
SequenceProblem::SequenceProblem(SequenceProblem&&) noexcept = default;

const JumpTask& SequenceProblem::task() const { return impl_->task; }

void SequenceProblem::setInitialPoint(Eigen::VectorXd x) {
  if (x.size() != impl_->layout.variables())
    throw std::invalid_argument("SequenceProblem::setInitialPoint: wrong size");
  impl_->initial = std::move(x);
}

/// The seed posture held, the body a projectile over each flight (the first guess of issue 21).
Eigen::VectorXd SequenceProblem::Impl::heldPostureGuess(double flight_speed) const {
  const Impl& p = *this;
  const Model& model = p.task.model;
  const detail::SequenceLayout& layout = p.layout;
  const PhaseKnots& knots = layout.knots();
  const int ix = model.bodyIndex(BodyAxis::X), iz = model.bodyIndex(BodyAxis::Z);
  const int ia = model.bodyIndex(BodyAxis::Alpha);
  DofVector<double> posture = p.task.seed_posture;
  if (iz >= 0) posture[iz] = p.task.initial_body_height.initial;
  const double g = model.gravity;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(layout.variables());
  double forward = 0.0;  // how far the flights so far carried the body [m]
  for (int phase = 0; phase < knots.phaseCount(); ++phase) {
    const ContactPhase& spec = p.task.phases[phase];
    const double T = spec.duration.initial;
    const ConstraintSet& contacts = layout.contacts(phase);
    // A flight onto a step reaches it (sequence_guess.cpp, guessFlightAdvance).
    const double speed =
        spec.isFlight() ? heldFlightAdvance(phase, posture, forward, flight_speed) / T : 0.0;
    for (int k = knots.firstKnot(phase); k <= knots.lastKnot(phase); ++k) {
      const double t = T * (k - knots.firstKnot(phase)) / (spec.knots - 1);
      for (int i = 0; i < layout.dof(); ++i) x[layout.q(k, i)] = posture[i];
      if (ix >= 0) x[layout.q(k, ix)] += forward;
      if (iz >= 0) x[layout.q(k, iz)] += detail::guessLift(p.task, phase, t / T);  // terrain
      if (ia >= 0) {  // a phase's rotation spread over it, held after it (a flip lands turned)
        x[layout.q(k, ia)] += detail::guessPitch(p.task, phase, t / T);
        x[layout.qd(k, ia)] = spec.rotation.value_or(0.0) / T;
      }
      if (spec.isFlight()) {
        // A projectile that leaves and lands at the stance height: up at g T / 2.
        if (ix >= 0) {
          x[layout.q(k, ix)] += speed * t;
          x[layout.qd(k, ix)] = speed;
        }
        if (iz >= 0) {
          x[layout.q(k, iz)] += 0.5 * g * t * (T - t);
          x[layout.qd(k, iz)] = g * (0.5 * T - t);
          x[layout.qdd(k, iz)] = -g;
        }
      }
      // Off the steps, onto the slope's plane under the body (its feet are within reach).
      if (iz >= 0 && ix >= 0 && detail::guessLift(p.task, phase, t / T) == 0.0)
        x[layout.q(k, iz)] += x[layout.q(k, ix)] * std::tan(p.task.slope);
      // The weight shared by the feet on the ground.
      const int feet = static_cast<int>(contacts.stanceFeet().size());
      for (int r = 0; r < contacts.size(); ++r)
        if (contacts.rows()[r].kind == ConstraintRow::Kind::FootContact &&
            contacts.rows()[r].axis == BodyAxis::Z)
          x[layout.force(k, r)] = model.totalMass() * g / feet;
    }
    if (spec.isFlight()) forward += speed * T;
    if (const int v = layout.duration(phase); v >= 0) x[v] = T;
  }
  for (std::size_t s = 0; s < p.task.foot_x.size(); ++s)
    if (const int v = layout.footX(static_cast<int>(s)); v >= 0) x[v] = p.task.foot_x[s].initial;
  detail::fillMidpoints(p.task, layout, x);
  return x.cwiseMax(p.lower).cwiseMin(p.upper);
}

/// How far flight `phase` carries the held posture, its feet where the posture puts them
/// `forward` ahead (guessFlightAdvance).
double SequenceProblem::Impl::heldFlightAdvance(int phase, const DofVector<double>& posture,
                                                double forward, double flight_speed) const {
  const Model& model = task.model;
  const auto kin = forwardKinematics(model, posture, DofVector<double>::Zero(model.dof()));
  std::vector<double> foot_x;
  for (int f = 0; f < static_cast<int>(model.feet.size()); ++f)
    foot_x.push_back(pointPosition(kin, footPoint(model, f)).x() + forward);
  return detail::guessFlightAdvance(task, phase, flight_speed, task.phases[phase].duration.initial,
                                    foot_x);
}

Eigen::VectorXd SequenceProblem::guess(const SequenceGuessOptions& options) const {
  const Impl& p = *impl_;
  if (!options.key_postures) return p.heldPostureGuess(options.flight_speed);
  Eigen::VectorXd x = detail::sequenceGuess(p.task, p.layout, options);
  detail::fillMidpoints(p.task, p.layout, x);
  return x.cwiseMax(p.lower).cwiseMin(p.upper);
}

Eigen::VectorXd SequenceProblem::guess(double flight_speed) const {
  SequenceGuessOptions options;
  options.flight_speed = flight_speed;
  return guess(options);
}

Eigen::VectorXd SequenceProblem::initialGuessFrom(const SequencePlan& plan) const {
  const Impl& p = *impl_;
  Eigen::VectorXd x = detail::sequenceWarmStart(p.task, p.layout, plan);
  // The plan keeps the knots only: with Hermite–Simpson each midpoint goes on its interval's
  // cubic through the rebuilt knots, as in the cold guess.
  detail::fillMidpoints(p.task, p.layout, x);
  return x.cwiseMax(p.lower).cwiseMin(p.upper);
}

std::string SequenceProblem::constraintName(int r) const { return impl_->terms.rows.names.at(r); }

SequencePlan SequenceProblem::plan(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const Impl& p = *impl_;
  if (x.size() != p.layout.variables())
    throw std::invalid_argument("SequenceProblem::plan: wrong size");
  SequencePlan out;
  const PhaseKnots& knots = p.layout.knots();
  for (int phase = 0; phase < knots.phaseCount(); ++phase)
    out.durations.push_back(p.durationOf(phase, x));
  out.t = knots.knotTimes(out.durations);
  const int count = knots.totalKnots(), n = p.layout.dof(), actuators = p.layout.actuators();
  out.q.resize(count, n);
  out.qd.resize(count, n);
  out.tau.resize(count, actuators);
  for (int k = 0; k < count; ++k) {
    out.phase.push_back(knots.phaseOf(k));
    for (int i = 0; i < n; ++i) {
      out.q(k, i) = x[p.layout.q(k, i)];
      out.qd(k, i) = x[p.layout.qd(k, i)];
    }
    for (int a = 0; a < actuators; ++a) {
      out.tau(k, a) = 0.0;
      for (const auto& [variable, weight] : p.layout.torqueAt(k, a))
        out.tau(k, a) += weight * x[variable];
    }
  }
  return out;
}

int SequenceProblem::DoNumVariables() const { return impl_->layout.variables(); }
int SequenceProblem::DoNumConstraints() const { return impl_->rowCount(); }
void SequenceProblem::DoVariableBounds(Ref lower, Ref upper) const {
  lower = impl_->lower;
  upper = impl_->upper;
}
void SequenceProblem::DoConstraintBounds(Ref lower, Ref upper) const {
  const detail::RowTable& rows = impl_->terms.rows;
  for (int r = 0; r < rows.size(); ++r) {
    lower[r] = rows.lower[r];
    upper[r] = rows.upper[r];
  }
}
void SequenceProblem::DoInitialPoint(Ref x) const { x = impl_->initial; }
double SequenceProblem::DoObjective(const ConstRef& x) {
  impl_->ensureValues(x);
  return impl_->f;
}
void SequenceProblem::DoObjectiveGradient(const ConstRef& x, Ref gradient) {
  impl_->ensureDerivatives(x);
  gradient = impl_->gradient;
}
void SequenceProblem::DoConstraints(const ConstRef& x, Ref g) {
  impl_->ensureValues(x);
  g = impl_->g;
}
SparsityPattern SequenceProblem::DoJacobianSparsity() const {
  return impl_->evaluator->jacobianPattern();
}
void SequenceProblem::DoJacobianValues(const ConstRef& x, Ref values) {
  impl_->ensureDerivatives(x);
  values = impl_->jacobian;
}
SparsityPattern SequenceProblem::DoHessianSparsity() const {
  return impl_->evaluator->hessianPattern();
}
void SequenceProblem::DoHessianValues(const ConstRef& x, double sigma_f, const ConstRef& lambda,
                                      Ref values) {
  impl_->ensureDerivatives(x);
  impl_->evaluator->hessianValues(impl_->hessian, sigma_f, lambda, values);
}

}  // namespace jumpopt::trajopt
