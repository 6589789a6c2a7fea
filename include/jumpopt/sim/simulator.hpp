#pragma once
/// @file
/// Forward simulation of a planar robot through stance and flight phases (the paper's ode45
/// verification, Sec. IV-B, V-B).
///
/// Integration: adaptive Dormand–Prince 5(4) with error control and its 4th-order dense output
/// (Boost.Odeint), on a fixed-capacity state, so the loop allocates nothing. Steps end at the
/// controller's breaks (SimulationOptions::step_to_breaks).
///
/// Phases: in stance the stance feet are held where they touched down and the guides hold their
/// coordinates; q̈ and the forces d come from eq. (28). In flight only the guides act, and guide
/// friction opposes sliding. Both are the same constrained dynamics with different row sets.
///
/// Constraint drift: during a phase, Baumgarte stabilization asks the constraint rows for
/// ḧ = −2ω J q̇ − ω² (h − p) instead of 0 (ω = baumgarte_omega), which makes drift decay instead of
/// grow while leaving the exact solution unchanged. At every phase change the state is projected
/// exactly onto the new constraint manifold (Newton on h(q) = p, then the mass-weighted velocity
/// projection). Projection at every step would be exact too, but it breaks the dense output
/// that events are located on.
///
/// Events (located by Illinois regula falsi on the dense output to `event_time_tolerance`):
///  - lift-off: a stance foot's normal force reaches zero; the last one is the take-off;
///  - touch-down: a foot in the air reaches the ground; perfectly plastic impact (eq. 35);
///  - apex: the body's vertical velocity reaches zero in flight (and the CoM's, recorded);
///  - slip: a stance foot's tangential force leaves the friction cone μ (then the run stops:
///    sliding contact is not modelled, and hiding it would give a wrong answer);
///  - pull: a foot that would need a negative normal force right at touch-down is let go;
///  - guide friction reversal: the sliding speed of a rail with friction changes sign; if its
///    friction can then hold the rail at rest (the other forces alone would accelerate it by
///    less than the friction can resist), the rail sticks: it becomes a constraint row whose
///    reaction is the static friction, until that reaction exceeds the friction (release). A
///    sliding rail that comes to rest without reversing (speed under 1e-6 m/s) sticks too when
///    its friction can hold it: otherwise Coulomb friction's sign would flip from step to step
///    and the rail crawl at zero speed into the step limit;
///  - ground collision: the body point or a joint reaches the ground (stops the run).
/// Watches that cross within the event tolerance of each other are all handled, the ones that only
/// record (apex, friction reversal) before the one that changes the phase.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/model/terrain.hpp"
#include "jumpopt/sim/controllers.hpp"

namespace jumpopt::sim {

/// A plane through the origin inclined by `slope` (rad, rising toward +x).
struct Ground {
  double slope = 0.0;
  /// Coulomb friction coefficient for the friction-cone check of feet without a rail;
  /// infinity disables the check.
  double mu = std::numeric_limits<double>::infinity();

  /// Steps, platforms and keep-out boxes on the plane (issue 21); without steps every answer
  /// below is the plane's.
  Terrain terrain;

