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

void addContactForces(const JumpTask& task, const SequenceLayout& layout, LinearRowsBuilder& rows,
                      RowTable& table) {
  const Model& model = task.model;
  for (int k = 0; k < layout.knots().totalKnots(); ++k) {
    const ConstraintSet& contacts = layout.contactsAt(k);
    for (int foot : contacts.stanceFeet()) {
      if (liftsOffAt(layout, k, foot)) continue;
      // The cone of the surface the foot stands on (sequence_terrain.cpp).
      const double surface_mu = footFriction(task, layout.knots().phaseOf(k), foot);
      const double mu = surface_mu * (1.0 - task.friction_margin);
      int rx = -1, rz = -1;
      for (int r = 0; r < contacts.size(); ++r)
        if (contacts.rows()[r].kind == ConstraintRow::Kind::FootContact &&
            contacts.rows()[r].foot == foot)
          (contacts.rows()[r].axis == BodyAxis::X ? rx : rz) = r;
      const std::string at = "[" + std::to_string(k) + "]." + model.feet[foot].name;
      const int dx = layout.force(k, rx), dz = layout.force(k, rz);
      // Normal and tangential force on the surface's plane (eq. 20 with β; a step's top is flat).
      const double beta = footSurfaceSlope(task, layout.knots().phaseOf(k), foot);
      const double sb = std::sin(beta), cb = std::cos(beta);
      const Combination normal{{dx, -sb}, {dz, cb}};
      const Combination tangent{{dx, cb}, {dz, sb}};
      rows.add(table.add("normal_force" + at, 0.0, kInfinity), normal);
      if (!std::isfinite(surface_mu)) continue;
      rows.add(table.add("friction+" + at, -kInfinity, 0.0), plus(tangent, scaled(normal, -mu)));
      rows.add(table.add("friction-" + at, -kInfinity, 0.0),
               plus(scaled(tangent, -1.0), scaled(normal, -mu)));
    }
  }
}

/// |τ| ≤ γ τ_max and |τ ± γ b θ̇| ≤ b ω_max with b = γ τ_max / (ω_max − ω_c) at every knot.
void addMotors(const JumpTask& task, const SequenceLayout& layout, LinearRowsBuilder& rows,
               RowTable& table) {
  const Model& model = task.model;
  for (int k = 0; k < layout.knots().totalKnots(); ++k)
    for (int a = 0; a < layout.actuators(); ++a) {
      const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
      const Motor& motor = *joint.motor;
      const std::string at = "[" + std::to_string(k) + "]." + joint.name;
      const Combination tau = layout.torqueAt(k, a);
      const double peak = motor.gear_ratio * motor.tau_max;
      rows.add(table.add("motor_torque" + at, -peak, peak), tau);
      if (!(motor.omega_max > motor.omega_c)) continue;
      const double b = peak / (motor.omega_max - motor.omega_c);
      const double limit = b * motor.omega_max;
      const Combination speed{{layout.qd(k, joint.index), motor.gear_ratio * b}};
      rows.add(table.add("motor_speed+" + at, -limit, limit), plus(tau, speed));
      const bool mirrored =
          task.motor_envelope == MotorEnvelope::Paper || motor.braking == MotorBraking::Mirrored;
      if (mirrored)
        rows.add(table.add("motor_speed-" + at, -limit, limit), plus(tau, scaled(speed, -1.0)));
    }
}

}  // namespace

void addSequenceLinearRows(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  LinearRowsBuilder rows;
  addContinuity(task, layout, rows, out.rows);
  addContactForces(task, layout, rows, out.rows);
  addMotors(task, layout, rows, out.rows);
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
  addSequenceClearance(task, layout, out);
  addSequenceLinearRows(task, layout, out);
  addSequenceGoals(task, layout, out);
  addSequenceTorqueRegularization(task, layout, out);
  addSequenceTerrain(task, layout, out);
  return out;
}

}  // namespace jumpopt::trajopt::detail
