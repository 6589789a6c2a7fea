#pragma once
// The simulator's run (not installed): the state of one simulation as it steps from phase to
// phase, shared by simulator.cpp (the integration loop), simulator_events.cpp (the event
// watches and what each event does) and simulator_phases.cpp (phase starts, impacts, samples).

#include "jumpopt/sim/simulator.hpp"

#include <string>
#include <vector>

namespace jumpopt::sim::internal {

constexpr int kMaxOdeState = 2 * kMaxDof + 2 * kMaxDof + 1;
using OdeState = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxOdeState, 1>;

/// Everything the dynamics give at one state of one phase.
struct Evaluation {
  FrameKinematics<double> kin;
  ActuatorVector<double> tau;
  DofVector<double> friction;
  Acceleration<double> acc;
};

/// One watched event function: the value whose sign change is the event.
struct Watch {
  EventKind kind;
  int foot = -1;      ///< a foot, or a frame (GroundCollision), or -1 for a body coordinate
  bool armed = true;  ///< a function starting at (numerically) zero arms once clearly positive
  BodyAxis axis = BodyAxis::Z;  ///< the sliding direction (FrictionReversal, Release)
  int row = -1;                 ///< the stuck constraint row (Release)
  /// GroundCollision of a foot (index `foot`) with a keep-out box, rather than of a frame.
  bool foot_point = false;
};

/// The constraint row that holds a rail at rest: a BodyGuide row on the body coordinate, or a
/// FootRail row along the foot's free direction.
inline ConstraintRow stuckRow(int foot, BodyAxis axis) {
  return {foot < 0 ? ConstraintRow::Kind::BodyGuide : ConstraintRow::Kind::FootRail, foot, axis};
}

inline bool sameRow(const ConstraintRow& a, const ConstraintRow& b) {
  return a.kind == b.kind && a.foot == b.foot && a.axis == b.axis;
}

/// One simulation: integrates phase by phase, watches for events and appends what it sees to a
/// result.
class Run {
 public:
  /// Appends the run to `result` (its phase indices continue those already there).
  Run(const Model& model, const Controller& stance, const Controller& flight,
      const SimulationOptions& options, SimulationResult& result)
      : model_(model),
        stance_controller_(stance),
        flight_controller_(flight),
        options_(options),
        result_(result) {
    result_.ground = options.ground;
    result_.status = SimulationStatus::Completed;
    result_.message.clear();
    // Room for a run of a thousand steps (a jump at rtol 1e-8 takes several hundred): growing
    // the history from empty copied every sample some ten times over, each time into fresh
    // pages, and with about 0.5 kB a sample that cost a third of a simulated jump.
    constexpr std::size_t kHistoryChunk = 1024;
    if (options.record_history &&
        result_.history.capacity() - result_.history.size() < kHistoryChunk)
      result_.history.reserve(result_.history.size() + kHistoryChunk);
    n_ = model.dof();
    na_ = model.actuatorCount();
    state_size_ = 2 * n_ + 2 * na_ + 1;
  }

  void run(const State& initial, const std::vector<int>& initial_stance);

 private:
  // --- state layout: [q, q̇, ∫|τθ̇|, ∫τθ̇, friction work] ---
  State unpack(const OdeState& x) const { return {x.head(n_), x.segment(n_, n_)}; }

  /// The dynamics at (t, x) in the current phase. The reference stays valid until the next call
  /// (it is the cache below).
  const Evaluation& evaluate(const OdeState& x, double t) const;
  void rhs(const OdeState& x, OdeState& dxdt, double t) const;
  double watchValue(const Watch& watch, const OdeState& x, const Evaluation& e) const;
  /// Whether a stance foot carries almost no normal force (a cone violation there is a lift-off).
  bool unloadedFoot(int foot, const Evaluation& e) const;
  std::vector<double> watchValues(const OdeState& x, double t) const;

