#pragma once
/// @file
/// The simulator's check of a solved contact sequence (issue 21, docs/method.md "Verifying a
/// sequence"). verifySequence simulates the plan twice from its first knot, on the task's ground,
/// to the plan's end and a short hold beyond it:
///   1. open loop: the plan's knot torques, linear between knots, replayed by the sequence's
///      absolute time (the simulator's controller clock does not restart at events);
///   2. with joint tracking, as the gait does: the same torque as feed-forward plus joint PD on
///      the planned joint angles and rates (sim::PlanTracking), clamped to the motors.
/// Each run's events are matched to the plan's boundaries in order; then the landing point of
/// every touching-down foot, the body pitch at landing, slips, the final stance and the body
/// apex are measured against the plan. The tracking run decides the verdict (the issue's
/// acceptance: landing within 2 cm, rotation within 5°, no slip, the final stance at rest); the
/// open-loop run is judged by the same rules and reported alongside: without feedback, errors
/// of the transcription grow through a flight, so it is not expected to meet them.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "jumpopt/sim/simulator.hpp"
#include "jumpopt/trajopt/jump_task.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/verification_verdict.hpp"

namespace jumpopt::trajopt {

/// What a run must meet to confirm a plan (the thresholds' reasons: docs/method.md).
struct SequenceTolerances {
  /// Distance between the simulated and the planned touch-down point of each foot [m]: 2 cm,
  /// the acceptance (a tenth of the two-DOF leg's 0.2 m links).
  double landing = 0.02;
  /// |simulated − planned| body pitch at each touch-down [deg]: 5°, the acceptance.
  double rotation_deg = 5.0;
  /// Largest |q̇| of any coordinate at the end [m/s or rad/s] for the final stance to be at
  /// rest. The plan ends at q̇ = 0; a landing not yet absorbed moves at the touch-down's order,
  /// 1–3 m/s and several rad/s. 0.05 is a few per cent of that.
  double rest_speed = 0.05;
};

struct SequenceVerificationOptions {
  /// Tracking gains per actuator [N m/rad, N m s/rad]; NaN: derived as the gait derives its
  /// stance gains (sim::GaitSimulationOptions), from the stance joint inertia I at the first
  /// knot: kp = I ω², kd = 2 ζ I ω with ω = tracking_bandwidth / T_0 (T_0 the first phase).
  double kp = std::numeric_limits<double>::quiet_NaN();
  double kd = std::numeric_limits<double>::quiet_NaN();
  double tracking_bandwidth = 4.0;  ///< ω T_0 [-]
  double tracking_damping = 1.0;    ///< ζ [-]
  /// Whether the tracking's joint feedback in a stance that closes a chain (two feet down) drops
  /// the torques that only squeeze the feet (docs/method.md, "Contact sequences"). Off: on the
  /// backflip it turned the right foot's unloading at lift-off into a slip.
  bool stance_feedback_without_squeeze = false;
  /// Whether the tracking's joint reference is the quintic Hermite interpolant through the
  /// knots' accelerations (detail::knotJointAccelerations) rather than the cubic one. Off: with
  /// it the forward jump's foot slips 0.3 ms before its lift-off.
  bool quintic_reference = false;
  /// Whether the tracking's joint feedback in a stance is scaled down, feet by feet, so that
  /// the contact forces it asks for stay in their friction cones, as a legged robot's stance
  /// controller never asks for a force outside the cone (detail::feedbackWithinCone,
  /// docs/method.md "Contact sequences"). Off by default: it changes what the tracking run
  /// tests (the plan with a feedback that gives way where it would make a foot slip rather than
  /// plain joint PD), and the shipped examples were measured without it (bench/README.md,
  /// "Tracking within the friction cone").
  bool feedback_within_cone = false;
  /// Simulated past the plan's end [s], the last knot's torque and reference held: a final
  /// stance that holds stays at rest; one that does not (a foot sliding, the body sinking)
  /// shows it in this time.
  double hold_time = 0.2;
  SequenceTolerances tolerances;
  /// Integration tolerances and steps; stop, end_time, ground and the controller clock are set
  /// by verifySequence (StopAt::Time, the task's slope, μ and terrain, one absolute clock).
  sim::SimulationOptions base;
};

/// One lift-off or touch-down, the plan's matched to the simulation's.
struct MatchedEvent {
  sim::EventKind kind = sim::EventKind::TouchDown;  ///< LiftOff (take-offs too) or TouchDown
  int foot = -1;
  /// The plan's boundary (between phases boundary and boundary + 1); -1 for a simulated event
  /// the plan does not have.
  int boundary = -1;
  double planned_time = std::numeric_limits<double>::quiet_NaN();    ///< [s]
  double simulated_time = std::numeric_limits<double>::quiet_NaN();  ///< NaN: did not happen
  /// simulated − planned [s] (NaN unless both happened).
  double timeError() const { return simulated_time - planned_time; }
};

/// The plan's lift-offs and touch-downs against the simulation's, in order.
struct EventMatch {
  /// Every event of the plan in boundary order (matched or not), then the simulation's events
  /// that the plan does not have.
  std::vector<MatchedEvent> events;
  /// Whether the simulation's events, in time order, are the plan's boundary by boundary (the
  /// events of one boundary in any order), with none missing and none extra.
  bool order_matches = false;
  std::string mismatch;  ///< the first difference, empty when the order matches
};

/// Matches the simulated lift-offs (take-offs) and touch-downs to the boundaries of `phases`
/// with the given durations. Every simulated event is reported: one the plan does not have, in
/// the wrong order or late, makes the order differ and is described, not fatal. A planned
/// touch-down is the foot's simulated touch-down nearest its time along the foot's own contact
/// changes: a re-touch just after a lift-off that leaves again before the landing is a contact
/// the plan does not have (the order differs, described as a re-touch), and the landing after
/// it is the plan's, the one the landing check measures; a bounce after the landing is the
/// extra contact there.
EventMatch matchSequenceEvents(const Model& model, const std::vector<ContactPhase>& phases,
                               const std::vector<double>& durations,
                               const std::vector<sim::Event>& simulated);

/// One touching-down foot at one boundary: where and how the simulation landed it.
struct LandingCheck {
  int boundary = -1;
  int foot = -1;
  double planned_time = 0.0, simulated_time = 0.0;  ///< [s]
  /// The foot's (x, z) at touch-down [m].
  Eigen::Vector2d planned_point = Eigen::Vector2d::Zero();
  Eigen::Vector2d simulated_point = Eigen::Vector2d::Zero();
  double error = 0.0;  ///< their distance [m]
  /// Body pitch at touch-down [rad] and |difference| [deg]; NaN for a body without pitch.
  double planned_pitch = std::numeric_limits<double>::quiet_NaN();
  double simulated_pitch = std::numeric_limits<double>::quiet_NaN();
  double rotation_error_deg = std::numeric_limits<double>::quiet_NaN();
};

/// Whether the final stance holds at the end of the run.
struct FinalStance {
  bool checked = false;         ///< false when the plan ends in a flight
  bool feet_on_ground = false;  ///< the run ends in a stance on the plan's last contacts
  double max_speed = std::numeric_limits<double>::infinity();  ///< largest |q̇| at the end
  bool torque_within_motors = false;  ///< the last request needs no clamp to the motors
  bool holds(double rest_speed) const {
    return feet_on_ground && max_speed <= rest_speed && torque_within_motors;
  }
};

/// One simulated run of the plan and what it shows.
struct SequenceRun {
  std::string name;  ///< "open loop" or "tracking"
  sim::SimulationResult simulation;
  EventMatch events;
  std::vector<LandingCheck> landings;  ///< per matched touch-down of a foot
  std::vector<sim::Event> slips;       ///< feet that left their friction cone (not at lift-off)
  FinalStance final_stance;
  double body_apex = std::numeric_limits<double>::quiet_NaN();          ///< simulated [m]
  double planned_body_apex = std::numeric_limits<double>::quiet_NaN();  ///< over the knots [m]
  VerificationVerdict verdict;
};

/// The verdict of a run by `tolerances`: contradicted, with the first reason of (in this
/// order) the simulation's failure, the contact order, a landing point, a rotation, a slip, the
/// final stance; else verified.
VerificationVerdict judgeSequenceRun(const SequenceRun& run, const SequenceTolerances& tolerances);

struct SequenceVerification {
  SequenceRun open_loop;
  SequenceRun tracking;
  /// The tracking run's verdict: the plan's.
  VerificationStatus status = VerificationStatus::NotRun;
  std::string reason;
  Eigen::VectorXd kp, kd;  ///< the tracking gains used, per actuator
};

/// The plan's knot torques as one open-loop law of the sequence's absolute time: linear between
/// the knots of a phase, a step at a boundary (its two knots share a time), held after the end.
std::unique_ptr<sim::Controller> sequenceTorque(const SequencePlan& plan);

/// Simulates `plan` of `task`'s sequence open loop and with tracking and judges both. Throws
/// std::invalid_argument for a plan that does not fit the task (sizes, phases, times).
SequenceVerification verifySequence(const JumpTask& task, const SequencePlan& plan,
                                    const SequenceVerificationOptions& options = {});

/// "open loop: verified" or "tracking: contradicted (landing: ...)" and one line per landing,
/// for logs and reports.
std::string describe(const SequenceRun& run);

}  // namespace jumpopt::trajopt
