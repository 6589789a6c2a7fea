// The nonlinear terms of a contact sequence: each knot's dynamics with its phase's contacts, the
// trapezoidal defects inside each phase (its own Δt), the contacts' start (position, the
// touch-down impact), the feet's clearance in the air, and the torque tie-break.
#include "sequence_terms.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace jumpopt::trajopt::detail {

namespace {

/// M q̈ + C − B τ − Jᵀ d = 0 and J q̈ + J̇ q̇ = 0 with the phase's contacts (none in a flight:
/// the free floating-base dynamics). u = (q, q̇); w = (q̈, τ's variables, d): each torque column
/// is `weight` times a variable of actuator `actuator` (a coefficient of its polynomial).
class KnotDynamics final : public TermOf<KnotDynamics> {
 public:
  struct TorqueColumn {
    int coordinate = 0;  ///< q index of the actuator's joint
    double weight = 1.0;
  };
  KnotDynamics(TermShape shape, const ConstraintSet& contacts, std::vector<TorqueColumn> torque)
      : TermOf(std::move(shape)), contacts_(&contacts), torque_(std::move(torque)) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* G) const {
    const ModelTpl<S>& model = e.model();
    const int n = model.dof();
    const int m = contacts_->size();
    const int columns = static_cast<int>(torque_.size());
    const int lin = linearCount();
    const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
    const DofVector<S> q = segment(u, 0, n);
    const DofVector<S> v = segment(u, n, n);
    const auto kin = forwardKinematics(model, q, v);
    DofMatrix<S> mass;
    DofVector<S> nonlinear;
    massMatrixAndNonlinearEffects(model, kin, mass, nonlinear);
    for (int i = 0; i < n; ++i) {
      f[i] = nonlinear[i];
      for (int j = 0; j < n; ++j) g(i, j) = mass(i, j);
    }
    for (int c = 0; c < columns; ++c) g(torque_[c].coordinate, n + c) = S(-torque_[c].weight);
    if (m == 0) return;
    const ConstraintMatrix<S> jac = constraintJacobian(model, kin, *contacts_);
    const ConstraintVector<S> bias = constraintBiasAcceleration(model, kin, *contacts_);
    for (int r = 0; r < m; ++r) {
      for (int i = 0; i < n; ++i) g(i, n + columns + r) = -jac(r, i);
      f[n + r] = bias[r];
      for (int j = 0; j < n; ++j) g(n + r, j) = jac(r, j);
    }
  }

 private:
  const ConstraintSet* contacts_;
  std::vector<TorqueColumn> torque_;
};

/// The trapezoid rule (eq. 14) inside a phase, h = T_p / (N_p − 1), for the coordinates
/// `coordinates`: q_{k+1} − q_k − h/2 (q̇_k + q̇_{k+1}) = 0, the same for q̇ with q̈. u = (T_p)
/// when free; w = (q_k, q_{k+1}, q̇_k, q̇_{k+1}, q̈_k, q̈_{k+1}) of those coordinates.
class PhaseDefect final : public TermOf<PhaseDefect> {
 public:
  PhaseDefect(TermShape shape, DurationInput duration, int knots, int coordinates)
      : TermOf(std::move(shape)), duration_(duration), knots_(knots), c_(coordinates) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* u, S* /*f*/, S* G) const {
    const int c = c_;
    const int lin = linearCount();
    const S half_step = duration_.at(u) * (0.5 / (knots_ - 1));
    const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
    for (int i = 0; i < c; ++i) {
      g(i, i) = S(-1.0);
      g(i, c + i) = S(1.0);
      g(i, 2 * c + i) = -half_step;
      g(i, 3 * c + i) = -half_step;
      g(c + i, 2 * c + i) = S(-1.0);
      g(c + i, 3 * c + i) = S(1.0);
      g(c + i, 4 * c + i) = -half_step;
      g(c + i, 5 * c + i) = -half_step;
    }
  }

 private:
  DurationInput duration_;
  int knots_ = 2, c_ = 0;
};

