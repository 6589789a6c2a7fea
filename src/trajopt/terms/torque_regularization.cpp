// The torque tie-break in the objective: ε Σ c² over the torque polynomial's coefficients (or the
// knot torques when S = N − 1). The least-energy objective is nearly flat along combinations of
// the coefficients (wherever the power is positive the energy is the work, which depends on the
// end states, not on the path), and a small convex term makes its minimum strict (see
// JumpTask::torque_regularization).
#include "families.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// ε x² of one variable, u = (x).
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

}  // namespace

void addTorqueRegularizationTerms(TermAssembly& assembly) {
  const JumpTask& task = assembly.task();
  const Layout& layout = assembly.layout();
  if (task.torque_regularization == 0.0) return;
  const int values = layout.torquePerKnot() ? layout.knots() : layout.order() + 1;
  for (int i = 0; i < values; ++i)
    for (int a = 0; a < layout.actuators(); ++a) {
      TermShape shape;
      shape.rows = {kObjectiveRow};
      shape.nonlinear = {layout.torquePerKnot() ? layout.torqueAtKnot(i, a)
                                                : layout.torqueCoefficient(i, a)};
      assembly.add(std::make_unique<TorqueSquare>(std::move(shape), task.torque_regularization));
    }
}

}  // namespace jumpopt::trajopt::detail
