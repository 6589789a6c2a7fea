#include "jumpopt/trajopt/jump_problem.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>

#include "initial_guess.hpp"
#include "jumpopt/autodiff/jet_dynamics.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/sim/simulator.hpp"
#include "layout.hpp"
#include "terms.hpp"

namespace jumpopt::trajopt {

using detail::HessianEntry;
using detail::JacobianEntry;
using detail::kObjectiveRow;
using detail::Layout;
using detail::LinearRole;
using detail::Term;
using detail::TermConstants;
using detail::TermContext;
using detail::TermKind;

namespace {

/// Limits stored as ±1e9 in the model mean "none".
double boundOrInfinity(double value) {
  return std::abs(value) >= 1e8 ? std::copysign(kInfinity, value) : value;
}

/// The row and column blocks of one term's jets at a point: the row jets
/// f + G w and G itself.
template <class S>
struct TermJets {
  std::vector<S> inputs, rows, g;
};

template <class J>
void evaluateJets(const TermContext<J>& ctx, const Term& term, const Eigen::VectorXd& x,
                  TermJets<J>& out) {
  const int k = static_cast<int>(term.nonlinear.size());
  const int lin = static_cast<int>(term.linear.size());
  const int rows = static_cast<int>(term.rows.size());
  out.inputs.resize(k);
  for (int i = 0; i < k; ++i) out.inputs[i] = J::variable(x[term.nonlinear[i]], i, k);
  out.rows.assign(rows, J(0.0));
  out.g.assign(static_cast<std::size_t>(rows) * lin, J(0.0));
  detail::evaluateTerm(ctx, term, out.inputs.data(), out.rows.data(), out.g.data());
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < lin; ++j) {
      const J& coefficient = out.g[r * lin + j];
      if (coefficient.size() == 0 && coefficient.value() == 0.0) continue;
      out.rows[r] += coefficient * x[term.linear[j]];
    }
}

template <class J>
double jacobianValue(const Term& term, const TermJets<J>& jets, const JacobianEntry& e) {
  const int k = static_cast<int>(term.nonlinear.size());
  const int lin = static_cast<int>(term.linear.size());
  if (e.input < k) return jets.rows[e.local_row].gradient(e.input);
  return jets.g[e.local_row * lin + (e.input - k)].value();
}

template <class J>
double hessianValue(const Term& term, const TermJets<J>& jets, const HessianEntry& e) {
  const int lin = static_cast<int>(term.linear.size());
  if (!e.cross) return jets.rows[e.local_row].hessian(e.a, e.b);
  return e.factor * jets.g[e.local_row * lin + e.b].gradient(e.a);
}

/// Derivatives through one jet type (chosen by the largest number of directions of a term).
class DerivativeEngine {
 public:
  virtual ~DerivativeEngine() = default;
  /// Finds each term's structurally nonzero Jacobian and Hessian entries by evaluating at two
  /// points; fills Term::jacobian (slots = local candidate index for now) and Term::hessian.
  virtual void analyze(std::vector<Term>& terms, const Eigen::VectorXd& x1,
                       const Eigen::VectorXd& x2) const = 0;
  /// Jacobian values, objective gradient and the Hessian coefficients of every term at x.
  virtual void evaluate(const std::vector<Term>& terms, const Eigen::VectorXd& x,
                        Eigen::VectorXd& jacobian, Eigen::VectorXd& gradient,
                        std::vector<double>& hessian) const = 0;
};

template <class J>
class JetEngine final : public DerivativeEngine {
 public:
  JetEngine(const Model& model, const TermContext<double>& constants)
      : model_(model.cast<J>()), design_model_(model_) {
    static_cast<TermConstants&>(ctx_) = constants;
    ctx_.model = &model_;
    ctx_.design_model = &design_model_;
  }

  void analyze(std::vector<Term>& terms, const Eigen::VectorXd& x1,
               const Eigen::VectorXd& x2) const override {
    TermJets<J> a, b;
    for (Term& term : terms) {
      evaluateJets(ctx_, term, x1, a);
      evaluateJets(ctx_, term, x2, b);
      const int k = static_cast<int>(term.nonlinear.size());
      const int lin = static_cast<int>(term.linear.size());
      const int rows = static_cast<int>(term.rows.size());
      term.jacobian.clear();
      term.hessian.clear();
      for (int r = 0; r < rows; ++r) {
        for (int input = 0; input < k + lin; ++input) {
          const JacobianEntry e{-1, r, input};
          if (jacobianValue(term, a, e) != 0.0 || jacobianValue(term, b, e) != 0.0)
            term.jacobian.push_back(e);
        }
        for (int i = 0; i < k; ++i) {
          for (int j = 0; j <= i; ++j) {
            const HessianEntry e{-1, r, i, j, false, 1.0};
            if (hessianValue(term, a, e) != 0.0 || hessianValue(term, b, e) != 0.0)
              term.hessian.push_back(e);
          }
          for (int j = 0; j < lin; ++j) {
            const HessianEntry e{-1, r, i, j, true, 1.0};
            if (hessianValue(term, a, e) != 0.0 || hessianValue(term, b, e) != 0.0)
              term.hessian.push_back(e);
          }
        }
      }
    }
  }

  void evaluate(const std::vector<Term>& terms, const Eigen::VectorXd& x,
                Eigen::VectorXd& jacobian, Eigen::VectorXd& gradient,
                std::vector<double>& hessian) const override {
    jacobian.setZero();
    gradient.setZero();
    TermJets<J> jets;
    for (const Term& term : terms) {
      evaluateJets(ctx_, term, x, jets);
      for (const JacobianEntry& e : term.jacobian) {
        const double value = jacobianValue(term, jets, e);
        if (term.rows[e.local_row] == kObjectiveRow) gradient[e.slot] += value;
        else jacobian[e.slot] += value;
      }
      for (std::size_t i = 0; i < term.hessian.size(); ++i)
        hessian[term.hessian_offset + i] = hessianValue(term, jets, term.hessian[i]);
    }
  }

 private:
  ModelTpl<J> model_;
  /// The scratch model of the terms with free link lengths (termModel()).
  mutable ModelTpl<J> design_model_;
  TermContext<J> ctx_;
};

}  // namespace

struct JumpProblem::Impl {
  JumpTask task;
  ConstraintSet constraints;
  Layout layout;
  std::vector<std::string> coordinate_names, actuator_names, row_labels;
  std::vector<Term> terms;
  std::vector<double> row_lower, row_upper;
  std::vector<std::string> row_names;
  Eigen::VectorXd x_lower, x_upper, initial;
  TermContext<double> ctx;
  Model design_model;  ///< the value evaluation's scratch model (free link lengths)
  std::unique_ptr<DerivativeEngine> engine;
  SparsityPattern jacobian_pattern, hessian_pattern;
  std::vector<int> hessian_slot;  ///< per Hessian coefficient: its slot
  std::vector<int> hessian_row;   ///< per Hessian coefficient: its global row
  int hessian_coefficients = 0;
  /// The torque tie-break: ε Σ x_i² over these variables (ε = task.torque_regularization), with
  /// the Hessian slot of each (i, i).
  std::vector<int> regularized, regularized_slot;

  // Caches: values (f, g) and derivatives (Jacobian, gradient, Hessian coefficients) at the
  // last points they were computed for.
  Eigen::VectorXd value_x, g;
  double f = 0.0;
  Eigen::VectorXd derivative_x, jacobian, gradient;
  std::vector<double> hessian;
  std::vector<double> value_inputs, value_rows, value_coefficients;

