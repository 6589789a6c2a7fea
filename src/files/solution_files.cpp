#include "jumpopt/files/solution_files.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jumpopt/files/csv_table.hpp"
#include "jumpopt/files/format.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "objective_text.hpp"

namespace jumpopt::files {

namespace {

using nlohmann::json;

json nullable(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json rowMap(const std::vector<std::string>& names, const Eigen::MatrixXd& values) {
  json out = json::object();
  for (int i = 0; i < values.rows(); ++i) {
    std::vector<double> row(values.cols());
    for (int k = 0; k < values.cols(); ++k) row[k] = values(i, k);
    out[names[i]] = row;
  }
  return out;
}

std::vector<std::string> actuatorNames(const Model& model) {
  std::vector<std::string> names;
  for (int j : model.actuatedJoints()) names.push_back(model.joints[j].name);
  return names;
}

std::vector<std::string> rowLabels(const trajopt::JumpTask& task) {
  std::vector<std::string> labels;
  const ConstraintSet cs(task.model, task.stance_feet);
  for (const auto& row : cs.rows()) labels.push_back(row.label(task.model));
  return labels;
}

}  // namespace

std::string objectiveName(const trajopt::JumpTask& task) {
  const trajopt::ObjectiveWeights& w = task.objective;
  const char* energy = task.energy_model == trajopt::EnergyModel::Electrical
                           ? "electrical energy [J]"
                       : task.energy_model == trajopt::EnergyModel::MechanicalPaper
                           ? "mechanical energy [J], eq. (13) with |tau| |thetadot|"
                           : "mechanical energy [J], eq. (13)";
  return detail::objectiveText({
      {w.body_height, "-(body apex), eq. (11)"},
      {w.com_height, "-(CoM apex), eq. (10)"},
      {w.energy, energy},
      {w.cost_of_transport,
       task.gait.enabled ? "cost of transport, eq. (38)" : "cost of transport, eq. (29)"},
      {task.torque_regularization, "sum of squared torque coefficients"},
  });
}

std::string statusWord(const SolveResult& r) {
  return r.success() ? "solved" : std::string(toString(r.status));
}

namespace {

json solutionJson(const TaskFile& file, const trajopt::JumpSolution& s) {
  const trajopt::JumpTask& task = file.task;
  const trajopt::JumpTrajectory& t = s.trajectory;
  const Model model = trajopt::designedModel(task, t);  // the motors' limits at the optimized γ
  const int iz = model.bodyIndex(BodyAxis::Z);
  json j;
  j["format"] = kSolutionJson.name;
  j["version"] = kSolutionJson.version;
  j["robot"] = model.name;
  j["task"] = task.name;
  const auto& v = s.verification;
  j["summary"] = {
      {"status", statusWord(s.result)},
      {"message", s.result.message},
      {"solver_status", s.result.solver_status},
      {"iterations", s.result.iterations},
      {"solve_time_s", s.result.wall_time},
      {"objective", nullable(s.result.objective)},
      {"objective_name", objectiveName(task)},
      {"constraint_violation", nullable(s.result.constraint_violation)},
      {"h_max_predicted", s.predicted_apex},
      {"h_max_simulated", v.ran ? nullable(v.simulated_apex) : json(nullptr)},
      {"h_max_simulated_flight", v.ran ? nullable(v.simulated_flight_apex) : json(nullptr)},
      // The simulation's verdict on the plan (trajopt/verification_verdict.hpp): a plan can be
      // "solved" by the solver and "contradicted" by the simulation.
      {"verification", {{"status", trajopt::toString(v.status)}, {"reason", v.reason}}},
      {"height_metric", sim::toString(task.height_metric)},
      {"p", t.foot_x.empty() ? json(nullptr) : json(t.foot_x[0])},
      {"z1", iz >= 0 ? json(t.q(iz, 0)) : json(nullptr)},
      {"T", t.duration},
      {"simulated_stance_s", v.ran ? json(v.simulated_stance) : json(nullptr)},
      {"max_constraint_drift_m", s.max_constraint_drift},
      {"best_start", s.best_start},
      {"energy_J", t.energy},
      {"electrical_energy_J", nullable(t.electrical_energy)},
      {"simulated_energy_J", v.ran ? json(v.simulated_energy) : json(nullptr)},
      {"warnings", s.warnings},
  };
  if (t.gait) {
    const auto& g = *t.gait;
    double peak = 0.0;
    for (int a = 0; a < t.tau.rows(); ++a)
      peak = std::max(peak, t.tau.row(a).cwiseAbs().maxCoeff());
    j["gait"] = {{"desired_velocity", task.gait.desired_velocity},
                 {"touchdown_vertical_velocity", g.touchdown_vertical_velocity},
                 {"flight_time_s", g.flight_time},
                 {"step_length_m", g.step_length},
                 {"foot_clearance_m", g.foot_clearance},
                 {"cost_of_transport", g.cost_of_transport},
                 {"peak_torque_Nm", peak},
                 {"degenerate", !s.warnings.empty() && s.warnings[0].rfind("degenerate", 0) == 0}};
  }
  j["transcription"] = {{"knots", task.knots},
                        {"order", task.order},
                        {"scheme", trajopt::schemeName(task.scheme)},
                        {"variables", s.counts.variables},
                        {"fixed_variables", s.counts.fixed_variables},
                        {"equalities", s.counts.equalities},
                        {"inequalities", s.counts.inequalities}};
  json starts = json::array();
  for (const auto& st : s.starts)
    starts.push_back({{"status", std::string(toString(st.status))},
                      {"iterations", st.iterations},
                      {"time_s", st.wall_time},
                      {"objective", nullable(st.objective)},
                      {"h_max_predicted", st.apex}});
  j["starts"] = starts;
  j["coordinates"] = model.coordinateNames();
  const auto actuators = actuatorNames(model);
  j["actuators"] = actuators;
  const auto labels = rowLabels(task);
  j["constraint_rows"] = labels;
  j["feet_x"] = t.foot_x;
  // Knots and (Hermite–Simpson) midpoints carry the same columns.
  const auto samples = [&](const Eigen::VectorXd& time, const Eigen::MatrixXd& q,
                           const Eigen::MatrixXd& qd, const Eigen::MatrixXd& qdd,
                           const Eigen::MatrixXd& tau, const Eigen::MatrixXd& force) {
    return nlohmann::json{{"t", std::vector<double>(time.data(), time.data() + time.size())},
                          {"q", rowMap(model.coordinateNames(), q)},
                          {"qd", rowMap(model.coordinateNames(), qd)},
                          {"qdd", rowMap(model.coordinateNames(), qdd)},
                          {"tau", rowMap(actuators, tau)},
                          {"force", rowMap(labels, force)}};
  };
  j["knots"] = samples(t.time, t.q, t.qd, t.qdd, t.tau, t.force);
  if (t.midpoints) {
    // Hermite–Simpson: the values at the intervals' midpoints, one per interval, which the
    // midpoint dynamics and contact constraint hold at (q, qd: the Hermite interpolants).
    const auto& mid = *t.midpoints;
    j["midpoints"] = samples(mid.time, mid.q, mid.qd, mid.qdd, mid.tau, mid.force);
  }
  if (t.tau_coefficients.size() > 0) {
    j["tau_polynomial"] = {{"basis", "tau(t) = sum_i c_i (t / T)^i"},
                           {"T", t.duration},
                           {"coefficients", rowMap(actuators, t.tau_coefficients)}};
  }
  json motors = json::object();
  for (int jnt : model.actuatedJoints()) {
    const Motor& m = *model.joints[jnt].motor;
    motors[model.joints[jnt].name] = {{"tau_peak", m.gear_ratio * m.tau_max},
                                      {"omega_c", m.omega_c / m.gear_ratio},
                                      {"omega_max", m.omega_max / m.gear_ratio},
                                      {"braking", motorBrakingName(m.braking)}};
  }
  j["motors"] = motors;
  j["motor_envelope"] = trajopt::motorEnvelopeName(task.motor_envelope);
  // The design the trajectory is for: every actuator's γ, the task's link lengths.
  json gears = json::object();
  for (std::size_t a = 0; a < t.gear_ratio.size(); ++a)
    gears[actuators[a]] = {{"value", t.gear_ratio[a]},
                           {"free", a < task.gear_ratio.size() && task.gear_ratio[a].free}};
  json lengths = json::object();
  for (std::size_t i = 0; i < t.link_length.size() && i < task.link_lengths.size(); ++i)
    lengths[task.link_lengths[i].link] = {{"value", t.link_length[i]},
                                          {"free", task.link_lengths[i].length.free}};
  j["design"] = {{"gear_ratio", gears}, {"link_lengths", lengths}};
  return j;
}

/// One line per sample: t, q, q̇, τ, d (the columns of knots.csv).
std::string samplesCsv(Format format, const TaskFile& file, const Eigen::VectorXd& time,
                       const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd,
                       const Eigen::MatrixXd& tau, const Eigen::MatrixXd& force) {
  const Model& model = file.task.model;
  std::string out = csvFormatLine(format) + "t [s]";
  for (const auto& c : model.coordinateNames()) out += "," + columnHeader("q." + c, "");
  for (const auto& c : model.coordinateNames()) out += "," + columnHeader("qd." + c, "");
  for (const auto& a : actuatorNames(model)) out += "," + columnHeader("tau." + a, "N m");
  for (const auto& r : rowLabels(file.task)) out += "," + columnHeader("d." + r, "N");
  out += "\n";
  for (int k = 0; k < time.size(); ++k) {
    out += fmt::format("{:.17g}", time[k]);
    for (const Eigen::MatrixXd* block : {&q, &qd, &tau, &force})
      for (int i = 0; i < block->rows(); ++i) out += fmt::format(",{:.17g}", (*block)(i, k));
    out += "\n";
  }
  return out;
}

}  // namespace

std::string solutionJsonText(const TaskFile& file, const trajopt::JumpSolution& solution) {
  // Every name was checked at load; a path or a message may hold bytes that are not UTF-8
  // (Linux paths are bytes): they are written with U+FFFD rather than losing the results.
  return solutionJson(file, solution).dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

std::string midpointsCsv(const TaskFile& file, const trajopt::JumpTrajectory& t) {
  if (!t.midpoints) return "";
  const auto& mid = *t.midpoints;
  return samplesCsv(kMidpointsCsv, file, mid.time, mid.q, mid.qd, mid.tau, mid.force);
}

std::string knotsCsv(const TaskFile& file, const trajopt::JumpTrajectory& t) {
  return samplesCsv(kKnotsCsv, file, t.time, t.q, t.qd, t.tau, t.force);
}

std::string torqueCsv(const TaskFile& file, const trajopt::JumpTrajectory& t) {
  const auto actuators = actuatorNames(file.task.model);
  std::string out = csvFormatLine(kTorqueCsv) +
                    "# tau(t) = sum_i c_i (t / T)^i, T = " + fmt::format("{:.17g}", t.duration) +
                    " s\nactuator";
  for (int i = 0; i < t.tau_coefficients.cols(); ++i) out += ",c" + std::to_string(i) + " [N m]";
  out += "\n";
  for (int a = 0; a < t.tau_coefficients.rows(); ++a) {
    out += io::csvField(actuators[a]);
    for (int i = 0; i < t.tau_coefficients.cols(); ++i)
      out += fmt::format(",{:.17g}", t.tau_coefficients(a, i));
    out += "\n";
  }
  return out;
}

namespace {

/// The rows `names` of a solution's series as a matrix (one column per knot); std::runtime_error
/// naming the first missing or short row.
Eigen::MatrixXd rowsOf(const std::map<std::string, std::vector<double>>& series,
                       const std::vector<std::string>& names, std::size_t columns,
                       const char* what) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(names.size()), static_cast<Eigen::Index>(columns));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto it = series.find(names[i]);
    if (it == series.end()) throw std::runtime_error(std::string(what) + " has no row " + names[i]);
    if (it->second.size() != columns)
      throw std::runtime_error(std::string(what) + "." + names[i] + " has the wrong length");
    for (std::size_t k = 0; k < columns; ++k)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = it->second[k];
  }
  return m;
}

}  // namespace

