#pragma once
/// @file
/// One forward simulation as a workflow: what `jumpopt simulate` runs, as library calls. A start
/// state (a static posture from the foot position p and body height z1 by inverse kinematics,
/// or given coordinates q), a stance torque law (the motors' limit pushing up, zero, or sampled
/// from a file), a flight torque law (zero, or PD toward the start posture) and the simulator's
/// stop condition. files::writeSimulationCsv()/writeSimulationJson() write the result.
///
///     study::SimulateSetup setup;
///     setup.model = loadRobotFile("robots/single_dof_leg.yaml");
///     setup.start = study::startAtPosture(setup.model, 0.0775, 0.03);
///     const study::SimulateRun run = study::runSimulation(setup);
///     // run.result.bodyApex(), run.result.phases, ...
#include <filesystem>
#include <string>
#include <vector>

#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/torque_samples.hpp"
#include "jumpopt/model/model.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::study {

/// Sets the integrator's relative tolerance and the absolute one that goes with it
/// (min(1e-10, rtol / 100)). Throws InputError(field "rtol") unless 0 < rtol < 1.
void setTolerances(sim::SimulationOptions& options, double rtol);

/// Sets the stop condition from its text: "takeoff", "apex", "jumps:N" (N touch-downs, an
/// integer in [1, 1000]) or "time:T" (T > 0 [s]). Throws InputError(field "until") otherwise.
void setStopCondition(sim::SimulationOptions& options, const std::string& until);

/// Where a simulation starts: the state and the feet that stand on the ground.
struct SimulationStart {
  sim::State state;
  std::vector<int> stance;  ///< indices into model.feet
};

/// The paper's static start: stance foot 0 on the ground at p, the body at height z1, the joints
/// from inverse kinematics from `joint_seed` (empty: sim::JumpSearchOptions' default, the single
/// leg's), every velocity zero. Throws InputError: field "joint_seed" for a seed without one
/// angle per joint, the robot file's "body.coordinates.z" (file `robot_file`) when z is not free,
/// "p/z1" when there is no posture there (saying why).
SimulationStart startAtPosture(const Model& model, double p, double z1,
                               const std::vector<double>& joint_seed = {},
                               const sim::SimulationOptions& options = {},
                               const std::string& robot_file = "");

/// A start at the coordinates q (in Model::coordinateNames() order) at rest; the feet within
/// 1 µm of the ground stand. Throws InputError(field "q") for the wrong number of values or a
/// foot below the ground.
SimulationStart startAtCoordinates(const Model& model, const std::vector<double>& q,
                                   const sim::Ground& ground = {});

enum class StanceTorque {
  Max,      ///< sim::MaxTorque pushing up (sim::pushDirections) from the stance feet
  Zero,     ///< motors off
  Samples,  ///< SimulateSetup::samples, linear between samples, zero after the last
  /// SimulateSetup::polynomial (a solution's torque.csv), held at τ(T) after T until the
  /// take-off, as the solve's verification replays it
  Polynomial
};

enum class FlightTorque {
  Zero,  ///< motors off
  Pd     ///< sim::JointPd toward the start posture's joint angles
};

struct SimulateSetup {
  Model model;  ///< the robot as simulated (e.g. sim::withBodyRailFriction() applied)
  SimulationStart start;
  StanceTorque stance_torque = StanceTorque::Max;
  files::TorqueSamples samples;  ///< for StanceTorque::Samples
  /// For StanceTorque::Polynomial: one row of coefficients per actuator, in the model's order.
  files::TorquePolynomialData polynomial;
  FlightTorque flight_torque = FlightTorque::Zero;
  double kp = 10.0;                ///< PD stiffness [N m/rad]
  double kd = 0.3;                 ///< PD damping [N m s/rad]
  sim::SimulationOptions options;  ///< tolerances, stop condition, time limit, ground
};

struct SimulateRun {
  std::string stance_controller;  ///< the stance controller's describe()
  std::string flight_controller;
  sim::SimulationResult result;
};

/// Sets the stance torque from a file, told apart by its first line: a solution's torque.csv
/// (format jumpopt-torque-polynomial, files::readTorqueCsv(); its actuators matched to the
/// model's by name) or samples (files::readTorqueSamplesCsv(), with or without their format
/// line). Throws InputError naming the file.
void setStanceTorqueFile(SimulateSetup& setup, const std::filesystem::path& file);

/// Sets the torque laws from their words, as `jumpopt simulate` and the Python package take
/// them: `torque` "max" (the motors' limit, the default), "zero" or a file
/// (setStanceTorqueFile()); `flight` "zero" or "pd" with the gains kp, kd [N m/rad, N m s/rad].
/// Throws InputError naming the field "flight" for another word (a file's errors name the file).
void setTorqueLaws(SimulateSetup& setup, const std::string& torque, const std::string& flight,
                   double kp, double kd);

/// Throws InputError for a PD gain that is not finite and ≥ 0 (fields "kp", "kd", with
/// FlightTorque::Pd) or samples whose columns do not match the actuators ("samples").
void validate(const SimulateSetup& setup);

/// Builds the controllers (validate()'s errors) and simulates; a simulation that did not
/// complete is a value (result.status).
SimulateRun runSimulation(const SimulateSetup& setup);

/// Writes what `jumpopt simulate` writes into `dir`: simulation.csv, simulation.json and a copy
/// of `robot_file` (so that `jumpopt report DIR` needs nothing else), under the folder's claim
/// (io::FolderLock: a second writer fails at once). Returns the two simulation files' paths.
std::vector<std::filesystem::path> writeSimulateFolder(const std::filesystem::path& dir,
                                                       const SimulateSetup& setup,
                                                       const SimulateRun& run,
                                                       const std::filesystem::path& robot_file);

/// Totals over all phases of a run.
struct EnergyTotals {
  Eigen::VectorXd motor_energy;    ///< ∫|τ θ̇| dt per actuator [J]
  Eigen::VectorXd motor_net_work;  ///< ∫τ θ̇ dt per actuator [J]
  double friction_work = 0.0;      ///< guide friction [J]
};
EnergyTotals energyTotals(const Model& model, const sim::SimulationResult& result);

/// The run as lines, as `jumpopt simulate` prints them: the controllers, the guide friction, the
/// initial state, the status, the take-off state and its ballistic apexes, the simulated apexes,
/// each motor's energy and net work, the friction work and the counts.
std::string summaryText(const SimulateSetup& setup, const SimulateRun& run);

}  // namespace jumpopt::study
