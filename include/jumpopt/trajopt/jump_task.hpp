#pragma once
/// @file
/// A jumping task: what the trajectory optimizer is asked to do (paper Sec. III), independent of
/// how it is transcribed. Loaded from a task file by io/task_file.hpp, or filled in code.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/model/terrain.hpp"
#include "jumpopt/sim/height_metric.hpp"

namespace jumpopt::trajopt {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// How the stance phase becomes an NLP (docs/method.md, "Transcriptions"). The task file and CLI
/// names are `projected`, `paper` and `acceleration` (the default).
enum class Transcription {
  /// `projected`, kept for comparison. Variables q, q̇, q̈ and the contact forces d at each
  /// knot; the dynamics M q̈ + C = B τ + Jᵀ d and the constraint at acceleration level
  /// J q̈ + J̇ q̇ = 0 hold at every knot, the position and velocity constraints h(q) = p and
  /// J q̇ = 0 too, and each trapezoidal defect carries a projection slack along Jᵀ (Posa,
  /// Kuindersma and Tedrake 2016) that absorbs the O(Δt²) drift of the integration rule off the
  /// constraint manifold. The count of equations then matches the count of unknowns, but the
  /// Euclidean projection can add energy: the verification exposes plans that jump higher than
  /// their torque does.
  Consistent,
  /// The paper's eq. (23) as written: d a polynomial of order S, h(q) = p and J q̇ = 0 at every
  /// knot, trapezoidal defects without slack (q̈ enters as a variable with its dynamics rows,
  /// which changes no count). Over-determined: see docs/method.md.
  Paper,
  /// `acceleration`, the default: the index-reduced form, the constraint at acceleration level at
  /// every knot, at position and velocity level at the first knot only, per-knot d, no slack.
  /// Consistent too; the position constraint drifts by O(Δt²) over the stance.
  AccelerationLevel
};

/// The collocation rule of the defects.
enum class Scheme {
  Trapezoidal,  ///< paper eq. (14)
  /// Hermite–Simpson (4th order; AccelerationLevel only). Per interval the midpoint has q̈_m and
  /// d_m variables, and q_m, q̇_m variables held to the Hermite interpolants
  /// q_m = (q_k + q_{k+1})/2 + h/8 (q̇_k − q̇_{k+1}), q̇_m likewise from q̇ and q̈ (the compressed
  /// form's equations, the midpoint state kept as variables to keep the jets at 2n directions);
  /// the dynamics and J q̈ + J̇ q̇ = 0 hold there, and the Simpson defects
  /// q_{k+1} − q_k = h/6 (q̇_k + 4 q̇_m + q̇_{k+1}), q̇_{k+1} − q̇_k = h/6 (q̈_k + 4 q̈_m + q̈_{k+1})
  /// replace eq. (14). τ_m is the polynomial at the midpoint, or with one τ per knot the mean of
  /// its two knots (linear interpolation, what the verification replays). The motor polyhedron,
  /// friction cone, normal force, joint limits and z bound hold at the midpoints too, and the
  /// energy (objective, a gait's cycle energy, the reported eq. 13) is Simpson's rule on knots and
  /// midpoints, with the power split at the midpoints too: the knots' trapezoid would let the
  /// optimizer hide power between the knots (3–7 % below the simulated energy on the paper's
  /// minimum-energy sweep at N = 15).
  HermiteSimpson
};

/// An enumerator and its name in task files, on the command line and in solution.json.
template <class Enum>
struct NamedEnumerator {
  Enum value;
  const char* name;
};

/// The transcriptions' names, in the order the task file's errors and the CLI's help list them.
inline constexpr NamedEnumerator<Transcription> kTranscriptionNames[] = {
    {Transcription::AccelerationLevel, "acceleration"},
    {Transcription::Consistent, "projected"},
    {Transcription::Paper, "paper"},
};
/// The schemes' names, in the same sense.
inline constexpr NamedEnumerator<Scheme> kSchemeNames[] = {
    {Scheme::Trapezoidal, "trapezoidal"},
    {Scheme::HermiteSimpson, "hermite_simpson"},
};

/// The name of `value` in its table.
template <class Enum, std::size_t N>
constexpr const char* nameIn(const NamedEnumerator<Enum> (&table)[N], Enum value) {
  for (const auto& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "?";  // unreachable while every enumerator is in its table
}
/// The enumerator a table names `name`; none for any other text.
template <class Enum, std::size_t N>
constexpr std::optional<Enum> valueIn(const NamedEnumerator<Enum> (&table)[N],
                                      std::string_view name) {
  for (const auto& entry : table) {
    if (entry.name == name) return entry.value;
  }
  return std::nullopt;
}

constexpr const char* transcriptionName(Transcription transcription) {
  return nameIn(kTranscriptionNames, transcription);
}
constexpr const char* schemeName(Scheme scheme) { return nameIn(kSchemeNames, scheme); }
/// The transcription (scheme) of a name in the table; none for any other text.
constexpr std::optional<Transcription> transcriptionFromName(std::string_view name) {
  return valueIn(kTranscriptionNames, name);
}
constexpr std::optional<Scheme> schemeFromName(std::string_view name) {
  return valueIn(kSchemeNames, name);
}

/// A table's names as a list for messages and help: "a, b or c".
template <class Enum, std::size_t N>
std::string namesText(const NamedEnumerator<Enum> (&table)[N]) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    out += i == 0 ? "" : (i + 1 == N ? " or " : ", ");
    out += table[i].name;
  }
  return out;
}

