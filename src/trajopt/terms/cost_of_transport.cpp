// The cost-of-transport family: the energy Ẽ of the stance as a variable defined by its row (a
// gait's, always; a jump's for eq. 29), and the cost of transport in the objective: a gait's
// eq. (38) Ẽ / (m g |Δx|), a jump's eq. (29) Ẽ / (m g (h_max − z[1])).
#include <string>

#include "families.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// Ẽ − Σ_k w_k Δt (P⁺ + P⁻) = 0, the smooth eq. (13) integrated as the objective does.
/// u = (T) if T is free; w = (Ẽ, the P's), `coefficients` per unit T for the P's.
class EnergyVariable final : public TermOf<EnergyVariable> {
 public:
  EnergyVariable(TermShape shape, DurationInput duration, std::vector<double> coefficients)
      : TermOf(std::move(shape)), duration_(duration), coefficients_(std::move(coefficients)) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* u, S* /*f*/, S* G) const {
    const S duration = duration_.at(u);
    G[0] = S(1.0);
    for (std::size_t j = 1; j < coefficients_.size(); ++j) G[j] = duration * coefficients_[j];
  }

 private:
  DurationInput duration_;
  std::vector<double> coefficients_;
};

/// weight · Ẽ / (m g distance), u = (Ẽ, |Δx|) (a gait) or (Ẽ, h_max, z[1]) (a jump).
class CostOfTransport final : public TermOf<CostOfTransport> {
 public:
  CostOfTransport(TermShape shape, double scale) : TermOf(std::move(shape)), scale_(scale) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* u, S* f, S* /*G*/) const {
    const S distance = nonlinearCount() == 3 ? u[1] - u[2] : u[1];
    f[0] = u[0] / distance * scale_;
  }

 private:
  double scale_ = 0.0;  ///< weight / (m g)
};

void addEnergyVariable(TermAssembly& assembly, int energy_var, const std::string& row_name) {
  const Layout& layout = assembly.layout();
  const int last = layout.knots() - 1;
  const bool electrical = assembly.task().energy_model == EnergyModel::Electrical;
  TermShape shape;
  shape.rows = {assembly.addRow(row_name, 0.0, 0.0)};
  const DurationInput duration = assembly.addDurationInput(shape.nonlinear);
  shape.linear.push_back(energy_var);
  std::vector<double> coefficients{1.0};
  for (const PathPoint& point : layout.pathPoints()) {
    const double weight = layout.quadratureWeight(point) / last;
    for (int a = 0; a < layout.actuators(); ++a) {
      shape.linear.push_back(layout.powerPlusAt(point, a));
      coefficients.push_back(-weight);
      if (!electrical) {
        shape.linear.push_back(layout.powerMinusAt(point, a));
        coefficients.push_back(-weight);
      }
    }
  }
  assembly.add(
      std::make_unique<EnergyVariable>(std::move(shape), duration, std::move(coefficients)));
}

void addCostOfTransport(TermAssembly& assembly, std::vector<int> inputs) {
  const Model& model = assembly.model();
  TermShape shape;
  shape.rows = {kObjectiveRow};
  shape.nonlinear = std::move(inputs);
  const double scale =
      assembly.task().objective.cost_of_transport / (model.totalMass() * model.gravity);
  assembly.add(std::make_unique<CostOfTransport>(std::move(shape), scale));
}

}  // namespace

void addCostOfTransportTerms(TermAssembly& assembly) {
  const JumpTask& task = assembly.task();
  const Layout& layout = assembly.layout();
  if (task.gait.enabled) {
    addEnergyVariable(assembly, layout.cycleEnergy(), "gait_cycle_energy");
    if (task.objective.cost_of_transport != 0.0)
      addCostOfTransport(assembly, {layout.cycleEnergy(), layout.stepLength()});
  } else if (layout.hasJumpCostOfTransport()) {
    addEnergyVariable(assembly, layout.stanceEnergy(), "cot_stance_energy");
    addCostOfTransport(assembly, {layout.stanceEnergy(), layout.heightVariable(),
                                  layout.q(0, task.model.bodyIndex(BodyAxis::Z))});
  }
}

}  // namespace jumpopt::trajopt::detail