trajopt::JumpTrajectory readWarmStart(const std::string& path, const trajopt::JumpTask& task) {
  const SolutionData data = readSolutionJson(path);
  try {
    const Model& model = task.model;
    const std::size_t n = data.t.size();
    trajopt::JumpTrajectory t;
    t.time = Eigen::Map<const Eigen::VectorXd>(data.t.data(), static_cast<Eigen::Index>(n));
    t.q = rowsOf(data.q, model.coordinateNames(), n, "knots.q");
    t.qd = rowsOf(data.qd, model.coordinateNames(), n, "knots.qd");
    t.qdd = rowsOf(data.qdd, model.coordinateNames(), n, "knots.qdd");
    const std::vector<std::string> actuators = actuatorNames(model);
    t.tau = rowsOf(data.tau, actuators, n, "knots.tau");
    t.force = rowsOf(data.force, rowLabels(task), n, "knots.force");
    if (!data.tau_coefficients.empty()) {
      // The coefficients themselves: the warm start then reproduces τ exactly, not a refit of
      // its knot samples (a resumed sweep gives the same points as an uninterrupted one).
      const std::size_t terms = data.tau_coefficients.begin()->second.size();
      t.tau_coefficients =
          rowsOf(data.tau_coefficients, actuators, terms, "tau_polynomial.coefficients");
    }
    if (!std::isfinite(data.T)) throw std::runtime_error("summary.T is missing");
    t.duration = data.T;
    t.foot_x = data.feet_x;
    // The design only for the same design variables: a held value in this task wins over the file's.
    if (data.gear_ratio.size() == actuators.size())
      for (const auto& name : actuators) t.gear_ratio.push_back(data.gear_ratio.at(name).value);
    bool same_links = data.link_lengths.size() == task.link_lengths.size();
    for (const auto& l : task.link_lengths)
      same_links = same_links && data.link_lengths.count(l.link) > 0;
    if (same_links)
      for (const auto& l : task.link_lengths)
        t.link_length.push_back(data.link_lengths.at(l.link).value);
    return t;
  } catch (const std::exception& e) {
    throw InputError(path, "knots",
                     std::string("does not match the task's robot and stance: ") + e.what());
  }
}

void writeSolutionFiles(const std::filesystem::path& dir, const TaskFile& file,
                        const trajopt::JumpSolution& s, bool simulation) {
  io::writeFileAtomically(dir / "solution.json", solutionJsonText(file, s));
  io::writeFileAtomically(dir / "knots.csv", knotsCsv(file, s.trajectory));
  if (s.trajectory.midpoints)
    io::writeFileAtomically(dir / "midpoints.csv", midpointsCsv(file, s.trajectory));
  if (s.trajectory.tau_coefficients.size() > 0)
    io::writeFileAtomically(dir / "torque.csv", torqueCsv(file, s.trajectory));
  if (s.verification.ran && simulation) {
    // The robot the verification simulated: a design task's, with the optimized γ and links
    // (the task's model would put the take-off state on other legs: another ballistic apex).
    const Model designed = trajopt::designedModel(file.task, s.trajectory);
    files::writeSimulationJson(dir / "simulation.json", designed, s.verification.simulation);
    files::writeSimulationCsv(dir / "simulation.csv", designed, s.verification.simulation);
  }
}

}  // namespace jumpopt::files