  Impl(JumpTask t)
      : task(withInitialDesign(std::move(t))),
        constraints(task.model, task.stance_feet),
        layout(task, constraints) {}

  int addRow(const std::string& name, double lower, double upper) {
    row_names.push_back(name);
    row_lower.push_back(lower);
    row_upper.push_back(upper);
    return static_cast<int>(row_names.size()) - 1;
  }
  int rowCount() const { return static_cast<int>(row_names.size()); }

  /// Where the path constraints of Sec. III-C (motor polyhedron, friction cone, normal force)
  /// hold: at the knots, and with Hermite–Simpson at the intervals' midpoints too (linear rows in
  /// the midpoint's τ, q̇ and d, as at the knots).
  struct PathPoint {
    int k;
    bool midpoint;  ///< the midpoint of interval k → k + 1
  };
  std::vector<PathPoint> pathPoints() const {
    std::vector<PathPoint> out;
    for (int k = 0; k < layout.knots(); ++k) out.push_back({k, false});
    if (layout.hasMidpoints())
      for (int k = 0; k + 1 < layout.knots(); ++k) out.push_back({k, true});
    return out;
  }
  static std::string pointLabel(PathPoint p) { return "[" + std::to_string(p.k) + (p.midpoint ? ".5]" : "]"); }
  detail::Combination torqueAt(PathPoint p, int a) const {
    return p.midpoint ? layout.torqueAtMidpoint(p.k, a) : layout.torqueAt(p.k, a);
  }
  detail::Combination forceAt(PathPoint p, int r) const {
    return p.midpoint ? detail::Combination{{layout.midForce(p.k, r), 1.0}} : layout.forceAt(p.k, r);
  }
  int qdAt(PathPoint p, int i) const { return p.midpoint ? layout.midQd(p.k, i) : layout.qd(p.k, i); }
  int powerPlusAt(PathPoint p, int a) const {
    return p.midpoint ? layout.powerPlusMid(p.k, a) : layout.powerPlus(p.k, a);
  }
  int powerMinusAt(PathPoint p, int a) const {
    return p.midpoint ? layout.powerMinusMid(p.k, a) : layout.powerMinus(p.k, a);
  }
  double quadratureWeight(PathPoint p) const { return layout.quadratureWeight(p.k, p.midpoint); }

  /// The task with its model at the initial design (gear ratios, link lengths): the NLP's
  /// reference, from which the free design values scale.
  static JumpTask withInitialDesign(JumpTask t) {
    t.model = initialDesignModel(t);
    return t;
  }
  void validate() const;
  void validateDesign() const;
  /// Appends the free link lengths to a term's nonlinear inputs (a term whose value depends on
  /// the geometry).
  void addLengthInputs(Term& term) const;
  void addIntervalStates(Term& term, int k) const;
  void addGearMotorTerm(PathPoint point, int a);
  /// Whether the motor polyhedron has eq. (17)'s mirrored rows |τ − γ b θ̇| ≤ b ω_max, which
  /// limit braking like driving (see MotorEnvelope).
  bool limitsBrakingAlongTheDrivingCurve(const Motor& motor) const {
    return task.motor_envelope == MotorEnvelope::Paper || motor.braking == MotorBraking::Mirrored;
  }
  void buildContext();
  void buildKnotTerms();
  void buildDefectTerms();
  void buildHermiteSimpsonTerms();
  void buildTakeOffTerm();
  void buildMotorTerms();
  void buildContactTerms();
  void buildEnergyTerms();
  void buildGaitTerms();
  void addEnergyVariable(int energy_var, const std::string& row_name);
  void buildJumpCostOfTransport();
  void buildBounds();
  void buildMidpointBounds();
  void analyzeSparsity();
  void ensureValues(const Eigen::VectorXd& x);
  void ensureDerivatives(const Eigen::VectorXd& x);
  void buildTorqueRegularization();
};

void JumpProblem::Impl::validate() const {
  if (task.knots < 2) throw InputError("", "knots", "need at least 2 knots, got " + std::to_string(task.knots));
  if (task.order < 0) throw InputError("", "order", "the polynomial order must be >= 0");
  if (task.stance_feet.empty()) throw InputError("", "stance_feet", "at least one foot must be in stance");
  if (task.foot_x.size() != task.stance_feet.size())
    throw InputError("", "feet", "one x position per stance foot is needed (" +
                                     std::to_string(task.stance_feet.size()) + " feet, " +
                                     std::to_string(task.foot_x.size()) + " positions)");
  if (task.objective.body_height != 0.0 && task.model.bodyIndex(BodyAxis::Z) < 0)
    throw InputError("", "objective.body_height", "the body's z is fixed: use com_height");
  if (task.gait.enabled && (task.model.bodyIndex(BodyAxis::X) < 0 || task.model.bodyIndex(BodyAxis::Z) < 0 ||
                            task.model.body.coordinates[0].mode != CoordinateMode::Free))
    throw InputError("", "gait", "a gait needs the body's x and z free (no guides)");
  if (task.objective.cost_of_transport != 0.0 && !task.gait.enabled && task.model.bodyIndex(BodyAxis::Z) < 0)
    throw InputError("", "objective.cost_of_transport",
                     "a jump's cost of transport (eq. 29) divides by h_max − z[1]: the body's z must be a coordinate");
  if (task.objective.cost_of_transport != 0.0 && !task.gait.enabled && task.energy_model == EnergyModel::MechanicalPaper)
    throw InputError("", "energy_model", "the cost of transport uses the smooth energy (mechanical or electrical)");
  if (task.gait.enabled && task.energy_model == EnergyModel::MechanicalPaper)
    throw InputError("", "energy_model", "gaits use the smooth energy (mechanical or electrical)");
  if (task.goal_height && task.height_metric == HeightMetric::Body &&
      task.model.bodyIndex(BodyAxis::Z) < 0)
    throw InputError("", "goal_height", "the body's z is fixed: measure the height at the CoM");
  if (task.seed_posture.size() != task.model.dof())
    throw InputError("", "seed_posture", "expected " + std::to_string(task.model.dof()) + " coordinates");
  // Hermite–Simpson needs per-knot d (its midpoint d mirrors them) and defects without the
  // projection slacks (derived for the trapezoid rule): the acceleration-level transcription.
  if (task.scheme == Scheme::HermiteSimpson && task.transcription != Transcription::AccelerationLevel)
    throw InputError("", "scheme",
                     "hermite_simpson is implemented for transcription: acceleration only (paper has d as "
                     "a polynomial and is over-determined whatever the scheme; projected's slacks project "
                     "the trapezoidal defects)");
  validateDesign();
}

void JumpProblem::Impl::validateDesign() const {
  const Model& model = task.model;
  if (!task.gear_ratio.empty() && static_cast<int>(task.gear_ratio.size()) != model.actuatorCount())
    throw InputError("", "gear_ratio", "expected one gear ratio per actuator (" +
                                           std::to_string(model.actuatorCount()) + "), got " +
                                           std::to_string(task.gear_ratio.size()));
  for (std::size_t a = 0; a < task.gear_ratio.size(); ++a) {
    const DesignValue& g = task.gear_ratio[a];
    const std::string field = "gear_ratio." + model.joints[model.actuatedJoints()[a]].name;
    if (g.free && !(g.lower > 0.0 && std::isfinite(g.upper)))
      throw InputError("", field, "a free gear ratio needs bounds [lower, upper] with 0 < lower (the motor rows "
                                  "divide by it, and the per-knot torque bounds use the upper one)");
  }
  for (const auto& l : task.link_lengths) {
    (void)detail::linkScaling(model, l.link, "link_lengths." + l.link);
    if (l.length.free && !(l.length.lower > 0.0))
      throw InputError("", "link_lengths." + l.link, "a free link length needs bounds with 0 < lower");
  }
}

