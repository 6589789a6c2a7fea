// The optimizer's result files (see solution_files.hpp), moved out of solve_command.cpp so that
// `jumpopt sweep` writes the same files for every point.
#include "solution_files.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/trajectory_io.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt::cli {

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

std::string statusWord(const SolveResult& r) { return r.success() ? "solved" : std::string(toString(r.status)); }

json solutionJson(const TaskFile& file, const trajopt::JumpSolution& s) {
  const trajopt::JumpTask& task = file.task;
  const trajopt::JumpTrajectory& t = s.trajectory;
  const Model model = trajopt::designedModel(task, t);  // the motors' limits at the optimized γ
  const int iz = model.bodyIndex(BodyAxis::Z);
  json j;
  j["format"] = "jumpopt-solution";
  j["version"] = 1;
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
      {"objective_name", task.objective.com_height != 0 ? "-(CoM apex), eq. (10)" : "-(body apex), eq. (11)"},
      {"constraint_violation", nullable(s.result.constraint_violation)},
      {"h_max_predicted", v.predicted_apex},
      {"h_max_simulated", v.ran ? nullable(v.simulated_apex) : json(nullptr)},
      {"h_max_simulated_flight", v.ran ? nullable(v.simulated_flight_apex) : json(nullptr)},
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
    for (int a = 0; a < t.tau.rows(); ++a) peak = std::max(peak, t.tau.row(a).cwiseAbs().maxCoeff());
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
  const auto samples = [&](const Eigen::VectorXd& time, const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd,
                           const Eigen::MatrixXd& qdd, const Eigen::MatrixXd& tau, const Eigen::MatrixXd& force) {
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
    motors[model.joints[jnt].name] = {
        {"tau_peak", m.gear_ratio * m.tau_max},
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
    lengths[task.link_lengths[i].link] = {{"value", t.link_length[i]}, {"free", task.link_lengths[i].length.free}};
  j["design"] = {{"gear_ratio", gears}, {"link_lengths", lengths}};
  return j;
}

namespace {

/// One line per sample: t, q, q̇, τ, d (the columns of knots.csv).
std::string samplesCsv(const TaskFile& file, const Eigen::VectorXd& time, const Eigen::MatrixXd& q,
                       const Eigen::MatrixXd& qd, const Eigen::MatrixXd& tau, const Eigen::MatrixXd& force) {
  const Model& model = file.task.model;
  std::string out = "t [s]";
  for (const auto& c : model.coordinateNames()) out += ",q." + c;
  for (const auto& c : model.coordinateNames()) out += ",qd." + c;
  for (const auto& a : actuatorNames(model)) out += ",tau." + a + " [N m]";
  for (const auto& r : rowLabels(file.task)) out += ",d." + r + " [N]";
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

std::string midpointsCsv(const TaskFile& file, const trajopt::JumpTrajectory& t) {
  if (!t.midpoints) return "";
  const auto& mid = *t.midpoints;
  return samplesCsv(file, mid.time, mid.q, mid.qd, mid.tau, mid.force);
}

std::string knotsCsv(const TaskFile& file, const trajopt::JumpTrajectory& t) {
  return samplesCsv(file, t.time, t.q, t.qd, t.tau, t.force);
}

std::string torqueCsv(const TaskFile& file, const trajopt::JumpTrajectory& t) {
  const auto actuators = actuatorNames(file.task.model);
  std::string out = "# tau(t) = sum_i c_i (t / T)^i, T = " + fmt::format("{:.17g}", t.duration) + " s\nactuator";
  for (int i = 0; i < t.tau_coefficients.cols(); ++i) out += ",c" + std::to_string(i) + " [N m]";
  out += "\n";
  for (int a = 0; a < t.tau_coefficients.rows(); ++a) {
    out += actuators[a];
    for (int i = 0; i < t.tau_coefficients.cols(); ++i) out += fmt::format(",{:.17g}", t.tau_coefficients(a, i));
    out += "\n";
  }
  return out;
}

trajopt::JumpTrajectory readWarmStart(const std::string& path, const trajopt::JumpTask& task) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the warm-start result");
  json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (j.value("format", "") != "jumpopt-solution")
    throw InputError(path, "format", "expected a jumpopt-solution file (solution.json of `jumpopt solve`)");
  try {
    const Model& model = task.model;
    const auto& knots = j.at("knots");
    const auto time = knots.at("t").get<std::vector<double>>();
    const int n = static_cast<int>(time.size());
    trajopt::JumpTrajectory t;
    t.time = Eigen::Map<const Eigen::VectorXd>(time.data(), n);
    const auto fill = [&](const json& block, const std::vector<std::string>& names, Eigen::MatrixXd& m) {
      m.resize(static_cast<Eigen::Index>(names.size()), n);
      for (std::size_t i = 0; i < names.size(); ++i) {
        const auto row = block.at(names[i]).get<std::vector<double>>();
        if (static_cast<int>(row.size()) != n) throw std::runtime_error("row " + names[i] + " has the wrong length");
        for (int k = 0; k < n; ++k) m(static_cast<Eigen::Index>(i), k) = row[k];
      }
    };
    fill(knots.at("q"), model.coordinateNames(), t.q);
    fill(knots.at("qd"), model.coordinateNames(), t.qd);
    fill(knots.at("qdd"), model.coordinateNames(), t.qdd);
    fill(knots.at("tau"), actuatorNames(model), t.tau);
    fill(knots.at("force"), rowLabels(task), t.force);
    if (j.contains("tau_polynomial")) {
      // The coefficients themselves: the warm start then reproduces τ exactly, not a refit of
      // its knot samples (a resumed sweep gives the same points as an uninterrupted one).
      const auto& coefficients = j.at("tau_polynomial").at("coefficients");
      const auto names = actuatorNames(model);
      const int terms = static_cast<int>(coefficients.at(names.at(0)).size());
      t.tau_coefficients.resize(static_cast<Eigen::Index>(names.size()), terms);
      for (std::size_t a = 0; a < names.size(); ++a) {
        const auto row = coefficients.at(names[a]).get<std::vector<double>>();
        if (static_cast<int>(row.size()) != terms) throw std::runtime_error("tau_polynomial rows differ in length");
        for (int i = 0; i < terms; ++i) t.tau_coefficients(static_cast<Eigen::Index>(a), i) = row[i];
      }
    }
    t.duration = j.at("summary").at("T").get<double>();
    t.foot_x = j.at("feet_x").get<std::vector<double>>();
    if (j.contains("design")) {
      // Only for the same design variables: a held value in this task wins over the file's.
      const auto& design = j.at("design");
      const auto names = actuatorNames(model);
      if (design.at("gear_ratio").size() == names.size())
        for (const auto& name : names) t.gear_ratio.push_back(design.at("gear_ratio").at(name).at("value").get<double>());
      bool same_links = design.at("link_lengths").size() == task.link_lengths.size();
      for (const auto& l : task.link_lengths) same_links = same_links && design.at("link_lengths").contains(l.link);
      if (same_links)
        for (const auto& l : task.link_lengths)
          t.link_length.push_back(design.at("link_lengths").at(l.link).at("value").get<double>());
    }
    return t;
  } catch (const std::exception& e) {
    throw InputError(path, "knots", std::string("does not match the task's robot and stance: ") + e.what());
  }
}

void writeSolutionFiles(const std::filesystem::path& dir, const TaskFile& file, const trajopt::JumpSolution& s,
                        bool simulation) {
  io::writeFileAtomically(dir / "solution.json", solutionJson(file, s).dump(2) + "\n");
  io::writeFileAtomically(dir / "knots.csv", knotsCsv(file, s.trajectory));
  if (s.trajectory.midpoints) io::writeFileAtomically(dir / "midpoints.csv", midpointsCsv(file, s.trajectory));
  if (s.trajectory.tau_coefficients.size() > 0) io::writeFileAtomically(dir / "torque.csv", torqueCsv(file, s.trajectory));
  if (s.verification.ran && simulation) {
    io::writeSimulationJson(dir / "simulation.json", file.task.model, s.verification.simulation);
    io::writeSimulationCsv(dir / "simulation.csv", file.task.model, s.verification.simulation);
  }
}

}  // namespace jumpopt::cli
