// A simulated multi-jump run measured cycle by cycle: footholds, steps, speed, flight time, the
// landings' error against the planned step, and the first cycle's cost of transport (eq. 38).

#include <algorithm>
#include <cmath>

#include "figure_helpers.hpp"
#include "jumpopt/report/drawing.hpp"
#include "jumpopt/report/summary.hpp"

namespace jumpopt::report {

namespace {

/// The drawing's point of the foot a stance stands on (its first foot), or -1.
int stanceFootPoint(const SimulationPhase& phase, const Model& model, const RobotTopology& top) {
  if (phase.stance_feet.empty()) return -1;
  for (std::size_t f = 0; f < model.feet.size() && f < top.feet.size(); ++f)
    if (model.feet[f].name == phase.stance_feet.front()) return top.feet[f];
  return -1;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace

GaitCycleMeasures measureGaitCycles(const SimulationData& sim, const Model& model,
                                    double planned_step) {
  GaitCycleMeasures out;
  if (!sim.samples() || sim.coordinates != model.coordinateNames()) return out;
  const RobotTopology top = robotTopology(model);
  std::vector<double> landing_time;
  const SimulationPhase* first_stance = nullptr;
  for (const SimulationPhase& phase : sim.phases) {
    if (phase.kind != "stance") continue;
    const int foot = stanceFootPoint(phase, model, top);
    if (foot < 0) continue;
    const std::vector<double> q = figure_detail::postureAt(sim, phase.start_time);
    out.landing_x.push_back(robotPose(model, q)[foot].x);
    landing_time.push_back(phase.start_time);
    if (!first_stance) first_stance = &phase;
  }
  if (out.landing_x.size() < 2) return out;
  for (std::size_t k = 0; k + 1 < out.landing_x.size(); ++k)
    out.steps.push_back(out.landing_x[k + 1] - out.landing_x[k]);
  out.cycles = static_cast<int>(out.steps.size());
  out.mean_step = mean(out.steps);
  const double span = landing_time.back() - landing_time.front();
  if (span > 0) out.speed = (out.landing_x.back() - out.landing_x.front()) / span;
  std::vector<double> flights, stances;
  for (const SimulationPhase& phase : sim.phases) {
    if (!(phase.end_time <= landing_time.back())) continue;  // the trailing phase
    (phase.kind == "flight" ? flights : stances).push_back(phase.end_time - phase.start_time);
  }
  out.mean_flight_time = mean(flights);
  out.mean_stance_time = mean(stances);
  if (std::isfinite(planned_step)) {
    out.landing_error = 0.0;
    for (double step : out.steps)
      out.landing_error = std::max(out.landing_error, std::abs(std::abs(step) - planned_step));
  }
  const double weight = model.totalMass() * model.gravity * std::abs(out.steps.front());
  if (weight > 0) out.cost_of_transport = first_stance->motor_energy / weight;
  return out;
}

}  // namespace jumpopt::report