/// Where a contact starts: h_r(q) = target_r (+ the foot's x variable where `column` ≥ 0) for
/// the rows `rows` of `contacts`, and with `velocity` J q̇ = 0 for all its rows. u = (q[, q̇]);
/// w = the free feet's x.
class ContactStart final : public TermOf<ContactStart> {
 public:
  struct Row {
    int row = 0;          ///< of the ConstraintSet
    double target = 0.0;  ///< [m] or [rad]
    int column = -1;      ///< linear input of the row's free target, -1 none
    /// On a slope: the foot's z row is z − x tan β, with x its row `along` (-1: none).
    int along = -1;
    double tan_slope = 0.0;
  };
  ContactStart(TermShape shape, const ConstraintSet& contacts, std::vector<Row> rows, bool velocity)
      : TermOf(std::move(shape)),
        contacts_(&contacts),
        rows_(std::move(rows)),
        velocity_(velocity) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* G) const {
    const ModelTpl<S>& model = e.model();
    const int n = model.dof();
    const int lin = linearCount();
    const DofVector<S> q = segment(u, 0, n);
    const DofVector<S> v = velocity_ ? segment(u, n, n) : DofVector<S>(DofVector<S>::Zero(n));
    const auto kin = forwardKinematics(model, q, v);
    const ConstraintVector<S> h = constraintValues(model, kin, *contacts_);
    const int count = static_cast<int>(rows_.size());
    for (int p = 0; p < count; ++p) {
      f[p] = h[rows_[p].row] - rows_[p].target;
      if (rows_[p].along >= 0) f[p] -= rows_[p].tan_slope * h[rows_[p].along];
      if (rows_[p].column >= 0) G[p * lin + rows_[p].column] = S(-1.0);
    }
    if (!velocity_) return;
    const ConstraintVector<S> hd = constraintJacobian(model, kin, *contacts_) * v;
    for (int r = 0; r < contacts_->size(); ++r) f[count + r] = hd[r];
  }

 private:
  const ConstraintSet* contacts_;
  std::vector<Row> rows_;
  bool velocity_ = false;
};

/// The plastic touch-down impact (eq. 35) into the later phase's contacts: M(q⁺) (q̇⁺ − q̇⁻) −
/// J(q⁺)ᵀ ξ = 0 and J(q⁺) q̇⁺ = 0. u = (q⁺); w = (q̇⁺, q̇⁻, ξ).
class TouchDownImpact final : public TermOf<TouchDownImpact> {
 public:
  TouchDownImpact(TermShape shape, const ConstraintSet& contacts)
      : TermOf(std::move(shape)), contacts_(&contacts) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* /*f*/, S* G) const {
    const ModelTpl<S>& model = e.model();
    const int n = model.dof();
    const int m = contacts_->size();
    const int lin = linearCount();
    const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
    const DofVector<S> q = segment(u, 0, n);
    const auto kin = forwardKinematics(model, q, DofVector<S>(DofVector<S>::Zero(n)));
    const DofMatrix<S> mass = massMatrix(model, kin);
    const ConstraintMatrix<S> jac = constraintJacobian(model, kin, *contacts_);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        g(i, j) = mass(i, j);
        g(i, n + j) = -mass(i, j);
      }
      for (int r = 0; r < m; ++r) g(i, 2 * n + r) = -jac(r, i);
    }
    for (int r = 0; r < m; ++r)
      for (int j = 0; j < n; ++j) g(n + r, j) = jac(r, j);
  }

 private:
  const ConstraintSet* contacts_;
};

/// The heights of feet in the air above the base ground's plane, z_foot − x_foot tan β ≥ 0 (steps:
/// ObstacleClearance). u = (q).
class FootClearance final : public TermOf<FootClearance> {
 public:
  FootClearance(TermShape shape, std::vector<int> feet, double tan_slope)
      : TermOf(std::move(shape)), feet_(std::move(feet)), tan_slope_(tan_slope) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* /*G*/) const {
    const ModelTpl<S>& model = e.model();
    const auto kin = knotPositionKinematics(model, u);
    for (std::size_t i = 0; i < feet_.size(); ++i) {
      const Vec2<S> p = pointPosition(kin, footPoint(model, feet_[i]));
      f[i] = p.y() - tan_slope_ * p.x();  // above the base ground's plane z = x tan β
    }
  }

 private:
  std::vector<int> feet_;
  double tan_slope_ = 0.0;
};

/// ε c², one torque variable (a coefficient, or a knot's value), into the objective. u = (c).
class TorqueSquare final : public TermOf<TorqueSquare> {
 public:
  TorqueSquare(TermShape shape, double weight) : TermOf(std::move(shape)), weight_(weight) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* u, S* f, S* /*G*/) const {
    f[0] = weight_ * u[0] * u[0];
  }

 private:
  double weight_ = 0.0;
};

