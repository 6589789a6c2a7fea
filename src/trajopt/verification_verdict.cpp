#include "jumpopt/trajopt/verification_verdict.hpp"

#include <cmath>

#include <fmt/format.h>

namespace jumpopt::trajopt {

const char* toString(VerificationStatus status) {
  switch (status) {
    case VerificationStatus::NotRun:
      return "not run";
    case VerificationStatus::Verified:
      return "verified";
    case VerificationStatus::Contradicted:
      return "contradicted";
  }
  return "unknown";
}

namespace {

/// The simulator's own stop, as a reason ("" when it reached the apex).
std::string simulationReason(const sim::SimulationResult& simulation) {
  switch (simulation.status) {
    case sim::SimulationStatus::Completed:
      return "";
    case sim::SimulationStatus::Collided:
      return "collision: " + simulation.message;
    case sim::SimulationStatus::Slipped:
      return "slip: " + simulation.message;
    default:
      return fmt::format("simulation {}: {}", sim::toString(simulation.status), simulation.message);
  }
}

/// Whether the energy objective's measure is one the simulator also integrates.
bool energyIsSimulated(const JumpTask& task) {
  const bool energy_objective =
      task.objective.energy != 0.0 || task.objective.cost_of_transport != 0.0;
  return energy_objective && !task.gait.enabled && task.energy_model != EnergyModel::Electrical;
}

double relativeDifference(double predicted, double simulated) {
  return std::abs(predicted - simulated) / std::abs(simulated);
}

}  // namespace

VerificationVerdict judgeVerification(const JumpTask& task, const JumpTrajectory& t,
                                      const Verification& v) {
  VerificationVerdict out;
  if (!v.ran) return out;
  out.status = VerificationStatus::Contradicted;
  out.reason = simulationReason(v.simulation);
  if (!out.reason.empty()) return out;
  if (!std::isfinite(v.simulated_apex)) {
    out.reason = "no take-off: the simulated stance never leaves the ground";
    return out;
  }
  const double apex_off = relativeDifference(v.predicted_apex, v.simulated_apex);
  if (!(apex_off <= kApexTolerance)) {
    out.reason = fmt::format(
        "apex: predicted {:.4f} m, simulated {:.4f} m ({:.1f} % apart, tolerance {:.0f} %)",
        v.predicted_apex, v.simulated_apex, 100 * apex_off, 100 * kApexTolerance);
    return out;
  }
  if (energyIsSimulated(task)) {
    const double energy_off = relativeDifference(t.energy, v.simulated_energy);
    if (!(energy_off <= kEnergyTolerance)) {
      out.reason = fmt::format(
          "energy: planned {:.4f} J, simulated {:.4f} J ({:.1f} % apart, tolerance {:.0f} %)",
          t.energy, v.simulated_energy, 100 * energy_off, 100 * kEnergyTolerance);
      return out;
    }
  }
  out.status = VerificationStatus::Verified;
  out.reason.clear();
  return out;
}

}  // namespace jumpopt::trajopt
