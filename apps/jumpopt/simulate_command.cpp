// `jumpopt simulate ROBOT.yaml ...`: one forward simulation (stance, take-off, flight,
// study/simulate_run.hpp), a summary on stdout and the full result in OUTDIR/simulation.csv and
// OUTDIR/simulation.json (files/simulation_files.hpp).

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/sim/grid_search.hpp"
#include "jumpopt/study/simulate_run.hpp"
#include "text_parsing.hpp"

namespace jumpopt::cli {

namespace {

struct SimulateArgs {
  std::string robot;
  std::string torque = "max";
  std::optional<double> p;
  std::optional<double> z1;
  std::optional<std::string> q;  ///< given, even empty: an error rather than the default posture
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

/// The start: coordinates from --q, or the static posture at --p/--z1.
study::SimulationStart startFrom(const SimulateArgs& args, const Model& model,
                                 const sim::SimulationOptions& options) {
  if (args.q) {
    if (args.p || args.z1) throw InputError("", "--q", "give either --q or --p/--z1, not both");
    return study::startAtCoordinates(model, parseList(*args.q, "--q"), options.ground);
  }
  // No seed is the library's default (single_dof_leg.yaml's); an empty --seed is an error.
  const std::vector<double> seed =
      args.seed ? parseList(*args.seed, "--seed") : std::vector<double>{};
  if (args.seed && seed.empty())
    throw InputError("", "--seed",
                     fmt::format("expected {} joint angles, got 0", model.joints.size()));
  // startAtPosture() checks this too; here the error tells which flag to use instead.
  const int z = static_cast<int>(BodyAxis::Z);
  if (model.bodyIndex(BodyAxis::Z) < 0 || model.body.coordinates[z].mode != CoordinateMode::Free)
    throw InputError(
        args.robot, "body.coordinates.z",
        "the start posture from --p/--z1 sets the body's height z, which is not a free "
        "coordinate of this robot; give the posture with --q");
  return study::startAtPosture(model, args.p.value_or(0.0775), args.z1.value_or(0.03), seed,
                               options, args.robot);
}

/// The setup from the command line. The library's errors name SimulateSetup's fields; the user
/// knows the flags.
study::SimulateSetup setupFrom(const SimulateArgs& args) {
  static const std::map<std::string, std::string> kFlags = {
      {"rtol", "--rtol"},      {"q", "--q"},         {"joint_seed", "--seed"},
      {"p/z1", "--p/--z1"},    {"kp", "--kp"},       {"kd", "--kd"},
      {"samples", "--torque"}, {"until", "--until"}, {"polynomial", "--torque"},
      {"flight", "--flight"}};
  try {
    study::SimulateSetup setup;
    setup.model = loadRobotFile(args.robot);
    if (args.friction) {
      if (!(*args.friction >= 0))
        throw InputError("", "--friction", "expected a guide friction d_f >= 0 [N]");
      setup.model = sim::withBodyRailFriction(setup.model, *args.friction);
    }
    const Model& model = setup.model;
    if (model.feet.empty())
      throw InputError(args.robot, "feet", "the robot has no foot to stand on");
    study::setTolerances(setup.options, args.rtol);
    if (!(args.time_limit > 0)) throw InputError("", "--time-limit", "expected a time > 0 [s]");
    setup.options.end_time = args.time_limit;
    study::setStopCondition(setup.options, args.until);
    setup.start = startFrom(args, model, setup.options);
    study::setTorqueLaws(setup, args.torque, args.flight, args.kp, args.kd);
    study::validate(setup);
    return setup;
  } catch (const InputError& e) {
    const auto flag = kFlags.find(e.field());
    if (!e.file().empty() || flag == kFlags.end()) throw;
    throw InputError("", flag->second, e.message());
  }
}

int runSimulate(const SimulateArgs& args) {
  const study::SimulateSetup setup = setupFrom(args);
  const std::filesystem::path dir(args.output);
  // Claimed before simulating, so that a second run into the folder fails at once.
  const io::FolderLock claim = io::FolderLock::claim(dir);
  const study::SimulateRun run = study::runSimulation(setup);
  std::cout << io::terminalText(fmt::format("robot: {} ({})\n", setup.model.name, args.robot) +
                                study::summaryText(setup, run));
  const auto written = study::writeSimulateFolder(dir, setup, run, args.robot);
  std::cout << io::terminalText("wrote " + written[0].string() + " and " + written[1].string())
            << "\n";
  if (!args.no_report) writeReportFor(dir.string());
  if (!run.result.ok()) {
    std::cerr << "jumpopt: error: the simulation did not complete: "
              << sim::toString(run.result.status) << ": " << io::terminalText(run.result.message)
              << "\n";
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
                  "Stance torque: max (the motors' speed-torque limit, pushing up), zero, a "
                  "CSV file of samples (header line; t [s], then one torque [N m] per actuator; "
                  "linear between samples, zero after the last), or the torque.csv of a "
                  "`jumpopt solve` folder (its polynomial, held after T until take-off)")
      ->capture_default_str();
  CLI::Option* p =
      cmd->add_option("--p", args->p, "Foot position along the ground [m] (default 0.0775)");
  CLI::Option* z1 = cmd->add_option("--z1", args->z1, "Initial body height [m] (default 0.03)");
  CLI::Option* q =
      cmd->add_option("--q", args->q,
                      "Initial coordinates instead of --p/--z1, comma-separated in q order, e.g. "
                      "\"0,0.03,-1,2.7\"; feet within 1 um of the ground start in stance");
  CLI::Option* seed =
      cmd->add_option("--seed", args->seed,
                      "Inverse-kinematics seed for --p/--z1, one angle per joint [rad] "
                      "(default -1,2.7: the single leg's knee-up branch)");
  cmd->add_option("--flight", args->flight, "Flight torque: zero or pd")->capture_default_str();
  CLI::Option* kp =
      cmd->add_option("--kp", args->kp, "PD stiffness [N m/rad] toward the initial posture")
          ->capture_default_str();
  CLI::Option* kd =
      cmd->add_option("--kd", args->kd, "PD damping [N m s/rad]")->capture_default_str();
  cmd->add_option("--until", args->until, "Stop at: takeoff, apex, jumps:N or time:T")
      ->capture_default_str();
  CLI::Option* time_limit =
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
  // --q gives the start itself: the posture flags would be ignored.
  q->excludes(p)->excludes(z1)->excludes(seed);
  cmd->callback([&action, args, kp, kd, time_limit] {
    // Flags that the chosen stop condition or flight law would ignore.
    if ((kp->count() > 0 || kd->count() > 0) && args->flight != "pd")
      throw CLI::ValidationError("--kp/--kd", "the PD gains need --flight pd");
    if (time_limit->count() > 0 && args->until.rfind("time:", 0) == 0)
      throw CLI::ValidationError("--time-limit", "--until time:T sets the end time itself");
    action = [args] { return runSimulate(*args); };
  });
}

}  // namespace jumpopt::cli
