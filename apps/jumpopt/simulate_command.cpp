// `jumpopt simulate ROBOT.yaml ...`: one forward simulation (stance, take-off, flight), a
// summary on stdout and the full result in OUTDIR/simulation.csv and OUTDIR/simulation.json.

#include <charconv>
#include <cmath>
#include <utility>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "text_parsing.hpp"
#include "jumpopt/files/result_folder.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/controllers.hpp"
#include "jumpopt/sim/grid_search.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::cli {

namespace {

struct SimulateArgs {
  std::string robot;
  std::string torque = "max";
  std::optional<double> p;
  std::optional<double> z1;
  std::optional<std::string> q;     ///< given, even empty: an error rather than the default posture
  std::optional<std::string> seed;
  std::string flight = "zero";
  double kp = 10.0;
  double kd = 0.3;
  std::string until = "apex";
  double time_limit = 2.0;
  double rtol = 1e-8;
  std::optional<double> friction;
  std::string output = ".";
  bool no_report = false;
};

/// A torque file: a header line (t, then one name per actuator), then rows of numbers.
/// Lines starting with '#' and blank lines are skipped.
sim::SampledTorque readTorqueFile(const std::string& path, const Model& model) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the torque file");
  std::string line;
  int line_number = 0;
  std::vector<std::string> header;
  std::vector<double> times;
  std::vector<std::vector<double>> rows;
  const int columns = 1 + model.actuatorCount();
  while (std::getline(in, line)) {
    ++line_number;
    const std::string text = io::trim(line);
    if (text.empty() || text[0] == '#') continue;
    const std::vector<std::string> fields = io::split(text, ',');
    const std::string where = "line " + std::to_string(line_number);
    if (header.empty()) {
      header = fields;
      if (static_cast<int>(fields.size()) != columns)
        throw InputError(path, where,
                         fmt::format("expected a header with {} columns (t [s], then one torque "
                                     "[N m] per actuator), got {}",
                                     columns, fields.size()));
      double ignored = 0.0;
      const std::string first = io::trim(fields[0]);
      if (std::from_chars(first.data(), first.data() + first.size(), ignored).ec == std::errc())
        throw InputError(path, where, "expected a header line of column names, got numbers");
      continue;
    }
    if (static_cast<int>(fields.size()) != columns)
      throw InputError(path, where, fmt::format("expected {} values, got {}", columns, fields.size()));
    std::vector<double> values;
    try {
      for (const std::string& field : fields) values.push_back(parseNumber(io::trim(field), where));
    } catch (const InputError& e) {
      throw e.inFile(path);  // parseNumber knows the line, not the file
    }
    if (!times.empty() && !(values[0] > times.back()))
      throw InputError(path, where, "the times must increase strictly");
    times.push_back(values[0]);
    rows.emplace_back(values.begin() + 1, values.end());
  }
  if (times.empty()) throw InputError(path, "", "no torque samples");
  Eigen::MatrixXd matrix(static_cast<Eigen::Index>(rows.size()), model.actuatorCount());
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int k = 0; k < model.actuatorCount(); ++k) matrix(static_cast<Eigen::Index>(r), k) = rows[r][k];
  // After the last sample the motors are off (an optimized stance profile ends at take-off).
  return sim::SampledTorque(times, matrix, true);
}

void parseUntil(const std::string& text, sim::SimulationOptions& options) {
  if (text == "takeoff") {
    options.stop = sim::StopAt::TakeOff;
  } else if (text == "apex") {
    options.stop = sim::StopAt::Apex;
  } else if (text.rfind("jumps:", 0) == 0) {
    const double n = parseNumber(text.substr(6), "--until");
    if (!(n >= 1) || n != std::floor(n) || n > 1000)
      throw InputError("", "--until", "jumps:N needs an integer N in [1, 1000]");
    options.stop = sim::StopAt::Touchdowns;
    options.jumps = static_cast<int>(n);
  } else if (text.rfind("time:", 0) == 0) {
    const double t = parseNumber(text.substr(5), "--until");
    if (!(t > 0)) throw InputError("", "--until", "time:T needs T > 0");
    options.stop = sim::StopAt::Time;
    options.end_time = t;
  } else {
    throw InputError("", "--until", "expected takeoff, apex, jumps:N or time:T, got '" + text + "'");
  }
}

std::string stateText(const Model& model, const sim::State& state) {
  const std::vector<std::string> names = model.coordinateNames();
  std::string out;
  for (int i = 0; i < model.dof(); ++i) {
    const std::string unit = files::coordinateUnit(model, i);
    out += fmt::format("    {:<8} q = {:>11.6f} {:<3}  qd = {:>11.6f} {}/s\n", names[i], state.q[i],
                       unit, state.qd[i], unit);
  }
  return out;
}

std::string heightText(double value) {
  return std::isfinite(value) ? fmt::format("{:.4f} m", value) : std::string("-");
}

