#pragma once
// The tracking controller's view of a sequence plan by contact set (internal; issue 21): what a
// robot's controller does when it switches its phase on contact detection rather than on the
// clock.
#include <string>
#include <vector>

#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/controllers.hpp"
#include "jumpopt/sim/simulator.hpp"
#include "jumpopt/trajopt/jump_task.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"

namespace jumpopt::trajopt::detail {

/// The actuated joints' accelerations at the plan's knots (actuators x knots), from each knot's
/// q, q̇, τ and its phase's contacts (the constrained dynamics, eq. 28): the tracking's quintic
/// reference (sim::PlanTracking) meets them.
Eigen::MatrixXd knotJointAccelerations(const JumpTask& task, const SequencePlan& plan);

/// What ContactView does to the law's feedback in a stance. Nothing is owned: the feed-forward
/// law and the ground outlive the view.
struct StanceFeedback {
  /// The law's feed-forward part; null: the law is applied unchanged.
  const sim::Controller* feedforward = nullptr;
  bool without_squeeze = false;  ///< drop the torques that only squeeze the feet
  /// The ground whose friction cones bound the feedback; null: no bound.
  const sim::Ground* cone_ground = nullptr;
};

/// `plan`'s control law seen by the feet that are down. At a time the plan spends in a phase
/// whose contacts are the feet down, the plan's law at that time. Otherwise the law of the
/// nearest (in time) plan phase with exactly those feet, just inside its nearest boundary: a
/// simulated touch-down 20 µs before the plan's meets the landing's first knot, not the flight's
/// last one (whose joint rates, a leg swung at 40 rad/s into the landing, the PD would drive
/// into the stance, tipping the foot's force out of its cone), and a front pair still down after
/// the planned end of a four-foot crouch keeps the crouch's last knot rather than the rear push's
/// law, computed for the rear pair alone. A set no phase has (two feet landing microseconds
/// apart, one of them first) takes the nearest phase of its kind instead (stance or flight),
/// the plan's own law if it is in one: of the laws the plan has, those were computed for feet
/// on the ground (or none), and the plan's clock keeps the reference in step.
///
/// Given the law's feed-forward part, the view can also change the rest of the law (the
/// feedback) in a stance: remove the torques that only squeeze the feet (withoutInternalForce,
/// sequence_stance_feedback.hpp) while the feet down are those of the plan's phase it follows,
/// and scale it down so that the feet down keep their contact forces in their friction cones
/// (feedbackWithinCone), with whichever feet are down.
class ContactView final : public sim::Controller {
 public:
  /// `law`: the plan's torque law in the sequence's time. Not owned, nor `task`: they outlive
  /// this view. Throws std::invalid_argument for a cone bound on a robot of more than 8 feet.
  ContactView(const sim::Controller& law, const JumpTask& task, const SequencePlan& plan,
              StanceFeedback stance = {});
  /// The plan's law by the clock (no feet known).
  ActuatorVector<double> torque(double time, const sim::State& state) const override;
  ActuatorVector<double> contactTorque(double time, const sim::State& state,
                                       sim::FootSet feet_down) const override;
  std::string describe() const override;
  double nextBreak(double time) const override;
  /// Where planTime(·, feet_down) jumps (a switch between two phases' boundaries, a phase's
  /// end) or the law's next break in a phase it follows.
  double contactNextBreak(double time, sim::FootSet feet_down) const override;
  /// The time of the plan whose law this view applies at `time` with `feet_down`.
  double planTime(double time, sim::FootSet feet_down) const;

 private:
  struct Span {
    double start = 0.0, end = 0.0;  ///< the last span's end is +infinity (the hold after it)
    sim::FootSet feet;              ///< the phase's contacts
    /// Its constraint rows in stances_ if the view projects its feedback there, else -1.
    int stance = -1;
  };
  /// The phases whose law the view may take with `feet_down` (those with exactly these feet, or
  /// if there is none, those of its kind) and the nearest of them before and after `here`.
  struct Neighbours {
    bool here = false;  ///< the span at the time is one of them
    int before = -1, after = -1;
  };
  int spanAt(double time) const;
  Neighbours neighbours(int here, sim::FootSet feet_down) const;

  /// feet_sets_ for every subset of the model's feet; throws std::invalid_argument for more
  /// feet than it prepares sets for.
  void buildFeetSets(const Model& model);

  const sim::Controller* law_;
  StanceFeedback stance_;
  const Model* model_;
  std::vector<Span> spans_;  ///< the plan's phases in time order, from t = 0
  /// The rows of the stances whose feedback the view projects (built here: a controller must not
  /// allocate).
  std::vector<ConstraintSet> stances_;
  /// With a cone bound: the rows of every set of feet that may be down, by FootSet::bits()
  /// (the simulator holds the feet down by these rows), empty for a set too large to hold.
  std::vector<ConstraintSet> feet_sets_;
};

}  // namespace jumpopt::trajopt::detail
