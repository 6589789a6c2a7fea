// `jumpopt solve TASK.yaml -o OUTDIR`: the trajectory optimizer, its open-loop verification in
// the simulator, and the result files (solution.json, knots.csv, torque.csv, simulation.*).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/io/trajectory_io.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"

namespace jumpopt::cli {

namespace {

struct SolveArgs {
  std::string task;
  std::string output = "out/solve";
  int starts = 0;
  int threads = 0;
  int knots = 0;
  int order = -1;
  std::string transcription;
  std::optional<double> friction;
  std::string warm_start;
  int print_level = -1;
  bool no_verify = false;
  bool no_report = false;
};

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

std::string statusWord(const SolveResult& r) { return r.success() ? "solved" : std::string(toString(r.status)); }

json solutionJson(const TaskFile& file, const trajopt::JumpSolution& s) {
  const trajopt::JumpTask& task = file.task;
  const Model& model = task.model;
  const trajopt::JumpTrajectory& t = s.trajectory;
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
      {"height_metric", task.height_metric == trajopt::HeightMetric::Body ? "body" : "com"},
      {"p", t.foot_x.empty() ? json(nullptr) : json(t.foot_x[0])},
      {"z1", iz >= 0 ? json(t.q(iz, 0)) : json(nullptr)},
      {"T", t.duration},
      {"simulated_stance_s", v.ran ? json(v.simulated_stance) : json(nullptr)},
      {"max_constraint_drift_m", s.max_constraint_drift},
      {"best_start", s.best_start},
  };
  j["transcription"] = {{"knots", task.knots},
                        {"order", task.order},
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
  std::vector<double> time(t.time.data(), t.time.data() + t.time.size());
  j["knots"] = {{"t", time},
                {"q", rowMap(model.coordinateNames(), t.q)},
                {"qd", rowMap(model.coordinateNames(), t.qd)},
                {"qdd", rowMap(model.coordinateNames(), t.qdd)},
                {"tau", rowMap(actuators, t.tau)},
                {"force", rowMap(labels, t.force)}};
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
                                      {"omega_max", m.omega_max / m.gear_ratio}};
  }
  j["motors"] = motors;
  return j;
}

std::string knotsCsv(const TaskFile& file, const trajopt::JumpTrajectory& t) {
  const Model& model = file.task.model;
  std::string out = "t [s]";
  for (const auto& c : model.coordinateNames()) out += ",q." + c;
  for (const auto& c : model.coordinateNames()) out += ",qd." + c;
  for (const auto& a : actuatorNames(model)) out += ",tau." + a + " [N m]";
  for (const auto& r : rowLabels(file.task)) out += ",d." + r + " [N]";
  out += "\n";
  for (int k = 0; k < t.time.size(); ++k) {
    out += fmt::format("{:.17g}", t.time[k]);
    for (int i = 0; i < t.q.rows(); ++i) out += fmt::format(",{:.17g}", t.q(i, k));
    for (int i = 0; i < t.qd.rows(); ++i) out += fmt::format(",{:.17g}", t.qd(i, k));
    for (int i = 0; i < t.tau.rows(); ++i) out += fmt::format(",{:.17g}", t.tau(i, k));
    for (int i = 0; i < t.force.rows(); ++i) out += fmt::format(",{:.17g}", t.force(i, k));
    out += "\n";
  }
  return out;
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
    t.duration = j.at("summary").at("T").get<double>();
    t.foot_x = j.at("feet_x").get<std::vector<double>>();
    return t;
  } catch (const std::exception& e) {
    throw InputError(path, "knots", std::string("does not match the task's robot and stance: ") + e.what());
  }
}