/// A scalar that the NLP may treat as a decision variable.
struct DesignValue {
  double initial = 0.0;
  double lower = -kInfinity;
  double upper = kInfinity;
  bool free = false;  ///< false: held at `initial`
};

/// A stance's duration T unless the task says otherwise: free in [0.02, 0.5] s from 0.09 s.
inline constexpr DesignValue kDefaultDuration{0.09, 0.02, 0.5, true};

/// One phase of a contact sequence (contact_phases.hpp says what its boundaries mean).
struct ContactPhase {
  /// A label for reports and messages ("push", "flight", ...); empty: phaseLabel's "phase i".
  std::string name;
  std::vector<int> contacts;  ///< feet in contact (indices into model.feet); empty: flight
  /// T_phase [s]: held at `initial`, or free within its bounds. Each phase has its own
  /// Δt = T_phase / (knots − 1).
  DesignValue duration = kDefaultDuration;
  int knots = 15;  ///< N of this phase; its first and last knot lie on its boundaries
  /// The terrain surface (JumpTask::terrain) the feet that touch down at this phase's start
  /// land on, and that the first phase's feet stand on: kBaseGround or a step's index.
  int surface = kBaseGround;
  /// The body's pitch change over the phase, α at its last knot − α at its first [rad]: for a
  /// flight, from lift-off to touch-down (a backflip is −2π). None: free. Needs α free.
  std::optional<double> rotation;
  /// Bounds on the joint angles at this phase's first knot, the touch-down posture of a phase
  /// that starts with a touch-down, per joint of model.joints (NaN: that joint's limits; empty:
  /// none). A distance optimum lands on a nearly straight leg, where the impact and the first
  /// stance forces hang on a near-singular leg and the tracked foot bounces off.
  std::vector<std::pair<double, double>> touch_down_joint_bounds;
  /// This phase's torques within (1 − margin) of the motor polyhedron (eq. 17) at every knot: room
  /// for the tracking's correction, which the simulator clamps to the motors. 0: the limits.
  double torque_margin = 0.0;

  bool isFlight() const { return contacts.empty(); }
};

/// Weights of the objective terms (to be minimized: heights enter with a minus sign).
struct ObjectiveWeights {
  double body_height = 0.0;  ///< −(z + ż² / 2 g_eff) at take-off, eq. (11) with friction
  double com_height = 0.0;   ///< −(z_c + ż_c² / 2 g_eff) at take-off, eq. (10)
  double energy = 0.0;       ///< + the actuators' energy over the stance [J], see EnergyModel
  /// + the cost of transport: a gait's η = Ẽ / (m g |Δx|), eq. (38); a jump's
  /// η = Ẽ / ((M + 2m) g (h_max − z[1])), eq. (29), with h_max by the height metric and z[1] the
  /// body's height at the first knot (needs the body's z as a coordinate)
  double cost_of_transport = 0.0;
  /// − the body's x at the last knot [m]: a sequence's (phases) forward distance, to be maximized
  double distance = 0.0;
  /// + a sequence's duration Σ T_p [s], to be minimized (phases only)
  double time = 0.0;
};

