#include "jumpopt/sim/simulator.hpp"

#include "simulator_internal.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>

namespace jumpopt::sim {

namespace odeint = boost::numeric::odeint;
/// A step is shortened to end at a controller break only if it keeps at least this fraction of
/// its proposed size. A break near the start of a step is crossed instead: the shortened step
/// would cost a whole step's evaluations for a short advance, and a kink close to the step's
/// start spoils the error estimate less. Measured on the 50-jump gait benchmark (right-hand-side
/// evaluations, bench/bench_gait.cpp): 0 gave 129.0k at rtol 1e-8 and 65.5k at 1e-6, 0.25 130.0k
/// and 61.2k, 0.5 138.1k and 55.4k, never shortening (the old behaviour) 157.0k and 54.9k.
constexpr double kBreakFraction = 0.25;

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

ImpactResult plasticImpact(const Model& model, const DofVector<double>& q,
                           const DofVector<double>& qd_minus, const ConstraintSet& constraints) {
  ImpactResult result;
  result.qd_plus = qd_minus;
  result.impulse = ConstraintVector<double>::Zero(constraints.size());
  const FrameKinematics<double> kin = forwardKinematics(model, q, qd_minus);
  const Eigen::LLT<DofMatrix<double>> mass(massMatrix(model, kin));
  if (mass.info() != Eigen::Success) return result;
  result.ok = true;
  if (constraints.size() == 0) return result;
  const ConstraintMatrix<double> jac = constraintJacobian(model, kin, constraints);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxConstraints> minv_jt =
      mass.solve(jac.transpose());
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConstraints, kMaxConstraints>
      schur = jac * minv_jt;
  const Eigen::LLT<decltype(schur)::PlainObject> schur_llt(schur);
  if (schur_llt.info() != Eigen::Success) {
    result.ok = false;
    return result;
  }
  result.impulse = schur_llt.solve(-(jac * qd_minus));
  result.qd_plus = qd_minus + minv_jt * result.impulse;
  return result;
}

bool solveStancePosture(const Model& model, const std::vector<int>& stance_feet,
                        const std::vector<Vec2<double>>& foot_targets, DofVector<double>& q) {
  if (stance_feet.size() != foot_targets.size()) return false;
  const int joints = static_cast<int>(model.joints.size());
  const int first_joint = model.dof() - joints;  // joint angles follow the body coordinates
  const DofVector<double> zero = DofVector<double>::Zero(model.dof());
  for (int iteration = 0; iteration < 50; ++iteration) {
    const FrameKinematics<double> kin = forwardKinematics(model, q, zero);
    Eigen::VectorXd residual(2 * stance_feet.size());
    Eigen::MatrixXd jac(2 * stance_feet.size(), joints);
    for (std::size_t k = 0; k < stance_feet.size(); ++k) {
      const FramePoint<double> foot = footPoint(model, stance_feet[k]);
      residual.segment<2>(2 * k) = pointPosition(kin, foot) - foot_targets[k];
      jac.middleRows<2>(2 * k) = pointJacobian(model, kin, foot).rightCols(joints);
    }
    if (residual.norm() < 1e-12) return true;
    // Minimum-norm Newton step (the system may be under-determined, e.g. a three-joint leg).
    const Eigen::VectorXd step =
        jac.transpose() * (jac * jac.transpose()).fullPivLu().solve(residual);
    const double largest = step.cwiseAbs().maxCoeff();
    const double scale = largest > 0.5 ? 0.5 / largest : 1.0;  // at most ~30° per iteration
    q.segment(first_joint, joints) -= scale * step;
    if (!q.allFinite()) return false;
  }
  return false;
}

namespace {

constexpr int kMaxOdeState = 2 * kMaxDof + 2 * kMaxDof + 1;
using OdeState = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxOdeState, 1>;
using Stepper =
    odeint::runge_kutta_dopri5<OdeState, double, OdeState, double, odeint::vector_space_algebra>;

/// Everything the dynamics give at one state of one phase.
struct Evaluation {
  FrameKinematics<double> kin;
  ActuatorVector<double> tau;
  DofVector<double> friction;
  Acceleration<double> acc;
};

/// Below this sliding speed a rail whose friction can hold it sticks [m/s] (the stepping loop):
/// far below any speed of a jump (0.1–5 m/s), far above the speeds of the sliding mode it ends
/// (1e-9 m/s and less).
constexpr double kStickSpeed = 1e-6;

/// One watched event function: the value whose sign change is the event.
struct Watch {
  EventKind kind;
  int foot = -1;      ///< a foot, or a frame (GroundCollision), or -1 for a body coordinate
  bool armed = true;  ///< a function starting at (numerically) zero arms once clearly positive
  BodyAxis axis = BodyAxis::Z;  ///< the sliding direction (FrictionReversal, Release)
  int row = -1;                 ///< the stuck constraint row (Release)
};

/// The constraint row that holds a rail at rest: a BodyGuide row on the body coordinate, or a
/// FootRail row along the foot's free direction.
ConstraintRow stuckRow(int foot, BodyAxis axis) {
  return {foot < 0 ? ConstraintRow::Kind::BodyGuide : ConstraintRow::Kind::FootRail, foot, axis};
}

bool sameRow(const ConstraintRow& a, const ConstraintRow& b) {
  return a.kind == b.kind && a.foot == b.foot && a.axis == b.axis;
}

class Run {
 public:
  /// Appends the run to `result` (its phase indices continue those already there).
  Run(const Model& model, const Controller& stance, const Controller& flight,
      const SimulationOptions& options, SimulationResult& result)
      : model_(model),
        stance_controller_(stance),
        flight_controller_(flight),
        options_(options),
        result_(result) {
    result_.ground = options.ground;
    result_.status = SimulationStatus::Completed;
    result_.message.clear();
    // Room for a run of a thousand steps (a jump at rtol 1e-8 takes several hundred): growing
    // the history from empty copied every sample some ten times over, each time into fresh
    // pages, and with about 0.5 kB a sample that cost a third of a simulated jump.
    constexpr std::size_t kHistoryChunk = 1024;
    if (options.record_history &&
        result_.history.capacity() - result_.history.size() < kHistoryChunk)
      result_.history.reserve(result_.history.size() + kHistoryChunk);
    n_ = model.dof();
    na_ = model.actuatorCount();
    state_size_ = 2 * n_ + 2 * na_ + 1;
  }