int runSolve(const SolveArgs& args) {
  TaskFile file = loadTaskFile(args.task);
  trajopt::JumpTask& task = file.task;
  if (args.knots > 0) task.knots = args.knots;
  if (args.order >= 0) task.order = args.order;
  if (!args.transcription.empty()) {
    if (args.transcription == "acceleration") task.transcription = trajopt::Transcription::AccelerationLevel;
    else if (args.transcription == "projected") task.transcription = trajopt::Transcription::Consistent;
    else if (args.transcription == "paper") task.transcription = trajopt::Transcription::Paper;
    else throw InputError("--transcription", "", "expected acceleration, projected or paper");
  }
  if (args.friction) task.model.body.coordinates[1].friction = *args.friction;
  trajopt::JumpSolveOptions options;
  options.solver = file.solver;
  if (args.print_level >= 0) options.solver.print_level = args.print_level;
  options.starts = args.starts > 0 ? args.starts : file.starts;
  options.threads = args.threads;
  options.verify = !args.no_verify;
  if (!args.warm_start.empty()) options.warm_start = readWarmStart(args.warm_start, task);

  const trajopt::JumpSolution s = trajopt::solveJump(task, options);
  const std::filesystem::path dir(args.output);
  std::filesystem::create_directories(dir);
  io::writeFileAtomically(dir / "solution.json", solutionJson(file, s).dump(2) + "\n");
  io::writeFileAtomically(dir / "knots.csv", knotsCsv(file, s.trajectory));
  if (s.trajectory.tau_coefficients.size() > 0) io::writeFileAtomically(dir / "torque.csv", torqueCsv(file, s.trajectory));
  if (s.verification.ran) {
    io::writeSimulationJson(dir / "simulation.json", task.model, s.verification.simulation);
    io::writeSimulationCsv(dir / "simulation.csv", task.model, s.verification.simulation);
  }
  report::copyRobotFile(file.robot_path, dir);

  const auto& t = s.trajectory;
  const int iz = task.model.bodyIndex(BodyAxis::Z);
  std::cout << fmt::format("task        {} ({} knots, order {}, {} variables, {} equalities)\n", task.name,
                           task.knots, task.order, s.counts.variables, s.counts.equalities);
  std::cout << fmt::format("status      {} ({}), {} iterations, {:.1f} ms\n", statusWord(s.result),
                           s.result.solver_status, s.result.iterations, 1e3 * s.result.wall_time);
  if (!s.result.message.empty() && !s.result.success()) std::cout << "message     " << s.result.message << "\n";
  std::cout << fmt::format("objective   {:.6f}\n", s.result.objective);
  std::cout << fmt::format("h_max       {:.4f} m predicted ({})\n", s.verification.predicted_apex,
                           task.height_metric == trajopt::HeightMetric::Body ? "body, eq. 11" : "CoM, eq. 10");
  for (std::size_t f = 0; f < t.foot_x.size(); ++f)
    std::cout << fmt::format("p           {:.2f} cm ({})\n", 100 * t.foot_x[f], task.model.feet[task.stance_feet[f]].name);
  if (iz >= 0) std::cout << fmt::format("z[1]        {:.2f} cm\n", 100 * t.q(iz, 0));
  std::cout << fmt::format("T           {:.1f} ms\n", 1e3 * t.duration);
  if (options.starts > 1) {
    int reached = 0;
    for (const auto& st : s.starts)
      if (std::abs(st.objective - s.result.objective) <= 1e-4 * std::abs(s.result.objective)) ++reached;
    double lo = 1e300, hi = -1e300;
    for (const auto& st : s.starts) lo = std::min(lo, st.apex), hi = std::max(hi, st.apex);
    std::cout << fmt::format("starts      {}: best is start {}, {} reach it; h_max spread {:.4f}–{:.4f} m\n",
                             options.starts, s.best_start, reached, lo, hi);
  }
  if (s.verification.ran) {
    const auto& v = s.verification;
    std::cout << fmt::format("simulated   {:.4f} m from the simulated take-off ({:+.2f} % predicted vs simulated), "
                             "stance {:.1f} ms, flight apex {:.4f} m ({})\n",
                             v.simulated_apex, 100 * v.relative_error(), 1e3 * v.simulated_stance,
                             v.simulated_flight_apex, sim::toString(v.simulation.status));
  }
  std::cout << "results     " << (dir / "solution.json").string() << "\n";
  if (!args.no_report) writeReportFor(dir.string(), "");
  return s.success() ? 0 : 1;
}

}  // namespace

void addSolveCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* cmd = app.add_subcommand("solve", "Optimize a jump (direct collocation on IPOPT) and verify it by simulation");
  cmd->add_option("task", args->task, "Task file (YAML)")->required();
  cmd->add_option("-o,--output", args->output, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--starts", args->starts, "Multistart: solve from K perturbed guesses, keep the best");
  cmd->add_option("--threads", args->threads, "Worker threads for the starts (0: all cores)");
  cmd->add_option("--knots", args->knots, "Override the task's N");
  cmd->add_option("--order", args->order, "Override the task's S");
  cmd->add_option("--transcription", args->transcription, "acceleration, projected or paper");
  cmd->add_option("--friction", args->friction, "Guide friction d_f on the body's z rail [N]");
  cmd->add_option("--warm-start", args->warm_start, "Start from a previous solution.json");
  cmd->add_option("--print-level", args->print_level, "IPOPT output level (0-12)");
  cmd->add_flag("--no-verify", args->no_verify, "Skip the open-loop simulation");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html");
  cmd->callback([args, &action]() { action = [args]() { return runSolve(*args); }; });
}

}  // namespace jumpopt::cli