/// What the energy objective measures.
enum class EnergyModel {
  /// ∫ |τ θ̇| dt by the trapezoid rule on the knots (eq. 13), through the exactly equivalent smooth
  /// form: τ θ̇ = P⁺ − P⁻ with P⁺, P⁻ ≥ 0 at each knot, minimizing Σ (P⁺ + P⁻). At a minimum one of
  /// the two is zero, so P⁺ + P⁻ = |τ θ̇|; the NLP stays smooth where τ θ̇ changes sign.
  Mechanical,
  /// Eq. (13) as the paper writes it, |τ| |θ̇| in the objective: not differentiable where τ or θ̇
  /// is zero (kept for comparison). IPOPT gets through its kinks only with
  /// IpoptOptions::linear_solver_scaling on (task key solver: {linear_solver_scaling: true}).
  MechanicalPaper,
  /// What the battery pays: the positive part of the electrical power τ θ̇ + R (τ / γ k_t)², with
  /// regeneration not credited (needs torque_constant and resistance in the robot file).
  Electrical
};

/// The speed-torque envelope the NLP holds the motors to.
enum class MotorEnvelope {
  /// Eq. (17) as the paper writes it, for every motor: the driving curve mirrored into the
  /// braking quadrants (|τ ± γ b θ̇| ≤ b ω_max), so braking torque too falls to zero at the
  /// no-load speed.
  Paper,
  /// Each motor's `braking` in the robot file, as the simulator uses it: a motor that brakes up
  /// to its current limit (the default) drops the mirrored rows |τ − γ b θ̇| ≤ b ω_max and keeps
  /// |τ| ≤ γ τ_max and |τ + γ b θ̇| ≤ b ω_max (the driving curve, for either sign of the speed).
  Robot,
};

/// The task file's (and solution.json's) name of an envelope: paper | robot.
inline const char* motorEnvelopeName(MotorEnvelope envelope) {
  return envelope == MotorEnvelope::Paper ? "paper" : "robot";
}

/// A periodic hopping gait (paper Sec. V): the stance of one cycle, starting right after the
/// touch-down impact, with the flight as a projectile (eqs. 33–37). The paper lists the gait
/// constraints only; without a least flight time the optimum degenerates into shuffling on a
/// locked leg with no flight, so the bounds below are part of the task.
struct GaitSpec {
  bool enabled = false;
  double desired_velocity = -1.0;  ///< v_d: horizontal velocity at take-off and in flight [m/s]
  double min_flight_time = 0.0;    ///< [s]
  /// Least height of the body's flight apex above its touch-down height: the foot, held in the
  /// touch-down posture, clears the ground by this much at the apex [m].
  double min_foot_clearance = 0.0;
  /// Bounds on the touch-down posture's joint angles (q[1] = q⁻), per joint; NaN: the limits.
  std::vector<std::pair<double, double>> touchdown_joint_bounds;
};

/// A link whose length the task sets or optimizes. A length change is a geometric scaling of the
/// link by s = l / l₀ (l₀ its length in the robot file): its length, its centre of mass, the
/// positions of the joints and feet attached to it all scale by s; its mass stays and its inertia
/// about the CoM scales by s² (the same mass distribution, stretched). The joint that carries the
/// link stays where it is on its parent.
struct LinkLengthDesign {
  std::string link;    ///< the link's name in the robot file
  DesignValue length;  ///< [m]
};

/// A point of the robot held at a position at one knot of a sequence (issue 21): a landing
/// target. Each of x and z is held to within `tolerance` of its value; NaN leaves it free.
struct LandingTarget {
  int foot = -1;   ///< a foot (index into model.feet), or -1 for the body's origin
  int phase = -1;  ///< at the first knot of this phase (its touch-down), or -1: the last knot
  double x = std::numeric_limits<double>::quiet_NaN();  ///< [m]
  double z = std::numeric_limits<double>::quiet_NaN();  ///< [m]
  double tolerance = 0.01;                              ///< [m]
};

/// What the goal-height constraint (and the reported h_max) measures.
using sim::HeightMetric;

struct JumpTask {
  std::string name;
  Model model;
  std::vector<int> stance_feet;  ///< feet on the ground during stance (indices into model.feet)

  /// A contact sequence of two or more phases (issue 21), in order; the first is a stance.
  /// Empty: today's single stance, of stance_feet for `duration` on `knots` knots, ending at
  /// take-off (a task file's one-phase `phases:` list is read into those fields). With a
  /// sequence, stance_feet is its first phase's contacts (the feet whose x foot_x gives) and
  /// `knots` and `duration` are unused.
  std::vector<ContactPhase> phases;

  int knots = 15;  ///< N
  int order = 5;   ///< S: τ (and, for Paper, d) are polynomials of order S in t / T;
                   ///< S = N − 1 gives one free value per knot instead
  Transcription transcription = Transcription::AccelerationLevel;
  Scheme scheme = Scheme::Trapezoidal;