void JumpProblem::Impl::addLengthInputs(Term& term) const {
  const std::vector<int>& lengths = layout.freeLinkLengths();
  if (lengths.empty()) return;
  term.length_offset = static_cast<int>(term.nonlinear.size());
  term.nonlinear.insert(term.nonlinear.end(), lengths.begin(), lengths.end());
}

void JumpProblem::Impl::buildContext() {
  const Model& model = task.model;
  ctx.model = &task.model;
  ctx.constraints = &constraints;
  ctx.layout = &layout;
  ctx.sin_slope = std::sin(task.slope);
  ctx.cos_slope = std::cos(task.slope);
  ctx.tan_slope = std::tan(task.slope);
  const double total_mass = model.totalMass();
  ctx.g_body = model.gravity + sim::verticalGuideFriction(model) / total_mass;
  ctx.g_com = ctx.g_body;
  ctx.weight_body = task.objective.body_height;
  ctx.weight_com = task.objective.com_height;
  ctx.goal_row = task.goal_height.has_value();
  ctx.goal_on_com = task.height_metric == HeightMetric::CentreOfMass;
  ctx.duration = task.duration.initial;
  ctx.friction_smoothing = task.friction_smoothing;
  ctx.gravity = model.gravity;
  ctx.total_mass = total_mass;
  ctx.desired_velocity = task.gait.desired_velocity;
  ctx.body_x = model.bodyIndex(BodyAxis::X);
  ctx.body_z = model.bodyIndex(BodyAxis::Z);
  for (int a = 0; a < 3; ++a) {
    const BodyCoordinate& c = model.body.coordinates[a];
    if (c.mode == CoordinateMode::Free && c.friction > 0.0) ctx.coordinate_friction.emplace_back(c.index, c.friction);
  }
  for (int j : model.actuatedJoints()) ctx.actuator_coordinate.push_back(model.joints[j].index);
  for (int j : model.actuatedJoints()) ctx.gear_reference.push_back(model.joints[j].motor->gear_ratio);
  for (std::size_t i = 0; i < task.link_lengths.size(); ++i)
    if (layout.linkLength(static_cast<int>(i)) >= 0)
      ctx.link_scaling.push_back(detail::linkScaling(model, task.link_lengths[i].link, "link_lengths"));
  design_model = model;
  ctx.design_model = &design_model;
  const int m = constraints.size();
  ctx.position_target.assign(m, 0.0);
  ctx.position_foot.assign(m, -1);
  ctx.position_foot_coefficient.assign(m, 0.0);
  for (int r = 0; r < m; ++r) {
    const ConstraintRow& row = constraints.rows()[r];
    if (row.kind == ConstraintRow::Kind::BodyGuide) {
      ctx.position_target[r] = model.body.coordinates[static_cast<int>(row.axis)].value;
      continue;
    }
    const int s = static_cast<int>(std::find(task.stance_feet.begin(), task.stance_feet.end(), row.foot) -
                                   task.stance_feet.begin());
    const DesignValue& x = task.foot_x[s];
    const double coefficient = row.axis == BodyAxis::X ? 1.0 : ctx.tan_slope;
    if (x.free) {
      ctx.position_foot[r] = s;
      ctx.position_foot_coefficient[r] = coefficient;
    } else {
      ctx.position_target[r] = coefficient * x.initial;
    }
  }
  for (const auto& c : model.coordinateNames()) coordinate_names.push_back(c);
  for (int j : model.actuatedJoints()) actuator_names.push_back(model.joints[j].name);
  for (const auto& row : constraints.rows()) row_labels.push_back(row.label(model));
}

void JumpProblem::Impl::buildKnotTerms() {
  const int n = layout.dof();
  const int m = layout.rows();
  const bool acceleration_rows = task.transcription != Transcription::Paper;
  for (int k = 0; k < layout.knots(); ++k) {
    const bool kinematic_rows = k == 0 || task.transcription != Transcription::AccelerationLevel;
    Term term;
    term.kind = TermKind::Knot;
    term.knot = k;
    const std::string at = "[" + std::to_string(k) + "].";
    term.knot_rows.dynamics = 0;
    for (int i = 0; i < n; ++i) term.rows.push_back(addRow("dynamics" + at + coordinate_names[i], 0, 0));
    int local = n;
    if (acceleration_rows) {
      term.knot_rows.acceleration = local;
      for (int r = 0; r < m; ++r) term.rows.push_back(addRow("acceleration" + at + row_labels[r], 0, 0));
      local += m;
    }
    if (kinematic_rows) {
      term.knot_rows.position = local;
      for (int r = 0; r < m; ++r) term.rows.push_back(addRow("position" + at + row_labels[r], 0, 0));
      local += m;
      term.knot_rows.velocity = local;
      for (int r = 0; r < m; ++r) term.rows.push_back(addRow("velocity" + at + row_labels[r], 0, 0));
    } else {
      term.knot_rows.position = term.knot_rows.velocity = -1;
    }
    for (int i = 0; i < n; ++i) term.nonlinear.push_back(layout.q(k, i));
    for (int i = 0; i < n; ++i) term.nonlinear.push_back(layout.qd(k, i));
    addLengthInputs(term);
    for (int i = 0; i < n; ++i) {
      term.linear.push_back(layout.qdd(k, i));
      term.roles.push_back({LinearRole::Kind::Acceleration, i, 1.0});
    }
    for (int r = 0; r < m; ++r)
      for (const auto& [var, weight] : layout.forceAt(k, r)) {
        term.linear.push_back(var);
        term.roles.push_back({LinearRole::Kind::Force, r, weight});
      }
    for (int a = 0; a < layout.actuators(); ++a)
      for (const auto& [var, weight] : layout.torqueAt(k, a)) {
        term.linear.push_back(var);
        term.roles.push_back({LinearRole::Kind::Torque, a, weight});
      }
    for (std::size_t s = 0; s < task.stance_feet.size(); ++s)
      if (layout.footX(static_cast<int>(s)) >= 0) {
        term.linear.push_back(layout.footX(static_cast<int>(s)));
        term.roles.push_back({LinearRole::Kind::FootX, static_cast<int>(s), 1.0});
      }
    terms.push_back(std::move(term));
  }
}

void JumpProblem::Impl::buildDefectTerms() {
  const int n = layout.dof();
  const int m = layout.rows();
  for (int k = 0; k + 1 < layout.knots(); ++k) {
    Term term;
    term.kind = TermKind::Defect;
    term.knot = k;
    const std::string at = "[" + std::to_string(k) + "].";
    for (int i = 0; i < n; ++i) term.rows.push_back(addRow("defect_q" + at + coordinate_names[i], 0, 0));
    for (int i = 0; i < n; ++i) term.rows.push_back(addRow("defect_qd" + at + coordinate_names[i], 0, 0));
    term.defect_slack = layout.hasSlacks();
    if (term.defect_slack) {
      for (int i = 0; i < n; ++i) term.nonlinear.push_back(layout.q(k + 1, i));
      addLengthInputs(term);  // J(q[k+1]) of the slack; before T, which stays the last input
    }
    term.defect_duration = layout.duration() >= 0;
    if (term.defect_duration) term.nonlinear.push_back(layout.duration());
    addIntervalStates(term, k);
    if (term.defect_slack)
      for (int r = 0; r < m; ++r) {
        term.linear.insert(term.linear.end(), {layout.slackQ(k, r), layout.slackQd(k, r)});
        term.roles.push_back({LinearRole::Kind::SlackQ, r, 1.0});
        term.roles.push_back({LinearRole::Kind::SlackV, r, 1.0});
      }
    terms.push_back(std::move(term));
  }
}

