#include "jumpopt/study/simulate_run.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "jumpopt/files/result_folder.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/controllers.hpp"
#include "jumpopt/sim/grid_search.hpp"

namespace jumpopt::study {

namespace {

std::unique_ptr<sim::Controller> polynomialController(const SimulateSetup& setup) {
  const files::TorquePolynomialData& p = setup.polynomial;
  const auto actuators = static_cast<Eigen::Index>(setup.model.actuatorCount());
  if (static_cast<Eigen::Index>(p.coefficients.size()) != actuators || p.coefficients.empty() ||
      !(p.T > 0.0))
    throw InputError("", "polynomial",
                     fmt::format("expected T > 0 and one row of coefficients per actuator ({})",
                                 actuators));
  Eigen::MatrixXd coefficients(actuators, static_cast<Eigen::Index>(p.coefficients[0].size()));
  for (Eigen::Index a = 0; a < actuators; ++a) {
    if (static_cast<Eigen::Index>(p.coefficients[a].size()) != coefficients.cols())
      throw InputError("", "polynomial", "expected as many coefficients for every actuator");
    for (Eigen::Index i = 0; i < coefficients.cols(); ++i)
      coefficients(a, i) = p.coefficients[a][i];
  }
  // Held past T until the foot leaves, as the solve's verification does (the plan's stance
  // ends where the normal force reaches zero; cutting the torque there presses the foot back).
  return std::make_unique<sim::PolynomialTorque>(coefficients, p.T, false);
}

std::unique_ptr<sim::Controller> stanceController(const SimulateSetup& setup) {
  const Model& model = setup.model;
  switch (setup.stance_torque) {
    case StanceTorque::Max: {
      // A start in the air pushes, after its touch-down, as if foot 0 stood.
      const std::vector<int>& stance = setup.start.stance;
      const std::vector<int> feet = stance.empty() ? std::vector<int>{0} : stance;
      return std::make_unique<sim::MaxTorque>(model,
                                              sim::pushDirections(model, setup.start.state, feet));
    }
    case StanceTorque::Zero:
      return std::make_unique<sim::ZeroTorque>(model);
    case StanceTorque::Samples:
      if (setup.samples.torque.cols() != model.actuatorCount() ||
          setup.samples.torque.rows() != static_cast<Eigen::Index>(setup.samples.times.size()))
        throw InputError("", "samples",
                         fmt::format("expected one row per time and {} columns (one per actuator)",
                                     model.actuatorCount()));
      // After the last sample the motors are off (an optimized stance profile ends at take-off).
      return std::make_unique<sim::SampledTorque>(setup.samples.times, setup.samples.torque, true);
    case StanceTorque::Polynomial:
      return polynomialController(setup);
  }
  throw std::invalid_argument("runSimulation: unknown stance torque");
}

std::unique_ptr<sim::Controller> flightController(const SimulateSetup& setup) {
  const Model& model = setup.model;
  if (setup.flight_torque == FlightTorque::Zero) return std::make_unique<sim::ZeroTorque>(model);
  // A NaN gain made the PD torque NaN, which the motor clamp turns into zero torque: a
  // zero-torque flight reported as a PD one.
  for (const auto& [name, gain] :
       {std::pair<const char*, double>{"kp", setup.kp}, {"kd", setup.kd}})
    if (!(std::isfinite(gain) && gain >= 0.0))
      throw InputError("", name, fmt::format("expected a finite gain >= 0, got {}", gain));
  Eigen::VectorXd target(model.actuatorCount());
  for (int k = 0; k < model.actuatorCount(); ++k)
    target[k] = setup.start.state.q[model.joints[model.actuatedJoints()[k]].index];
  return std::make_unique<sim::JointPd>(model, target, setup.kp, setup.kd);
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

std::string takeOffText(const Model& model, const sim::SimulationResult& result) {
  const sim::PhaseSummary* take_off = files::takeOffPhase(result);
  if (!take_off) return "take-off: none\n";
  return fmt::format("take-off: t = {:.4f} ms\n", 1e3 * take_off->end_time) + "take-off state:\n" +
         stateText(model, take_off->end) +
         fmt::format("ballistic apex from take-off: body {}, CoM {}\n",
                     heightText(sim::ballisticBodyApex(model, take_off->end)),
                     heightText(sim::ballisticComApex(model, take_off->end)));
}

/// A number of the stop condition's text.
double stopNumber(const std::string& text) {
  const std::optional<double> value = io::parseFiniteNumber(text);
  if (!value) throw InputError("", "until", "expected a finite number, got '" + text + "'");
  return *value;
}

}  // namespace

void setStanceTorqueFile(SimulateSetup& setup, const std::filesystem::path& file) {
  const std::string name = file.string();
  // The first line tells the formats apart: only a solution's torque.csv starts with its own.
  // (A file that cannot be read goes to the samples' reader, which says so.)
  std::ifstream in(file);
  std::string first_line;
  std::getline(in, first_line);
  const std::string polynomial_prefix = "# format: " + std::string(files::kTorqueCsv.name) + ",";
  if (!in || first_line.rfind(polynomial_prefix, 0) != 0) {
    setup.stance_torque = StanceTorque::Samples;
    setup.samples = files::readTorqueSamplesCsv(file, setup.model.actuatorCount());
    return;
  }
  files::TorquePolynomialData read = files::readTorqueCsv(file);
  const Model& model = setup.model;
  std::string expected;
  for (int j : model.actuatedJoints())
    expected += (expected.empty() ? "" : ", ") + model.joints[j].name;
  if (read.actuators.size() != static_cast<std::size_t>(model.actuatorCount()))
    throw InputError(name, "actuator",
                     fmt::format("expected one row per actuator of {} ({}), got {}", model.name,
                                 expected, read.actuators.size()));
  // The file's rows in the model's order, matched by name.
  files::TorquePolynomialData ordered = read;
  for (int k = 0; k < model.actuatorCount(); ++k) {
    const std::string& joint = model.joints[model.actuatedJoints()[k]].name;
    const auto row = std::find(read.actuators.begin(), read.actuators.end(), joint);
    if (row == read.actuators.end())
      throw InputError(name, "actuator",
                       fmt::format("no row for the actuator '{}' (expected the rows {})", joint,
                                   expected));
    const auto index = static_cast<std::size_t>(row - read.actuators.begin());
    ordered.actuators[k] = joint;
    ordered.coefficients[k] = read.coefficients[index];
  }
  setup.stance_torque = StanceTorque::Polynomial;
  setup.polynomial = std::move(ordered);
}

void setStopCondition(sim::SimulationOptions& options, const std::string& until) {
  if (until == "takeoff") {
    options.stop = sim::StopAt::TakeOff;
  } else if (until == "apex") {
    options.stop = sim::StopAt::Apex;
  } else if (until.rfind("jumps:", 0) == 0) {
    const double n = stopNumber(until.substr(6));
    if (!(n >= 1) || n != std::floor(n) || n > 1000)
      throw InputError("", "until", "jumps:N needs an integer N in [1, 1000]");
    options.stop = sim::StopAt::Touchdowns;
    options.jumps = static_cast<int>(n);
  } else if (until.rfind("time:", 0) == 0) {
    const double t = stopNumber(until.substr(5));
    if (!(t > 0)) throw InputError("", "until", "time:T needs T > 0");
    options.stop = sim::StopAt::Time;
    options.end_time = t;
  } else {
    throw InputError("", "until", "expected takeoff, apex, jumps:N or time:T, got '" + until + "'");
  }
}

void setTolerances(sim::SimulationOptions& options, double rtol) {
  if (!(rtol > 0 && rtol < 1)) throw InputError("", "rtol", "expected 0 < rtol < 1");
  options.relative_tolerance = rtol;
  options.absolute_tolerance = std::min(1e-10, rtol * 1e-2);
}

SimulationStart startAtPosture(const Model& model, double p, double z1,
                               const std::vector<double>& joint_seed,
                               const sim::SimulationOptions& options,
                               const std::string& robot_file) {
  sim::JumpSearchOptions posture_options;
  posture_options.simulation = options;
  if (!joint_seed.empty()) posture_options.joint_seed = joint_seed;
  if (posture_options.joint_seed.size() != model.joints.size())
    throw InputError("", "joint_seed",
                     fmt::format("expected {} joint angles, got {}", model.joints.size(),
                                 posture_options.joint_seed.size()));
  const auto z = static_cast<int>(BodyAxis::Z);
  if (model.bodyIndex(BodyAxis::Z) < 0 || model.body.coordinates[z].mode != CoordinateMode::Free)
    throw InputError(robot_file, "body.coordinates.z",
                     "the start posture from p and z1 sets the body's height z, which is not a "
                     "free coordinate of this robot");
  const sim::StartPosture posture = sim::startPosture(model, p, z1, posture_options);
  if (!posture.ok)
    throw InputError("", "p/z1",
                     fmt::format("no start posture at p = {} m, z1 = {} m: {}", p, z1,
                                 posture.reason));
  return {posture.state, {posture_options.foot}};
}

SimulationStart startAtCoordinates(const Model& model, const std::vector<double>& q,
                                   const sim::Ground& ground) {
  if (static_cast<int>(q.size()) != model.dof())
    throw InputError("", "q",
                     fmt::format("expected {} values ({}), got {}", model.dof(),
                                 fmt::join(model.coordinateNames(), ", "), q.size()));
  SimulationStart start;
  start.state.q = Eigen::Map<const Eigen::VectorXd>(q.data(), model.dof());
  start.state.qd = DofVector<double>::Zero(model.dof());
  const FrameKinematics<double> kin = forwardKinematics(model, start.state.q, start.state.qd);
  constexpr double kOnTheGround = 1e-6;  // [m]: a foot written to the micrometre stands
  for (int f = 0; f < static_cast<int>(model.feet.size()); ++f) {
    const double height = ground.height(pointPosition(kin, footPoint(model, f)));
    if (std::abs(height) <= kOnTheGround)
      start.stance.push_back(f);
    else if (height < 0)
      throw InputError("", "q",
                       fmt::format("foot '{}' is {:.4g} m below the ground", model.feet[f].name,
                                   -height));
  }
  return start;
}

void validate(const SimulateSetup& setup) {
  stanceController(setup);
  flightController(setup);
}

SimulateRun runSimulation(const SimulateSetup& setup) {
  const std::unique_ptr<sim::Controller> stance = stanceController(setup);
  const std::unique_ptr<sim::Controller> flight = flightController(setup);
  SimulateRun run;
  run.stance_controller = stance->describe();
  run.flight_controller = flight->describe();
  run.result = sim::simulate(setup.model, setup.start.state, setup.start.stance, *stance, *flight,
                             setup.options);
  return run;
}

EnergyTotals energyTotals(const Model& model, const sim::SimulationResult& result) {
  EnergyTotals totals;
  totals.motor_energy = Eigen::VectorXd::Zero(model.actuatorCount());
  totals.motor_net_work = Eigen::VectorXd::Zero(model.actuatorCount());
  for (const sim::PhaseSummary& phase : result.phases) {
    totals.motor_energy += phase.motor_energy;
    totals.motor_net_work += phase.motor_net_work;
    totals.friction_work += phase.friction_work;
  }
  return totals;
}

std::string summaryText(const SimulateSetup& setup, const SimulateRun& run) {
  const Model& model = setup.model;
  const sim::SimulationResult& result = run.result;
  std::string out =
      fmt::format("stance: {}; flight: {}\n", run.stance_controller, run.flight_controller);
  out +=
      fmt::format("guide friction (vertical rails): {:.6g} N\n", sim::verticalGuideFriction(model));
  out += "initial state:\n" + stateText(model, setup.start.state);
  out += fmt::format("status: {}{}\n", sim::toString(result.status),
                     result.message.empty() ? "" : " (" + result.message + ")");
  out += takeOffText(model, result);
  out += fmt::format("simulated apex: body {}, CoM {}\n", heightText(result.bodyApex()),
                     heightText(result.comApex()));
  const EnergyTotals totals = energyTotals(model, result);
  for (int k = 0; k < model.actuatorCount(); ++k)
    out += fmt::format("motor '{}': energy {:.4f} J (integral of |tau thetadot|), net work "
                       "{:.4f} J\n",
                       model.joints[model.actuatedJoints()[k]].name, totals.motor_energy[k],
                       totals.motor_net_work[k]);
  out += fmt::format("guide friction work: {:.4f} J\n", totals.friction_work);
  out +=
      fmt::format("phases: {}, events: {}, steps: {}, rhs evaluations: {}\n", result.phases.size(),
                  result.events.size(), result.steps, result.rhs_evaluations);
  return out;
}

void setTorqueLaws(SimulateSetup& setup, const std::string& torque, const std::string& flight,
                   double kp, double kd) {
  if (torque == "zero")
    setup.stance_torque = StanceTorque::Zero;
  else if (torque != "max")
    setStanceTorqueFile(setup, torque);
  if (flight == "pd")
    setup.flight_torque = FlightTorque::Pd;
  else if (flight != "zero")
    throw InputError("", "flight", "expected zero or pd, got '" + flight + "'");
  setup.kp = kp;
  setup.kd = kd;
}

std::vector<std::filesystem::path> writeSimulateFolder(const std::filesystem::path& dir,
                                                       const SimulateSetup& setup,
                                                       const SimulateRun& run,
                                                       const std::filesystem::path& robot_file) {
  const io::FolderLock claim = io::FolderLock::claim(dir);
  const std::filesystem::path csv = dir / "simulation.csv";
  const std::filesystem::path json = dir / "simulation.json";
  files::writeSimulationCsv(csv, setup.model, run.result);
  files::writeSimulationJson(json, setup.model, run.result);
  files::copyRobotFile(robot_file, dir);
  return {csv, json};
}

}  // namespace jumpopt::study
