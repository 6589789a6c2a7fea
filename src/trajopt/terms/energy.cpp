// The energy family: with the smooth energy models, the power balance τ θ̇ (+ copper loss)
// = P⁺ − P⁻ of every actuator at every path point; with an energy objective, its quadrature
// term at every path point (eq. 13: smooth in P⁺ and P⁻, or the paper's Σ |τ| |θ̇|).
#include <cmath>
#include <optional>
#include <string>

#include "families.hpp"
#include "jumpopt/input_error.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// The first nonlinear inputs of a power or energy term: per actuator the variables of its τ
/// (`per_actuator` each, τ_a = Σ weight · u), then the actuators' joint speeds.
struct TorqueAndSpeeds {
  int actuators = 0;
  int per_actuator = 0;
  std::vector<double> weight;

  template <class S>
  S torque(const S* u, int a) const {
    S tau(0.0);
    for (int i = 0; i < per_actuator; ++i) {
      const int index = a * per_actuator + i;
      tau += u[index] * weight[index];
    }
    return tau;
  }
  template <class S>
  const S& speed(const S* u, int a) const {
    return u[actuators * per_actuator + a];
  }
};

/// Power balance τ θ̇ (+ copper loss) − P⁺ + P⁻ = 0, one row per actuator at a point. With a
/// free γ the copper loss R (τ / γ k_t)² is the coefficient at γ₀ times (γ₀ / γ)².
class PowerBalance final : public TermOf<PowerBalance> {
 public:
  struct Copper {
    std::vector<double> coefficient;     ///< per actuator, R / (γ₀ k_t)² (0: mechanical)
    std::vector<int> gear_input;         ///< per actuator, the input of its free γ, or -1 (held)
    std::vector<double> gear_reference;  ///< per actuator, γ₀
  };
  PowerBalance(TermShape shape, TorqueAndSpeeds inputs, Copper copper,
               std::vector<double> coefficients)
      : TermOf(std::move(shape)),
        inputs_(std::move(inputs)),
        copper_(std::move(copper)),
        coefficients_(std::move(coefficients)) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* u, S* f, S* G) const {
    for (int a = 0; a < inputs_.actuators; ++a) {
      const S tau = inputs_.torque(u, a);
      f[a] = tau * inputs_.speed(u, a);
      if (copper_.coefficient[a] == 0.0) continue;
      if (!copper_.gear_input.empty() && copper_.gear_input[a] >= 0) {
        const S ratio = copper_.gear_reference[a] / u[copper_.gear_input[a]];
        f[a] += tau * tau * ratio * ratio * copper_.coefficient[a];
      } else {
        f[a] += tau * tau * copper_.coefficient[a];
      }
    }
    for (std::size_t i = 0; i < coefficients_.size(); ++i) G[i] = S(coefficients_[i]);
  }

 private:
  TorqueAndSpeeds inputs_;
  Copper copper_;
  std::vector<double> coefficients_;
};

/// Energy objective at a point: the quadrature weight × Δt times Σ (P⁺ + P⁻) (smooth, G), or
/// times Σ |τ| |θ̇| (the paper's form, f, with `inputs`).
class EnergyQuadrature final : public TermOf<EnergyQuadrature> {
 public:
  EnergyQuadrature(TermShape shape, std::optional<TorqueAndSpeeds> inputs, double scale,
                   DurationInput duration, std::vector<double> coefficients)
      : TermOf(std::move(shape)),
        inputs_(std::move(inputs)),
        scale_(scale),
        duration_(duration),
        coefficients_(std::move(coefficients)) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* u, S* f, S* G) const {
    const S scale = duration_.at(u) * scale_;
    if (inputs_) {
      using std::abs;
      S sum(0.0);
      for (int a = 0; a < inputs_->actuators; ++a)
        sum += abs(inputs_->torque(u, a)) * abs(inputs_->speed(u, a));
      f[0] = sum * scale;
    }
    for (std::size_t j = 0; j < coefficients_.size(); ++j) G[j] = scale * coefficients_[j];
  }

 private:
  std::optional<TorqueAndSpeeds> inputs_;
  double scale_ = 0.0;  ///< weight × quadrature weight / (N − 1), per unit T
  DurationInput duration_;
  std::vector<double> coefficients_;
};

/// Appends the torque's variables and the joint speeds at `point` to `nonlinear`.
TorqueAndSpeeds addTorqueAndSpeeds(const TermAssembly& assembly, PathPoint point,
                                   std::vector<int>& nonlinear) {
  const Layout& layout = assembly.layout();
  TorqueAndSpeeds out;
  out.actuators = layout.actuators();
  for (int a = 0; a < out.actuators; ++a) {
    const Combination tau = layout.torqueAt(point, a);
    out.per_actuator = static_cast<int>(tau.size());
    for (const auto& [var, weight] : tau) {
      nonlinear.push_back(var);
      out.weight.push_back(weight);
    }
  }
  for (int a = 0; a < out.actuators; ++a)
    nonlinear.push_back(layout.qdAt(point, assembly.actuatorJoint(a).index));
  return out;
}