int runSimulate(const SimulateArgs& args) {
  Model model = loadRobotFile(args.robot);
  if (args.friction) {
    if (!(*args.friction >= 0))
      throw InputError("", "--friction", "expected a guide friction d_f >= 0 [N]");
    model = sim::withBodyRailFriction(model, *args.friction);
  }
  if (model.feet.empty()) throw InputError(args.robot, "feet", "the robot has no foot to stand on");

  sim::SimulationOptions options;
  if (!(args.rtol > 0 && args.rtol < 1)) throw InputError("", "--rtol", "expected 0 < rtol < 1");
  options.relative_tolerance = args.rtol;
  options.absolute_tolerance = std::min(1e-10, args.rtol * 1e-2);
  if (!(args.time_limit > 0)) throw InputError("", "--time-limit", "expected a time > 0 [s]");
  options.end_time = args.time_limit;
  parseUntil(args.until, options);

  // The initial state: a posture from (p, z1) by inverse kinematics, or given as q.
  sim::State initial;
  std::vector<int> stance;
  if (args.q) {
    if (args.p || args.z1) throw InputError("", "--q", "give either --q or --p/--z1, not both");
    const std::vector<double> q = parseList(*args.q, "--q");
    if (static_cast<int>(q.size()) != model.dof())
      throw InputError("", "--q", fmt::format("expected {} values ({}), got {}", model.dof(),
                                              fmt::join(model.coordinateNames(), ", "), q.size()));
    initial.q = Eigen::Map<const Eigen::VectorXd>(q.data(), model.dof());
    initial.qd = DofVector<double>::Zero(model.dof());
    const FrameKinematics<double> kin = forwardKinematics(model, initial.q, initial.qd);
    for (int f = 0; f < static_cast<int>(model.feet.size()); ++f) {
      const double height = options.ground.height(pointPosition(kin, footPoint(model, f)));
      if (std::abs(height) <= 1e-6) stance.push_back(f);
      else if (height < 0)
        throw InputError("", "--q", fmt::format("foot '{}' is {:.4g} m below the ground",
                                                model.feet[f].name, -height));
    }
  } else {
    sim::JumpSearchOptions posture_options;
    posture_options.simulation = options;
    if (args.seed) posture_options.joint_seed = parseList(*args.seed, "--seed");
    if (static_cast<int>(posture_options.joint_seed.size()) != static_cast<int>(model.joints.size()))
      throw InputError("", "--seed", fmt::format("expected {} joint angles, got {}",
                                                 model.joints.size(), posture_options.joint_seed.size()));
    const double p = args.p.value_or(0.0775);
    const double z1 = args.z1.value_or(0.03);
    const int z = model.bodyIndex(BodyAxis::Z);
    if (z < 0 || model.body.coordinates[static_cast<int>(BodyAxis::Z)].mode != CoordinateMode::Free)
      throw InputError(args.robot, "body.coordinates.z",
                       "the start posture from --p/--z1 sets the body's height z, which is not a free "
                       "coordinate of this robot; give the posture with --q");
    const sim::StartPosture posture = sim::startPosture(model, p, z1, posture_options);
    if (!posture.ok)
      throw InputError("", "--p/--z1", fmt::format("no start posture at p = {} m, z1 = {} m: {}", p,
                                                   z1, posture.reason));
    initial = posture.state;
    stance = {posture_options.foot};
  }

  // Controllers.
  std::unique_ptr<sim::Controller> stance_controller;
  if (args.torque == "max") {
    const std::vector<int> feet = stance.empty() ? std::vector<int>{0} : stance;
    stance_controller =
        std::make_unique<sim::MaxTorque>(model, sim::pushDirections(model, initial, feet));
  } else if (args.torque == "zero") {
    stance_controller = std::make_unique<sim::ZeroTorque>(model);
  } else {
    stance_controller = std::make_unique<sim::SampledTorque>(readTorqueFile(args.torque, model));
  }
  std::unique_ptr<sim::Controller> flight_controller;
  if (args.flight == "zero") {
    flight_controller = std::make_unique<sim::ZeroTorque>(model);
  } else if (args.flight == "pd") {
    // A NaN gain made the PD torque NaN, which the motor clamp turns into zero torque: a
    // zero-torque flight reported as a PD one.
    for (const auto& [name, gain] : {std::pair<const char*, double>{"--kp", args.kp}, {"--kd", args.kd}})
      if (!(std::isfinite(gain) && gain >= 0.0))
        throw InputError("", name, fmt::format("expected a finite gain >= 0, got {}", gain));
    Eigen::VectorXd target(model.actuatorCount());
    for (int k = 0; k < model.actuatorCount(); ++k)
      target[k] = initial.q[model.joints[model.actuatedJoints()[k]].index];
    flight_controller = std::make_unique<sim::JointPd>(model, target, args.kp, args.kd);
  } else {
    throw InputError("", "--flight", "expected zero or pd, got '" + args.flight + "'");
  }

  const std::filesystem::path dir(args.output);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the output directory '" + dir.string() + "': " + ec.message());

  const sim::SimulationResult result =
      sim::simulate(model, initial, stance, *stance_controller, *flight_controller, options);

  // Summary.
  std::cout << fmt::format("robot: {} ({})\n", model.name, args.robot);
  std::cout << fmt::format("stance: {}; flight: {}\n", stance_controller->describe(),
                           flight_controller->describe());
  std::cout << fmt::format("guide friction (vertical rails): {:.6g} N\n",
                           sim::verticalGuideFriction(model));
  std::cout << "initial state:\n" << stateText(model, initial);
  std::cout << fmt::format("status: {}{}\n", sim::toString(result.status),
                           result.message.empty() ? "" : " (" + result.message + ")");
  if (const sim::PhaseSummary* take_off = files::takeOffPhase(result)) {
    std::cout << fmt::format("take-off: t = {:.4f} ms\n", 1e3 * take_off->end_time);
    std::cout << "take-off state:\n" << stateText(model, take_off->end);
    std::cout << fmt::format("ballistic apex from take-off: body {}, CoM {}\n",
                             heightText(sim::ballisticBodyApex(model, take_off->end)),
                             heightText(sim::ballisticComApex(model, take_off->end)));
  } else {
    std::cout << "take-off: none\n";
  }
  std::cout << fmt::format("simulated apex: body {}, CoM {}\n", heightText(result.bodyApex()),
                           heightText(result.comApex()));
  Eigen::VectorXd energy = Eigen::VectorXd::Zero(model.actuatorCount());
  Eigen::VectorXd net = Eigen::VectorXd::Zero(model.actuatorCount());
  double friction = 0.0;
  for (const sim::PhaseSummary& phase : result.phases) {
    energy += phase.motor_energy;
    net += phase.motor_net_work;
    friction += phase.friction_work;
  }
  for (int k = 0; k < model.actuatorCount(); ++k)
    std::cout << fmt::format("motor '{}': energy {:.4f} J (integral of |tau thetadot|), net work "
                             "{:.4f} J\n",
                             model.joints[model.actuatedJoints()[k]].name, energy[k], net[k]);
  std::cout << fmt::format("guide friction work: {:.4f} J\n", friction);
  std::cout << fmt::format("phases: {}, events: {}, steps: {}, rhs evaluations: {}\n",
                           result.phases.size(), result.events.size(), result.steps,
                           result.rhs_evaluations);

  const std::filesystem::path csv = dir / "simulation.csv";
  const std::filesystem::path json = dir / "simulation.json";
  files::writeSimulationCsv(csv, model, result);
  files::writeSimulationJson(json, model, result);
  std::cout << "wrote " << csv.string() << " and " << json.string() << "\n";
  files::copyRobotFile(args.robot, dir);  // the folder is self-contained: `jumpopt report DIR`
  if (!args.no_report) writeReportFor(dir.string());
  if (!result.ok()) {
    std::cerr << "jumpopt: error: the simulation did not complete: " << sim::toString(result.status)
              << ": " << result.message << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void addSimulateCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate one jump: stance with a torque law, take-off, flight; write simulation.csv/.json");
  cmd->add_option("robot", args->robot, "Robot file (YAML)")->required();
  cmd->add_option("--torque", args->torque,
                  "Stance torque: max (the motors' speed-torque limit, pushing up), zero, or a "
                  "CSV file (header line; t [s], then one torque [N m] per actuator; linear "
                  "between samples, zero after the last)")
      ->capture_default_str();
  cmd->add_option("--p", args->p, "Foot position along the ground [m] (default 0.0775)");
  cmd->add_option("--z1", args->z1, "Initial body height [m] (default 0.03)");
  cmd->add_option("--q", args->q,
                  "Initial coordinates instead of --p/--z1, comma-separated in q order, e.g. "
                  "\"0,0.03,-1,2.7\"; feet within 1 um of the ground start in stance");
  cmd->add_option("--seed", args->seed,
                  "Inverse-kinematics seed for --p/--z1, one angle per joint [rad] "
                  "(default -1,2.7: the single leg's knee-up branch)");
  cmd->add_option("--flight", args->flight, "Flight torque: zero or pd")->capture_default_str();
  cmd->add_option("--kp", args->kp, "PD stiffness [N m/rad] toward the initial posture")
      ->capture_default_str();
  cmd->add_option("--kd", args->kd, "PD damping [N m s/rad]")->capture_default_str();
  cmd->add_option("--until", args->until, "Stop at: takeoff, apex, jumps:N or time:T")
      ->capture_default_str();
  cmd->add_option("--time-limit", args->time_limit, "Time limit for apex and jumps:N [s]")
      ->capture_default_str();
  cmd->add_option("--rtol", args->rtol, "Relative tolerance of the integrator")
      ->capture_default_str();
  cmd->add_option("--friction", args->friction,
                  "Guide friction d_f [N], all of it on the body's vertical rail");
  cmd->add_option("-o,--output", args->output, "Output directory (created if missing)")
      ->capture_default_str();
  cmd->add_flag("--no-report", args->no_report,
                "Do not write OUTDIR/report.html and OUTDIR/figures/ (jumpopt report OUTDIR does)");
  cmd->callback([&action, args] {
    action = [args] { return runSimulate(*args); };
  });
}

}  // namespace jumpopt::cli
