#pragma once
// The terms of a JumpProblem and their evaluation, templated on the scalar (internal).
//
// A term adds f(u) + G(u) w to some rows: u are its `nonlinear` variables (the jet directions),
// w its `linear` ones, each with a role that says which column of G it gets.
#include <cmath>
#include <vector>

#include "jumpopt/autodiff/jet.hpp"
#include "design.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "layout.hpp"

namespace jumpopt::trajopt::detail {

/// The row index that means "the objective".
inline constexpr int kObjectiveRow = -1;

enum class TermKind {
  Knot, Defect, TakeOff, Linear, Power, Energy, Ballistic, Impact, CycleEnergy, CostOfTransport,
  HermiteSimpson, Motor
};

/// What a linear variable multiplies.
struct LinearRole {
  enum class Kind {
    Acceleration,  ///< q̈_i of the knot (Knot term)
    Force,         ///< contributes `weight` · d_r (Knot term)
    Torque,        ///< contributes `weight` · τ_a (Knot term)
    FootX,         ///< the x of stance foot `index` (Knot term, position rows)
    Q0, Q1, V0, V1, A0, A1,  ///< coordinate `index` at the interval's start (0) or end (1)
    SlackQ, SlackV,          ///< projection slack of row `index` (Defect term)
    QM, VM, AM,              ///< coordinate `index` at the interval's midpoint (HermiteSimpson term)
    /// Motor term (free γ of actuator `index`): the coefficient in Term::constant times γ₀ / γ
    /// (a torque variable) or γ / γ₀ (the joint speed).
    MotorTorque, MotorSpeed,
    Constant                 ///< Linear term: coefficients in Term::constant
  };
  Kind kind = Kind::Constant;
  int index = 0;
  double weight = 1.0;
};

/// The rows a Knot term fills, by block; -1 offsets for blocks it does not have.
struct KnotRows {
  int dynamics = 0, acceleration = -1, position = -1, velocity = -1;
};

struct JacobianEntry {
  int slot;       ///< index into the Jacobian values, or the variable for the objective row
  int local_row;
  int input;      ///< < K: a nonlinear direction; otherwise linear input input - K
};

struct HessianEntry {
  int slot;
  int local_row;
  int a, b;       ///< nonlinear directions (a >= b), or (direction a, linear input b)
  bool cross;     ///< false: ∂²/∂u_a∂u_b; true: ∂/∂u_a of G's column b
  double factor;  ///< 2 when both inputs are the same variable (a diagonal cross term)
};

struct Term {
  TermKind kind = TermKind::Linear;
  int knot = 0;
  std::vector<int> rows;       ///< global row per local row (kObjectiveRow: the objective)
  std::vector<int> nonlinear;  ///< variable per jet direction
  std::vector<int> linear;     ///< variable per linear input
  std::vector<LinearRole> roles;
  KnotRows knot_rows;
  bool defect_slack = false;   ///< Defect: nonlinear starts with q[k+1] (for J(q[k+1]))
  bool defect_duration = false;  ///< Defect: the last nonlinear input is T
  std::vector<double> constant;  ///< Linear, Power: rows x linear coefficients, row-major
  /// Power, Energy: τ_a = Σ weight · u over the first nonlinear inputs (one group per actuator,
  /// `torque_inputs` each), then the actuators' joint speeds, then T if `energy_duration`.
  std::vector<double> nonlinear_weight;
  int torque_inputs = 0;
  int actuators = 0;
  std::vector<double> copper;    ///< per actuator, R / (γ k_t)² (Power, electrical)
  double energy_scale = 0.0;     ///< Energy: weight × trapezoid weight / (N − 1), times T
  bool energy_duration = false;  ///< Energy: T is the last nonlinear input (else held)
  /// Terms that depend on the geometry, with link lengths free: u[length_offset + i] is the
  /// length of TermConstants::link_scaling[i] (-1: the model's geometry).
  int length_offset = -1;
  /// Power (electrical): per actuator, the input index of its free γ, or -1 (held).
  std::vector<int> gear_input;
  // Filled by the sparsity analysis:
  std::vector<JacobianEntry> jacobian;
  std::vector<HessianEntry> hessian;
  int hessian_offset = 0;  ///< position of this term's coefficients in the workspace
};

/// What every term reads besides its inputs and the model: constants of the task and the
/// transcription, the same whatever the scalar.
struct TermConstants {
  const ConstraintSet* constraints = nullptr;
  const Layout* layout = nullptr;
  double sin_slope = 0, cos_slope = 1, tan_slope = 0;
  double g_body = 9.81, g_com = 9.81;  ///< effective gravity of the apex formulas
  double weight_body = 0, weight_com = 0;
  bool goal_row = false;
  bool goal_on_com = false;
  double duration = 0.1;  ///< T when held
  double friction_smoothing = 1e-3;
  std::vector<std::pair<int, double>> coordinate_friction;  ///< (coordinate, Coulomb force)
  std::vector<double> position_target;  ///< constant part of h(q) = target, per row
  std::vector<int> position_foot;       ///< stance foot whose x a row depends on (-1 none)
  std::vector<double> position_foot_coefficient;  ///< ∂target/∂x_foot of that row
  std::vector<int> actuator_coordinate;  ///< q index of each actuator's joint
  // gaits
  double gravity = 9.81;
  double total_mass = 1.0;
  double desired_velocity = 0.0;
  int body_x = -1, body_z = -1;  ///< q indices of the body's x and z
  // design variables
  std::vector<double> gear_reference;  ///< per actuator, γ₀: the model's γ, the rows' scale
  std::vector<LinkScaling> link_scaling;  ///< the free links, in the order of their inputs
};

/// The constants and the model in the scalar S of an evaluation.
template <class S>
struct TermContext : TermConstants {
  const ModelTpl<S>* model = nullptr;
  /// With free link lengths: a copy of the model whose scaled links' fields are rewritten from
  /// each term's length inputs (one evaluation at a time: the problem's caches are not
  /// thread-safe either).
  ModelTpl<S>* design_model = nullptr;
};

/// The model a term sees: the task's, or with free link lengths the scaled copy, its lengths
/// (and so the geometry) being jet directions of the term.
template <class S>
const ModelTpl<S>& termModel(const TermContext<S>& ctx, const Term& term, const S* u) {
  if (term.length_offset < 0) return *ctx.model;
  ModelTpl<S>& model = *ctx.design_model;
  for (std::size_t i = 0; i < ctx.link_scaling.size(); ++i)
    scaleLink(model, ctx.link_scaling[i], u[term.length_offset + i]);
  return model;
}

template <class S>
DofVector<S> segment(const S* values, int offset, int size) {
  DofVector<S> out(size);
  for (int i = 0; i < size; ++i) out[i] = values[offset + i];
  return out;
}

/// f and G of a Knot term: dynamics, kinematics at acceleration, position and velocity level.
template <class S>
void evaluateKnot(const TermContext<S>& ctx, const Term& term, const S* u, S* f, S* G) {
  const ModelTpl<S>& model = termModel(ctx, term, u);
  const ConstraintSet& cs = *ctx.constraints;
  const int n = model.dof();
  const int m = cs.size();
  const int lin = static_cast<int>(term.linear.size());
  const DofVector<S> q = segment(u, 0, n);
  const DofVector<S> v = segment(u, n, n);
  const auto kin = forwardKinematics(model, q, v);
  DofMatrix<S> mass;
  DofVector<S> nonlinear;
  massMatrixAndNonlinearEffects(model, kin, mass, nonlinear);
  const ConstraintMatrix<S> jac = constraintJacobian(model, kin, cs);
  const KnotRows& rows = term.knot_rows;
  for (int i = 0; i < n; ++i) f[rows.dynamics + i] = nonlinear[i];
  for (const auto& [index, coulomb] : ctx.coordinate_friction) {
    using std::tanh;
    f[rows.dynamics + index] += coulomb * tanh(v[index] / ctx.friction_smoothing);
  }
  if (rows.acceleration >= 0) {
    const ConstraintVector<S> bias = constraintBiasAcceleration(model, kin, cs);
    for (int r = 0; r < m; ++r) f[rows.acceleration + r] = bias[r];
  }
  if (rows.position >= 0) {
    const ConstraintVector<S> h = constraintValues(model, kin, cs);
    for (int r = 0; r < m; ++r) f[rows.position + r] = h[r] - ctx.position_target[r];
  }
  if (rows.velocity >= 0) {
    const ConstraintVector<S> hd = jac * v;
    for (int r = 0; r < m; ++r) f[rows.velocity + r] = hd[r];
  }
  const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
  for (int j = 0; j < lin; ++j) {
    const LinearRole& role = term.roles[j];
    switch (role.kind) {
      case LinearRole::Kind::Acceleration:
        for (int i = 0; i < n; ++i) g(rows.dynamics + i, j) = mass(i, role.index);
        if (rows.acceleration >= 0)
          for (int r = 0; r < m; ++r) g(rows.acceleration + r, j) = jac(r, role.index);
        break;
      case LinearRole::Kind::Force:
        for (int i = 0; i < n; ++i) g(rows.dynamics + i, j) = jac(role.index, i) * -role.weight;
        break;
      case LinearRole::Kind::Torque:
        g(rows.dynamics + ctx.actuator_coordinate[role.index], j) = S(-role.weight);
        break;
      case LinearRole::Kind::FootX:
        if (rows.position < 0) break;
        for (int r = 0; r < m; ++r)
          if (ctx.position_foot[r] == role.index)
            g(rows.position + r, j) = S(-ctx.position_foot_coefficient[r]);
        break;
      default:
        break;
    }
  }
}

/// f and G of a trapezoidal Defect term between knots k and k + 1.
template <class S>
void evaluateDefect(const TermContext<S>& ctx, const Term& term, const S* u, S* /*f*/, S* G) {
  const ModelTpl<S>& model = termModel(ctx, term, u);
  const int n = model.dof();
  const int lin = static_cast<int>(term.linear.size());
  const int k_nl = static_cast<int>(term.nonlinear.size());
  const S duration = term.defect_duration ? u[k_nl - 1] : S(ctx.duration);
  const S half_step = duration * (0.5 / (ctx.layout->knots() - 1));
  ConstraintMatrix<S> jac;
  if (term.defect_slack) {
    const DofVector<S> q = segment(u, 0, n);
    const auto kin = forwardKinematics(model, q, DofVector<S>(DofVector<S>::Zero(n)));
    jac = constraintJacobian(model, kin, *ctx.constraints);
  }
  const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
  for (int j = 0; j < lin; ++j) {
    const LinearRole& role = term.roles[j];
    const int i = role.index;
    switch (role.kind) {
      case LinearRole::Kind::Q1: g(i, j) = S(1.0); break;
      case LinearRole::Kind::Q0: g(i, j) = S(-1.0); break;
      case LinearRole::Kind::V0:
      case LinearRole::Kind::V1:
        g(i, j) = -half_step;
        if (role.kind == LinearRole::Kind::V1) g(n + i, j) = S(1.0);
        else g(n + i, j) = S(-1.0);
        break;
      case LinearRole::Kind::A0:
      case LinearRole::Kind::A1: g(n + i, j) = -half_step; break;
      case LinearRole::Kind::SlackQ:
        for (int c = 0; c < n; ++c) g(c, j) = -jac(i, c);
        break;
      case LinearRole::Kind::SlackV:
        for (int c = 0; c < n; ++c) g(n + c, j) = -jac(i, c);
        break;
      default:
        break;
    }
  }
}

/// f and G of a HermiteSimpson term on interval k → k + 1, h = T / (N − 1). Rows, n each:
///   q_m − (q_k + q_{k+1}) / 2 − h/8 (q̇_k − q̇_{k+1}) = 0        (the Hermite midpoint state)
///   q̇_m − (q̇_k + q̇_{k+1}) / 2 − h/8 (q̈_k − q̈_{k+1}) = 0
///   q_{k+1} − q_k − h/6 (q̇_k + 4 q̇_m + q̇_{k+1}) = 0             (the Simpson defects)
///   q̇_{k+1} − q̇_k − h/6 (q̈_k + 4 q̈_m + q̈_{k+1}) = 0
/// Every variable enters linearly; only T (the last nonlinear input, if free) multiplies some.
template <class S>
void evaluateHermiteSimpson(const TermContext<S>& ctx, const Term& term, const S* u, S* /*f*/, S* G) {
  const int n = ctx.model->dof();
  const int lin = static_cast<int>(term.linear.size());
  const int k_nl = static_cast<int>(term.nonlinear.size());
  const S step = (term.defect_duration ? u[k_nl - 1] : S(ctx.duration)) * (1.0 / (ctx.layout->knots() - 1));
  const S eighth = step * 0.125;
  const S sixth = step * (1.0 / 6.0);
  const int interp_q = 0, interp_v = n, defect_q = 2 * n, defect_v = 3 * n;
  const auto g = [&](int row, int j) -> S& { return G[row * lin + j]; };
  for (int j = 0; j < lin; ++j) {
    const LinearRole& role = term.roles[j];
    const int i = role.index;
    using K = LinearRole::Kind;
    switch (role.kind) {
      case K::Q0:
      case K::Q1:
        g(interp_q + i, j) = S(-0.5);
        g(defect_q + i, j) = S(role.kind == K::Q1 ? 1.0 : -1.0);
        break;
      case K::V0:
      case K::V1:
        g(interp_q + i, j) = role.kind == K::V0 ? -eighth : eighth;
        g(interp_v + i, j) = S(-0.5);
        g(defect_q + i, j) = -sixth;
        g(defect_v + i, j) = S(role.kind == K::V1 ? 1.0 : -1.0);
        break;
      case K::A0:
      case K::A1:
        g(interp_v + i, j) = role.kind == K::A0 ? -eighth : eighth;
        g(defect_v + i, j) = -sixth;
        break;
      case K::QM: g(interp_q + i, j) = S(1.0); break;
      case K::VM:
        g(interp_v + i, j) = S(1.0);
        g(defect_q + i, j) = sixth * -4.0;
        break;
      case K::AM: g(defect_v + i, j) = sixth * -4.0; break;
      default:
        break;
    }
  }
}

/// The take-off term: objective (eqs. 10, 11), upward CoM velocity (eq. 22), goal height.
template <class S>
void evaluateTakeOff(const TermContext<S>& ctx, const Term& term, const S* u, S* f, S* G) {
  const ModelTpl<S>& model = termModel(ctx, term, u);
  const int n = model.dof();
  const DofVector<S> q = segment(u, 0, n);
  const DofVector<S> v = segment(u, n, n);
  const auto kin = forwardKinematics(model, q, v);
  const Vec2<S> com = comPosition(model, kin);
  const Vec2<S> com_velocity = comVelocity(model, kin);
  const S com_apex = com.y() + com_velocity.y() * com_velocity.y() / (2.0 * ctx.g_com);
  S body_apex(0.0);
  if (const int iz = model.bodyIndex(BodyAxis::Z); iz >= 0)
    body_apex = q[iz] + v[iz] * v[iz] / (2.0 * ctx.g_body);
  int row = 0;
  if (term.rows[row] == kObjectiveRow) {
    f[row++] = body_apex * -ctx.weight_body + com_apex * -ctx.weight_com;
  }
  f[row++] = com_velocity.y() * ctx.cos_slope - com_velocity.x() * ctx.sin_slope;
  if (ctx.goal_row) f[row++] = ctx.goal_on_com ? com_apex : body_apex;
  // Eq. (29) for a jump: h_max − H = 0 ties the variable H (the only linear input) to the apex.
  if (!term.linear.empty()) {
    f[row] = ctx.goal_on_com ? com_apex : body_apex;
    G[row * term.linear.size()] = S(-1.0);
  }
}

/// τ_a of a Power or Energy term from its nonlinear inputs.
template <class S>
S termTorque(const Term& term, const S* u, int a) {
  S tau(0.0);
  for (int i = 0; i < term.torque_inputs; ++i) {
    const int index = a * term.torque_inputs + i;
    tau += u[index] * term.nonlinear_weight[index];
  }
  return tau;
}

/// Power balance τ θ̇ (+ copper loss) − P⁺ + P⁻ = 0, one row per actuator at a knot.
/// With a free γ the copper loss R (τ / γ k_t)² is the coefficient at γ₀ times (γ₀ / γ)².
template <class S>
void evaluatePower(const TermContext<S>& ctx, const Term& term, const S* u, S* f, S* G) {
  const int speeds = term.actuators * term.torque_inputs;
  for (int a = 0; a < term.actuators; ++a) {
    const S tau = termTorque(term, u, a);
    f[a] = tau * u[speeds + a];
    if (!term.copper.empty() && term.copper[a] != 0.0) {
      if (!term.gear_input.empty() && term.gear_input[a] >= 0) {
        const S ratio = ctx.gear_reference[a] / u[term.gear_input[a]];
        f[a] += tau * tau * ratio * ratio * term.copper[a];
      } else {
        f[a] += tau * tau * term.copper[a];
      }
    }
  }
  for (std::size_t i = 0; i < term.constant.size(); ++i) G[i] = S(term.constant[i]);
}

/// Energy objective at a knot: the trapezoid weight × Δt times Σ (P⁺ + P⁻) (smooth, G), or
/// times Σ |τ| |θ̇| (the paper's form, f).
template <class S>
void evaluateEnergy(const TermContext<S>& ctx, const Term& term, const S* u, S* f, S* G) {
  const int k_nl = static_cast<int>(term.nonlinear.size());
  const S duration = term.energy_duration ? u[k_nl - 1] : S(ctx.duration);
  const S scale = duration * term.energy_scale;
  if (term.torque_inputs > 0) {
    using std::abs;
    const int speeds = term.actuators * term.torque_inputs;
    S sum(0.0);
    for (int a = 0; a < term.actuators; ++a) sum += abs(termTorque(term, u, a)) * abs(u[speeds + a]);
    f[0] = sum * scale;
  }
  for (std::size_t j = 0; j < term.linear.size(); ++j) G[j] = scale * term.constant[j];
}

/// The motor polyhedron (eq. 17) of one actuator at one knot with its gear ratio γ free, u = (γ),
/// w = (τ's variables, θ̇). Divided by γ / γ₀ so that its bounds stay constant (and equal the held
/// rows' at γ = γ₀): (γ₀/γ) τ ∈ ±γ₀ τ_max and (γ₀/γ) τ ± c γ₀ γ θ̇ ∈ ±c γ₀ ω_max with
/// c = τ_max / (ω_max − ω_c), i.e. the motor-side torque τ/γ and speed γ θ̇ on the speed-torque
/// curve. Exactly equivalent to the joint-side rows for γ > 0 (its bounds are positive).
template <class S>
void evaluateMotor(const TermContext<S>& ctx, const Term& term, const S* u, S* /*f*/, S* G) {
  const std::size_t lin = term.linear.size();
  const S ratio = u[0] / ctx.gear_reference[term.roles[0].index];  // one actuator per term
  const S inverse = 1.0 / ratio;
  for (std::size_t j = 0; j < lin; ++j) {
    const S& factor = term.roles[j].kind == LinearRole::Kind::MotorSpeed ? ratio : inverse;
    for (std::size_t r = 0; r < term.rows.size(); ++r)
      if (term.constant[r * lin + j] != 0.0) G[r * lin + j] = factor * term.constant[r * lin + j];
  }
}

/// The gait's flight, exactly: after take-off the CoM is a projectile whatever the legs do, and
/// with the joints at rest at touch-down (the paper's assumption) every point moves with the CoM
/// then. The paper writes eqs. (33)–(34) for the body, which the legs' swing in flight shifts; this
/// writes them for the CoM. u = (q[N], q̇[N], q[1], ż⁻), w = (|Δx|). Rows:
///   horizontal velocity ẋ_c[N] − v_d = 0 (eq. 33);
///   ballistic (ż⁻)² − ż_c[N]² − 2 g (z_c[N] − z_c(q[1])) = 0 (eq. 34);
///   clearance ż_c[N]² / 2g + z_c[N] − z_c(q[1]) ≥ c (the foot, held in the touch-down posture);
///   step |Δx| − s (x_c[N] − x_c(q[1]) + v_d t_f) = 0, t_f = (ż_c[N] − ż⁻) / g (eqs. 36–37);
///   flight time t_f ≥ t_min.
template <class S>
void evaluateGaitFlight(const TermContext<S>& ctx, const Term& term, const S* u, S* f, S* G) {
  const ModelTpl<S>& model = termModel(ctx, term, u);
  const int n = model.dof();
  const DofVector<S> q_end = segment(u, 0, n);
  const DofVector<S> v_end = segment(u, n, n);
  const DofVector<S> q_start = segment(u, 2 * n, n);
  const S zd_minus = u[3 * n];
  const auto kin_end = forwardKinematics(model, q_end, v_end);
  const auto kin_start = forwardKinematics(model, q_start, DofVector<S>(DofVector<S>::Zero(n)));
  const Vec2<S> c_end = comPosition(model, kin_end);
  const Vec2<S> cd_end = comVelocity(model, kin_end);
  const Vec2<S> c_start = comPosition(model, kin_start);
  const double g = ctx.gravity;
  const double direction = ctx.desired_velocity < 0 ? -1.0 : 1.0;
  const S flight_time = (cd_end.y() - zd_minus) / g;
  f[0] = cd_end.x() - ctx.desired_velocity;
  f[1] = zd_minus * zd_minus - cd_end.y() * cd_end.y() - (c_end.y() - c_start.y()) * (2.0 * g);
  f[2] = cd_end.y() * cd_end.y() / (2.0 * g) + c_end.y() - c_start.y();
  f[3] = (c_end.x() - c_start.x() + flight_time * ctx.desired_velocity) * -direction;
  G[3] = S(1.0);
  f[4] = flight_time;
}

/// The plastic touch-down impact (eq. 35): M(q[1]) (q̇[1] − q̇⁻) − J(q[1])ᵀ ξ = 0 with
/// q̇⁻ = (v_d, ż⁻, 0, ...): the joints at rest before touch-down, so the body moves with the CoM. u = q[1];
/// w = (q̇[1] (n), ż⁻, ξ (m)).
template <class S>
void evaluateImpact(const TermContext<S>& ctx, const Term& term, const S* u, S* f, S* G) {
  const ModelTpl<S>& model = termModel(ctx, term, u);
  const int n = model.dof();
  const int m = ctx.constraints->size();
  const int lin = n + 1 + m;
  const DofVector<S> q = segment(u, 0, n);
  const auto kin = forwardKinematics(model, q, DofVector<S>(DofVector<S>::Zero(n)));
  const DofMatrix<S> mass = massMatrix(model, kin);
  const ConstraintMatrix<S> jac = constraintJacobian(model, kin, *ctx.constraints);
  for (int i = 0; i < n; ++i) {
    f[i] = ctx.body_x >= 0 ? mass(i, ctx.body_x) * -ctx.desired_velocity : S(0.0);
    for (int j = 0; j < n; ++j) G[i * lin + j] = mass(i, j);
    G[i * lin + n] = -mass(i, ctx.body_z);
    for (int r = 0; r < m; ++r) G[i * lin + n + 1 + r] = -jac(r, i);
  }
}

/// The cycle's energy Ẽ = Σ_k w_k Δt (P⁺ + P⁻): Ẽ − Σ ... = 0. u = (T) if T is free;
/// w = (Ẽ, the P's), coefficients in Term::constant (per unit T for the P's).
template <class S>
void evaluateCycleEnergy(const TermContext<S>& ctx, const Term& term, const S* u, S* /*f*/, S* G) {
  const S duration = term.energy_duration ? u[0] : S(ctx.duration);
  G[0] = S(1.0);
  for (std::size_t j = 1; j < term.linear.size(); ++j) G[j] = duration * term.constant[j];
}

/// The cost of transport (eq. 38) in the objective: weight · Ẽ / (m g |Δx|); u = (Ẽ, |Δx|).
template <class S>
void evaluateCostOfTransport(const TermContext<S>& ctx, const Term& term, const S* u, S* f, S* /*G*/) {
  // A gait's eq. (38): Ẽ / (m g |Δx|), inputs (Ẽ, |Δx|); a jump's eq. (29): Ẽ / (m g (h − z[1])),
  // inputs (Ẽ, h, z[1]).
  const S distance = term.nonlinear.size() == 3 ? u[1] - u[2] : u[1];
  f[0] = u[0] / distance * (term.energy_scale / (ctx.total_mass * ctx.gravity));
}

template <class S>
void evaluateTerm(const TermContext<S>& ctx, const Term& term, const S* u, S* f, S* G) {
  switch (term.kind) {
    case TermKind::Knot: evaluateKnot(ctx, term, u, f, G); return;
    case TermKind::Defect: evaluateDefect(ctx, term, u, f, G); return;
    case TermKind::TakeOff: evaluateTakeOff(ctx, term, u, f, G); return;
    case TermKind::Linear:
      for (std::size_t i = 0; i < term.constant.size(); ++i) G[i] = S(term.constant[i]);
      return;
    case TermKind::Power: evaluatePower(ctx, term, u, f, G); return;
    case TermKind::Motor: evaluateMotor(ctx, term, u, f, G); return;
    case TermKind::Energy: evaluateEnergy(ctx, term, u, f, G); return;
    case TermKind::Ballistic: evaluateGaitFlight(ctx, term, u, f, G); return;
    case TermKind::Impact: evaluateImpact(ctx, term, u, f, G); return;
    case TermKind::CycleEnergy: evaluateCycleEnergy(ctx, term, u, f, G); return;
    case TermKind::CostOfTransport: evaluateCostOfTransport(ctx, term, u, f, G); return;
    case TermKind::HermiteSimpson: evaluateHermiteSimpson(ctx, term, u, f, G); return;
  }
}

}  // namespace jumpopt::trajopt::detail
