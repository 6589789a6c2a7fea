#pragma once
// What the sequence tests share: the NLP's derivative check at a point and away from it, and
// sequence.json's reader on an edited file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "../../src/trajopt/sequence/sequence_layout.hpp"
#include "../test_support.hpp"
#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/solve/derivative_check.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"

namespace jumpopt::test {

/// The two-DOF leg's `robot:` line, and the phases of a small forward jump of it (push, flight,
/// landing, 5 knots each, the distance objective): the start of a task file for the readers'
/// tests of the sequence-only keys.
inline std::string legRobotLine() {
  return "robot: " + std::string(JUMPOPT_SOURCE_DIR) + "/robots/two_dof_leg.yaml\n";
}
inline constexpr const char* kLegJumpPhases =
    "phases:\n  - {contacts: [foot], duration: 0.1, knots: 5}\n"
    "  - {contacts: [], duration: 0.2, knots: 5}\n"
    "  - {contacts: [foot], duration: 0.1, knots: 5}\n"
    "objective: {distance: 1}\n";

/// The biped's `robot:` line, and the phases of a small hop of it (push on both feet, flight,
/// landing on both feet, 4 knots each, the distance objective), the feet and the seed of the
/// keep-out biped: the start of a task file for the readers' tests of two-foot sequences.
inline std::string bipedRobotLine() {
  return "robot: " + std::string(JUMPOPT_SOURCE_DIR) + "/robots/biped.yaml\n";
}
inline constexpr const char* kBipedHopPhases =
    "phases:\n"
    "  - {contacts: [left_foot, right_foot], duration: 0.2, knots: 4}\n"
    "  - {contacts: [], duration: 0.3, knots: 4}\n"
    "  - {contacts: [left_foot, right_foot], duration: 0.3, knots: 4}\n"
    "objective: {distance: 1}\n"
    "feet: {left_foot: {x: 0.05}, right_foot: {x: -0.05}}\n"
    "seed_posture: {z: 0.22, left_hip: 0.3758, left_knee: 1.9431, right_hip: 0.8227,\n"
    "               right_knee: 1.9431}\n";

/// As test_jump_problem's: central differences with a relative step of 1e-6 leave ≤ 1e-7 on rows
/// of forces ~10 N and accelerations ~100 m/s²; a wrong term gives ≥ 1e-3.
inline constexpr double kSequenceDerivativeTolerance = 1e-5;

/// The NLP's derivatives exact at x (usually the guess) and at x moved by up to 5 % of each
/// variable (at least 0.05): the guess's flight is a parabola and its stances are at rest, where
/// some terms' derivatives vanish.
inline void expectExactDerivatives(trajopt::SequenceProblem& problem, Eigen::VectorXd x,
                                   unsigned seed = 7) {
  const DerivativeCheckReport at_x = checkDerivatives(problem, x);
  EXPECT_TRUE(at_x.passes(kSequenceDerivativeTolerance)) << at_x.summary();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (int i = 0; i < x.size(); ++i) x[i] += noise(random) * std::max(1.0, std::abs(x[i]));
  const DerivativeCheckReport away = checkDerivatives(problem, x);
  EXPECT_TRUE(away.passes(kSequenceDerivativeTolerance)) << away.summary();
}

/// A sequence.json with one piece of its text replaced, read back: the reader's error (or a note
/// that the piece is not in the file, so that a test of a changed format fails rather than
/// passing on an unedited file).
inline std::string sequenceJsonErrorOfEdited(const std::filesystem::path& good,
                                             const std::string& from, const std::string& to) {
  std::string text = readFile(good);
  const auto at = text.find(from);
  if (at == std::string::npos) return "the test's text '" + from + "' is not in the file";
  text.replace(at, from.size(), to);
  const std::filesystem::path bad = good.parent_path() / "edited.json";
  std::ofstream(bad, std::ios::binary) << text;
  return errorOf([&] { files::readSequenceJson(bad); });
}

/// The layout SequenceProblem numbers task's variables by (the same constructor, the same sets).
struct LayoutOf {
  explicit LayoutOf(const trajopt::JumpTask& task) : sets(setsOf(task)), layout(task, sets) {}
  LayoutOf(const LayoutOf&) = delete;  // layout points into sets
  static std::vector<ConstraintSet> setsOf(const trajopt::JumpTask& task) {
    std::vector<ConstraintSet> out;
    for (const trajopt::ContactPhase& phase : task.phases)
      out.emplace_back(task.model, phase.contacts);
    return out;
  }
  std::vector<ConstraintSet> sets;
  trajopt::detail::SequenceLayout layout;
};

/// The forward jump with 7 knots a phase (S = 5 < N − 1 still): the same sequence, small
/// enough to solve in seconds.
inline TaskFile shortForwardJump() {
  TaskFile file = loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) +
                               "/examples/tasks/two_dof_leg_forward_jump.yaml");
  for (trajopt::ContactPhase& phase : file.task.phases) phase.knots = 7;
  return file;
}

