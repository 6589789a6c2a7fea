#pragma once
/// @file
/// solution.json (format kSolutionJson) as plain data, and its reader. The writer is
/// files/solution_files.hpp (it needs the optimizer's types); this reader does not, so the
/// report and other core code read solutions without the optimizer.
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "jumpopt/files/csv_table.hpp"
#include "jumpopt/model/model.hpp"

namespace jumpopt::files {

/// A number the file does not have (null or absent).
inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

/// solution.json (format "jumpopt-solution", version 1), the optimizer's result.
struct SolutionData {
  struct MotorLimits {
    double tau_peak = kNoValue;                         ///< joint-side peak torque [N m]
    double omega_c = kNoValue;                          ///< joint-side corner speed [rad/s]
    double omega_max = kNoValue;                        ///< joint-side no-load speed [rad/s]
    MotorBraking braking = MotorBraking::CurrentLimit;  ///< the simulated motor's
  };
  std::filesystem::path file;
  std::string robot;
  std::string status, message, objective_name;
  /// summary.verification: "verified", "contradicted" or "not run", and why it is contradicted;
  /// "" for a file written before jumpopt recorded it.
  std::string verification_status, verification_reason;
  int iterations = -1;
  double solve_time_s = kNoValue, objective = kNoValue;
  double h_max_predicted = kNoValue, h_max_simulated = kNoValue;
  double p = kNoValue, z1 = kNoValue, T = kNoValue;
  std::vector<std::string> coordinates, actuators, constraint_rows;
  std::vector<double> t;
  std::map<std::string, std::vector<double>> q, qd, qdd, tau, force;
  std::vector<double> feet_x;  ///< each stance foot's x [m]
  /// τ(t) = Σ c_i (t/T)^i per actuator, when the solution has a torque polynomial.
  std::map<std::string, std::vector<double>> tau_coefficients;
  double energy = kNoValue;            ///< summary.energy_J, ∫|τθ̇| on the knots [J]
  double gait_flight_time = kNoValue;  ///< gait.flight_time_s [s]; NaN for a single jump
  /// The rest of the gait block (NaN for a single jump): gait.step_length_m [m] (|step|),
  /// gait.desired_velocity [m/s] (v_d, signed), gait.cost_of_transport (eq. 38),
  /// gait.foot_clearance_m [m], gait.touchdown_vertical_velocity [m/s].
  double gait_step_length = kNoValue, gait_desired_velocity = kNoValue;
  double gait_cost_of_transport = kNoValue, gait_foot_clearance = kNoValue;
  double gait_touchdown_vertical_velocity = kNoValue;
  bool isGait() const { return std::isfinite(gait_flight_time); }

  /// The rest of the summary, as solution.json names them (docs/formats.md); units in [].
  std::string task, solver_status, height_metric;
  double constraint_violation = kNoValue;
  double h_max_simulated_flight = kNoValue;  ///< [m]
  double simulated_stance_s = kNoValue;      ///< [s]
  double max_constraint_drift_m = kNoValue;  ///< [m]
  double electrical_energy = kNoValue;       ///< summary.electrical_energy_J [J]
  double simulated_energy = kNoValue;        ///< summary.simulated_energy_J [J]
  int best_start = -1;                       ///< the multistart start kept (0-based)

  /// The design the trajectory is for: every actuator's γ and the task's link lengths.
  struct DesignValue {
    double value = kNoValue;
    bool free = false;
  };
  std::map<std::string, DesignValue> gear_ratio, link_lengths;
  std::map<std::string, MotorLimits> motors;
  /// motor_envelope: robot, the NLP's motor rows by each motor's braking (else eq. 17; see
  /// trajopt::MotorEnvelope).
  bool robot_motor_envelope = false;
};

/// Throws InputError naming the file, the field and what was expected.
SolutionData readSolutionJson(const std::filesystem::path& file);

/// knots.csv (kKnotsCsv) and midpoints.csv (kMidpointsCsv): a header
/// t [s], q.<coordinate>, qd.<coordinate>, tau.<actuator> [N m], d.<constraint row> [N] and one
/// row per knot (midpoint). Throws InputError naming the file, the line and the column.
CsvTable readKnotsCsv(const std::filesystem::path& file);
CsvTable readMidpointsCsv(const std::filesystem::path& file);

/// torque.csv (kTorqueCsv): τ(t) = Σ c_i (t/T)^i per actuator.
struct TorquePolynomialData {
  double T = kNoValue;  ///< [s]
  std::vector<std::string> actuators;
  std::vector<std::vector<double>> coefficients;  ///< per actuator, c_0 first [N m]
};
TorquePolynomialData readTorqueCsv(const std::filesystem::path& file);

}  // namespace jumpopt::files