  void run(const State& initial, const std::vector<int>& initial_stance);

 private:
  // --- state layout: [q, q̇, ∫|τθ̇|, ∫τθ̇, friction work] ---
  State unpack(const OdeState& x) const { return {x.head(n_), x.segment(n_, n_)}; }

  /// The dynamics at (t, x) in the current phase. The reference stays valid until the next call
  /// (it is the cache below).
  const Evaluation& evaluate(const OdeState& x, double t) const;
  void rhs(const OdeState& x, OdeState& dxdt, double t) const;
  double watchValue(const Watch& watch, const OdeState& x, const Evaluation& e) const;
  /// Whether a stance foot carries almost no normal force (a cone violation there is a lift-off).
  bool unloadedFoot(int foot, const Evaluation& e) const;
  std::vector<double> watchValues(const OdeState& x, double t) const;

  void startPhase(PhaseKind kind, std::vector<int> stance_feet, double t, OdeState& x,
                  const std::vector<int>& just_lifted);
  void endPhase(double t, const OdeState& x);
  void record(double t, const OdeState& x);
  /// At a phase start, a stance foot that already needs a pulling force is let go, and one
  /// already outside its friction cone slips. Returns false if the run ends.
  bool settleAtPhaseStart(double t, OdeState& x);
  /// Returns true if the run continues.
  bool handleEvent(const Watch& watch, double t, OdeState& x);
  bool touchDown(int foot, double t, OdeState& x);
  template <class DenseStepper>
  double locate(const Watch& watch, double t0, double v0, double t1, double v1,
                DenseStepper& stepper) const;
  void fail(SimulationStatus status, std::string message) {
    result_.status = status;
    result_.message = std::move(message);
  }
  std::string forceDetail(const Evaluation& e, int foot) const;
  /// Non-empty (the explanation) if the friction of the rail (a foot's, or the body's z for -1)
  /// can hold it at rest in the state reached at a friction reversal.
  std::string stickingDetail(int foot, BodyAxis axis, double t, const OdeState& x) const;
  /// Restarts the current phase (same kind and stance feet) after the stuck rows changed.
  void restartPhase(double t, OdeState& x);

