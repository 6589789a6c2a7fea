// The linear rows of a contact sequence: q (and without a touch-down q̇) continuous across each
// boundary, each stance foot's unilateral force and friction cone (eq. 20, in its surface's frame), the
// motor polyhedron (eq. 17), and the distance objective.
#include <algorithm>
#include <cmath>
#include <string>

#include "../terms/linear_rows.hpp"
#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

namespace {

void addContinuity(const JumpTask& task, const SequenceLayout& layout, LinearRowsBuilder& rows,
                   RowTable& table) {
  const std::vector<std::string> coordinates = task.model.coordinateNames();
  const auto& boundaries = layout.boundaries();
  for (std::size_t b = 0; b < boundaries.size(); ++b) {
    const int before = layout.knots().lastKnot(boundaries[b].before);
    const int after = layout.knots().firstKnot(boundaries[b].before + 1);
    const std::string at = "[" + std::to_string(b) + "].";
    for (int i = 0; i < layout.dof(); ++i)
      rows.add(table.add("continuity_q" + at + coordinates[i], 0, 0),
               {{layout.q(after, i), 1.0}, {layout.q(before, i), -1.0}});
    if (!boundaries[b].velocityContinuous()) continue;  // the impact's rows instead
    for (int i = 0; i < layout.dof(); ++i)
      rows.add(table.add("continuity_qd" + at + coordinates[i], 0, 0),
               {{layout.qd(after, i), 1.0}, {layout.qd(before, i), -1.0}});
  }
}

/// Whether foot leaves the ground at the end of knot k's phase and k is that phase's last knot:
/// its force is zero there (a bound, sequence_problem.cpp), so its cone rows would be empty.
bool liftsOffAt(const SequenceLayout& layout, int k, int foot) {
  const int phase = layout.knots().phaseOf(k);
  if (k != layout.knots().lastKnot(phase) || phase + 1 >= layout.knots().phaseCount()) return false;
  const auto& leaving = layout.boundaries()[phase].lift_off;
  return std::find(leaving.begin(), leaving.end(), foot) != leaving.end();
}

/// The friction margin of foot's cone at knot k: the lift-off margin at the last loaded knot
/// before the foot lifts off (JumpTask::lift_off_friction_margin), else the plain one.
double coneMargin(const JumpTask& task, const SequenceLayout& layout, int k, int foot) {
  const bool before_lift_off = k + 1 < layout.knots().totalKnots() &&
                               layout.knots().phaseOf(k + 1) == layout.knots().phaseOf(k) &&
                               liftsOffAt(layout, k + 1, foot);
  return before_lift_off ? std::max(task.friction_margin, task.lift_off_friction_margin)
                         : task.friction_margin;
}

/// At every knot and (Hermite–Simpson) midpoint; a midpoint takes the margin of the knot that
/// starts its interval (the lift-off margin in the last loaded interval).
void addContactForces(const JumpTask& task, const SequenceLayout& layout, LinearRowsBuilder& rows,
                      RowTable& table) {
  const Model& model = task.model;
  for (const SequencePoint p : layout.points()) {
    const int k = p.k;
    const ConstraintSet& contacts = layout.contacts(layout.phaseOf(p));
    for (int foot : contacts.stanceFeet()) {
      if (!p.midpoint && liftsOffAt(layout, k, foot)) continue;
      // The cone of the surface the foot stands on (sequence_terrain.cpp).
      const double surface_mu = footFriction(task, layout.phaseOf(p), foot);
      const double mu = surface_mu * (1.0 - coneMargin(task, layout, k, foot));
      int rx = -1, rz = -1;
      for (int r = 0; r < contacts.size(); ++r)
        if (contacts.rows()[r].kind == ConstraintRow::Kind::FootContact &&
            contacts.rows()[r].foot == foot)
          (contacts.rows()[r].axis == BodyAxis::X ? rx : rz) = r;
      const std::string at = "[" + SequenceLayout::label(p) + "]." + model.feet[foot].name;
      const int dx = layout.forceAt(p, rx), dz = layout.forceAt(p, rz);
      // Normal and tangential force on the surface's plane (eq. 20 with β; a step's top is flat).
      const double beta = footSurfaceSlope(task, layout.knots().phaseOf(k), foot);
      const double sb = std::sin(beta), cb = std::cos(beta);
      const Combination normal{{dx, -sb}, {dz, cb}};
      const Combination tangent{{dx, cb}, {dz, sb}};
      rows.add(table.add("normal_force" + at, task.min_normal_force, kInfinity), normal);
      if (!std::isfinite(surface_mu)) continue;
      rows.add(table.add("friction+" + at, -kInfinity, 0.0), plus(tangent, scaled(normal, -mu)));
      rows.add(table.add("friction-" + at, -kInfinity, 0.0),
               plus(scaled(tangent, -1.0), scaled(normal, -mu)));
    }
  }
}

/// The share of the motor polyhedron kept free at knot k: its phase's torque margin, and at the
/// last knot of a final stance the holding torque's (JumpTask::final_torque_margin).
double motorMargin(const JumpTask& task, const SequenceLayout& layout, int k) {
  const int phase = layout.knots().phaseOf(k);
  double margin = task.phases[phase].torque_margin;
  const bool holding = k + 1 == layout.knots().totalKnots() && !task.phases[phase].isFlight();
  if (holding) margin = std::max(margin, task.final_torque_margin);
  return margin;
}

/// |τ| ≤ γ τ_max and |τ ± γ b θ̇| ≤ b ω_max with b = γ τ_max / (ω_max − ω_c) at every knot
/// (and Hermite–Simpson midpoint),
/// their bounds shrunk by the knot's margin (the slope b stays: the same speed-torque line).
void addMotors(const JumpTask& task, const SequenceLayout& layout, LinearRowsBuilder& rows,
               RowTable& table) {
  const Model& model = task.model;
  for (const SequencePoint p : layout.points())  // a midpoint: its interval's first knot's margin
    for (int a = 0; a < layout.actuators(); ++a) {
      const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
      const Motor& motor = *joint.motor;
      const std::string at = "[" + SequenceLayout::label(p) + "]." + joint.name;
      const Combination tau = layout.torqueAt(p, a);
      const double peak = motor.gear_ratio * motor.tau_max;
      const double share = 1.0 - motorMargin(task, layout, p.k);
      // At a midpoint |τ_m| ≤ peak follows from its knots' rows (τ_m is their mean), and where
      // both knots saturate it would be active too, a linear combination of theirs: no row.
      if (!p.midpoint) rows.add(table.add("motor_torque" + at, -share * peak, share * peak), tau);
      if (!(motor.omega_max > motor.omega_c)) continue;
      const double b = peak / (motor.omega_max - motor.omega_c);
      const double limit = share * b * motor.omega_max;
      const Combination speed{{layout.qdAt(p, joint.index), motor.gear_ratio * b}};
      rows.add(table.add("motor_speed+" + at, -limit, limit), plus(tau, speed));
      const bool mirrored =
          task.motor_envelope == MotorEnvelope::Paper || motor.braking == MotorBraking::Mirrored;
      if (mirrored)
        rows.add(table.add("motor_speed-" + at, -limit, limit), plus(tau, scaled(speed, -1.0)));
    }
}

/// The touch-down's impulse ξ in the cone of each foot in contact after it, |ξ_t| ≤ μ (1 − m) ξ_n,
/// as the simulator checks it (an impact that needs more friction slips at touch-down); t and n
/// on the foot's surface (the task's slope β on the base ground, a step's top flat).
void addImpactCones(const JumpTask& task, const SequenceLayout& layout, LinearRowsBuilder& rows,
                    RowTable& table) {
  const Model& model = task.model;
  const auto& boundaries = layout.boundaries();
  for (std::size_t b = 0; b < boundaries.size(); ++b) {
    if (boundaries[b].touch_down.empty()) continue;
    const int after = boundaries[b].before + 1;
    const auto& contact_rows = layout.contacts(after).rows();
    for (int foot : layout.contacts(after).stanceFeet()) {
      const double surface_mu = footFriction(task, after, foot);
      if (!std::isfinite(surface_mu)) continue;
      const double mu = surface_mu * (1.0 - task.friction_margin);
      int rx = -1, rz = -1;
      for (int r = 0; r < static_cast<int>(contact_rows.size()); ++r)
        if (contact_rows[r].kind == ConstraintRow::Kind::FootContact &&
            contact_rows[r].foot == foot)
          (contact_rows[r].axis == BodyAxis::X ? rx : rz) = r;
      const int ix = layout.impulse(static_cast<int>(b), rx);
      const int iz = layout.impulse(static_cast<int>(b), rz);
      const double beta = footSurface(task, after, foot) == kBaseGround ? task.slope : 0.0;
      const double sb = std::sin(beta), cb = std::cos(beta);
      const Combination normal{{ix, -sb}, {iz, cb}};
      const Combination tangent{{ix, cb}, {iz, sb}};
      const std::string at = "[" + std::to_string(b) + "]." + model.feet[foot].name;
      rows.add(table.add("impact_friction+" + at, -kInfinity, 0.0),
               plus(tangent, scaled(normal, -mu)));
      rows.add(table.add("impact_friction-" + at, -kInfinity, 0.0),
               plus(scaled(tangent, -1.0), scaled(normal, -mu)));
    }
  }
}

/// τ after each lift-off and touch-down = τ before it (JumpTask::continuous_torque).
void addTorqueContinuity(const JumpTask& task, const SequenceLayout& layout,
                         LinearRowsBuilder& rows, RowTable& table) {
  const Model& model = task.model;
  const auto& boundaries = layout.boundaries();
  for (std::size_t b = 0; b < boundaries.size(); ++b) {
    const int before = layout.knots().lastKnot(boundaries[b].before);
    const int after = layout.knots().firstKnot(boundaries[b].before + 1);
    for (int a = 0; a < layout.actuators(); ++a)
      rows.add(table.add("torque_continuity[" + std::to_string(b) + "]." +
                             model.joints[model.actuatedJoints()[a]].name,
                         0, 0),
               plus(layout.torqueAt(after, a), scaled(layout.torqueAt(before, a), -1.0)));
  }
}

}  // namespace