  Vec2<double> normal() const;
  Vec2<double> tangent() const;
  /// Signed distance of a point above the plane.
  double height(const Vec2<double>& point) const { return normal().dot(point); }
  /// How far a point is above the terrain under it: the plane's signed distance without steps,
  /// else z − Terrain::heightAt(x) (a jump at a riser: simulator_events.cpp tells a
  /// landing on a top from a hit on the riser).
  double heightAbove(const Vec2<double>& point) const {
    return terrain.steps.empty() ? height(point) : point.y() - terrain.heightAt(point.x(), slope);
  }
  /// μ of the surface under x.
  double muAt(double x) const { return terrain.steps.empty() ? mu : terrain.frictionAt(x, mu); }
  /// A stance foot's contact force (world x, z) [N] in the ground's frame: (tangential, normal),
  /// the components the friction cone is judged by.
  Vec2<double> groundComponents(const Vec2<double>& force) const {
    return {tangent().dot(force), normal().dot(force)};
  }
  /// How far inside its friction cone the force of a foot at `foot` is: μ f_n − |f_t| [N], at
  /// the μ under the foot; negative outside the cone (the simulator's slip).
  double frictionConeMargin(const Vec2<double>& foot, const Vec2<double>& force) const {
    const Vec2<double> c = groundComponents(force);
    return muAt(foot.x()) * c.y() - std::abs(c.x());
  }
};

enum class StopAt {
  TakeOff,     ///< the first take-off (all feet in the air): stance-only runs, grid searches
  Apex,        ///< the first flight's apexes of both the body and the CoM (or its touch-down)
  Touchdowns,  ///< the `jumps`-th touch-down after a flight
  Time         ///< `end_time`
};

struct SimulationOptions {
  double relative_tolerance = 1e-8;
  double absolute_tolerance = 1e-10;
  double event_time_tolerance = 1e-10;  ///< [s]
  double initial_step = 1e-4;           ///< [s]
  double max_step = 5e-3;               ///< [s]
  double baumgarte_omega = 100.0;       ///< [rad/s], 0 disables stabilization
  StopAt stop = StopAt::Apex;
  int jumps = 1;
  double end_time = 2.0;  ///< [s]; with Apex and Touchdowns: the time limit
  int max_steps = 200000;
  Ground ground;
  bool record_history = true;  ///< false: only phases and events (grid searches)
  /// End a step at a break of the phase's controller (Controller::nextBreak: a knot of a sampled
  /// torque or of a tracked plan) that lies in the step's later three quarters, instead of
  /// stepping across the kink; the next step starts again from the size it would have had. At
  /// rtol 1e-8 a step across a kink mostly fails its error test and is retried smaller: ending
  /// steps at the knots saves those retries (17 % of the evaluations of the 50-jump gait) and is
  /// more accurate, not less. false: steps cross the breaks (as before this option).
  bool step_to_breaks = true;
  /// true: the stance controller's clock restarts at every touch-down and the flight
  /// controller's at every take-off (a stance plan replayed from its first knot at each landing).
  /// false: both see the time since the run's start, through every event: a contact sequence's
  /// plan (trajopt::verifySequence) is indexed by the sequence's one clock, which events do not
  /// restart.
  bool restart_controller_clock = true;
};

enum class PhaseKind { Stance, Flight };

struct PhaseSummary {
  PhaseKind kind = PhaseKind::Stance;
  std::vector<int> stance_feet;
  double start_time = 0.0;
  double end_time = 0.0;
  State start;
  State end;
  double body_apex_height = std::numeric_limits<double>::quiet_NaN();  ///< flight only [m]
  double body_apex_time = std::numeric_limits<double>::quiet_NaN();
  double com_apex_height = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd motor_energy;    ///< ∫ |τ θ̇| dt per actuator [J]
  Eigen::VectorXd motor_net_work;  ///< ∫ τ θ̇ dt per actuator [J]
  double friction_work = 0.0;      ///< work of guide friction (≤ 0) [J]
  double duration() const { return end_time - start_time; }
};

enum class EventKind {
  LiftOff,
  TakeOff,
  TouchDown,
  Apex,
  ComApex,
  Slip,
  Pull,
  FrictionReversal,
  Stick,           ///< a rail's static friction holds it at rest: it becomes a constraint row
  Release,         ///< a stuck rail's reaction exceeds its friction: it slides again
  GroundCollision  ///< the body point or a joint reaches the ground: the run stops
};
const char* toString(EventKind kind);

struct Event {
  EventKind kind;
  double time;
  int foot = -1;       ///< the foot concerned, -1 if none (the frame, for GroundCollision)
  std::string detail;  ///< human-readable, e.g. "normal force 0 N, tangential 3.1 N"
};

enum class SimulationStatus {
  Completed,    ///< reached the stop condition
  Slipped,      ///< a foot left its friction cone
  Singular,     ///< the constraint rows became dependent (e.g. a stretched leg on a rail)
  StepFailure,  ///< the integrator could not meet the tolerance, or the step limit was hit
  TimeLimit,    ///< end_time reached before the Apex / Touchdowns condition
  NotFinite,    ///< NaN or infinity in the state
  Collided      ///< the body or a joint hit the ground (only feet may touch it)
};
const char* toString(SimulationStatus status);

/// One row of the time history (at every accepted step and at every event).
struct Sample {
  double time;
  int phase;  ///< index into SimulationResult::phases
  DofVector<double> q;
  DofVector<double> qd;
  ActuatorVector<double> tau;    ///< applied (clamped) torques
  Eigen::VectorXd foot_forces;   ///< (f_x, f_z) per foot, zero in the air [N]
  Eigen::VectorXd guide_forces;  ///< reaction per guided body coordinate and rail [N]
  double kinetic_energy;
  double potential_energy;
};

struct SimulationResult {
  SimulationStatus status = SimulationStatus::Completed;
  std::string message;
  std::vector<PhaseSummary> phases;
  std::vector<Event> events;
  std::vector<Sample> history;
  int steps = 0;
  int rhs_evaluations = 0;
  Ground ground;  ///< the ground the run was simulated on (for reports: the friction cone)