  const Model& model_;
  const Controller& stance_controller_;
  const Controller& flight_controller_;
  const SimulationOptions& options_;
  int n_, na_, state_size_;

  // the current phase
  PhaseKind kind_ = PhaseKind::Stance;
  ConstraintSet constraints_;
  ConstraintVector<double> targets_;
  double phase_start_ = 0.0;  ///< when the current stance (or flight) began: the controller's t = 0
  bool phase_started_ = false;  ///< whether a phase has started (the first one sets the clock)
  const Controller* controller_ = nullptr;
  std::vector<Watch> watches_;
  std::vector<Vec2<double>> rail_positions_;  ///< per foot: the held coordinate's value
  mutable int evaluations_ = 0;
  std::vector<ConstraintRow> stuck_;  ///< rails held at rest by their static friction

  /// The latest evaluation and the point it was made at. Dormand–Prince is FSAL: its last stage
  /// is evaluated at the end (t1, x1) of every step, which is exactly where the event watches
  /// look next; and each step after an (re)initialization starts where the watches just looked.
  /// Reusing it saves one evaluation per step. Only an identical (t, x) in the same phase hits.
  struct EvaluationCache {
    Evaluation e;
    OdeState x;
    double t = 0.0;
    bool valid = false;
  };
  mutable EvaluationCache cache_;
  bool phase_open_ = false;
  int touchdowns_after_flight_ = 0;