void addSequenceLinearRows(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  LinearRowsBuilder rows;
  addContinuity(task, layout, rows, out.rows);
  addContactForces(task, layout, rows, out.rows);
  addMotors(task, layout, rows, out.rows);
  addImpactCones(task, layout, rows, out.rows);
  if (task.continuous_torque) addTorqueContinuity(task, layout, rows, out.rows);
  // The distance: the body's x at the last knot, to be maximized.
  if (task.objective.distance != 0.0) {
    const int last = layout.knots().totalKnots() - 1;
    rows.add(kObjectiveRow,
             {{layout.q(last, task.model.bodyIndex(BodyAxis::X)), -task.objective.distance}});
  }
  if (!rows.empty()) out.terms.push_back(rows.finish());
}

SequenceTerms sequenceTerms(const JumpTask& task, const SequenceLayout& layout) {
  SequenceTerms out;
  addSequenceDynamics(task, layout, out);
  addSequenceDefects(task, layout, out);
  addSequenceContactStarts(task, layout, out);
  addTouchDownSpeeds(task, layout, out);
  addSequenceClearance(task, layout, out);
  addSequenceLinearRows(task, layout, out);
  addSequenceGoals(task, layout, out);
  addSequenceTorqueRegularization(task, layout, out);
  addSequenceTerrain(task, layout, out);
  addJointClearance(task, layout, out);
  addFinalSupport(task, layout, out);
  return out;
}

}  // namespace jumpopt::trajopt::detail
