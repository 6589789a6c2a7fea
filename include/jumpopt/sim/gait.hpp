#pragma once
/// @file
/// Simulation of a periodic hopping gait (paper Sec. V-B, Fig. 11): the planned stance torque,
/// take-off, a joint PD flight controller that returns the leg to the touch-down posture,
/// the plastic touch-down impact (eq. 35), the next stance, and so on for many cycles, with a
/// check at every touch-down that the robot is still near the planned cycle.
///
/// A cycle is simulated as one run of sim::simulate (StopAt::Touchdowns, jumps = 1) from the
/// post-impact state, so the stance controller's clock starts at the touch-down as the plan's
/// does; the runs are joined into one SimulationResult (times, phase indices continued), which
/// files::writeSimulationJson writes like any other run and the report draws as Fig. 11a.
///
/// Divergence (GaitSimulationResult::stop_reason), in the order they are checked:
///  - "slip": a stance foot leaves the friction cone (the simulator stops: sliding is not modelled);
///  - "pull": a foot would need a negative normal force (at a touch-down or at a stance start);
///  - "fall": the body point or a joint reaches the ground;
///  - "no take-off" / "no touch-down": the stance or the flight outlasts the cycle time limit;
///  - "left the neighbourhood": the post-impact state at a touch-down differs from the plan's by
///    more than GaitNeighbourhood allows; the message names the coordinate and the error.
#include <limits>
#include <string>
#include <vector>

#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::sim {

/// One planned cycle, starting right after the touch-down impact (filled by the gait NLP).
struct GaitPlan {
  std::vector<int> stance_feet{0};  ///< feet in stance, usually {0}
  Eigen::VectorXd knot_time;        ///< t[k], k = 0..N-1, t[0] = 0, t[N-1] = T [s]
  Eigen::MatrixXd q, qd, tau;       ///< n x N, n x N, actuators x N (the planned stance)
  /// actuators x (S+1), τ(t) = Σ c_i (t/T)^i; empty: the knot torques, linear between knots.
  Eigen::MatrixXd tau_coefficients;
  double duration = 0.0;                ///< T [s]
  DofVector<double> touchdown_posture;  ///< q⁻ (= q[0] up to the x translation)
  DofVector<double> post_impact_qd;     ///< planned q̇[0] right after the impact
  double flight_time = 0.0;             ///< planned [s]
  /// Planned Δx per cycle (eq. 36, the change of foothold): a distance ≥ 0 [m], travelled in the
  /// direction of desired_velocity.
  double step_length = 0.0;
  double cost_of_transport = 0.0;  ///< planned η (eq. 38)
  double desired_velocity = 0.0;   ///< v_d [m/s]

  /// The planned post-impact state: q[0] (or touchdown_posture without knots) and post_impact_qd.
  State initialState() const;
  /// Throws std::invalid_argument if the sizes do not match the model or the knots do not increase.
  void validate(const Model& model) const;
};

/// How far the post-impact state at a touch-down may be from the planned one (x excluded: a gait
/// translates). The flight PD brings the joints to the posture to well under 0.01 rad when it
/// works, so these bounds catch a real departure from the cycle, not integration noise:
///  - 0.1 rad on a joint angle moves the foot by about 2 cm relative to the hip (0.2 m links),
///    some 15 % of the stance stroke;
///  - 0.02 m on the body height, the same 0.1 rad through a 0.2 m link;
///  - 0.3 m/s on the body velocity, 30 % of the paper's |v_d| = 1 m/s and about 10 % of a
///    touch-down speed of 2-3 m/s;
///  - 1.5 rad/s on a joint rate: the impact turns the body velocity into joint rates through the
///    leg's lever of 0.2-0.4 m, so 0.3 m/s of body velocity is 0.75-1.5 rad/s.
struct GaitNeighbourhood {
  double joint_angle = 0.1;     ///< [rad] (and the body pitch, if free)
  double body_position = 0.02;  ///< [m], body z (x is not compared)
  double body_velocity = 0.3;   ///< [m/s], body ẋ and ż
  double joint_velocity = 1.5;  ///< [rad/s] (and the body pitch rate)
};