  SimulationResult& result_;
  int steps_ = 0;  ///< accepted steps of this run (result_ may hold earlier runs' too)
};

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
  e.tau = clampToMotors(model_, controller_->torque(t - phase_start_, s), s.qd);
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
      const double normal = ground.normal().dot(force);
      if (watch.kind == EventKind::LiftOff) return normal;
      return ground.mu * normal - std::abs(ground.tangent().dot(force));
    }
    case EventKind::TouchDown:
      return ground.height(pointPosition(e.kin, footPoint(model_, watch.foot)));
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
      return ground.height(Vec2<double>(e.kin.origin.col(watch.foot)));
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

void Run::startPhase(PhaseKind kind, std::vector<int> stance_feet, double t, OdeState& x,
                     const std::vector<int>& just_lifted) {
  const PhaseKind previous_kind = kind_;
  kind_ = kind;
  cache_.valid = false;  // the dynamics change with the phase
  // A stance foot holds its rail's coordinates itself: drop stuck rows of stance feet.
  stuck_.erase(std::remove_if(stuck_.begin(), stuck_.end(),
                              [&](const ConstraintRow& row) {
                                return row.foot >= 0 &&
                                       std::count(stance_feet.begin(), stance_feet.end(), row.foot);
                              }),
               stuck_.end());
  constraints_ = ConstraintSet(model_, stance_feet, stuck_);
  controller_ = kind == PhaseKind::Stance ? &stance_controller_ : &flight_controller_;
  // The controller's clock runs from the start of a stance (or a flight), not of each phase: a
  // foot that lifts off or lands while others stay down, or a rail that sticks, continues the
  // same stance; restarting the clock there replayed a multi-foot plan from its first torque.
  if (!phase_started_ || kind != previous_kind) phase_start_ = t;
  phase_started_ = true;

  // Targets: stance feet stay where they are now, guides at their values, rails where they began.
  const FrameKinematics<double> kin = forwardKinematics(model_, unpack(x).q, unpack(x).qd);
  targets_ = constraintValues(model_, kin, constraints_);
  const int base_rows = constraints_.size() - static_cast<int>(stuck_.size());
  for (int r = 0; r < base_rows; ++r) {  // stuck rows stay where they stuck
    const ConstraintRow& row = constraints_.rows()[r];
    if (row.kind == ConstraintRow::Kind::BodyGuide)
      targets_[r] = model_.body.coordinates[static_cast<int>(row.axis)].value;
    else if (row.kind == ConstraintRow::Kind::FootRail)
      targets_[r] = rail_positions_[row.foot][static_cast<int>(row.axis)];
  }
  // Exact projection onto the new manifold: positions by Newton, velocities by the
  // mass-weighted projection (the plastic impact map; a no-op at a take-off).
  DofVector<double> q = unpack(x).q;
  for (int iteration = 0; iteration < 20 && constraints_.size() > 0; ++iteration) {
    const FrameKinematics<double> k = forwardKinematics(model_, q, DofVector<double>::Zero(n_));
    const ConstraintVector<double> error = constraintValues(model_, k, constraints_) - targets_;
    if (error.cwiseAbs().maxCoeff() < 1e-14) break;
    const ConstraintMatrix<double> jac = constraintJacobian(model_, k, constraints_);
    q -= jac.transpose() * (jac * jac.transpose()).ldlt().solve(error);
  }
  x.head(n_) = q;
  const ImpactResult projected = plasticImpact(model_, q, unpack(x).qd, constraints_);
  if (projected.ok) x.segment(n_, n_) = projected.qd_plus;

  phase_open_ = true;
  PhaseSummary summary;
  summary.kind = kind;
  summary.stance_feet = stance_feet;
  summary.start_time = t;
  summary.start = unpack(x);
  summary.motor_energy = x.segment(2 * n_, na_);  // offsets, replaced by the differences
  summary.motor_net_work = x.segment(2 * n_ + na_, na_);
  summary.friction_work = x[2 * n_ + 2 * na_];
  result_.phases.push_back(summary);

  watches_.clear();
  for (int foot : stance_feet) {
    watches_.push_back({EventKind::LiftOff, foot});
    const auto& rail = model_.feet[foot].rail;
    if (std::isfinite(options_.ground.mu) && !rail) watches_.push_back({EventKind::Slip, foot});
  }
  // Rails with friction: a sliding one is watched for reversals, a stuck one for its release.
  auto watch_rail = [&](int foot, BodyAxis axis) {
    const ConstraintRow held = stuckRow(foot, axis);
    for (int r = base_rows; r < constraints_.size(); ++r)
      if (sameRow(constraints_.rows()[r], held)) {
        watches_.push_back({EventKind::Release, foot, true, axis, r});
        return;
      }
    watches_.push_back({EventKind::FrictionReversal, foot, true, axis});
  };
  for (int foot = 0; foot < static_cast<int>(model_.feet.size()); ++foot) {
    if (constraints_.inStance(foot)) continue;
    const bool lifted = std::count(just_lifted.begin(), just_lifted.end(), foot) > 0;
    watches_.push_back({EventKind::TouchDown, foot, !lifted});
    const auto& rail = model_.feet[foot].rail;
    if (rail && rail->friction > 0)
      watch_rail(foot, rail->held == BodyAxis::X ? BodyAxis::Z : BodyAxis::X);
  }
  for (int a = 0; a < 3; ++a) {
    const BodyCoordinate& c = model_.body.coordinates[a];
    if (c.mode == CoordinateMode::Free && c.friction > 0) watch_rail(-1, static_cast<BodyAxis>(a));
  }
  // Only feet may touch the ground: the body point and every joint are watched. A point that
  // starts on or below the ground (a joint on the ground line) arms once it is clearly above.
  {
    const FrameKinematics<double> k = forwardKinematics(model_, unpack(x).q, unpack(x).qd);
    for (int f = 0; f < model_.frameCount(); ++f)
      watches_.push_back({EventKind::GroundCollision, f,
                          options_.ground.height(Vec2<double>(k.origin.col(f))) > 1e-9});
  }
  if (kind == PhaseKind::Flight) {
    watches_.push_back({EventKind::Apex});
    watches_.push_back({EventKind::ComApex});
    // A flight that starts already falling has its apex at its start.
    const std::vector<double> values = watchValues(x, t);
    PhaseSummary& phase = result_.phases.back();
    const FrameKinematics<double> k = forwardKinematics(model_, unpack(x).q, unpack(x).qd);
    const int z = model_.bodyIndex(BodyAxis::Z);
    if (values[values.size() - 2] <= 0) {
      phase.body_apex_height = z >= 0 ? x[z] : comPosition(model_, k).y();
      phase.body_apex_time = t;
    }
    if (values.back() <= 0) phase.com_apex_height = comPosition(model_, k).y();
  }
}

void Run::endPhase(double t, const OdeState& x) {
  if (!phase_open_) return;
  phase_open_ = false;
  PhaseSummary& phase = result_.phases.back();
  phase.end_time = t;
  phase.end = unpack(x);
  phase.motor_energy = x.segment(2 * n_, na_) - phase.motor_energy;
  phase.motor_net_work = x.segment(2 * n_ + na_, na_) - phase.motor_net_work;
  phase.friction_work = x[2 * n_ + 2 * na_] - phase.friction_work;
}

void Run::record(double t, const OdeState& x) {
  if (!options_.record_history) return;
  const Evaluation& e = evaluate(x, t);
  Sample sample;
  sample.time = t;
  sample.phase = static_cast<int>(result_.phases.size()) - 1;
  sample.q = x.head(n_);
  sample.qd = x.segment(n_, n_);
  sample.tau = e.tau;
  sample.foot_forces = Eigen::VectorXd::Zero(2 * model_.feet.size());
  int guides = 0;
  for (const auto& c : model_.body.coordinates) guides += c.mode == CoordinateMode::Guided;
  for (const auto& foot : model_.feet) guides += foot.rail.has_value();
  sample.guide_forces = Eigen::VectorXd::Zero(guides);
  int guide = 0;
  for (int r = 0; r < constraints_.size(); ++r) {
    const ConstraintRow& row = constraints_.rows()[r];
    if (row.kind == ConstraintRow::Kind::FootContact)
      sample.foot_forces[2 * row.foot + static_cast<int>(row.axis)] = e.acc.force[r];
  }
  // Guide reactions in a fixed order: guided body coordinates, then rails (zero in stance).
  for (int a = 0; a < 3; ++a) {
    if (model_.body.coordinates[a].mode != CoordinateMode::Guided) continue;
    for (int r = 0; r < constraints_.size(); ++r)
      if (constraints_.rows()[r].kind == ConstraintRow::Kind::BodyGuide &&
          static_cast<int>(constraints_.rows()[r].axis) == a)
        sample.guide_forces[guide] = e.acc.force[r];
    ++guide;
  }
  for (int foot = 0; foot < static_cast<int>(model_.feet.size()); ++foot) {
    if (!model_.feet[foot].rail) continue;
    for (int r = 0; r < constraints_.size(); ++r)
      if (constraints_.rows()[r].kind == ConstraintRow::Kind::FootRail &&
          constraints_.rows()[r].foot == foot)
        sample.guide_forces[guide] = e.acc.force[r];
    ++guide;
  }
  sample.kinetic_energy = kineticEnergy(model_, e.kin);
  sample.potential_energy = potentialEnergy(model_, e.kin);
  result_.history.push_back(std::move(sample));
}

bool Run::touchDown(int foot, double t, OdeState& x) {
  std::vector<int> stance = constraints_.stanceFeet();
  const bool from_flight = kind_ == PhaseKind::Flight;
  stance.push_back(foot);
  const DofVector<double> q = x.head(n_);
  const DofVector<double> qd_minus = x.segment(n_, n_);
  result_.events.push_back({EventKind::TouchDown, t, foot, ""});
  // Other feet on (or, within the event tolerance, below) the ground and approaching it land in
  // the same impact: a symmetric landing puts two feet down at once.
  {
    const FrameKinematics<double> kin = forwardKinematics(model_, q, qd_minus);
    for (int other = 0; other < static_cast<int>(model_.feet.size()); ++other) {
      if (other == foot || constraints_.inStance(other)) continue;
      const FramePoint<double> point = footPoint(model_, other);
      const double height = options_.ground.height(pointPosition(kin, point));
      const double approach = options_.ground.normal().dot(pointVelocity(kin, point));
      if (height <= 1e-9 && approach < 0) {
        stance.push_back(other);
        result_.events.push_back({EventKind::TouchDown, t, other,
                                  "together with foot '" + model_.feet[foot].name + "'"});
      }
    }
  }
  // Plastic impact with every foot that stays down; a foot whose impulse or subsequent force
  // would have to pull on the ground is let go and the impact solved again without it.
  std::vector<int> released;
  for (;;) {
    const ConstraintSet set(model_, stance);
    const ImpactResult impact = plasticImpact(model_, q, qd_minus, set);
    if (!impact.ok) {
      fail(SimulationStatus::Singular, "the constraint rows are dependent at touch-down");
      return false;
    }
    int puller = -1;
    for (std::size_t k = 0; k < stance.size() && puller < 0; ++k) {
      const Vec2<double> xi(impact.impulse[2 * k], impact.impulse[2 * k + 1]);
      const double normal = options_.ground.normal().dot(xi);
      if (normal < 0) puller = stance[k];
      const bool checks_cone = std::isfinite(options_.ground.mu) && !model_.feet[stance[k]].rail;
      if (puller < 0 && checks_cone &&
          std::abs(options_.ground.tangent().dot(xi)) > options_.ground.mu * normal) {
        std::ostringstream detail;
        detail << "impulse outside the friction cone: normal " << normal << " N s, tangential "
               << options_.ground.tangent().dot(xi) << " N s";
        result_.events.push_back({EventKind::Slip, t, stance[k], detail.str()});
        fail(SimulationStatus::Slipped,
             "foot '" + model_.feet[stance[k]].name + "' slips at touch-down: " + detail.str());
        return false;
      }
    }
    if (puller < 0) {
      x.segment(n_, n_) = impact.qd_plus;
      break;
    }
    result_.events.push_back({EventKind::Pull, t, puller, "negative impulse at touch-down"});
    stance.erase(std::find(stance.begin(), stance.end(), puller));
    released.push_back(puller);
  }
  endPhase(t, x);
  startPhase(stance.empty() ? PhaseKind::Flight : PhaseKind::Stance, stance, t, x, released);
  if (from_flight && !stance.empty()) ++touchdowns_after_flight_;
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
      const std::string what =
          watch.foot == 0 ? "the body point" : "joint '" + model_.joints[watch.foot - 1].name + "'";
      result_.events.push_back(
          {EventKind::GroundCollision, t, watch.foot, what + " reaches the ground"});
      fail(SimulationStatus::Collided, what + " reaches the ground at t = " + std::to_string(t) +
                                           " s (only feet may touch it)");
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
      clampToMotors(model_, controller_->torque(t - phase_start_, s), s.qd);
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
  if (!settleAtPhaseStart(t, x)) {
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
      const double next_break = phase_start_ + controller_->nextBreak(now + behind - phase_start_);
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

}  // namespace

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
  Run(model, stance, flight, options, result).run(initial, initial_stance);
  return result;
}

void simulateAppend(SimulationResult& into, double time_offset, const Model& model,
                    const State& initial, const std::vector<int>& initial_stance,
                    const Controller& stance, const Controller& flight,
                    const SimulationOptions& options) {
  validate(model, initial, stance, flight, options);
  const std::size_t phases = into.phases.size(), events = into.events.size(),
                    samples = into.history.size();
  Run(model, stance, flight, options, into).run(initial, initial_stance);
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
