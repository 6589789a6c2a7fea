#pragma once
/// @file
/// Replays a plan (an optimizer solution) in MuJoCo: an independent check of jumpopt's dynamics,
/// contact and simulator, which share their code with the NLP.
///
/// The replay starts from the plan's first knot (q[0], q̇[0]) with the feet on the ground, and
/// applies the plan's torque open loop, as the paper's experiments do and as the solve's
/// verification (trajopt verifyBySimulation) does: the polynomial τ(t) = Σ c_i (t/T)^i, held at
/// τ(T) after T until the feet leave (or the knots' torques, linear between knots); zero torque
/// in flight. With `tracking`, the stance adds joint PD on the planned joint angles and the
/// flight a joint PD to the touch-down posture (sim::PlanTracking, as the gait simulation does).
/// Every command is clamped to the motors' speed–torque envelope with sim::clampToMotors(),
/// the simulator's own clamp. The run stops at the first flight's apex of both the body and the
/// centre of mass, or, with `jumps` > 1, at the jumps-th touch-down.
///
/// Take-off is the last instant of ground contact before the flight: the last step with a
/// positive normal force on some foot before all feet have been off the ground for 2 ms (a stiff
/// soft contact chatters: it drops out for a step or a few where its equilibrium penetration of
/// a few µm nears zero). Off the ground the flight's torque law acts at once; the stance energy
/// ends at the last contact. Slip is the largest distance a foot travels along the
/// ground while it is in contact.

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/mujoco/mjcf.hpp"
#include "jumpopt/report/results.hpp"

namespace jumpopt::mujoco {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct ValidateOptions {
  ContactSettings contact;
  double slope = 0.0;  ///< [rad]
  double mu = std::numeric_limits<double>::infinity();
  bool tracking = false;
  int jumps = 1;  ///< > 1: a gait, replayed for this many touch-downs (with tracking)
  /// Stance tracking ω T and damping ζ, flight PD ω t_f (sim::GaitSimulationOptions' meaning;
  /// 1 as `jumpopt solve` uses for gaits, whose plans press the friction cone's edge).
  double tracking_bandwidth = 1.0;
  double tracking_damping = 1.0;
  double flight_bandwidth = 8.0;
  double time_limit = 10.0;  ///< [s]
};

/// One recorded step.
struct ValidationSample {
  double time = 0.0;
  int phase = 0;  ///< 0, 1, 2, ...: stance, flight, stance, ...
  DofVector<double> q, qd;
  ActuatorVector<double> tau;        ///< applied joint torques (after the motor clamp) [N m]
  std::vector<double> normal_force;  ///< per foot [N]
  Vec2<double> com = Vec2<double>::Zero();
  Vec2<double> com_velocity = Vec2<double>::Zero();
};

struct ValidationResult {
  std::string status = "completed";  ///< completed | time_limit | no_take_off | fall | not_finite
  std::string message;
  std::string engine;  ///< "MuJoCo 2.2.2"
  ValidateOptions options;
  double take_off_time = kNaN;        ///< last instant of ground contact [s]
  double com_apex = kNaN;             ///< highest CoM in the first flight [m]
  double body_apex = kNaN;            ///< highest body point in the first flight [m]
  double ballistic_com_apex = kNaN;   ///< eq. (10) from MuJoCo's take-off state [m]
  double ballistic_body_apex = kNaN;  ///< eq. (11) [m]
  double peak_normal_force = 0.0;     ///< largest sum over the feet [N]
  double stance_energy = 0.0;         ///< ∫|τ θ̇| dt up to the take-off, all actuators [J]
  double energy = 0.0;                ///< ∫|τ θ̇| dt over the run [J]
  double max_slip = 0.0;              ///< [m]
  double max_penetration = 0.0;       ///< deepest foot penetration over the run [m]
  int jumps_completed = 0;            ///< touch-downs after a flight
  std::vector<double> touchdown_times;
  std::vector<std::string> coordinates, actuators, feet;
  std::vector<ValidationSample> history;
  bool ok() const { return status == "completed"; }
};

/// Replays `solution` on `model` (the solution's robot, e.g. OUTDIR/robot.yaml with the run's
/// guide friction). Throws InputError if the solution does not fit the model (coordinates,
/// actuators) or has no torque.
ValidationResult validate(const report::SolutionData& solution, const Model& model,
                          const ValidateOptions& options = {});

/// The robot of a result folder as its simulation ran: DIR/robot.yaml with the guide friction
/// d_f that simulation.json records (a `--friction` solve copies the robot file unchanged).
Model resultFolderModel(const std::filesystem::path& dir, const report::SimulationData* simulation);

/// mujoco.json: the replay's figures next to the simulator's (simulation.json, may be null) and
/// the NLP's (solution.json); and mujoco.csv: the trajectory (t, phase, q.*, qd.*, tau.*,
/// <foot>.fn, com.x, com.z). Written atomically.
void writeValidationFiles(const std::filesystem::path& dir, const ValidationResult& result,
                          const report::SolutionData& solution,
                          const report::SimulationData* simulation);

}  // namespace jumpopt::mujoco
