#include "figure_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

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

namespace {

/// A band's colour by its kind: pale, so that the lines over it stay readable.
const char* bandColour(const std::string& kind) {
  if (kind == "stance") return "#dcefd3";
  if (kind == "flight") return "#e3ecf7";
  static const char* const others[] = {"#f6e3cf", "#eadcf0", "#f3f0c9", "#d6eeee"};
  return others[std::hash<std::string>{}(kind) % 4];
}

bool overlaps(const PhaseInterval& p, double t0, double t1) { return p.end > t0 && p.start < t1; }

}  // namespace

std::string phaseBands(const std::vector<PhaseInterval>& phases, double t0, double t1,
                       double label_at) {
  std::string out;
  int id = 100;  // objects 1.. are the figures' own (the ground)
  for (const PhaseInterval& p : phases) {
    if (!overlaps(p, t0, t1)) continue;
    const double a = 1e3 * std::max(p.start, t0), b = 1e3 * std::min(p.end, t1);
    out += fmt::format("set object {} rect from first {}, graph 0 to first {}, graph 1 fc rgb '{}' "
                       "fs solid 1.0 noborder behind\n",
                       id, num(a), num(b), bandColour(p.kind));
    // A label needs about 1/14 of the axis at this font size (6-8 characters).
    if ((b - a) > 1e3 * (t1 - t0) * std::max<std::size_t>(p.label.size(), 6) / 90.0)
      out += fmt::format("set label {} {} at first {}, graph {} center tc rgb '#556655' font "
                         "',11' front\n",
                         id, io::gnuplotString(p.label), num(0.5 * (a + b)), num(label_at));
    ++id;
  }
  return out;
}

std::string phaseBandKeys(const std::vector<PhaseInterval>& phases, double t0, double t1) {
  std::vector<std::string> kinds;
  std::string out;
  for (const PhaseInterval& p : phases) {
    if (!overlaps(p, t0, t1) || std::find(kinds.begin(), kinds.end(), p.kind) != kinds.end())
      continue;
    kinds.push_back(p.kind);
    out += fmt::format(", \\\n     keyentry with boxes fc rgb '{}' fs solid 1.0 title {}",
                       bandColour(p.kind), io::gnuplotString(p.kind));
  }
  return out;
}

std::string groundObjects(const GroundProfile& ground, double x0, double x1, double bottom) {
  std::string out;
  int id = 1;
  int edge = 200;  // the outline's arrows: above the guides' (1, 2, ...)
  const GroundSegment* previous = nullptr;
  for (const GroundSegment& g : ground.segments) {
    const double a = std::max(g.x0, x0), b = std::min(g.x1, x1);
    if (!(a < b) || id > 60) continue;
    // The piece's own line (not heightAt(): at a step, the ends belong to both pieces).
    const auto z = [&](double x) { return g.z0 + (g.z1 - g.z0) * (x - g.x0) / (g.x1 - g.x0); };
    out +=
        fmt::format("set object {} polygon from {},{} to {},{} to {},{} to {},{} to {},{} fc rgb "
                    "'#d9d0c1' fs solid 1.0 noborder behind\n",
                    id++, num(a), num(z(a)), num(b), num(z(b)), num(b), num(bottom), num(a),
                    num(bottom), num(a), num(z(a)));
    const auto line = [&](double xa, double za, double xb, double zb) {
      out += fmt::format("set arrow {} from {},{} to {},{} nohead lc rgb '#8c7b5e' lw 1.5 back\n",
                         edge++, num(xa), num(za), num(xb), num(zb));
    };
    if (previous && previous->x1 >= x0 && (previous->z1 != g.z0 || previous->x1 != g.x0))
      line(previous->x1, previous->z1, g.x0, g.z0);  // a riser (or a gap's edge)
    line(a, z(a), b, z(b));
    previous = &g;
  }
  for (const KeepOutBox& k : ground.keep_out) {
    if (!(k.x1 > x0 && k.x0 < x1) || id > 99) continue;
    out +=
        fmt::format("set object {} rect from {},{} to {},{} fc rgb '#CC3311' fs pattern 4 "
                    "border lc rgb '#CC3311' lw 1.5 behind\n",
                    id++, num(std::max(k.x0, x0)), num(k.z0), num(std::min(k.x1, x1)), num(k.z1));
  }
  return out;
}

std::string clearMarks() { return "unset arrow\nunset label\nunset object\n"; }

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