std::string at(const char* what, int k) {
  return std::string(what) + "[" + std::to_string(k) + "].";
}

void appendState(const SequenceLayout& layout, int k, int (SequenceLayout::*part)(int, int) const,
                 std::vector<int>& out) {
  for (int i = 0; i < layout.dof(); ++i) out.push_back((layout.*part)(k, i));
}

}  // namespace

void addSequenceDynamics(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  const Model& model = task.model;
  const std::vector<std::string> coordinates = model.coordinateNames();
  // At every knot, and with Hermite–Simpson at every interval's midpoint too.
  for (const SequencePoint p : layout.points()) {
    const ConstraintSet& contacts = layout.contacts(layout.phaseOf(p));
    const std::string dynamics = "dynamics[" + SequenceLayout::label(p) + "].";
    const std::string acceleration = "acceleration[" + SequenceLayout::label(p) + "].";
    TermShape shape;
    for (const std::string& c : coordinates) shape.rows.push_back(out.rows.add(dynamics + c, 0, 0));
    for (const ConstraintRow& row : contacts.rows())
      shape.rows.push_back(out.rows.add(acceleration + row.label(model), 0, 0));
    for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.qAt(p, i));
    for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.qdAt(p, i));
    for (int i = 0; i < layout.dof(); ++i) shape.linear.push_back(layout.qddAt(p, i));
    std::vector<KnotDynamics::TorqueColumn> torque;
    for (int a = 0; a < layout.actuators(); ++a)
      for (const auto& [variable, weight] : layout.torqueAt(p, a)) {
        shape.linear.push_back(variable);
        torque.push_back({model.joints[model.actuatedJoints()[a]].index, weight});
      }
    for (int r = 0; r < contacts.size(); ++r) shape.linear.push_back(layout.forceAt(p, r));
    out.terms.push_back(std::make_unique<KnotDynamics>(std::move(shape), contacts, torque));
  }
}

namespace {

/// Whether phase p's intervals are written for the CoM (addFlightCentreOfMass): a flight with
/// nothing holding the robot (no guide) and the body's x and z free.
bool ballisticFlight(const JumpTask& task, const SequenceLayout& layout, int p) {
  const Model& model = task.model;
  return task.phases[p].isFlight() && layout.contacts(p).size() == 0 &&
         model.bodyIndex(BodyAxis::X) >= 0 && model.bodyIndex(BodyAxis::Z) >= 0;
}

void addInterval(const JumpTask& task, const SequenceLayout& layout, int p, int k,
                 SequenceTerms& out) {
  const std::vector<std::string> names = task.model.coordinateNames();
  const ContactPhase& phase = task.phases[p];
  DurationInput duration;
  duration.held = phase.duration.initial;
  const std::vector<int> coordinates = defectCoordinates(task, layout, p);
  TermShape shape;
  for (int i : coordinates) shape.rows.push_back(out.rows.add(at("defect_q", k) + names[i], 0, 0));
  for (int i : coordinates) shape.rows.push_back(out.rows.add(at("defect_qd", k) + names[i], 0, 0));
  if (layout.duration(p) >= 0) {
    duration.input = 0;
    shape.nonlinear.push_back(layout.duration(p));
  }
  for (int knot : {k, k + 1})
    for (int i : coordinates) shape.linear.push_back(layout.q(knot, i));
  for (int knot : {k, k + 1})
    for (int i : coordinates) shape.linear.push_back(layout.qd(knot, i));
  for (int knot : {k, k + 1})
    for (int i : coordinates) shape.linear.push_back(layout.qdd(knot, i));
  out.terms.push_back(std::make_unique<PhaseDefect>(std::move(shape), duration, phase.knots,
                                                    static_cast<int>(coordinates.size())));
}

}  // namespace

std::vector<int> defectCoordinates(const JumpTask& task, const SequenceLayout& layout, int p) {
  const Model& model = task.model;
  const bool ballistic = ballisticFlight(task, layout, p);
  std::vector<int> coordinates;
  for (int i = 0; i < layout.dof(); ++i)
    if (!ballistic || (i != model.bodyIndex(BodyAxis::X) && i != model.bodyIndex(BodyAxis::Z)))
      coordinates.push_back(i);
  return coordinates;
}

