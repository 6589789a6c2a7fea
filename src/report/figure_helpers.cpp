#include "figure_helpers.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace jumpopt::report::figure_detail {

namespace {

// Okabe-Ito: distinguishable with colour-vision deficiencies and in greyscale print.
const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"};

double interpolate(const std::vector<double>& t, const std::vector<double>& y, double at) {
  if (t.empty()) return kNaN;
  if (at <= t.front()) return y.front();
  if (at >= t.back()) return y.back();
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  const double w = (t[i] - t[i - 1]) > 0 ? (at - t[i - 1]) / (t[i] - t[i - 1]) : 1.0;
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

const Motor* actuatorMotor(const Model* model, const std::string& actuator) {
  if (!model) return nullptr;
  for (const auto& joint : model->joints)
    if (joint.name == actuator && joint.motor) return &*joint.motor;
  return nullptr;
}

}  // namespace

const char* colour(std::size_t i) { return kColours[i % 6]; }

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.7g}", v) : std::string("?"); }

const std::vector<double>* col(const SimulationData& sim, const std::string& name) {
  return sim.column(name);
}

std::vector<double> postureAt(const SimulationData& sim, double at) {
  std::vector<double> q;
  const std::vector<double>& t = *col(sim, "t");
  for (const std::string& c : sim.coordinates) q.push_back(interpolate(t, *col(sim, "q." + c), at));
  return q;
}

/// Time range of the stance-focused plots: the first stance and a little of the flight for a
/// single jump; the first cycle (to the first touch-down after a flight, and a little more) when
/// there are several stances, since 50 cycles on one time axis show nothing; the whole run when
/// there is no take-off.
std::pair<double, double> stanceWindow(const SimulationData* sim, const SolutionData* sol) {
  double end = kNaN, start = 0.0;
  if (sim && sim->samples()) {
    const std::vector<double>& t = *col(*sim, "t");
    start = t.front();
    end = t.back();
    if (sim->stancePhaseCount() <= 1 && std::isfinite(sim->take_off_time))
      end = std::min(end, sim->take_off_time + 0.25 * (sim->take_off_time - start));
    if (sim->stancePhaseCount() > 1) {
      for (const SimulationEvent& e : sim->events)
        if (e.kind == "touch-down") {
          end = std::min(end, e.time + 0.15 * (e.time - start));
          break;
        }
    }
  }
  if (sol && !sol->t.empty()) {
    start = std::min(start, sol->t.front());
    if (!std::isfinite(end) || end < sol->t.back()) end = sol->t.back() * 1.05;
  }
  return {start, end};
}

std::string takeOffMarks(const SimulationData* sim, double t0, double t1) {
  if (!sim) return {};
  std::string out;
  int i = 0;
  for (const SimulationEvent& e : sim->events) {
    if (e.kind != "take-off" && e.kind != "touch-down") continue;
    const double ms = 1e3 * e.time;
    if (!(e.time >= t0 && e.time <= t1)) continue;
    out += fmt::format(
        "set arrow {} from {}, graph 0 to {}, graph 1 nohead dt 2 lw 1.2 lc rgb '#777777' back\n",
        100 + i, ms, ms);
    out += fmt::format("set label {} {} at {}, graph 0.97 right rotate by 90 offset -0.7,0 tc rgb "
                       "'#555555' font ',12' front\n",
                       100 + i, io::gnuplotString(e.kind), ms);
    ++i;
  }
  return out;
}

std::string clearMarks() { return "unset arrow\nunset label\n"; }

/// The joint-side motor of an actuator: the robot file's, else the solution's limits.
std::optional<Motor> motorFor(const Model* model, const SolutionData* sol,
                              const std::string& name) {
  if (const Motor* m = actuatorMotor(model, name)) return *m;
  if (sol) {
    auto it = sol->motors.find(name);
    if (it != sol->motors.end()) {
      Motor m;
      m.gear_ratio = 1.0;
      m.tau_max = it->second.tau_peak;
      m.omega_c = it->second.omega_c;
      m.omega_max = it->second.omega_max;
      m.braking = it->second.braking;
      return m;
    }
  }
  return std::nullopt;
}

std::vector<std::string> angleCoordinates(const std::vector<std::string>& coordinates) {
  std::vector<std::string> out;
  for (const std::string& c : coordinates)
    if (c != "x" && c != "z") out.push_back(c);
  return out;
}

/// Feet with force columns in the history ("foot.fx").
std::vector<std::string> forceFeet(const SimulationData& sim) {
  std::vector<std::string> feet;
  for (const auto& [name, values] : sim.history) {
    if (name.rfind("guide.", 0) == 0) continue;
    if (name.size() > 3 && name.compare(name.size() - 3, 3, ".fx") == 0)
      feet.push_back(name.substr(0, name.size() - 3));
  }
  return feet;
}

std::string multiplotLayout(int rows, int cols) {
  return fmt::format("set multiplot layout {},{}\n", rows, cols);
}

}  // namespace jumpopt::report::figure_detail