/// The linear inputs q, q̇, q̈ of both ends of interval k, for the defect rows.
void JumpProblem::Impl::addIntervalStates(Term& term, int k) const {
  for (int i = 0; i < layout.dof(); ++i) {
    const std::pair<int, LinearRole::Kind> inputs[] = {
        {layout.q(k, i), LinearRole::Kind::Q0},    {layout.q(k + 1, i), LinearRole::Kind::Q1},
        {layout.qd(k, i), LinearRole::Kind::V0},   {layout.qd(k + 1, i), LinearRole::Kind::V1},
        {layout.qdd(k, i), LinearRole::Kind::A0},  {layout.qdd(k + 1, i), LinearRole::Kind::A1}};
    for (const auto& [var, kind] : inputs) {
      term.linear.push_back(var);
      term.roles.push_back({kind, i, 1.0});
    }
  }
}

/// Hermite–Simpson (compressed form's equations, with the midpoint state as variables): per
/// interval, the dynamics and J q̈ + J̇ q̇ = 0 at the midpoint (a Knot term on the midpoint's
/// variables, τ from Layout::torqueAtMidpoint), and the Hermite interpolation and Simpson defect
/// rows. Carrying q_m and q̇_m as variables tied by linear rows is the same NLP with q_m and q̇_m
/// eliminated, but keeps the midpoint term at 2n jet directions: in terms of the knots it would
/// need 6n + 1 (25 for the single leg, LargeJet holds 24).
void JumpProblem::Impl::buildHermiteSimpsonTerms() {
  const int n = layout.dof();
  const int m = layout.rows();
  for (int k = 0; k + 1 < layout.knots(); ++k) {
    const std::string at = "[" + std::to_string(k) + ".5].";
    Term mid;
    mid.kind = TermKind::Knot;
    mid.knot = k;
    mid.knot_rows.dynamics = 0;
    mid.knot_rows.acceleration = n;
    for (int i = 0; i < n; ++i) mid.rows.push_back(addRow("dynamics" + at + coordinate_names[i], 0, 0));
    for (int r = 0; r < m; ++r) mid.rows.push_back(addRow("acceleration" + at + row_labels[r], 0, 0));
    for (int i = 0; i < n; ++i) mid.nonlinear.push_back(layout.midQ(k, i));
    for (int i = 0; i < n; ++i) mid.nonlinear.push_back(layout.midQd(k, i));
    addLengthInputs(mid);  // the midpoint's dynamics depend on the geometry as the knots' do
    for (int i = 0; i < n; ++i) {
      mid.linear.push_back(layout.midQdd(k, i));
      mid.roles.push_back({LinearRole::Kind::Acceleration, i, 1.0});
    }
    for (int r = 0; r < m; ++r) {
      mid.linear.push_back(layout.midForce(k, r));
      mid.roles.push_back({LinearRole::Kind::Force, r, 1.0});
    }
    for (int a = 0; a < layout.actuators(); ++a)
      for (const auto& [var, weight] : layout.torqueAtMidpoint(k, a)) {
        mid.linear.push_back(var);
        mid.roles.push_back({LinearRole::Kind::Torque, a, weight});
      }
    terms.push_back(std::move(mid));

    Term hs;
    hs.kind = TermKind::HermiteSimpson;
    hs.knot = k;
    const std::string interval = "[" + std::to_string(k) + "].";
    for (const char* block : {"hermite_q", "hermite_qd", "simpson_q", "simpson_qd"})
      for (int i = 0; i < n; ++i) hs.rows.push_back(addRow(block + interval + coordinate_names[i], 0, 0));
    hs.defect_duration = layout.duration() >= 0;
    if (hs.defect_duration) hs.nonlinear.push_back(layout.duration());
    addIntervalStates(hs, k);
    const auto add = [&hs](int var, LinearRole::Kind kind, int index) {
      hs.linear.push_back(var);
      hs.roles.push_back({kind, index, 1.0});
    };
    for (int i = 0; i < n; ++i) {
      add(layout.midQ(k, i), LinearRole::Kind::QM, i);
      add(layout.midQd(k, i), LinearRole::Kind::VM, i);
      add(layout.midQdd(k, i), LinearRole::Kind::AM, i);
    }
    terms.push_back(std::move(hs));
  }
}

void JumpProblem::Impl::buildTakeOffTerm() {
  const int n = layout.dof();
  const int last = layout.knots() - 1;
  Term term;
  term.kind = TermKind::TakeOff;
  term.knot = last;
  if (task.objective.body_height != 0.0 || task.objective.com_height != 0.0) term.rows.push_back(kObjectiveRow);
  term.rows.push_back(addRow("takeoff_velocity", task.min_takeoff_velocity, kInfinity));
  if (task.goal_height) term.rows.push_back(addRow("goal_height", *task.goal_height, *task.goal_height));
  if (layout.hasJumpCostOfTransport()) {
    term.rows.push_back(addRow("cot_height", 0.0, 0.0));
    term.linear = {layout.heightVariable()};
    term.roles = {{}};
  }
  for (int i = 0; i < n; ++i) term.nonlinear.push_back(layout.q(last, i));
  for (int i = 0; i < n; ++i) term.nonlinear.push_back(layout.qd(last, i));
  addLengthInputs(term);
  terms.push_back(std::move(term));
}

/// A Linear term over the given variables, one row per call of `row`.
struct LinearTermBuilder {
  Term term;
  std::map<int, int> column;
  std::vector<std::map<int, double>> entries;
  void add(int row_index, const detail::Combination& combination) {
    term.rows.push_back(row_index);
    entries.emplace_back();
    for (const auto& [var, weight] : combination) entries.back()[var] += weight;
  }
  Term finish() {
    for (const auto& row : entries)
      for (const auto& [var, weight] : row)
        if (column.emplace(var, static_cast<int>(term.linear.size())).second) {
          term.linear.push_back(var);
          term.roles.push_back({});
        }
    const int lin = static_cast<int>(term.linear.size());
    term.constant.assign(entries.size() * lin, 0.0);
    for (std::size_t r = 0; r < entries.size(); ++r)
      for (const auto& [var, weight] : entries[r]) term.constant[r * lin + column[var]] = weight;
    term.kind = TermKind::Linear;
    return std::move(term);
  }
};

detail::Combination scaled(detail::Combination c, double factor) {
  for (auto& entry : c) entry.second *= factor;
  return c;
}

