#pragma once
// The tracking controller's view of a sequence plan by contact (internal; issue 21): what a
// robot's controller does when it switches its phase on contact detection rather than on the
// clock.
#include <memory>
#include <string>
#include <vector>

#include "jumpopt/sim/controllers.hpp"
#include "jumpopt/trajopt/jump_task.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"

namespace jumpopt::trajopt::detail {

/// `plan`'s control law seen from one kind of phase (stance or flight): at a time the plan
/// spends in a phase of the other kind, the law of the nearest boundary's side of this kind.
/// A simulated touch-down 20 µs before the plan's then meets the landing's reference, not the
/// flight's last one (whose joint rates, a leg swung at 40 rad/s into the landing, the PD would
/// drive into the stance for those 20 µs, tipping the foot's force out of its cone at the
/// instant the stance starts), and a late one keeps the flight's.
class ContactView final : public sim::Controller {
 public:
  /// `law`: the plan's torque law in the sequence's time (not owned; outlives this view).
  /// `stance`: the view of the stance phases (else of the flights).
  ContactView(const sim::Controller& law, const JumpTask& task, const SequencePlan& plan,
              bool stance);
  ActuatorVector<double> torque(double time, const sim::State& state) const override;
  std::string describe() const override;
  double nextBreak(double time) const override;
  /// The time of the plan whose law this view applies at `time`.
  double planTime(double time) const;

 private:
  struct Span {
    double start = 0.0, end = 0.0;
    bool own = true;  ///< a phase of this view's kind
  };
  const sim::Controller* law_;
  std::vector<Span> spans_;  ///< the plan's phases in time order, from t = 0
  bool stance_ = true;
};

}  // namespace jumpopt::trajopt::detail