struct GaitSimulationOptions {
  int jumps = 50;           ///< cycles to simulate (the goal)
  bool closed_loop = true;  ///< stance: PlanTracking (true) or the plan's torque alone (false)
  /// Stance tracking gains [N m/rad, N m s/rad]; NaN: derived per joint from the stance joint
  /// inertia I (the stance-constrained mass matrix in joint coordinates at the first knot) as
  /// kp = I ω², kd = 2 ζ I ω with ω = tracking_bandwidth / T, ζ = tracking_damping. The errors
  /// must decay within the stance (T ≈ 0.1 s), hence ω T of a few units.
  double kp = std::numeric_limits<double>::quiet_NaN();
  double kd = std::numeric_limits<double>::quiet_NaN();
  double tracking_bandwidth = 4.0;  ///< ω T [-]
  double tracking_damping = 1.0;    ///< ζ [-]
  /// Flight PD gains [N m/rad, N m s/rad]; NaN: from the flight joint inertia (the joints' block
  /// of the free-floating mass matrix with the body eliminated, at the touch-down posture) with
  /// ω = flight_bandwidth / t_f (t_f the planned flight time, or 0.3 s when it is 0), ζ = 1: the
  /// leg must arrive at rest, as the plan assumes (q̇⁻ of the joints = 0).
  double flight_kp = std::numeric_limits<double>::quiet_NaN();
  double flight_kd = std::numeric_limits<double>::quiet_NaN();
  double flight_bandwidth = 8.0;  ///< ω t_f [-]
  /// The flight PD's target joint angles (one per actuator); empty: the plan's touch-down posture.
  /// A PD that has not settled by the touch-down lands short of its target, so a plan made from
  /// a simulated cycle (gaitPlanFromSimulation) needs the target that cycle used.
  Eigen::VectorXd flight_target;
  /// The simulated robot's body mass is the model's times this (the plan is unchanged): 1.05 is a
  /// 5 % model error.
  double body_mass_scale = 1.0;
  GaitNeighbourhood neighbourhood;
  /// Time limit of one cycle [s]; NaN: 4 (T + t_f), at least 1 s.
  double cycle_time_limit = std::numeric_limits<double>::quiet_NaN();
  /// Integration tolerances, ground (slope, μ), history. stop, jumps and end_time are set per
  /// cycle. Default μ = 1, the paper's for its gait.
  SimulationOptions base = defaultBase();

  /// The simulator's defaults but μ = 1 and a relative tolerance of 1e-6 (absolute 1e-8)
  /// instead of 1e-8: over 50 closed-loop cycles it keeps the touch-down states within 1.5e-8
  /// (angles, heights) and 4.4e-7 (rates) of an rtol-1e-11 run and the simulated η within
  /// 1.3e-5 of it, five orders of magnitude below the neighbourhood (0.02 m, 0.1 rad, 0.3 m/s)
  /// and the 2 % η check the gait run decides on, at half the evaluations
  /// (test GaitSimulation.DefaultToleranceIsFarFinerThanWhatTheRunDecides).
  static SimulationOptions defaultBase() {
    SimulationOptions o;
    o.ground.mu = 1.0;
    o.relative_tolerance = 1e-6;
    o.absolute_tolerance = 1e-8;
    return o;
  }
};

/// One simulated cycle: stance, flight, touch-down.
struct GaitCycle {
  double start_time = 0.0;       ///< of the stance [s]
  double stance_duration = 0.0;  ///< [s]
  double flight_duration = 0.0;  ///< [s]
  double step = 0.0;             ///< foothold change along x [m] (signed)
  double stance_energy = 0.0;    ///< ∫ |τ θ̇| dt over the stance, all actuators [J]
  double flight_energy = 0.0;    ///< the same over the flight (the PD's) [J]
  State touchdown;               ///< the post-impact state that ends the cycle
  /// Largest neighbourhood ratio over the coordinates (error / tolerance) at that touch-down.
  double neighbourhood_ratio = 0.0;
};