detail::Combination plus(detail::Combination a, const detail::Combination& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

void JumpProblem::Impl::buildMotorTerms() {
  const Model& model = task.model;
  for (const PathPoint& point : pathPoints()) {
    const int k = point.k;
    LinearTermBuilder builder;
    builder.term.knot = k;
    for (int a = 0; a < layout.actuators(); ++a) {
      if (layout.gearRatio(a) >= 0) {
        addGearMotorTerm(point, a);
        continue;
      }
      const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
      const Motor& motor = *joint.motor;
      const std::string at = pointLabel(point) + "." + joint.name;
      const detail::Combination tau = torqueAt(point, a);
      const double peak = motor.gear_ratio * motor.tau_max;
      builder.add(addRow("motor_torque" + at, -peak, peak), tau);
      if (motor.omega_max > motor.omega_c) {
        // eq. (17) with b = γ τ_max / (ω_max − ω_c) > 0 (NOTES.md): |τ ± γ b θ̇| ≤ b ω_max.
        const double b = peak / (motor.omega_max - motor.omega_c);
        const detail::Combination speed{{qdAt(point, joint.index), motor.gear_ratio * b}};
        builder.add(addRow("motor_speed+" + at, -b * motor.omega_max, b * motor.omega_max),
                    plus(tau, speed));
        if (limitsBrakingAlongTheDrivingCurve(motor))
          builder.add(addRow("motor_speed-" + at, -b * motor.omega_max, b * motor.omega_max),
                      plus(tau, scaled(speed, -1.0)));
      }
    }
    if (!builder.entries.empty()) terms.push_back(builder.finish());
  }
}

void JumpProblem::Impl::addGearMotorTerm(PathPoint point, int a) {
  const Joint<double>& joint = task.model.joints[task.model.actuatedJoints()[a]];
  const Motor& motor = *joint.motor;
  const double gear = motor.gear_ratio;  // γ₀, the reference of the rows' scale
  const std::string at = pointLabel(point) + "." + joint.name;
  Term term;
  term.kind = TermKind::Motor;
  term.knot = point.k;
  term.nonlinear = {layout.gearRatio(a)};
  const detail::Combination tau = torqueAt(point, a);
  for (const auto& entry : tau) {
    term.linear.push_back(entry.first);
    term.roles.push_back({LinearRole::Kind::MotorTorque, a, 1.0});
  }
  term.linear.push_back(qdAt(point, joint.index));
  term.roles.push_back({LinearRole::Kind::MotorSpeed, a, 1.0});
  const int lin = static_cast<int>(term.linear.size());
  const double peak = gear * motor.tau_max;
  term.rows.push_back(addRow("motor_torque" + at, -peak, peak));
  std::vector<double> speed_weight{0.0};
  if (motor.omega_max > motor.omega_c) {
    // The held rows' |τ ± γ b θ̇| ≤ b ω_max at γ₀ (see buildMotorTerms): b = c γ₀.
    const double c = motor.tau_max / (motor.omega_max - motor.omega_c);
    const double bound = c * gear * motor.omega_max;
    term.rows.push_back(addRow("motor_speed+" + at, -bound, bound));
    speed_weight = {0.0, c * gear * gear};
    if (limitsBrakingAlongTheDrivingCurve(motor)) {
      term.rows.push_back(addRow("motor_speed-" + at, -bound, bound));
      speed_weight.push_back(-c * gear * gear);
    }
  }
  term.constant.assign(term.rows.size() * lin, 0.0);
  for (std::size_t r = 0; r < term.rows.size(); ++r) {
    for (std::size_t i = 0; i < tau.size(); ++i) term.constant[r * lin + i] = tau[i].second;
    term.constant[r * lin + lin - 1] = speed_weight[r];
  }
  terms.push_back(std::move(term));
}

void JumpProblem::Impl::buildContactTerms() {
  const Model& model = task.model;
  const auto& rows = constraints.rows();
  const int m = layout.rows();
  const int last = layout.knots() - 1;
  for (const PathPoint& point : pathPoints()) {
    const int k = point.k;
    const bool take_off = !point.midpoint && k == last;
    LinearTermBuilder builder;
    builder.term.knot = k;
    for (int foot : task.stance_feet) {
      int row_x = -1, row_z = -1;
      for (int r = 0; r < m; ++r)
        if (rows[r].kind == ConstraintRow::Kind::FootContact && rows[r].foot == foot)
          (rows[r].axis == BodyAxis::X ? row_x : row_z) = r;
      const std::string at = pointLabel(point) + "." + model.feet[foot].name;
      const bool on_rail = model.feet[foot].rail.has_value();
      // Normal and tangential force on the inclined ground (eq. 20); a foot on a rail has only
      // its normal force limited (the rail takes the tangential one).
      const detail::Combination dx = forceAt(point, row_x);
      const detail::Combination dz = forceAt(point, row_z);
      const double sb = on_rail ? 0.0 : ctx.sin_slope;
      const double cb = on_rail ? 1.0 : ctx.cos_slope;
      const detail::Combination normal = plus(scaled(dx, -sb), scaled(dz, cb));
      const detail::Combination tangent = plus(scaled(dx, cb), scaled(dz, sb));
      if (!take_off || !layout.forcePerKnot()) builder.add(addRow("normal_force" + at, 0.0, kInfinity), normal);
      if (!on_rail && std::isfinite(task.friction_mu) && (!take_off || !layout.forcePerKnot())) {
        // The cone holds at the knots only, and an optimum sits on its edge: the margin keeps
        // the force between knots (and in the simulator, which checks it continuously) inside.
        const double mu = task.friction_mu * (1.0 - task.friction_margin);
        builder.add(addRow("friction+" + at, -kInfinity, 0.0), plus(tangent, scaled(normal, -mu)));
        builder.add(addRow("friction-" + at, -kInfinity, 0.0), plus(scaled(tangent, -1.0), scaled(normal, -mu)));
      }
      // Take-off (eq. 21): the contact force the flight does not keep is zero. Per-knot forces
      // get this as a bound instead.
      if (take_off && !layout.forcePerKnot()) {
        for (int r : {row_x, row_z}) {
          const bool rail_keeps = on_rail && model.feet[foot].rail->held == rows[r].axis;
          if (!rail_keeps) builder.add(addRow("takeoff_force[" + row_labels[r] + "]", 0.0, 0.0), layout.forceAt(k, r));
        }
      }
    }
    if (!builder.entries.empty()) terms.push_back(builder.finish());
  }
}

void JumpProblem::Impl::buildEnergyTerms() {
  if (task.objective.energy == 0.0 && !task.gait.enabled && !layout.hasJumpCostOfTransport()) return;
  const Model& model = task.model;
  const int knots = layout.knots();
  const int actuators = layout.actuators();
  const bool smooth = task.energy_model != EnergyModel::MechanicalPaper;
  const bool electrical = task.energy_model == EnergyModel::Electrical;
  for (int a = 0; a < actuators && electrical; ++a) {
    const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
    if (!joint.motor->hasElectricalModel())
      throw InputError("", "energy_model", "electrical energy needs torque_constant and resistance in the motor of joint '" +
                                               joint.name + "'");
  }
  // The torque inputs and joint speeds at a path point, as nonlinear inputs of a Power or Energy
  // term.
  const auto addTorqueAndSpeeds = [&](Term& term, PathPoint point) {
    term.actuators = actuators;
    for (int a = 0; a < actuators; ++a) {
      const detail::Combination tau = torqueAt(point, a);
      term.torque_inputs = static_cast<int>(tau.size());
      for (const auto& [var, weight] : tau) {
        term.nonlinear.push_back(var);
        term.nonlinear_weight.push_back(weight);
      }
    }
    for (int a = 0; a < actuators; ++a)
      term.nonlinear.push_back(qdAt(point, model.joints[model.actuatedJoints()[a]].index));
  };
  for (const PathPoint& point : pathPoints()) {
    const int k = point.k;
    if (smooth) {
      Term power;
      power.kind = TermKind::Power;
      power.knot = k;
      addTorqueAndSpeeds(power, point);
      for (int a = 0; a < actuators; ++a) {
        const Joint<double>& joint = model.joints[model.actuatedJoints()[a]];
        power.rows.push_back(addRow("power" + pointLabel(point) + "." + joint.name, 0.0, 0.0));
        power.copper.push_back(electrical ? joint.motor->copperLossCoefficient() : 0.0);
      }
      if (electrical && task.hasFreeGearRatio())  // the copper loss R / (γ k_t)² with γ free
        for (int a = 0; a < actuators; ++a) {
          const int var = layout.gearRatio(a);
          power.gear_input.push_back(var >= 0 ? static_cast<int>(power.nonlinear.size()) : -1);
          if (var >= 0) power.nonlinear.push_back(var);
        }
      for (int a = 0; a < actuators; ++a) {
        power.linear.push_back(powerPlusAt(point, a));
        power.linear.push_back(powerMinusAt(point, a));
        power.roles.push_back({});
        power.roles.push_back({});
      }
      const int lin = static_cast<int>(power.linear.size());
      power.constant.assign(actuators * lin, 0.0);
      for (int a = 0; a < actuators; ++a) {
        power.constant[a * lin + 2 * a] = -1.0;
        power.constant[a * lin + 2 * a + 1] = 1.0;
      }
      terms.push_back(std::move(power));
    }
    if (task.objective.energy == 0.0) continue;  // a gait's power split, for its cycle energy
    Term energy;
    energy.kind = TermKind::Energy;
    energy.knot = k;
    energy.rows.push_back(kObjectiveRow);
    energy.energy_scale = task.objective.energy * quadratureWeight(point) / (knots - 1);
    if (!smooth) addTorqueAndSpeeds(energy, point);
    energy.energy_duration = layout.duration() >= 0;
    if (energy.energy_duration) energy.nonlinear.push_back(layout.duration());
    if (smooth) {
      for (int a = 0; a < actuators; ++a) {
        energy.linear.push_back(powerPlusAt(point, a));
        energy.roles.push_back({});
        energy.constant.push_back(1.0);
        if (!electrical) {  // the battery is not credited with regenerated energy
          energy.linear.push_back(powerMinusAt(point, a));
          energy.roles.push_back({});
          energy.constant.push_back(1.0);
        }
      }
    }
    terms.push_back(std::move(energy));
  }
}

/// A row defining `energy_var` as the stance's energy, the smooth eq. (13) integrated as the
/// objective does (Σ w Δt (P⁺ + P⁻)): a gait's Ẽ for eq. (38), a jump's for eq. (29).
void JumpProblem::Impl::addEnergyVariable(int energy_var, const std::string& row_name) {
  const int last = layout.knots() - 1;
  Term energy;
  energy.kind = TermKind::CycleEnergy;
  energy.rows = {addRow(row_name, 0.0, 0.0)};
  energy.energy_duration = layout.duration() >= 0;
  if (energy.energy_duration) energy.nonlinear.push_back(layout.duration());
  energy.linear.push_back(energy_var);
  energy.constant.push_back(1.0);
  const bool electrical = task.energy_model == EnergyModel::Electrical;
  for (const PathPoint& point : pathPoints()) {
    const double weight = quadratureWeight(point) / last;
    for (int a = 0; a < layout.actuators(); ++a) {
      energy.linear.push_back(powerPlusAt(point, a));
      energy.constant.push_back(-weight);
      if (!electrical) {
        energy.linear.push_back(powerMinusAt(point, a));
        energy.constant.push_back(-weight);
      }
    }
  }
  energy.roles.assign(energy.linear.size(), {});
  terms.push_back(std::move(energy));
}

/// Eq. (29) for a jump, η = Ẽ / ((M + 2m) g (h_max − z[1])): Ẽ and h_max are variables defined
/// by their rows (the energy row, the take-off's cot_height row), z[1] the body's height at the
/// first knot.
void JumpProblem::Impl::buildJumpCostOfTransport() {
  if (!layout.hasJumpCostOfTransport()) return;
  addEnergyVariable(layout.stanceEnergy(), "cot_stance_energy");
  Term cot;
  cot.kind = TermKind::CostOfTransport;
  cot.rows = {kObjectiveRow};
  cot.nonlinear = {layout.stanceEnergy(), layout.heightVariable(), layout.q(0, task.model.bodyIndex(BodyAxis::Z))};
  cot.energy_scale = task.objective.cost_of_transport;
  terms.push_back(std::move(cot));
}

void JumpProblem::Impl::buildGaitTerms() {
  if (!task.gait.enabled) return;
  const int n = layout.dof();
  const int m = layout.rows();
  const int last = layout.knots() - 1;
  // The flight (eqs. 33, 34, 36, 37 for the CoM), the foot clearance and the least flight time.
  Term flight;
  flight.kind = TermKind::Ballistic;
  flight.knot = last;
  flight.rows = {addRow("gait_takeoff_velocity_x", 0.0, 0.0), addRow("gait_ballistic", 0.0, 0.0),
                 addRow("gait_foot_clearance", task.gait.min_foot_clearance, kInfinity),
                 addRow("gait_step_length", 0.0, 0.0),
                 addRow("gait_flight_time", task.gait.min_flight_time, kInfinity)};
  for (int i = 0; i < n; ++i) flight.nonlinear.push_back(layout.q(last, i));
  for (int i = 0; i < n; ++i) flight.nonlinear.push_back(layout.qd(last, i));
  for (int i = 0; i < n; ++i) flight.nonlinear.push_back(layout.q(0, i));
  flight.nonlinear.push_back(layout.touchdownVelocity());
  addLengthInputs(flight);
  flight.linear = {layout.stepLength()};
  flight.roles = {{}};
  terms.push_back(std::move(flight));
  // The touch-down impact (eq. 35) into the first knot.
  Term impact;
  impact.kind = TermKind::Impact;
  impact.knot = 0;
  for (int i = 0; i < n; ++i) impact.rows.push_back(addRow("gait_impact." + coordinate_names[i], 0.0, 0.0));
  for (int i = 0; i < n; ++i) impact.nonlinear.push_back(layout.q(0, i));
  addLengthInputs(impact);
  for (int i = 0; i < n; ++i) impact.linear.push_back(layout.qd(0, i));
  impact.linear.push_back(layout.touchdownVelocity());
  for (int r = 0; r < m; ++r) impact.linear.push_back(layout.impulse(r));
  impact.roles.assign(impact.linear.size(), {});
  terms.push_back(std::move(impact));
  // The cycle's energy Ẽ (the smooth eq. 13) as a variable, for the ratio of eq. (38).
  addEnergyVariable(layout.cycleEnergy(), "gait_cycle_energy");
  if (task.objective.cost_of_transport != 0.0) {
    Term cot;
    cot.kind = TermKind::CostOfTransport;
    cot.rows = {kObjectiveRow};
    cot.nonlinear = {layout.cycleEnergy(), layout.stepLength()};
    cot.energy_scale = task.objective.cost_of_transport;
    terms.push_back(std::move(cot));
  }
}

void JumpProblem::Impl::buildBounds() {
  const Model& model = task.model;
  const int nv = layout.variables();
  x_lower = Eigen::VectorXd::Constant(nv, -kInfinity);
  x_upper = Eigen::VectorXd::Constant(nv, kInfinity);
  const int n = layout.dof();
  for (int k = 0; k < layout.knots(); ++k)
    for (const auto& joint : model.joints) {
      x_lower[layout.q(k, joint.index)] = boundOrInfinity(joint.lower_limit);
      x_upper[layout.q(k, joint.index)] = boundOrInfinity(joint.upper_limit);
    }
  if (const int iz = model.bodyIndex(BodyAxis::Z); iz >= 0) {
    const DesignValue& z1 = task.initial_body_height;
    // The paper's z[1] >= 3 cm keeps the body clear of the ground; it must stay clear at every
    // knot, or the optimizer crouches below the start (and below the ground) to push longer.
    for (int k = 1; k < layout.knots(); ++k) x_lower[layout.q(k, iz)] = z1.lower;
    x_lower[layout.q(0, iz)] = z1.free ? z1.lower : z1.initial;
    x_upper[layout.q(0, iz)] = z1.free ? z1.upper : z1.initial;
  }
  if (const int ia = model.bodyIndex(BodyAxis::Alpha);
      ia >= 0 && model.body.coordinates[static_cast<int>(BodyAxis::Alpha)].mode == CoordinateMode::Free) {
    const DesignValue& a1 = task.initial_body_pitch;
    x_lower[layout.q(0, ia)] = a1.free ? boundOrInfinity(a1.lower) : a1.initial;
    x_upper[layout.q(0, ia)] = a1.free ? boundOrInfinity(a1.upper) : a1.initial;
  }
  if (task.static_start && !task.gait.enabled)
    for (int i = 0; i < n; ++i) x_lower[layout.qd(0, i)] = x_upper[layout.qd(0, i)] = 0.0;
  if (task.gait.enabled) {
    x_upper[layout.touchdownVelocity()] = 0.0;  // falling at touch-down
    x_lower[layout.stepLength()] = 1e-3;        // a step forward (η's denominator)
    x_lower[layout.cycleEnergy()] = 0.0;
    for (std::size_t j = 0; j < task.gait.touchdown_joint_bounds.size() && j < model.joints.size(); ++j) {
      const auto [lo, hi] = task.gait.touchdown_joint_bounds[j];
      const int var = layout.q(0, model.joints[j].index);
      if (!std::isnan(lo)) x_lower[var] = std::max(x_lower[var], lo);
      if (!std::isnan(hi)) x_upper[var] = std::min(x_upper[var], hi);
    }
  }
  if (layout.forcePerKnot()) {
    const int last = layout.knots() - 1;
    const auto& rows = constraints.rows();
    for (int r = 0; r < layout.rows(); ++r) {
      if (rows[r].kind != ConstraintRow::Kind::FootContact) continue;
      const auto& rail = model.feet[rows[r].foot].rail;
      if (rail && rail->held == rows[r].axis) continue;
      x_lower[layout.force(last, r)] = x_upper[layout.force(last, r)] = 0.0;
    }
  }
  if (layout.torquePerKnot())
    for (int k = 0; k < layout.knots(); ++k)
      for (int a = 0; a < layout.actuators(); ++a) {
        const Motor& motor = *model.joints[model.actuatedJoints()[a]].motor;
        // With γ free, its upper bound; the motor rows hold the limit of the optimized γ.
        const double gear = layout.gearRatio(a) >= 0 ? task.gear_ratio[a].upper : motor.gear_ratio;
        x_lower[layout.torqueAtKnot(k, a)] = -gear * motor.tau_max;
        x_upper[layout.torqueAtKnot(k, a)] = gear * motor.tau_max;
      }
  for (int a = 0; a < layout.actuators(); ++a)
    if (const int var = layout.gearRatio(a); var >= 0) {
      x_lower[var] = task.gear_ratio[a].lower;
      x_upper[var] = task.gear_ratio[a].upper;
    }
  for (std::size_t i = 0; i < task.link_lengths.size(); ++i)
    if (const int var = layout.linkLength(static_cast<int>(i)); var >= 0) {
      x_lower[var] = task.link_lengths[i].length.lower;
      x_upper[var] = task.link_lengths[i].length.upper;
    }
  if (layout.duration() >= 0) {
    x_lower[layout.duration()] = task.duration.lower;
    x_upper[layout.duration()] = task.duration.upper;
  }
  for (std::size_t s = 0; s < task.foot_x.size(); ++s)
    if (const int var = layout.footX(static_cast<int>(s)); var >= 0) {
      x_lower[var] = task.foot_x[s].lower;
      x_upper[var] = task.foot_x[s].upper;
    }
  if (layout.hasPowerSplit())
    for (int k = 0; k < layout.knots(); ++k)
      for (int a = 0; a < layout.actuators(); ++a) {
        x_lower[layout.powerPlus(k, a)] = 0.0;
        x_lower[layout.powerMinus(k, a)] = 0.0;
      }
}

/// The knots' bounds at the midpoints: joint limits, the body clear of the ground.
void JumpProblem::Impl::buildMidpointBounds() {
  if (!layout.hasMidpoints()) return;
  const Model& model = task.model;
  const int iz = model.bodyIndex(BodyAxis::Z);
  for (int k = 0; k + 1 < layout.knots(); ++k) {
    for (const auto& joint : model.joints) {
      x_lower[layout.midQ(k, joint.index)] = boundOrInfinity(joint.lower_limit);
      x_upper[layout.midQ(k, joint.index)] = boundOrInfinity(joint.upper_limit);
    }
    if (iz >= 0) x_lower[layout.midQ(k, iz)] = task.initial_body_height.lower;
  }
}

/// ε Σ c² over the torque polynomial's coefficients (or the knot torques when S = N − 1): the
/// least-energy objective is nearly flat along combinations of the coefficients (wherever the
/// power is positive the energy is the work, which depends on the end states, not on the path),
/// and a small convex term makes its minimum strict (see JumpTask::torque_regularization).
void JumpProblem::Impl::buildTorqueRegularization() {
  regularized.clear();
  if (task.torque_regularization == 0.0) return;
  const int values = layout.torquePerKnot() ? layout.knots() : layout.order() + 1;
  for (int i = 0; i < values; ++i)
    for (int a = 0; a < layout.actuators(); ++a)
      regularized.push_back(layout.torquePerKnot() ? layout.torqueAtKnot(i, a) : layout.torqueCoefficient(i, a));
}

void JumpProblem::Impl::analyzeSparsity() {
  int max_directions = 0;
  for (const Term& term : terms) max_directions = std::max<int>(max_directions, term.nonlinear.size());
  if (max_directions <= SmallJet::kCapacity)
    engine = std::make_unique<JetEngine<SmallJet>>(task.model, ctx);
  else if (max_directions <= LargeJet::kCapacity)
    engine = std::make_unique<JetEngine<LargeJet>>(task.model, ctx);
  else
    throw InputError("", "", "a knot of this robot has " + std::to_string(max_directions) +
                                 " derivative directions (2 n, plus the free link lengths); at most " +
                                 std::to_string(LargeJet::kCapacity) + " are supported");
  // Two generic points: structural zeros are exact zeros of the jet arithmetic at both, any
  // other entry is nonzero at a random point with probability one. The second point is small,
  // so that saturating functions (the tanh of the smoothed guide friction, flat to the last bit
  // at speeds of 1 m/s) still show their derivatives.
  std::mt19937 random(12345);
  std::uniform_real_distribution<double> uniform(0.3, 1.3);
  Eigen::VectorXd x1(layout.variables()), x2(layout.variables());
  for (int i = 0; i < x1.size(); ++i) {
    x1[i] = uniform(random);
    x2[i] = 1e-4 * uniform(random);
  }
  engine->analyze(terms, x1, x2);
  std::map<std::pair<int, int>, int> jacobian_slot, hessian_slots;
  hessian_slot.clear();
  hessian_row.clear();
  for (Term& term : terms) {
    const int k = static_cast<int>(term.nonlinear.size());
    const auto variable = [&](int input) { return input < k ? term.nonlinear[input] : term.linear[input - k]; };
    for (JacobianEntry& e : term.jacobian) {
      const int row = term.rows[e.local_row];
      const int col = variable(e.input);
      if (row == kObjectiveRow) {
        e.slot = col;
        continue;
      }
      auto [it, inserted] = jacobian_slot.emplace(std::make_pair(row, col), jacobian_pattern.size());
      if (inserted) jacobian_pattern.add(row, col);
      e.slot = it->second;
    }
    term.hessian_offset = hessian_coefficients;
    for (HessianEntry& e : term.hessian) {
      const int va = term.nonlinear[e.a];
      const int vb = e.cross ? term.linear[e.b] : term.nonlinear[e.b];
      if (e.cross && va == vb) e.factor = 2.0;
      const auto key = std::make_pair(std::max(va, vb), std::min(va, vb));
      auto [it, inserted] = hessian_slots.emplace(key, hessian_pattern.size());
      if (inserted) hessian_pattern.add(key.first, key.second);
      e.slot = it->second;
      hessian_slot.push_back(e.slot);
      hessian_row.push_back(term.rows[e.local_row]);
      ++hessian_coefficients;
    }
  }
  regularized_slot.clear();
  for (int v : regularized) {
    auto [it, inserted] = hessian_slots.emplace(std::make_pair(v, v), hessian_pattern.size());
    if (inserted) hessian_pattern.add(v, v);
    regularized_slot.push_back(it->second);
  }
  hessian.assign(hessian_coefficients, 0.0);
  jacobian.resize(jacobian_pattern.size());
  gradient.resize(layout.variables());
}

void JumpProblem::Impl::ensureValues(const Eigen::VectorXd& x) {
  if (value_x.size() == x.size() && value_x == x) return;
  g.setZero(rowCount());
  f = 0.0;
  // Workspaces kept between calls: the callbacks allocate nothing once warm.
  std::vector<double>& inputs = value_inputs;
  std::vector<double>& rows = value_rows;
  std::vector<double>& coefficients = value_coefficients;
  for (const Term& term : terms) {
    const int k = static_cast<int>(term.nonlinear.size());
    const int lin = static_cast<int>(term.linear.size());
    const int nrows = static_cast<int>(term.rows.size());
    inputs.resize(k);
    for (int i = 0; i < k; ++i) inputs[i] = x[term.nonlinear[i]];
    rows.assign(nrows, 0.0);
    coefficients.assign(static_cast<std::size_t>(nrows) * lin, 0.0);
    detail::evaluateTerm(ctx, term, inputs.data(), rows.data(), coefficients.data());
    for (int r = 0; r < nrows; ++r) {
      double value = rows[r];
      for (int j = 0; j < lin; ++j) value += coefficients[r * lin + j] * x[term.linear[j]];
      if (term.rows[r] == kObjectiveRow) f += value;
      else g[term.rows[r]] += value;
    }
  }
  for (int v : regularized) f += task.torque_regularization * x[v] * x[v];
  value_x = x;
}

void JumpProblem::Impl::ensureDerivatives(const Eigen::VectorXd& x) {
  if (derivative_x.size() == x.size() && derivative_x == x) return;
  engine->evaluate(terms, x, jacobian, gradient, hessian);
  for (int v : regularized) gradient[v] += 2.0 * task.torque_regularization * x[v];
  derivative_x = x;
}

// --- JumpProblem -----------------------------------------------------------------------------

JumpProblem::JumpProblem(JumpTask task) : impl_(std::make_unique<Impl>(std::move(task))) {
  Impl& p = *impl_;
  p.validate();
  p.buildContext();
  p.buildKnotTerms();
  if (p.task.scheme == Scheme::HermiteSimpson) p.buildHermiteSimpsonTerms();
  else p.buildDefectTerms();
  p.buildTakeOffTerm();
  p.buildMotorTerms();
  p.buildContactTerms();
  p.buildEnergyTerms();
  p.buildGaitTerms();
  p.buildJumpCostOfTransport();
  p.buildTorqueRegularization();
  p.buildBounds();
  p.buildMidpointBounds();
  p.analyzeSparsity();
  p.initial = defaultInitialGuess();
}

JumpProblem::~JumpProblem() = default;
JumpProblem::JumpProblem(JumpProblem&&) noexcept = default;

const JumpTask& JumpProblem::task() const { return impl_->task; }

Eigen::VectorXd JumpProblem::defaultInitialGuess() const {
  return detail::defaultInitialGuess(impl_->task, impl_->constraints, impl_->layout);
}

Eigen::VectorXd JumpProblem::initialGuessFrom(const JumpTrajectory& previous) const {
  return detail::guessFromTrajectory(impl_->task, impl_->constraints, impl_->layout, previous);
}

void JumpProblem::setInitialPoint(Eigen::VectorXd x) {
  if (x.size() != impl_->layout.variables())
    throw std::invalid_argument("JumpProblem::setInitialPoint: wrong size");
  impl_->initial = std::move(x);
}

JumpTrajectory JumpProblem::trajectory(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != impl_->layout.variables())
    throw std::invalid_argument("JumpProblem::trajectory: x has size " + std::to_string(x.size()) +
                                ", expected " + std::to_string(impl_->layout.variables()));
  return detail::extractTrajectory(impl_->task, impl_->constraints, impl_->layout, x);
}

