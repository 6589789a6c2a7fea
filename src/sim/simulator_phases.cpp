#include "simulator_run.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

// Phase switching and contact: the plastic impact map, the projection onto a new phase's
// constraints and its watches, touch-down with the feet that land together, and the history
// samples.

namespace jumpopt::sim {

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

}  // namespace jumpopt::sim

namespace jumpopt::sim::internal {

namespace {

/// Feet that reach the ground within this time of each other land in one impact [s]. A plan
/// that lands two feet at one instant has them arrive microseconds apart in the simulator (8 µs
/// for the biped over the keep-out box): no controller times its feet that finely, and a real
/// foot's contact (tenths of a millimetre of compliance) lasts milliseconds, so the two
/// arrivals are one impact. 0.1 ms moves a foot arriving at 3 m/s by 0.3 mm onto the ground, a
/// sixtieth of the landing tolerance (docs/method.md, "The simulator").
constexpr double kSameImpactWindow = 1e-4;

/// Whether a foot `height` above the ground and moving `approach` along its normal (< 0: down)
/// lands in the impact of a foot touching down now: on the ground (1e-9 m, the event location's
/// reach) or reaching it within kSameImpactWindow at its approach speed.
bool landsInSameImpact(double height, double approach) {
  return approach < 0 && height <= std::max(1e-9, -approach * kSameImpactWindow);
}

/// The feet not in `stance` (the feet down and the one touching down) that land in its impact,
/// each with its height above the ground.
std::vector<std::pair<int, double>> feetLandingWith(const Model& model, const Ground& ground,
                                                    const std::vector<int>& stance,
                                                    const DofVector<double>& q,
                                                    const DofVector<double>& qd) {
  std::vector<std::pair<int, double>> joined;
  const FrameKinematics<double> kin = forwardKinematics(model, q, qd);
  for (int other = 0; other < static_cast<int>(model.feet.size()); ++other) {
    if (std::count(stance.begin(), stance.end(), other)) continue;
    const FramePoint<double> point = footPoint(model, other);
    const double height = ground.heightAbove(pointPosition(kin, point));
    if (landsInSameImpact(height, ground.normal().dot(pointVelocity(kin, point))))
      joined.push_back({other, height});
  }
  return joined;
}

/// Moves the joints so that the `joined` feet above the ground are on it and the other feet of
/// `stance` stay where they are; false (q unchanged) when none is above it or the posture's
/// Newton does not converge: the foot is then held where it is, at most a window's travel up.
bool placeOnGround(const Model& model, const Ground& ground, const std::vector<int>& stance,
                   const std::vector<std::pair<int, double>>& joined, DofVector<double>& q) {
  if (std::none_of(joined.begin(), joined.end(), [](const auto& j) { return j.second > 1e-9; }))
    return false;
  // heightAbove is the plane's signed distance without steps, the height over a top with them.
  const Vec2<double> down =
      ground.terrain.steps.empty() ? Vec2<double>(-ground.normal()) : Vec2<double>(0.0, -1.0);
  const FrameKinematics<double> kin =
      forwardKinematics(model, q, DofVector<double>::Zero(model.dof()));
  std::vector<Vec2<double>> targets;
  for (int foot : stance) {
    Vec2<double> p = pointPosition(kin, footPoint(model, foot));
    for (const auto& [other, height] : joined)
      if (other == foot && height > 0) p += height * down;
    targets.push_back(p);
  }
  DofVector<double> moved = q;
  if (!solveStancePosture(model, stance, targets, moved)) return false;
  q = moved;
  return true;
}

}  // namespace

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
  feet_down_ = FootSet::of(stance_feet);
  controller_ = kind == PhaseKind::Stance ? &stance_controller_ : &flight_controller_;
  // The controller's clock runs from the start of a stance (or a flight), not of each phase: a
  // foot that lifts off or lands while others stay down, or a rail that sticks, continues the
  // same stance; restarting the clock there replayed a multi-foot plan from its first torque.
  // Without restarts (a sequence's absolute time) the first phase's start, t = 0, stays.
  if (!phase_started_ || (kind != previous_kind && options_.restart_controller_clock))
    phase_start_ = t;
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
    if (std::isfinite(options_.ground.muAt(footX(foot, x))) && !rail)
      watches_.push_back({EventKind::Slip, foot});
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
                          options_.ground.heightAbove(Vec2<double>(k.origin.col(f))) > 1e-9});
    // Feet in the air and the keep-out boxes (simulator_terrain.cpp).
    if (!options_.ground.terrain.keep_out.empty())
      for (int foot = 0; foot < static_cast<int>(model_.feet.size()); ++foot)
        if (!constraints_.inStance(foot))
          watches_.push_back({EventKind::GroundCollision, foot, true, BodyAxis::Z, -1, true});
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
  DofVector<double> q = x.head(n_);
  const DofVector<double> qd_minus = x.segment(n_, n_);
  if (const std::string riser = riserHit(foot, x); !riser.empty()) {
    // The foot's height above the terrain jumped at a riser, not down to a top (terrain).
    result_.events.push_back({EventKind::GroundCollision, t, foot, riser});
    fail(SimulationStatus::Collided,
         "foot '" + model_.feet[foot].name + "' " + riser + " at t = " + std::to_string(t) + " s");
    return false;
  }
  result_.events.push_back({EventKind::TouchDown, t, foot, ""});
  // Other feet approaching the ground and on it (or, within the event tolerance, below it) or
  // reaching it within kSameImpactWindow land in the same impact: a symmetric landing puts two
  // feet down at once. The ones still above it are moved onto it first.
  const std::vector<std::pair<int, double>> joined =
      feetLandingWith(model_, options_.ground, stance, q, qd_minus);
  for (const auto& [other, height] : joined) {
    stance.push_back(other);
    std::ostringstream detail;
    detail << "together with foot '" << model_.feet[foot].name << "'";
    if (height > 1e-9) detail << ", moved " << height << " m onto the ground";
    result_.events.push_back({EventKind::TouchDown, t, other, detail.str()});
  }
  if (placeOnGround(model_, options_.ground, stance, joined, q)) x.head(n_) = q;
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
      const double mu = options_.ground.muAt(footX(stance[k], x));
      const bool checks_cone = std::isfinite(mu) && !model_.feet[stance[k]].rail;
      if (puller < 0 && checks_cone && std::abs(options_.ground.tangent().dot(xi)) > mu * normal) {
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

}  // namespace jumpopt::sim::internal