/// Every row's value at x, by name.
inline std::map<std::string, double> rowsByName(trajopt::SequenceProblem& problem,
                                                const Eigen::VectorXd& x) {
  Eigen::VectorXd g(problem.numConstraints());
  problem.constraints(x, g);
  std::map<std::string, double> out;
  for (int r = 0; r < problem.numConstraints(); ++r) out[problem.constraintName(r)] = g[r];
  return out;
}

/// The acceptance on a solved sequence's tracking run: the simulator's verdict, the
/// plan's contact order, `landings` touch-downs each within 2 cm of its planned point with the
/// pitch within 5°, no slip, the final stance at rest (SequenceTolerances' rest speed). Both
/// runs are printed.
inline void expectConfirmedByTracking(const trajopt::SequenceResult& result, const Model& model,
                                      std::size_t landings) {
  ASSERT_TRUE(result.simulation.has_value());
  const trajopt::SequenceRun& tracking = result.simulation->tracking;
  std::printf("open loop:\n%stracking:\n%s", describe(result.simulation->open_loop).c_str(),
              describe(tracking).c_str());
  EXPECT_EQ(result.verification, trajopt::VerificationStatus::Verified)
      << result.verification_reason;
  EXPECT_TRUE(tracking.events.order_matches) << tracking.events.mismatch;
  ASSERT_EQ(tracking.landings.size(), landings);
  for (const trajopt::LandingCheck& landing : tracking.landings) {
    EXPECT_LT(landing.error, 0.02) << model.feet[landing.foot].name;
    EXPECT_LT(landing.rotation_error_deg, 5.0) << model.feet[landing.foot].name;
  }
  EXPECT_TRUE(tracking.slips.empty()) << describe(tracking);
  EXPECT_TRUE(tracking.final_stance.holds(trajopt::SequenceTolerances{}.rest_speed))
      << tracking.final_stance.max_speed;
}

/// The bounds of the row named `name`.
inline Vec2<double> rowBounds(trajopt::SequenceProblem& problem, const std::string& name) {
  int r = 0;
  while (problem.constraintName(r) != name) ++r;
  Eigen::VectorXd lower(problem.numConstraints()), upper(problem.numConstraints());
  problem.constraintBounds(lower, upper);
  return {lower[r], upper[r]};
}

/// Foot 0's velocity along the normal (−sin β, cos β) and the tangent (cos β, sin β) of a
/// surface tilted by β, at knot k of the plan, from the dynamics' own kinematics.
inline Vec2<double> footSpeeds(const Model& model, const trajopt::SequencePlan& plan, int k,
                               double beta) {
  const auto kin = forwardKinematics(model, DofVector<double>(plan.q.row(k).transpose()),
                                     DofVector<double>(plan.qd.row(k).transpose()));
  const Vec2<double> v = pointVelocity(kin, footPoint(model, 0));
  return {-std::sin(beta) * v.x() + std::cos(beta) * v.y(),
          std::cos(beta) * v.x() + std::sin(beta) * v.y()};
}

}  // namespace jumpopt::test