TranscriptionCounts JumpProblem::counts() const {
  TranscriptionCounts c;
  c.variables = impl_->layout.variables();
  for (int i = 0; i < c.variables; ++i)
    if (impl_->x_lower[i] == impl_->x_upper[i]) ++c.fixed_variables;
  for (int r = 0; r < impl_->rowCount(); ++r)
    (impl_->row_lower[r] == impl_->row_upper[r] ? c.equalities : c.inequalities) += 1;
  return c;
}

std::string JumpProblem::variableName(int i) const {
  return impl_->layout.name(i, impl_->coordinate_names, impl_->actuator_names, impl_->row_labels);
}
std::string JumpProblem::constraintName(int r) const { return impl_->row_names.at(r); }

int JumpProblem::DoNumVariables() const { return impl_->layout.variables(); }
int JumpProblem::DoNumConstraints() const { return impl_->rowCount(); }

void JumpProblem::DoVariableBounds(Ref lower, Ref upper) const {
  lower = impl_->x_lower;
  upper = impl_->x_upper;
}

void JumpProblem::DoConstraintBounds(Ref lower, Ref upper) const {
  for (int r = 0; r < impl_->rowCount(); ++r) {
    lower[r] = impl_->row_lower[r];
    upper[r] = impl_->row_upper[r];
  }
}

