// mujoco.json and mujoco.csv (validate.hpp): the replay's figures against the simulator's and the
// NLP's, and its trajectory. The report reads mujoco.csv (report::loadMujocoTrajectory).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jumpopt/files/csv_table.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/mujoco/validate.hpp"

namespace jumpopt::mujoco {

namespace {

using nlohmann::json;

json nullable(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// (a − b) / b in percent; NaN when either is missing.
double percent(double a, double b) { return 100.0 * (a - b) / b; }

/// The largest sum over the feet of the ground's normal force: from (f_x, f_z) pairs per foot.
double peakNormal(const std::vector<const std::vector<double>*>& fx,
                  const std::vector<const std::vector<double>*>& fz, double slope) {
  const double nx = -std::sin(slope), nz = std::cos(slope);
  double peak = kNaN;
  if (fx.empty()) return peak;
  for (std::size_t k = 0; k < fz.front()->size(); ++k) {
    double total = 0.0;
    for (std::size_t f = 0; f < fz.size(); ++f) total += nx * (*fx[f])[k] + nz * (*fz[f])[k];
    peak = std::isnan(peak) ? total : std::max(peak, total);
  }
  return peak;
}

double simulatorPeak(const report::SimulationData& sim, const std::vector<std::string>& feet,
                     double slope) {
  std::vector<const std::vector<double>*> fx, fz;
  for (const std::string& foot : feet) {
    const auto* x = sim.column(foot + ".fx");
    const auto* z = sim.column(foot + ".fz");
    if (x && z) fx.push_back(x), fz.push_back(z);
  }
  return peakNormal(fx, fz, slope);
}

double nlpPeak(const report::SolutionData& s, const std::vector<std::string>& feet, double slope) {
  std::vector<const std::vector<double>*> fx, fz;
  for (const std::string& foot : feet) {
    auto x = s.force.find(foot + ".x");
    auto z = s.force.find(foot + ".z");
    if (x != s.force.end() && z != s.force.end())
      fx.push_back(&x->second), fz.push_back(&z->second);
  }
  return peakNormal(fx, fz, slope);
}

double simulatorEnergy(const report::SimulationData& sim) {
  if (sim.motor_energy.empty()) return kNaN;
  double total = 0.0;
  for (const auto& [name, value] : sim.motor_energy) total += value;
  return total;
}

json settingsJson(const ValidateOptions& o) {
  const auto& c = o.contact;
  return {{"timestep_s", c.timestep},
          {"integrator", c.integrator},
          {"solref", {c.time_constant, c.damping_ratio}},
          {"solimp", c.solimp},
          {"cone", "elliptic"},
          {"friction", std::isfinite(o.mu) ? o.mu : c.unbounded_friction},
          {"foot_radius_m", c.foot_radius},
          {"noslip_iterations", c.noslip_iterations},
          {"slope_rad", o.slope},
          {"tracking", o.tracking},
          {"jumps", o.jumps}};
}

std::string historyCsv(const ValidationResult& r) {
  std::string out = "t [s],phase";
  for (const auto& c : r.coordinates) out += "," + files::columnHeader("q." + c, "");
  for (const auto& c : r.coordinates) out += "," + files::columnHeader("qd." + c, "");
  for (const auto& a : r.actuators) out += "," + files::columnHeader("tau." + a, "N m");
  for (const auto& f : r.feet) out += "," + files::columnHeader(f + ".fn", "N");
  out += ",com.x [m],com.z [m]\n";
  for (const ValidationSample& s : r.history) {
    out += fmt::format("{},{}", s.time, s.phase);
    for (int i = 0; i < s.q.size(); ++i) out += fmt::format(",{}", s.q[i]);
    for (int i = 0; i < s.qd.size(); ++i) out += fmt::format(",{}", s.qd[i]);
    for (int i = 0; i < s.tau.size(); ++i) out += fmt::format(",{}", s.tau[i]);
    for (double f : s.normal_force) out += fmt::format(",{}", f);
    out += fmt::format(",{},{}\n", s.com.x(), s.com.y());
  }
  return out;
}

}  // namespace

Model resultFolderModel(const std::filesystem::path& dir,
                        const report::SimulationData* simulation) {
  Model model = loadRobotFile((dir / "robot.yaml").string());
  if (!simulation || !std::isfinite(simulation->vertical_guide_friction)) return model;
  BodyCoordinate& z = model.body.coordinates[static_cast<int>(BodyAxis::Z)];
  double rails = 0.0;
  for (const auto& foot : model.feet)
    if (foot.rail && foot.rail->held == BodyAxis::X) rails += foot.rail->friction;
  if (z.mode == CoordinateMode::Free)
    z.friction = std::max(0.0, simulation->vertical_guide_friction - rails);
  return model;
}

void writeValidationFiles(const std::filesystem::path& dir, const ValidationResult& r,
                          const report::SolutionData& solution,
                          const report::SimulationData* simulation) {
  const double slope = r.options.slope;
  json j;
  j["format"] = "jumpopt-mujoco";
  j["version"] = 1;
  j["engine"] = r.engine;
  j["robot"] = solution.robot;
  j["status"] = r.status;
  j["message"] = r.message;
  j["settings"] = settingsJson(r.options);
  j["mujoco"] = {{"take_off_time_s", nullable(r.take_off_time)},
                 {"com_apex_m", nullable(r.com_apex)},
                 {"body_apex_m", nullable(r.body_apex)},
                 {"ballistic_com_apex_m", nullable(r.ballistic_com_apex)},
                 {"ballistic_body_apex_m", nullable(r.ballistic_body_apex)},
                 {"peak_normal_force_N", r.peak_normal_force},
                 {"stance_energy_J", r.stance_energy},
                 {"energy_J", r.energy},
                 {"max_slip_m", r.max_slip},
                 {"max_penetration_m", r.max_penetration},
                 {"jumps_completed", r.jumps_completed},
                 {"touchdown_times_s", r.touchdown_times}};
  const double nlp_peak = nlpPeak(solution, r.feet, slope);
  j["nlp"] = {{"T_s", nullable(solution.T)},
              {"h_max_predicted_m", nullable(solution.h_max_predicted)},
              {"energy_J", nullable(solution.energy)},
              {"peak_normal_force_N", nullable(nlp_peak)}};
  json diff = {{"take_off_vs_plan_T_ms", nullable(1e3 * (r.take_off_time - solution.T))},
               {"energy_vs_nlp_percent", nullable(percent(r.stance_energy, solution.energy))},
               {"peak_normal_force_vs_nlp_percent",
                nullable(percent(r.peak_normal_force, nlp_peak))}};
  if (simulation) {
    const double sim_peak = simulatorPeak(*simulation, r.feet, slope);
    const double sim_energy = simulatorEnergy(*simulation);
    j["simulator"] = {{"status", simulation->status},
                      {"take_off_time_s", nullable(simulation->take_off_time)},
                      {"com_apex_m", nullable(simulation->com_apex)},
                      {"body_apex_m", nullable(simulation->body_apex)},
                      {"ballistic_com_apex_m", nullable(simulation->ballistic_com_apex)},
                      {"ballistic_body_apex_m", nullable(simulation->ballistic_body_apex)},
                      {"peak_normal_force_N", nullable(sim_peak)},
                      {"energy_J", nullable(sim_energy)}};
    diff["com_apex_vs_simulator_percent"] = nullable(percent(r.com_apex, simulation->com_apex));
    diff["body_apex_vs_simulator_percent"] = nullable(percent(r.body_apex, simulation->body_apex));
    diff["take_off_vs_simulator_ms"] =
        nullable(1e3 * (r.take_off_time - simulation->take_off_time));
    diff["energy_vs_simulator_percent"] = nullable(percent(r.stance_energy, sim_energy));
    diff["peak_normal_force_vs_simulator_percent"] =
        nullable(percent(r.peak_normal_force, sim_peak));
  }
  j["differences"] = diff;
  j["csv"] = "mujoco.csv";
  io::writeFileAtomically(dir / "mujoco.json", j.dump(2) + "\n");
  io::writeFileAtomically(dir / "mujoco.csv", historyCsv(r));
}

}  // namespace jumpopt::mujoco
