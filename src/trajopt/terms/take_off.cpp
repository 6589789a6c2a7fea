// The take-off family: at the last knot the objective (eqs. 10, 11), the upward CoM velocity
// (eq. 22), the goal height, and for a jump's cost of transport (eq. 29) h_max − H = 0.
#include <cmath>

#include "families.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// What the take-off term computes besides its rows' layout.
struct TakeOffConstants {
  double sin_slope = 0, cos_slope = 1;
  double g_body = 9.81, g_com = 9.81;  ///< effective gravity of the apex formulas
  double weight_body = 0, weight_com = 0;
  bool objective = false;  ///< the first row is the objective
  bool goal_row = false;
  bool goal_on_com = false;
  int length_offset = -1;
};

/// u = (q[N], q̇[N], the free link lengths); w = (H) with eq. (29).
class TakeOff final : public TermOf<TakeOff> {
 public:
  TakeOff(TermShape shape, TakeOffConstants constants) : TermOf(std::move(shape)), c_(constants) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* G) const {
    const ModelTpl<S>& model = e.designedModel(c_.length_offset, u);
    const int n = model.dof();
    const DofVector<S> q = segment(u, 0, n);
    const DofVector<S> v = segment(u, n, n);
    const auto kin = forwardKinematics(model, q, v);
    const Vec2<S> com = comPosition(model, kin);
    const Vec2<S> com_velocity = comVelocity(model, kin);
    const S com_apex = com.y() + com_velocity.y() * com_velocity.y() / (2.0 * c_.g_com);
    S body_apex(0.0);
    if (const int iz = model.bodyIndex(BodyAxis::Z); iz >= 0)
      body_apex = q[iz] + v[iz] * v[iz] / (2.0 * c_.g_body);
    int row = 0;
    if (c_.objective) f[row++] = body_apex * -c_.weight_body + com_apex * -c_.weight_com;
    f[row++] = com_velocity.y() * c_.cos_slope - com_velocity.x() * c_.sin_slope;
    if (c_.goal_row) f[row++] = c_.goal_on_com ? com_apex : body_apex;
    // Eq. (29) for a jump: h_max − H = 0 ties the variable H (the only linear input) to the apex.
    if (linearCount() > 0) {
      f[row] = c_.goal_on_com ? com_apex : body_apex;
      G[row * linearCount()] = S(-1.0);
    }
  }

 private:
  TakeOffConstants c_;
};

}  // namespace

void addTakeOffTerms(TermAssembly& assembly) {
  const JumpTask& task = assembly.task();
  const Model& model = task.model;
  const Layout& layout = assembly.layout();
  const int n = layout.dof();
  const int last = layout.knots() - 1;
  TakeOffConstants c;
  c.sin_slope = std::sin(task.slope);
  c.cos_slope = std::cos(task.slope);
  c.g_body = model.gravity + sim::verticalGuideFriction(model) / model.totalMass();
  c.g_com = c.g_body;
  c.weight_body = task.objective.body_height;
  c.weight_com = task.objective.com_height;
  c.goal_row = task.goal_height.has_value();
  c.goal_on_com = task.height_metric == HeightMetric::CentreOfMass;
  TermShape shape;
  c.objective = task.objective.body_height != 0.0 || task.objective.com_height != 0.0;
  if (c.objective) shape.rows.push_back(kObjectiveRow);
  shape.rows.push_back(assembly.addRow("takeoff_velocity", task.min_takeoff_velocity, kInfinity));
  if (task.goal_height)
    shape.rows.push_back(assembly.addRow("goal_height", *task.goal_height, *task.goal_height));
  if (layout.hasJumpCostOfTransport()) {
    shape.rows.push_back(assembly.addRow("cot_height", 0.0, 0.0));
    shape.linear = {layout.heightVariable()};
  }
  for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.q(last, i));
  for (int i = 0; i < n; ++i) shape.nonlinear.push_back(layout.qd(last, i));
  c.length_offset = assembly.addLengthInputs(shape.nonlinear);
  assembly.add(std::make_unique<TakeOff>(std::move(shape), c));
}

}  // namespace jumpopt::trajopt::detail