  ObjectiveWeights objective{1.0, 0.0, 0.0, 0.0};
  GaitSpec gait;
  EnergyModel energy_model = EnergyModel::Mechanical;
  /// ε of a tie-break ε Σ c² added to the objective, c the torque polynomial's coefficients (the
  /// knot torques when S = N − 1) [objective units per N² m²]; 0: none. The least
  /// mechanical energy is nearly flat along combinations of the coefficients (wherever the power
  /// is positive the energy is the work, set by the end states, not by the path), so IPOPT creeps
  /// there and the optimum's torque is nearly arbitrary. A small ε makes the minimum strict: on
  /// the shipped goal-height sweep (N = 60, d_f = 0) 1e-6 moves the energies by at most 0.065 % and
  /// halves the warm-started iterations; with d_f = 9.126 N it is faster too, but raises the
  /// energies by up to 0.33 % (docs/results.md, "The tie-break"). The reported energies exclude
  /// it; the objective includes it.
  double torque_regularization = 0.0;
  MotorEnvelope motor_envelope = MotorEnvelope::Paper;
  HeightMetric height_metric = HeightMetric::Body;
  /// h_max = goal (for minimum-energy tasks); none by default.
  std::optional<double> goal_height;

  DesignValue duration = kDefaultDuration;  ///< T [s]
  /// Foot positions along x on the ground, one per stance foot [m]. Feet stand on the ground
  /// plane z = x tan β.
  std::vector<DesignValue> foot_x;
  /// Gear ratios γ, one per actuator in the order of τ (empty: the motors' ratios, held). γ
  /// enters the motor polyhedron (eq. 17) and the copper loss; the model has no rotor inertia, so
  /// γ does not enter M(q). The NLP uses `initial` where the motor's own ratio differs.
  std::vector<DesignValue> gear_ratio;
  /// Link lengths set or optimized by the task (see LinkLengthDesign); links not listed keep the
  /// robot file's geometry.
  std::vector<LinkLengthDesign> link_lengths;
  /// Body height at the first knot: the lower bound is the paper's z[1] ≥ 3 cm.
  DesignValue initial_body_height{0.03, 0.03, kInfinity, true};
  /// Body pitch α at the first knot [rad], when α is a free coordinate; held (level) by default.
  /// A body whose CoM lies on the hip axis of every leg (the biped) pitches without changing
  /// anything else: α + c with every hip angle − c is the same jump, a flat direction of the NLP
  /// that IPOPT drifts along without converging, unless α[1] is pinned.
  DesignValue initial_body_pitch{0.0, -kInfinity, kInfinity, false};
  /// The posture that seeds the inverse kinematics of the initial guess (and picks its branch);
  /// body coordinates other than z are held at their values here.
  DofVector<double> seed_posture;
  bool static_start = true;  ///< q̇[1] = 0 (the leg at rest before the push)

  double slope = 0.0;              ///< β [rad], the ground rises toward +x
  double friction_mu = kInfinity;  ///< μ of the friction cone (eq. 20); infinity: no cone
  /// The NLP uses μ (1 − margin): the cone is imposed at the knots only, and the optimum presses
  /// against it, so without a margin the force between knots leaves the cone.
  double friction_margin = 0.05;
  /// A sequence's cone at the last loaded knot of a stance before each lift-off is
  /// μ (1 − max(friction_margin, this)). Both forces vanish at lift-off, and their ratio as
  /// they do is set by how they fall, which a tracking controller's correction tilts: a push
  /// that leaves along the cone's edge slips in the simulator 0.1 ms before it lifts off
  /// (docs/method.md, "Verifying a sequence"). 0: the plain margin.
  double lift_off_friction_margin = 0.0;
  /// A sequence's least normal force on each stance foot [N], at every stance knot but the knot
  /// where that foot lifts off (its force is zero there). A plan whose foot carries a few newtons
  /// at a knot leaves the simulator's cone there once a tracking controller's correction tilts
  /// the force (docs/method.md, "Contact sequences"). 0: the unilateral force f_n >= 0 only.
  double min_normal_force = 0.0;
  /// A sequence's landing feet arrive moving into their surface at least this fast [m/s]: a foot
  /// that lands tangent to the ground has an impulse of two near-zeros, which the simulator's
  /// slightest deviation tips out of the cone or off the ground again. 0: no bound.
  double touch_down_speed = 0.0;
  /// ... and at most this fast [m/s]: the distance's optimum otherwise drops the feet in at
  /// metres a second, and the landing stance's forces right after so hard an impact are as
  /// sensitive to the simulated post-impact state as the impact is to its instant. Infinity: no
  /// bound.
  double max_touch_down_speed = kInfinity;
  /// ... and slide along it at most this fast [m/s] (ground speed matching): the distance's
  /// optimum otherwise swings the leg into the landing and lets the plastic impact stop it for
  /// free, which a touch-down a fraction of a millisecond off the plan's turns into a slip.
  /// Infinity: no bound.
  double touch_down_tangential_speed = kInfinity;
  /// The body point and the joints at least this high above the base ground's plane at every
  /// knot [m] (terms/joint_clearance.cpp for a single stance, sequence_joint_clearance.cpp for a
  /// sequence): only feet may touch the ground, and a knee
  /// the plan puts below it (a leg folded through the ground in a stance) or a few millimetres
  /// above it at touch-down is a collision for the simulator. Empty: no rows.
  std::optional<double> joint_clearance;
  /// Least normal velocity of the CoM at take-off (eq. 22 asks > 0) [m/s].
  double min_takeoff_velocity = 0.0;
  /// Width of the tanh that smooths the guides' Coulomb friction in stance [m/s].
  double friction_smoothing = 1e-3;