  void startPhase(PhaseKind kind, std::vector<int> stance_feet, double t, OdeState& x,
                  const std::vector<int>& just_lifted);
  void endPhase(double t, const OdeState& x);
  void record(double t, const OdeState& x);
  /// At a phase start, a stance foot that already needs a pulling force is let go, and one
  /// already outside its friction cone slips. Returns false if the run ends.
  bool settleAtPhaseStart(double t, OdeState& x);
  /// Returns true if the run continues.
  bool handleEvent(const Watch& watch, double t, OdeState& x);
  bool touchDown(int foot, double t, OdeState& x);
  template <class DenseStepper>
  double locate(const Watch& watch, double t0, double v0, double t1, double v1,
                DenseStepper& stepper) const;
  void fail(SimulationStatus status, std::string message) {
    result_.status = status;
    result_.message = std::move(message);
  }
  std::string forceDetail(const Evaluation& e, int foot) const;
  // The terrain's steps and keep-out boxes (simulator_terrain.cpp).
  /// False (the run failed: Collided) if a joint or the body point starts inside the ground: its
  /// collision watch arms only once it is above the ground, so it would go unnoticed.
  bool startsClearOfTheGround(const OdeState& x);
  /// x of a foot's contact point in state x [m].
  double footX(int foot, const OdeState& x) const;
  /// A GroundCollision watch's value: the frame's height above the terrain, or (foot_point) a
  /// foot's, and the least TerrainBox::outside of every keep-out box; < 0: a collision.
  double collisionClearance(const Watch& watch, const Evaluation& e) const;
  /// What a collision hit: "reaches the ground", "hits the riser of 'box'", "enters ...".
  std::string collisionDetail(const Watch& watch, const Evaluation& e) const;
  /// Non-empty (what it hit) when a touch-down watch fired at a riser: the foot's height above
  /// the terrain jumped there (the event is located at the jump) rather than fell to zero.
  std::string riserHit(int foot, const OdeState& x) const;
  /// Non-empty (the explanation) if the friction of the rail (a foot's, or the body's z for -1)
  /// can hold it at rest in the state reached at a friction reversal.
  std::string stickingDetail(int foot, BodyAxis axis, double t, const OdeState& x) const;
  /// Restarts the current phase (same kind and stance feet) after the stuck rows changed.
  void restartPhase(double t, OdeState& x);

  const Model& model_;
  const Controller& stance_controller_;
  const Controller& flight_controller_;
  const SimulationOptions& options_;
  int n_, na_, state_size_;

  // the current phase
  PhaseKind kind_ = PhaseKind::Stance;
  ConstraintSet constraints_;
  FootSet feet_down_;  ///< constraints_'s stance feet, as the controller is told them
  ConstraintVector<double> targets_;
  double phase_start_ = 0.0;  ///< when the current stance (or flight) began: the controller's t = 0
  bool phase_started_ = false;  ///< whether a phase has started (the first one sets the clock)
  const Controller* controller_ = nullptr;
  std::vector<Watch> watches_;
  std::vector<Vec2<double>> rail_positions_;  ///< per foot: the held coordinate's value
  mutable int evaluations_ = 0;
  std::vector<ConstraintRow> stuck_;  ///< rails held at rest by their static friction

  /// The latest evaluation and the point it was made at. Dormand–Prince is FSAL: its last stage
  /// is evaluated at the end (t1, x1) of every step, which is exactly where the event watches
  /// look next; and each step after an (re)initialization starts where the watches just looked.
  /// Reusing it saves one evaluation per step. Only an identical (t, x) in the same phase hits.
  struct EvaluationCache {
    Evaluation e;
    OdeState x;
    double t = 0.0;
    bool valid = false;
  };
  mutable EvaluationCache cache_;
  bool phase_open_ = false;
  int touchdowns_after_flight_ = 0;

  SimulationResult& result_;
  int steps_ = 0;  ///< accepted steps of this run (result_ may hold earlier runs' too)
};

}  // namespace jumpopt::sim::internal