void JumpProblem::DoInitialPoint(Ref x) const { x = impl_->initial; }

double JumpProblem::DoObjective(const ConstRef& x) {
  impl_->ensureValues(x);
  return impl_->f;
}

void JumpProblem::DoObjectiveGradient(const ConstRef& x, Ref gradient) {
  impl_->ensureDerivatives(x);
  gradient = impl_->gradient;
}

void JumpProblem::DoConstraints(const ConstRef& x, Ref g) {
  impl_->ensureValues(x);
  g = impl_->g;
}

SparsityPattern JumpProblem::DoJacobianSparsity() const { return impl_->jacobian_pattern; }

void JumpProblem::DoJacobianValues(const ConstRef& x, Ref values) {
  impl_->ensureDerivatives(x);
  values = impl_->jacobian;
}

SparsityPattern JumpProblem::DoHessianSparsity() const { return impl_->hessian_pattern; }

void JumpProblem::DoHessianValues(const ConstRef& x, double sigma_f, const ConstRef& lambda,
                                  Ref values) {
  Impl& p = *impl_;
  p.ensureDerivatives(x);
  values.setZero();
  for (int i = 0; i < p.hessian_coefficients; ++i) {
    const int row = p.hessian_row[i];
    const double weight = row == kObjectiveRow ? sigma_f : lambda[row];
    values[p.hessian_slot[i]] += weight * p.hessian[i];
  }
  for (int slot : p.regularized_slot) values[slot] += sigma_f * 2.0 * p.task.torque_regularization;
}

}  // namespace jumpopt::trajopt