  // Terrain, keep-out boxes and landing targets of a sequence (issue 21).
  /// Steps, platforms and keep-out boxes on the base ground (slope, friction_mu).
  Terrain terrain;
  std::vector<LandingTarget> landing_targets;
  /// A sequence's torque continuous across each lift-off and touch-down (the two knots of a
  /// boundary share their τ): the simulator's events fall a fraction of a millisecond before or
  /// after the plan's, and a torque that steps at the planned time acts on the wrong contacts
  /// then (a push's last torque in the air, a flight's in stance: a slip at touch-down).
  bool continuous_torque = false;
  /// A sequence's foot clearance row (foot above the ground) at a flight's first knot after the
  /// foot lifts off and its last knot before it touches down, where the stance's and the
  /// touch-down's rows already hold the foot on the ground. false drops them: active and
  /// dependent on those rows, they left IPOPT's dual infeasibility stuck at 1e3-1e5 on the biped
  /// over the keep-out box; the forward jump needs them (without them its optimum is one the
  /// simulator contradicts), hence the default.
  bool flight_boundary_clearance = true;
  /// A sequence ending in a stance: the last knot's torque within (1 − this) of the motor
  /// polyhedron (eq. 17). The simulator's hold after the plan's end keeps that torque plus the
  /// tracking's correction, which must not be clamped (FinalStance::torque_within_motors); a
  /// distance optimum's final crouch otherwise holds a joint at its limit. 0: the limits.
  double final_torque_margin = 0.0;
  /// A sequence ending in a stance: q̈ = 0 as well as q̇ = 0 at the last knot, so that the last
  /// knot's torque holds the robot in equilibrium. Without it the plan is at rest for an
  /// instant only: a distance optimum ends still accelerating the body forward (the forward
  /// jump's hip at −8.1 N m where standing still takes −2.6), and the simulator's hold, which
  /// keeps that torque, slides the foot.
  bool final_static = false;
  /// A sequence ending in a stance on two or more feet: the CoM's x (gravity's horizontal, also
  /// on a slope) at least this far inside the interval between the final stance's back and front
  /// feet [m] at its knots but the first (docs/method.md, "Contact sequences"). The back, front
  /// feet: those of the final stance with the least and the greatest start x (foot_x, or the seed
  /// posture's; a tie: the model's foot order). Two feet on one point are a pivot, an inverted
  /// pendulum that the hold tips over. 0: no rows.
  double final_support_margin = 0.0;

  int actuatorCount() const { return model.actuatorCount(); }
  bool hasFreeGearRatio() const;
  bool hasFreeLinkLength() const;
  bool torquePerKnot() const { return order >= knots - 1; }
  /// A sequence of two or more phases (else today's single stance).
  bool isSequence() const { return phases.size() > 1; }
};

/// The model with a design applied: actuator a's gear ratio set to gear_ratio[a] and each listed
/// link scaled (LinkLengthDesign) from its current length to `lengths[i]`, for the links of
/// task.link_lengths in order. Empty vectors leave that part alone. Throws InputError for an
/// unknown link or a link of zero length.
Model applyDesign(const Model& model, const JumpTask& task, const std::vector<double>& gear_ratio,
                  const std::vector<double>& lengths);
/// The task's model with its design values at their `initial`.
Model initialDesignModel(const JumpTask& task);

}  // namespace jumpopt::trajopt