void addPowerBalance(TermAssembly& assembly, PathPoint point) {
  const JumpTask& task = assembly.task();
  const Layout& layout = assembly.layout();
  const int actuators = layout.actuators();
  const bool electrical = task.energy_model == EnergyModel::Electrical;
  TermShape shape;
  const TorqueAndSpeeds inputs = addTorqueAndSpeeds(assembly, point, shape.nonlinear);
  PowerBalance::Copper copper;
  for (int a = 0; a < actuators; ++a) {
    const Joint<double>& joint = assembly.actuatorJoint(a);
    shape.rows.push_back(
        assembly.addRow("power" + TermAssembly::pointLabel(point) + "." + joint.name, 0.0, 0.0));
    copper.coefficient.push_back(electrical ? joint.motor->copperLossCoefficient() : 0.0);
    copper.gear_reference.push_back(joint.motor->gear_ratio);
  }
  if (electrical && task.hasFreeGearRatio())  // the copper loss R / (γ k_t)² with γ free
    for (int a = 0; a < actuators; ++a) {
      const int var = layout.gearRatio(a);
      copper.gear_input.push_back(var >= 0 ? static_cast<int>(shape.nonlinear.size()) : -1);
      if (var >= 0) shape.nonlinear.push_back(var);
    }
  for (int a = 0; a < actuators; ++a) {
    shape.linear.push_back(layout.powerPlusAt(point, a));
    shape.linear.push_back(layout.powerMinusAt(point, a));
  }
  const int lin = static_cast<int>(shape.linear.size());
  std::vector<double> coefficients(actuators * lin, 0.0);
  for (int a = 0; a < actuators; ++a) {
    coefficients[a * lin + 2 * a] = -1.0;
    coefficients[a * lin + 2 * a + 1] = 1.0;
  }
  assembly.add(std::make_unique<PowerBalance>(std::move(shape), inputs, std::move(copper),
                                              std::move(coefficients)));
}

void addEnergyQuadrature(TermAssembly& assembly, PathPoint point) {
  const JumpTask& task = assembly.task();
  const Layout& layout = assembly.layout();
  const bool smooth = task.energy_model != EnergyModel::MechanicalPaper;
  const bool electrical = task.energy_model == EnergyModel::Electrical;
  TermShape shape;
  shape.rows.push_back(kObjectiveRow);
  const double scale =
      task.objective.energy * layout.quadratureWeight(point) / (layout.knots() - 1);
  std::optional<TorqueAndSpeeds> inputs;
  if (!smooth) inputs = addTorqueAndSpeeds(assembly, point, shape.nonlinear);
  const DurationInput duration = assembly.addDurationInput(shape.nonlinear);
  std::vector<double> coefficients;
  if (smooth)
    for (int a = 0; a < layout.actuators(); ++a) {
      shape.linear.push_back(layout.powerPlusAt(point, a));
      coefficients.push_back(1.0);
      if (!electrical) {  // the battery is not credited with regenerated energy
        shape.linear.push_back(layout.powerMinusAt(point, a));
        coefficients.push_back(1.0);
      }
    }
  assembly.add(std::make_unique<EnergyQuadrature>(std::move(shape), std::move(inputs), scale,
                                                  duration, std::move(coefficients)));
}

/// Throws InputError if the electrical energy lacks a motor's constants.
void checkElectricalModel(const TermAssembly& assembly) {
  if (assembly.task().energy_model != EnergyModel::Electrical) return;
  for (int a = 0; a < assembly.layout().actuators(); ++a) {
    const Joint<double>& joint = assembly.actuatorJoint(a);
    if (!joint.motor->hasElectricalModel())
      throw InputError("", "energy_model",
                       "electrical energy needs torque_constant and resistance in the motor of "
                       "joint '" +
                           joint.name + "'");
  }
}

}  // namespace

void addEnergyTerms(TermAssembly& assembly) {
  const JumpTask& task = assembly.task();
  const Layout& layout = assembly.layout();
  if (task.objective.energy == 0.0 && !task.gait.enabled && !layout.hasJumpCostOfTransport())
    return;
  checkElectricalModel(assembly);
  const bool smooth = task.energy_model != EnergyModel::MechanicalPaper;
  for (const PathPoint& point : layout.pathPoints()) {
    if (smooth) addPowerBalance(assembly, point);
    // Without an energy objective: a gait's (or a jump's eq. 29) power split, for its energy.
    if (task.objective.energy != 0.0) addEnergyQuadrature(assembly, point);
  }
}

}  // namespace jumpopt::trajopt::detail
