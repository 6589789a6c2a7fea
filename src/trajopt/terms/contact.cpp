// The contact family: at every path point the unilateral normal force and the friction cone
// (eq. 20) of each stance foot, and at take-off the contact force the flight does not keep
// (eq. 21). Linear rows in the force variables.
#include <cmath>
#include <string>

#include "families.hpp"
#include "linear_rows.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// The constraint rows of a foot's x and z contact.
struct FootRows {
  int x = -1, z = -1;
};

FootRows footRows(const ConstraintSet& constraints, int foot) {
  FootRows out;
  const auto& rows = constraints.rows();
  for (int r = 0; r < constraints.size(); ++r)
    if (rows[r].kind == ConstraintRow::Kind::FootContact && rows[r].foot == foot)
      (rows[r].axis == BodyAxis::X ? out.x : out.z) = r;
  return out;
}

void addFootRows(TermAssembly& assembly, PathPoint point, int foot, LinearRowsBuilder& builder) {
  const JumpTask& task = assembly.task();
  const Model& model = task.model;
  const Layout& layout = assembly.layout();
  const bool take_off = !point.midpoint && point.k == layout.knots() - 1;
  const FootRows rows = footRows(assembly.constraints(), foot);
  const std::string at = TermAssembly::pointLabel(point) + "." + model.feet[foot].name;
  const bool on_rail = model.feet[foot].rail.has_value();
  // Normal and tangential force on the inclined ground (eq. 20); a foot on a rail has only its
  // normal force limited (the rail takes the tangential one).
  const Combination dx = layout.forceAt(point, rows.x);
  const Combination dz = layout.forceAt(point, rows.z);
  const double sb = on_rail ? 0.0 : std::sin(task.slope);
  const double cb = on_rail ? 1.0 : std::cos(task.slope);
  const Combination normal = plus(scaled(dx, -sb), scaled(dz, cb));
  const Combination tangent = plus(scaled(dx, cb), scaled(dz, sb));
  // Per-knot forces get the take-off's zero force as a bound instead (variable_bounds.cpp).
  const bool at_take_off_bound = take_off && layout.forcePerKnot();
  if (!at_take_off_bound) builder.add(assembly.addRow("normal_force" + at, 0.0, kInfinity), normal);
  if (!on_rail && std::isfinite(task.friction_mu) && !at_take_off_bound) {
    // The cone holds at the knots only, and an optimum sits on its edge: the margin keeps the
    // force between knots (and in the simulator, which checks it continuously) inside.
    const double mu = task.friction_mu * (1.0 - task.friction_margin);
    builder.add(assembly.addRow("friction+" + at, -kInfinity, 0.0),
                plus(tangent, scaled(normal, -mu)));
    builder.add(assembly.addRow("friction-" + at, -kInfinity, 0.0),
                plus(scaled(tangent, -1.0), scaled(normal, -mu)));
  }
  if (take_off && !layout.forcePerKnot()) {  // eq. (21) on the force polynomial
    for (int r : {rows.x, rows.z}) {
      const auto& row = assembly.constraints().rows()[r];
      const bool rail_keeps = on_rail && model.feet[foot].rail->held == row.axis;
      if (!rail_keeps)
        builder.add(assembly.addRow("takeoff_force[" + assembly.rowLabels()[r] + "]", 0.0, 0.0),
                    layout.forceAt(point.k, r));
    }
  }
}

}  // namespace

void addContactTerms(TermAssembly& assembly) {
  for (const PathPoint& point : assembly.layout().pathPoints()) {
    LinearRowsBuilder builder;
    for (int foot : assembly.task().stance_feet) addFootRows(assembly, point, foot, builder);
    if (!builder.empty()) assembly.add(builder.finish());
  }
}

}  // namespace jumpopt::trajopt::detail
