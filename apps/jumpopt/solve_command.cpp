// `jumpopt solve TASK.yaml -o OUTDIR`: the trajectory optimizer, its open-loop verification in
// the simulator, and the result files (solution.json, knots.csv, torque.csv, simulation.*).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/io/trajectory_io.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/sim/gait.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "solution_files.hpp"
#include "task_overrides.hpp"

namespace jumpopt::cli {

namespace {

struct SolveArgs {
  std::string task;
  std::string output = "out/solve";
  int starts = cli::kNotGiven;
  int threads = 0;
  int processes = 0;
  int knots = cli::kNotGiven;
  int order = cli::kNotGiven;
  std::string transcription;
  std::string scheme;
  std::string motor_envelope;
  std::optional<double> friction;
  std::vector<std::string> sets;  ///< --set NAME=VALUE, in order
  std::string warm_start;
  int print_level = cli::kNotGiven;
  bool no_verify = false;
  bool no_report = false;
};

/// The stance tracking bandwidth ω T of the gait simulation's closed loop. 1 rather than the
/// simulator's default 4: the planned gait presses its foot against the friction cone's edge,
/// and stiffer corrections push it out (measured: 4 slips at the second touch-down with a 5 %
/// mass error, 1 completes 50 jumps with ±5 %).
constexpr double kGaitTracking = 1.0;

/// A gait's plan run for 50 cycles, closed loop (with ±5 % body mass) and open loop; the
/// closed-loop run replaces simulation.json, so that the report draws its paths (Fig. 11).
void simulateGaitCycles(const TaskFile& file, const trajopt::JumpSolution& s, const std::filesystem::path& dir) {
  const Model& model = file.task.model;
  const sim::GaitPlan plan = trajopt::gaitPlan(file.task, s.trajectory);
  sim::GaitSimulationOptions options;
  options.tracking_bandwidth = kGaitTracking;
  options.base.ground.mu = std::isfinite(file.task.friction_mu) ? file.task.friction_mu : options.base.ground.mu;
  options.base.ground.slope = file.task.slope;
  const auto cycle = sim::oneCycleError(model, plan, options);
  std::cout << fmt::format("periodic    one cycle from the planned post-impact state returns within {:.2g} m/rad, "
                           "{:.2g} m/s or rad/s, step {:.2g} m{}\n",
                           cycle.max_position_error, cycle.max_velocity_error, cycle.step_error,
                           cycle.completed ? "" : " (" + cycle.message + ")");
  sim::GaitSimulationResult closed;
  for (double scale : {1.0, 1.05, 0.95}) {
    options.body_mass_scale = scale;
    options.closed_loop = true;
    const auto c = sim::simulateGait(model, plan, options);
    options.closed_loop = false;
    const auto o = sim::simulateGait(model, plan, options);
    std::cout << fmt::format("gait sim    body mass x{:.2f}: closed loop {} of {} jumps ({}), open loop {} ({}: {})\n",
                             scale, c.jumps_completed, options.jumps, c.stop_reason, o.jumps_completed,
                             o.stop_reason, o.message);
    if (scale == 1.0) {
      closed = c;
      std::cout << fmt::format("            eta simulated {:.4f} (open loop {:.4f}) against {:.4f} planned\n",
                               c.cost_of_transport_simulated, o.cost_of_transport_simulated, plan.cost_of_transport);
    }
  }
  io::writeSimulationJson(dir / "simulation.json", model, closed.simulation);
  io::writeSimulationCsv(dir / "simulation.csv", model, closed.simulation);
}

int runSolve(const SolveArgs& args) {
  TaskFile file = loadTaskFile(args.task);
  trajopt::JumpTask& task = file.task;
  if (args.knots != cli::kNotGiven) task.knots = cli::wholeNumberOption("--knots", args.knots, 2, 2000);
  if (args.order != cli::kNotGiven) task.order = cli::wholeNumberOption("--order", args.order, 0, 2000);
  if (!args.transcription.empty()) {
    const auto transcription = trajopt::transcriptionFromName(args.transcription);
    if (!transcription)
      throw InputError("--transcription", "",
                       "expected " + trajopt::namesText(trajopt::kTranscriptionNames));
    task.transcription = *transcription;
  }
  if (!args.scheme.empty()) {
    const auto scheme = trajopt::schemeFromName(args.scheme);
    if (!scheme)
      throw InputError("--scheme", "", "expected " + trajopt::namesText(trajopt::kSchemeNames));
    task.scheme = *scheme;
  }
  cli::applyMotorEnvelope(task, args.motor_envelope);
  if (args.friction) cli::applyFriction(file, *args.friction);
  cli::applySettings(file, args.sets);
  trajopt::JumpSolveOptions options = solveOptions(file);
  if (args.print_level != cli::kNotGiven)
    options.solver.print_level = cli::wholeNumberOption("--print-level", args.print_level, 0, 12);
  options.starts = args.starts != cli::kNotGiven ? cli::wholeNumberOption("--starts", args.starts, 1, 10000) : file.starts;
  options.threads = cli::wholeNumberOption("--threads", args.threads, 0, 1024);
  cli::wholeNumberOption("--processes", args.processes, 0, 1024);
  // Starts side by side need processes (IPOPT/MUMPS is one solve at a time per process).
  options.processes = args.processes > 0 ? args.processes : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.verify = !args.no_verify;
  if (!args.warm_start.empty()) options.warm_start = readWarmStart(args.warm_start, task);

  const trajopt::JumpSolution s = [&] {
    try {
      return trajopt::solveJump(task, options);
    } catch (const InputError& e) {
      // Checks of the task against its robot (a gait on guided body, the posture of the
      // crouch, ...) know the field, not the file.
      if (e.file().empty()) throw e.inFile(args.task);
      throw;
    }
  }();
  const std::filesystem::path dir(args.output);
  std::filesystem::create_directories(dir);
  writeSolutionFiles(dir, file, s);
  const bool design = !task.gear_ratio.empty() || !task.link_lengths.empty();
  if (design) {
    // The robot the trajectory is for: `jumpopt simulate` and the report's drawings use it.
    io::writeFileAtomically(dir / "robot.yaml",
                            robotFileText(trajopt::designedModel(task, s.trajectory),
                                          "The robot of " + file.robot_path + " with the design of task '" + task.name +
                                              "' (gear ratios, link lengths),\nwritten by `jumpopt solve`" +
                                              (task.model.body.coordinates[1].friction > 0 ? " (with the task's guide friction)" : "")));
  } else {
    report::copyRobotFile(file.robot_path, dir);
  }

  const auto& t = s.trajectory;
  const int iz = task.model.bodyIndex(BodyAxis::Z);
  std::cout << fmt::format("task        {} ({} knots, order {}, {}, {} variables, {} equalities)\n", task.name,
                           task.knots, task.order,
                           task.scheme == trajopt::Scheme::HermiteSimpson ? "Hermite-Simpson" : "trapezoidal",
                           s.counts.variables, s.counts.equalities);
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
  for (std::size_t a = 0; a < task.gear_ratio.size() && a < t.gear_ratio.size(); ++a)
    std::cout << fmt::format("gamma       {:.3f} ({}{})\n", t.gear_ratio[a],
                             task.model.joints[task.model.actuatedJoints()[a]].name,
                             task.gear_ratio[a].free ? ", optimized" : "");
  for (std::size_t i = 0; i < task.link_lengths.size() && i < t.link_length.size(); ++i)
    std::cout << fmt::format("l           {:.2f} cm ({}{})\n", 100 * t.link_length[i], task.link_lengths[i].link,
                             task.link_lengths[i].length.free ? ", optimized" : "");
  std::cout << fmt::format("energy      {:.4f} J (eq. 13, |tau thetadot| on the knots)\n", t.energy);
  if (!t.gait && iz >= 0 && task.objective.cost_of_transport != 0.0) {
    const double rise = (task.height_metric == trajopt::HeightMetric::Body ? t.body_apex : t.com_apex) - t.q(iz, 0);
    std::cout << fmt::format("eta         {:.4f} (eq. 29, E / (m g (h_max - z[1])))\n",
                             t.energy / (task.model.totalMass() * task.model.gravity * rise));
  }
  if (t.gait) {
    const auto& g = *t.gait;
    std::cout << fmt::format("gait        flight {:.1f} ms, step {:.2f} cm, foot clearance {:.2f} cm, eta {:.4f} (eq. 38)\n",
                             1e3 * g.flight_time, 100 * g.step_length, 100 * g.foot_clearance, g.cost_of_transport);
  }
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
  if (t.gait && s.success() && !args.no_verify) simulateGaitCycles(file, s, dir);
  for (const auto& w : s.warnings) std::cout << "warning     " << w << "\n";
  if (design) std::cout << "robot       " << (dir / "robot.yaml").string() << " (the optimized design)\n";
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
  cmd->add_option("--processes", args->processes,
                  "Worker processes for the starts, solved side by side (0: one per core; 1: in this process, see --threads)");
  cmd->add_option("--threads", args->threads, "With --processes 1: worker threads for the starts' guesses (0: all cores)");
  cmd->add_option("--knots", args->knots, "Override the task's N");
  cmd->add_option("--order", args->order, "Override the task's S");
  cmd->add_option("--transcription", args->transcription,
                  trajopt::namesText(trajopt::kTranscriptionNames));
  cmd->add_option("--scheme", args->scheme,
                  trajopt::namesText(trajopt::kSchemeNames) + " (with transcription acceleration)");
  cmd->add_option("--friction", args->friction, "Guide friction d_f on the body's z rail [N]");
  cmd->add_option("--set", args->sets,
                  "NAME=VALUE: hold a task parameter at a value (the names of sweep --vary; repeatable)");
  cmd->add_option("--motor-envelope", args->motor_envelope,
                  "paper (eq. 17: braking limited like driving) or robot (each motor's braking, as simulated)");
  cmd->add_option("--warm-start", args->warm_start, "Start from a previous solution.json");
  cmd->add_option("--print-level", args->print_level, "IPOPT output level (0-12)");
  cmd->add_flag("--no-verify", args->no_verify, "Skip the open-loop simulation");
  cmd->add_flag("--no-report", args->no_report, "Do not write report.html");
  cmd->callback([args, &action]() { action = [args]() { return runSolve(*args); }; });
}

}  // namespace jumpopt::cli