struct GaitSimulationResult {
  int jumps_completed = 0;  ///< cycles that ended in a touch-down inside the neighbourhood
  bool completed = false;   ///< all options.jumps cycles
  std::string stop_reason;  ///< "completed", "slip", "pull", "fall", "left the neighbourhood", ...
  std::string message;      ///< the details: which coordinate by how much, the simulator's message
  SimulationResult simulation;          ///< the whole run (the paths, Fig. 11)
  std::vector<State> touchdown_states;  ///< post-impact, one per completed or failing touch-down
  std::vector<GaitCycle> cycles;        ///< every cycle that reached a touch-down
  /// η (eq. 38) of the first cycle: its stance motor energy / (m_total g |Δx|), Δx the foothold
  /// change; NaN without a first cycle, infinite for a hop in place.
  double cost_of_transport_simulated = std::numeric_limits<double>::quiet_NaN();
  /// The same with the flight PD's energy added (the paper's η counts the stance only).
  double cost_of_transport_with_flight = std::numeric_limits<double>::quiet_NaN();
  double kp = 0.0, kd = 0.0, flight_kp = 0.0, flight_kd = 0.0;  ///< the gains used (first joint)
  Eigen::VectorXd kp_per_joint, kd_per_joint, flight_kp_per_joint, flight_kd_per_joint;
};

/// Simulates up to options.jumps cycles of the plan on `model` (its body mass scaled by
/// options.body_mass_scale) from the planned post-impact state. Throws std::invalid_argument for a
/// plan that does not fit the model.
GaitSimulationResult simulateGait(const Model& model, const GaitPlan& plan,
                                  const GaitSimulationOptions& options = {});

/// The periodicity check: one cycle simulated from the planned post-impact state, its
/// post-impact state at the next touch-down compared with the planned one.
struct CycleError {
  bool completed = false;  ///< the cycle reached a touch-down
  std::string message;     ///< why not, if not
  /// q⁺ − q[0] per coordinate; for x: (x⁺ − x[0]) − the planned step (step_length in the
  /// direction of desired_velocity) [m, rad].
  DofVector<double> position_error;
  DofVector<double> velocity_error;  ///< q̇⁺ − post_impact_qd [m/s, rad/s]
  double max_position_error = std::numeric_limits<double>::infinity();  ///< over body z, angles
  double max_velocity_error = std::numeric_limits<double>::infinity();
  double step_error = std::numeric_limits<double>::infinity();  ///< |x error| [m]
  double cycle_time = 0.0;                                      ///< stance + flight [s]
};
CycleError oneCycleError(const Model& model, const GaitPlan& plan,
                         const GaitSimulationOptions& options = {});

/// The plan of a simulated cycle: the first stance phase of `cycle` (a run with history that
/// starts in stance right after a touch-down, takes off and touches down again) with the history
/// samples as knots (τ the applied torques, linear between them), touchdown_posture and
/// post_impact_qd its start, flight_time, step_length, desired_velocity (the mean body ẋ in
/// flight) and cost_of_transport (stance ∫|τθ̇| / (m g |Δx|)) from the run. For tests and
/// benchmarks (a periodic plan without the gait NLP), and to hand a feedback gait to the
/// tracking controller. Throws std::invalid_argument if the run has no such cycle.
GaitPlan gaitPlanFromSimulation(const Model& model, const SimulationResult& cycle);

/// The stance joint inertia at q with the given feet held: Gᵀ M G with G the joint-to-coordinate
/// map of the constrained motion (actuators x actuators); empty if the feet cannot be held.
Eigen::MatrixXd stanceJointInertia(const Model& model, const DofVector<double>& q,
                                   const std::vector<int>& stance_feet);
/// The flight joint inertia: the actuated joints' block of M with the body coordinates eliminated
/// (Schur complement), actuators x actuators.
Eigen::MatrixXd flightJointInertia(const Model& model, const DofVector<double>& q);

}  // namespace jumpopt::sim