void addSequenceDefects(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  const PhaseKnots& knots = layout.knots();
  for (int p = 0; p < knots.phaseCount(); ++p) {
    for (int k = knots.firstKnot(p); k < knots.lastKnot(p); ++k)
      if (layout.hasMidpoints())
        addHermiteSimpsonInterval(task, layout, p, k, out);  // sequence_midpoints.cpp
      else
        addInterval(task, layout, p, k, out);
    // The body's x and z defects replaced by the CoM's, per knot (sequence_flight.cpp).
    if (ballisticFlight(task, layout, p)) addFlightCentreOfMass(task, layout, p, out);
  }
}

namespace {

/// A foot's z row on a sloped surface: z − x tan β = target, x the foot's own x row.
void onSurfacePlane(const ConstraintSet& contacts, int z_row, double tan_slope,
                    ContactStart::Row& entry) {
  if (tan_slope == 0.0) return;
  const int foot = contacts.rows()[z_row].foot;
  for (int r = 0; r < contacts.size(); ++r)
    if (contacts.rows()[r].kind == ConstraintRow::Kind::FootContact &&
        contacts.rows()[r].foot == foot && contacts.rows()[r].axis == BodyAxis::X) {
      entry.along = r;
      entry.tan_slope = tan_slope;
    }
}

/// The first knot's contacts: every row at its place (the feet at task.foot_x on the ground, the
/// guides at their values) and at rest along them, J q̇ = 0.
void addFirstContacts(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  const Model& model = task.model;
  const ConstraintSet& contacts = layout.contacts(0);
  TermShape shape;
  std::vector<ContactStart::Row> rows;
  for (int r = 0; r < contacts.size(); ++r) {
    const ConstraintRow& row = contacts.rows()[r];
    ContactStart::Row entry{r, 0.0, -1};
    if (row.kind == ConstraintRow::Kind::BodyGuide) {
      entry.target = model.body.coordinates[static_cast<int>(row.axis)].value;
    } else if (row.kind == ConstraintRow::Kind::FootContact && row.axis == BodyAxis::Z) {
      entry.target = footSurfaceHeight(task, 0, row.foot);  // on its surface (terrain)
      onSurfacePlane(contacts, r, std::tan(footSurfaceSlope(task, 0, row.foot)), entry);
    } else if (row.axis == BodyAxis::X) {
      const auto s = std::find(task.stance_feet.begin(), task.stance_feet.end(), row.foot) -
                     task.stance_feet.begin();
      entry.target = task.foot_x[s].initial;
      if (layout.footX(static_cast<int>(s)) >= 0) {
        entry.target = 0.0;
        entry.column = static_cast<int>(shape.linear.size());
        shape.linear.push_back(layout.footX(static_cast<int>(s)));
      }
    }
    rows.push_back(entry);
    shape.rows.push_back(out.rows.add("position[0]." + row.label(model), 0, 0));
  }
  for (int r = 0; r < contacts.size(); ++r)
    shape.rows.push_back(out.rows.add("velocity[0]." + contacts.rows()[r].label(model), 0, 0));
  appendState(layout, 0, &SequenceLayout::q, shape.nonlinear);
  appendState(layout, 0, &SequenceLayout::qd, shape.nonlinear);
  out.terms.push_back(std::make_unique<ContactStart>(std::move(shape), contacts, rows, true));
}

/// A touch-down: the arriving feet on the ground (z = 0; x where the plan lands them), and the
/// impact into the later phase's contacts.
void addTouchDown(const JumpTask& task, const SequenceLayout& layout, const PhaseBoundary& b,
                  int index, SequenceTerms& out) {
  const Model& model = task.model;
  const int after = b.before + 1;
  const ConstraintSet& contacts = layout.contacts(after);
  const int k_minus = layout.knots().lastKnot(b.before);
  const int k_plus = layout.knots().firstKnot(after);
  TermShape height;
  std::vector<ContactStart::Row> rows;
  for (int r = 0; r < contacts.size(); ++r) {
    const ConstraintRow& row = contacts.rows()[r];
    const bool arriving =
        std::find(b.touch_down.begin(), b.touch_down.end(), row.foot) != b.touch_down.end();
    if (row.kind != ConstraintRow::Kind::FootContact || row.axis != BodyAxis::Z || !arriving)
      continue;
    ContactStart::Row entry{r, footSurfaceHeight(task, after, row.foot), -1};  // on its surface
    onSurfacePlane(contacts, r, std::tan(footSurfaceSlope(task, after, row.foot)), entry);
    rows.push_back(entry);
    height.rows.push_back(out.rows.add(at("touchdown", k_plus) + row.label(model), 0, 0));
  }
  appendState(layout, k_plus, &SequenceLayout::q, height.nonlinear);
  out.terms.push_back(std::make_unique<ContactStart>(std::move(height), contacts, rows, false));
  TermShape impact;
  for (const std::string& c : model.coordinateNames())
    impact.rows.push_back(out.rows.add(at("impact", k_plus) + c, 0, 0));
  for (const ConstraintRow& row : contacts.rows())
    impact.rows.push_back(out.rows.add(at("impact_velocity", k_plus) + row.label(model), 0, 0));
  appendState(layout, k_plus, &SequenceLayout::q, impact.nonlinear);
  appendState(layout, k_plus, &SequenceLayout::qd, impact.linear);
  appendState(layout, k_minus, &SequenceLayout::qd, impact.linear);
  for (int r = 0; r < contacts.size(); ++r) impact.linear.push_back(layout.impulse(index, r));
  out.terms.push_back(std::make_unique<TouchDownImpact>(std::move(impact), contacts));
}

}  // namespace

