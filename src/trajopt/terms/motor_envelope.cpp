// The motor envelope family: the motor polyhedron (eq. 17) of every actuator at every path
// point, as linear rows with γ held, or as a term in γ when the gear ratio is a design variable.
#include <string>

#include "families.hpp"
#include "linear_rows.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// The motor polyhedron of one actuator at one point with its gear ratio γ free, u = (γ),
/// w = (τ's variables, θ̇). Divided by γ / γ₀ so that its bounds stay constant (and equal the
/// held rows' at γ = γ₀): (γ₀/γ) τ ∈ ±γ₀ τ_max and (γ₀/γ) τ ± c γ₀ γ θ̇ ∈ ±c γ₀ ω_max with
/// c = τ_max / (ω_max − ω_c), i.e. the motor-side torque τ/γ and speed γ θ̇ on the speed-torque
/// curve. Exactly equivalent to the joint-side rows for γ > 0 (its bounds are positive).
class FreeGearMotor final : public TermOf<FreeGearMotor> {
 public:
  /// `coefficients` (rows x linear, row-major) at γ = γ₀ = `gear_reference`; the last linear
  /// input is the joint speed, the others the torque's.
  FreeGearMotor(TermShape shape, std::vector<double> coefficients, double gear_reference)
      : TermOf(std::move(shape)),
        coefficients_(std::move(coefficients)),
        gear_reference_(gear_reference) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* u, S* /*f*/, S* G) const {
    const std::size_t lin = linearCount();
    const S ratio = u[0] / gear_reference_;
    const S inverse = 1.0 / ratio;
    for (std::size_t j = 0; j < lin; ++j) {
      // γ / γ₀ at the speed (γ θ̇ is the motor's speed), γ₀ / γ at the torque.
      const S& factor = j + 1 == lin ? ratio : inverse;
      for (std::size_t r = 0; r < static_cast<std::size_t>(rowCount()); ++r)
        if (coefficients_[r * lin + j] != 0.0) G[r * lin + j] = factor * coefficients_[r * lin + j];
    }
  }

 private:
  std::vector<double> coefficients_;
  double gear_reference_ = 1.0;
};

/// Whether the motor polyhedron has eq. (17)'s mirrored rows |τ − γ b θ̇| ≤ b ω_max, which
/// limit braking like driving (see MotorEnvelope).
bool limitsBrakingAlongTheDrivingCurve(const JumpTask& task, const Motor& motor) {
  return task.motor_envelope == MotorEnvelope::Paper || motor.braking == MotorBraking::Mirrored;
}

void addFreeGearMotor(TermAssembly& assembly, PathPoint point, int a) {
  const Layout& layout = assembly.layout();
  const Joint<double>& joint = assembly.actuatorJoint(a);
  const Motor& motor = *joint.motor;
  const double gear = motor.gear_ratio;  // γ₀, the reference of the rows' scale
  const std::string at = TermAssembly::pointLabel(point) + "." + joint.name;
  TermShape shape;
  shape.nonlinear = {layout.gearRatio(a)};
  const Combination tau = layout.torqueAt(point, a);
  for (const auto& entry : tau) shape.linear.push_back(entry.first);
  shape.linear.push_back(layout.qdAt(point, joint.index));
  const int lin = static_cast<int>(shape.linear.size());
  const double peak = gear * motor.tau_max;
  shape.rows.push_back(assembly.addRow("motor_torque" + at, -peak, peak));
  std::vector<double> speed_weight{0.0};
  if (motor.omega_max > motor.omega_c) {
    // The held rows' |τ ± γ b θ̇| ≤ b ω_max at γ₀ (see addMotorEnvelopeTerms): b = c γ₀.
    const double c = motor.tau_max / (motor.omega_max - motor.omega_c);
    const double bound = c * gear * motor.omega_max;
    shape.rows.push_back(assembly.addRow("motor_speed+" + at, -bound, bound));
    speed_weight = {0.0, c * gear * gear};
    if (limitsBrakingAlongTheDrivingCurve(assembly.task(), motor)) {
      shape.rows.push_back(assembly.addRow("motor_speed-" + at, -bound, bound));
      speed_weight.push_back(-c * gear * gear);
    }
  }
  std::vector<double> coefficients(shape.rows.size() * lin, 0.0);
  for (std::size_t r = 0; r < shape.rows.size(); ++r) {
    for (std::size_t i = 0; i < tau.size(); ++i) coefficients[r * lin + i] = tau[i].second;
    coefficients[r * lin + lin - 1] = speed_weight[r];
  }
  assembly.add(std::make_unique<FreeGearMotor>(std::move(shape), std::move(coefficients), gear));
}

/// The held γ's rows: |τ| ≤ γ τ_max and eq. (17) with b = γ τ_max / (ω_max − ω_c) > 0:
/// |τ ± γ b θ̇| ≤ b ω_max.
void addHeldGearMotor(TermAssembly& assembly, PathPoint point, int a, LinearRowsBuilder& rows) {
  const Joint<double>& joint = assembly.actuatorJoint(a);
  const Motor& motor = *joint.motor;
  const std::string at = TermAssembly::pointLabel(point) + "." + joint.name;
  const Combination tau = assembly.layout().torqueAt(point, a);
  const double peak = motor.gear_ratio * motor.tau_max;
  rows.add(assembly.addRow("motor_torque" + at, -peak, peak), tau);
  if (motor.omega_max > motor.omega_c) {
    const double b = peak / (motor.omega_max - motor.omega_c);
    const Combination speed{{assembly.layout().qdAt(point, joint.index), motor.gear_ratio * b}};
    rows.add(assembly.addRow("motor_speed+" + at, -b * motor.omega_max, b * motor.omega_max),
             plus(tau, speed));
    if (limitsBrakingAlongTheDrivingCurve(assembly.task(), motor))
      rows.add(assembly.addRow("motor_speed-" + at, -b * motor.omega_max, b * motor.omega_max),
               plus(tau, scaled(speed, -1.0)));
  }
}

}  // namespace

void addMotorEnvelopeTerms(TermAssembly& assembly) {
  const Layout& layout = assembly.layout();
  for (const PathPoint& point : layout.pathPoints()) {
    LinearRowsBuilder held;
    for (int a = 0; a < layout.actuators(); ++a) {
      if (layout.gearRatio(a) >= 0)
        addFreeGearMotor(assembly, point, a);
      else
        addHeldGearMotor(assembly, point, a, held);
    }
    if (!held.empty()) assembly.add(held.finish());
  }
}

}  // namespace jumpopt::trajopt::detail