  bool ok() const { return status == SimulationStatus::Completed; }
  /// The first stance phase that ended in a take-off, or nullptr.
  const PhaseSummary* firstStance() const;
  /// The first flight phase, or nullptr.
  const PhaseSummary* firstFlight() const;
  /// Highest body height over all flights (NaN if there was no flight).
  double bodyApex() const;
  double comApex() const;
};

/// Throws std::invalid_argument for options out of range (tolerances and steps must be > 0,
/// jumps ≥ 1) and for controllers whose torque vector does not match the robot's actuators.
/// Simulates from `initial` with the listed feet in stance (they are held where they are; use
/// placeStance... helpers to put them on the ground first). The stance controller's clock
/// restarts at every touch-down, the flight controller's at every take-off, unless
/// options.restart_controller_clock is false.
SimulationResult simulate(const Model& model, const State& initial,
                          const std::vector<int>& initial_stance, const Controller& stance,
                          const Controller& flight, const SimulationOptions& options = {});

/// Ballistic apex of the body from a take-off state: z + ż² / (2 g_eff), with g_eff = g +
/// d_f / m_total for a body rail friction d_f (the paper's eq. 11 with its friction correction).
double ballisticBodyApex(const Model& model, const State& take_off);
/// Ballistic apex of the centre of mass from a take-off state: z_c + ż_c² / (2 g_eff) with g_eff =
/// g + (sum of the vertical rails' friction) / m_total. Exact without friction, since guides push
/// only horizontally (paper eq. 10, with eq. 26's friction correction).
double ballisticComApex(const Model& model, const State& take_off);
/// The total Coulomb friction of the rails along z (body z coordinate and foot rails holding x).
double verticalGuideFriction(const Model& model);

/// Plastic impact (eq. 35): the post-impact velocity for which the rows of `constraints` have zero
/// velocity, and the impulse ξ (one per row) with M (q̇⁺ − q̇⁻) = Jᵀ ξ.
struct ImpactResult {
  DofVector<double> qd_plus;
  ConstraintVector<double> impulse;
  bool ok = false;
};
ImpactResult plasticImpact(const Model& model, const DofVector<double>& q,
                           const DofVector<double>& qd_minus, const ConstraintSet& constraints);

/// Joint angles that put the feet of `stance_feet` at `foot_targets` (one 2D point each) with the
/// body coordinates held at their values in `seed`; Newton from the seed, which selects the
/// branch (for the paper's leg: knee up or down). Returns false if it does not converge to 1e-12.
bool solveStancePosture(const Model& model, const std::vector<int>& stance_feet,
                        const std::vector<Vec2<double>>& foot_targets, DofVector<double>& q);

}  // namespace jumpopt::sim