void addSequenceContactStarts(const JumpTask& task, const SequenceLayout& layout,
                              SequenceTerms& out) {
  addFirstContacts(task, layout, out);
  const auto& boundaries = layout.boundaries();
  for (std::size_t b = 0; b < boundaries.size(); ++b)
    if (!boundaries[b].touch_down.empty())
      addTouchDown(task, layout, boundaries[b], static_cast<int>(b), out);
}

namespace {

bool hasContact(const ContactPhase& phase, int foot) {
  return std::find(phase.contacts.begin(), phase.contacts.end(), foot) != phase.contacts.end();
}

/// Whether knot k is a boundary knot at which `foot`, in the air in k's phase, is on the ground
/// by other rows: the first knot after it lifts off (q is the stance's last knot, whose foot the
/// stance rows hold down) or the last knot before it touches down (q is the touch-down knot's,
/// whose row puts the foot on the ground). A clearance row there is active and linearly
/// dependent on those rows, so neither multiplier is unique: on the biped over the keep-out box
/// IPOPT's dual infeasibility stalled at 1e3-1e5 with pairs of nearly opposite multipliers of
/// 1e5 (JumpTask::flight_boundary_clearance).
bool footOnTheGroundByOtherRows(const JumpTask& task, const PhaseKnots& knots, int k, int foot) {
  const int p = knots.phaseOf(k);
  const bool lifted_off = p > 0 && k == knots.firstKnot(p) && hasContact(task.phases[p - 1], foot);
  const bool touches_down =
      p + 1 < knots.phaseCount() && k == knots.lastKnot(p) && hasContact(task.phases[p + 1], foot);
  return lifted_off || touches_down;
}

}  // namespace

void addSequenceClearance(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  const Model& model = task.model;
  for (const SequencePoint p : layout.points()) {  // with Hermite–Simpson the midpoints too
    const ContactPhase& phase = task.phases[layout.phaseOf(p)];
    std::vector<int> airborne;
    TermShape shape;
    for (int foot = 0; foot < static_cast<int>(model.feet.size()); ++foot) {
      if (hasContact(phase, foot)) continue;
      if (!task.flight_boundary_clearance && !p.midpoint &&
          footOnTheGroundByOtherRows(task, layout.knots(), p.k, foot))
        continue;
      airborne.push_back(foot);
      shape.rows.push_back(
          out.rows.add("clearance[" + SequenceLayout::label(p) + "]." + model.feet[foot].name, 0.0,
                       kInfinity));
    }
    if (airborne.empty()) continue;
    for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.qAt(p, i));
    out.terms.push_back(std::make_unique<FootClearance>(std::move(shape), std::move(airborne),
                                                        std::tan(task.slope)));
  }
}

void addSequenceTorqueRegularization(const JumpTask& task, const SequenceLayout& layout,
                                     SequenceTerms& out) {
  if (task.torque_regularization == 0.0) return;
  for (int variable : layout.torqueVariables()) {
    TermShape shape;
    shape.rows = {kObjectiveRow};
    shape.nonlinear = {variable};
    out.terms.push_back(
        std::make_unique<TorqueSquare>(std::move(shape), task.torque_regularization));
  }
}

}  // namespace jumpopt::trajopt::detail
