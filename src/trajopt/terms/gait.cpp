// The gait family: the flight of the cycle from take-off to touch-down and the touch-down
// impact into the first knot (Sec. IV, eqs. 33–37).
#include <string>

#include "families.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// The gait's flight, exactly: after take-off the CoM is a projectile whatever the legs do, and
/// with the joints at rest at touch-down (the paper's assumption) every point moves with the CoM
/// then. The paper writes eqs. (33)–(34) for the body, which the legs' swing in flight shifts;
/// this writes them for the CoM. u = (q[N], q̇[N], q[1], ż⁻, the free link lengths),
/// w = (|Δx|). Rows:
///   horizontal velocity ẋ_c[N] − v_d = 0 (eq. 33);
///   ballistic (ż⁻)² − ż_c[N]² − 2 g (z_c[N] − z_c(q[1])) = 0 (eq. 34);
///   clearance ż_c[N]² / 2g + z_c[N] − z_c(q[1]) ≥ c (the foot, held in the touch-down posture);
///   step |Δx| − s (x_c[N] − x_c(q[1]) + v_d t_f) = 0, t_f = (ż_c[N] − ż⁻) / g (eqs. 36–37);
///   flight time t_f ≥ t_min.
class GaitFlight final : public TermOf<GaitFlight> {
 public:
  GaitFlight(TermShape shape, double gravity, double desired_velocity, int length_offset)
      : TermOf(std::move(shape)),
        gravity_(gravity),
        desired_velocity_(desired_velocity),
        length_offset_(length_offset) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* G) const {
    const ModelTpl<S>& model = e.designedModel(length_offset_, u);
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
    const double g = gravity_;
    const double direction = desired_velocity_ < 0 ? -1.0 : 1.0;
    const S flight_time = (cd_end.y() - zd_minus) / g;
    f[0] = cd_end.x() - desired_velocity_;
    f[1] = zd_minus * zd_minus - cd_end.y() * cd_end.y() - (c_end.y() - c_start.y()) * (2.0 * g);
    f[2] = cd_end.y() * cd_end.y() / (2.0 * g) + c_end.y() - c_start.y();
    f[3] = (c_end.x() - c_start.x() + flight_time * desired_velocity_) * -direction;
    G[3] = S(1.0);
    f[4] = flight_time;
  }

 private:
  double gravity_ = 9.81;
  double desired_velocity_ = 0.0;
  int length_offset_ = -1;
};

/// The plastic touch-down impact (eq. 35): M(q[1]) (q̇[1] − q̇⁻) − J(q[1])ᵀ ξ = 0 with
/// q̇⁻ = (v_d, ż⁻, 0, ...): the joints at rest before touch-down, so the body moves with the
/// CoM. u = (q[1], the free link lengths); w = (q̇[1] (n), ż⁻, ξ (m)).
class GaitImpact final : public TermOf<GaitImpact> {
 public:
  GaitImpact(TermShape shape, double desired_velocity, int body_x, int body_z, int length_offset)
      : TermOf(std::move(shape)),
        desired_velocity_(desired_velocity),
        body_x_(body_x),
        body_z_(body_z),
        length_offset_(length_offset) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* G) const {
    const ModelTpl<S>& model = e.designedModel(length_offset_, u);
    const int n = model.dof();
    const int m = e.constraints().size();
    const int lin = n + 1 + m;
    const DofVector<S> q = segment(u, 0, n);
    const auto kin = forwardKinematics(model, q, DofVector<S>(DofVector<S>::Zero(n)));
    const DofMatrix<S> mass = massMatrix(model, kin);
    const ConstraintMatrix<S> jac = constraintJacobian(model, kin, e.constraints());
    for (int i = 0; i < n; ++i) {
      f[i] = body_x_ >= 0 ? mass(i, body_x_) * -desired_velocity_ : S(0.0);
      for (int j = 0; j < n; ++j) G[i * lin + j] = mass(i, j);
      G[i * lin + n] = -mass(i, body_z_);
      for (int r = 0; r < m; ++r) G[i * lin + n + 1 + r] = -jac(r, i);
    }
  }

 private:
  double desired_velocity_ = 0.0;
  int body_x_ = -1, body_z_ = -1;  ///< q indices of the body's x and z
  int length_offset_ = -1;
};

void addFlight(TermAssembly& assembly) {
  const JumpTask& task = assembly.task();
  const Layout& layout = assembly.layout();
  const int n = layout.dof();
  const int last = layout.knots() - 1;
  TermShape shape;
  shape.rows = {assembly.addRow("gait_takeoff_velocity_x", 0.0, 0.0),
                assembly.addRow("gait_ballistic", 0.0, 0.0),
                assembly.addRow("gait_foot_clearance", task.gait.min_foot_clearance, kInfinity),
                assembly.addRow("gait_step_length", 0.0, 0.0),
                assembly.addRow("gait_flight_time", task.gait.min_flight_time, kInfinity)};
  for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.q(last, i));
  for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.qd(last, i));
  for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.q(0, i));
  shape.nonlinear.push_back(layout.touchdownVelocity());
  const int length_offset = assembly.addLengthInputs(shape.nonlinear);
  shape.linear = {layout.stepLength()};
  assembly.add(std::make_unique<GaitFlight>(std::move(shape), task.model.gravity,
                                            task.gait.desired_velocity, length_offset));
}

void addImpact(TermAssembly& assembly) {
  const Model& model = assembly.model();
  const Layout& layout = assembly.layout();
  const int n = layout.dof();
  TermShape shape;
  for (int i = 0; i < n; ++i)
    shape.rows.push_back(assembly.addRow("gait_impact." + assembly.coordinateNames()[i], 0.0, 0.0));
  for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.q(0, i));
  const int length_offset = assembly.addLengthInputs(shape.nonlinear);
  for (int i = 0; i < n; ++i) shape.linear.push_back(layout.qd(0, i));
  shape.linear.push_back(layout.touchdownVelocity());
  for (int r = 0; r < layout.rows(); ++r) shape.linear.push_back(layout.impulse(r));
  assembly.add(std::make_unique<GaitImpact>(std::move(shape), assembly.task().gait.desired_velocity,
                                            model.bodyIndex(BodyAxis::X),
                                            model.bodyIndex(BodyAxis::Z), length_offset));
}

}  // namespace

void addGaitTerms(TermAssembly& assembly) {
  if (!assembly.task().gait.enabled) return;
  addFlight(assembly);
  addImpact(assembly);
}

}  // namespace jumpopt::trajopt::detail
