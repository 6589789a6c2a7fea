#pragma once
/// @file
/// Contact sequences (issue 21): a jump as an ordered list of phases, each with the feet in
/// contact (none: flight), its duration and its knots. Today's single stance is the one-phase
/// special case. The task file's `phases:` (io/task_file.hpp) fills JumpTask::phases; this
/// header holds what follows from a sequence.
///
/// What a boundary between two phases means follows from the two contact sets alone
/// (phaseBoundaries): a foot in contact before and not after lifts off at the end of the earlier
/// phase (its normal force goes to zero there, as at today's take-off); a foot in contact after
/// and not before touches down at the start of the later one (it is on the terrain, and q̇ jumps
/// by the plastic impact of eq. 35 with the impulse as variables, as in the gait); q is continuous
/// across every boundary, q̇ across every boundary without a touch-down.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "jumpopt/model/model.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt::trajopt {

/// What happens at the boundary between phases `before` and `before + 1`.
struct PhaseBoundary {
  int before = 0;
  std::vector<int> lift_off;    ///< feet in contact before and not after, in model.feet order
  std::vector<int> touch_down;  ///< feet in contact after and not before, in model.feet order
  /// q̇ is continuous across the boundary (no foot touches down, so no impact).
  bool velocityContinuous() const { return touch_down.empty(); }
};

/// The largest sequence jumpopt transcribes: kMaxSequencePhases phases and kMaxSequenceKnots
/// knots in all (a single stance's cap, 2000). An MIT Cheetah-style jump onto a platform has
/// five phases; the caps keep a hostile task file from asking for an NLP no machine can hold.
inline constexpr int kMaxSequencePhases = 32;
inline constexpr int kMaxSequenceKnots = 2000;

/// Checks a task's sequence as JumpProblem needs it, the one place its rules are written: at
/// least two phases or none, at most kMaxSequencePhases phases and kMaxSequenceKnots knots in
/// all, each with 2 or more knots, a positive duration and distinct feet of the model, a
/// torque_margin in [0, 1) and a touch-down posture (lower <= upper) only where a foot touches
/// down; the first a stance; no two flights in a row; the final stance's torque_margin in
/// [0, 1), its keys only on a sequence ending in a stance, a support_margin >= 0 needing two
/// feet; stance_feet the first phase's contacts. Throws InputError naming the field as the task
/// file's path to it ("phases[2].touch_down_posture.knee"), which the file's reader, calling
/// this, locates at its line.
void checkSequence(const JumpTask& task);

/// The boundaries of a sequence, one per pair of consecutive phases.
std::vector<PhaseBoundary> phaseBoundaries(const std::vector<ContactPhase>& phases);

/// Whether a foot touches down at the start of phase p: it is in phase p's contacts and not in
/// phase p − 1's (never for the first phase, which starts on the ground at rest).
inline bool startsWithTouchDown(const std::vector<ContactPhase>& phases, std::size_t p) {
  if (p == 0) return false;
  const std::vector<int>& before = phases[p - 1].contacts;
  for (int foot : phases[p].contacts)
    if (std::find(before.begin(), before.end(), foot) == before.end()) return true;
  return false;
}

/// The knots of a sequence in one numbering: phase p's knots are firstKnot(p) ..
/// firstKnot(p) + phases[p].knots − 1. A boundary has two knots, the last of the earlier phase
/// and the first of the later one (the state before and after an impact).
class PhaseKnots {
 public:
  explicit PhaseKnots(const std::vector<ContactPhase>& phases);

  int phaseCount() const { return static_cast<int>(first_.size()) - 1; }
  int totalKnots() const { return first_.back(); }
  int firstKnot(int phase) const { return first_[phase]; }
  int lastKnot(int phase) const { return first_[phase + 1] - 1; }
  /// The phase a knot of the sequence belongs to.
  int phaseOf(int knot) const;
  /// The time of every knot [s] for the given phase durations (one per phase): phase p's knots
  /// evenly spaced by its Δt = T_p / (N_p − 1) from its start, so a boundary's two knots share
  /// one time.
  std::vector<double> knotTimes(const std::vector<double>& durations) const;

 private:
  std::vector<int> first_;  ///< first knot of each phase, then the total
};

/// The start time of each phase and, last, the sequence's end time, for the given phase
/// durations (one per phase) [s].
std::vector<double> phaseStartTimes(const std::vector<double>& durations);

/// "phase 2" for an unnamed third phase (numbered from 1, as a reader counts), else its name.
std::string phaseLabel(const std::vector<ContactPhase>& phases, int phase);

/// The feet of a contact set by name, "[]" for a flight: "[left_foot, right_foot]".
std::string contactNames(const Model& model, const std::vector<int>& contacts);

}  // namespace jumpopt::trajopt
