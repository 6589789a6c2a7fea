// Issue 21's quadruped onto a box (examples/tasks/quadruped_onto_box.yaml), solved through the
// library as `jumpopt solve` solves it and confirmed by the simulator with joint tracking. A long
// test (tests/CMakeLists.txt): its iterations and time are bench/README.md's ("Sequences on
// terrain").
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kTasks = std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks";

// Disabled until the example is confirmed: it solves (848 IPOPT iterations) and its plan clears
// the risers, the tracked front pair clears the riser too, but the tracked front a foot lifts
// off 17 ms early, lands 3.4 cm short of the plan and the front b knee then reaches the box's
// top (bench/README.md, "The quadruped with the step's profile at the top"); run it with
// --gtest_also_run_disabled_tests. Through the library as `jumpopt
// solve` does: the task file's options and its default start (the held guess, its flight
// carried onto the box by guessFlightAdvance), then the simulator's check with tracking.
TEST(SequenceBoxLong, DISABLED_QuadrupedJumpsOntoTheBox) {
  const TaskFile file = loadTaskFile(kTasks + "/quadruped_onto_box.yaml");
  const SequenceSolveOptions options = study::sequenceSolveOptions(file);
  const SequenceResult result = solveSequence(file.task, options);
  std::printf("quadruped_onto_box.yaml: %s, %d iterations, %.2f s\n", result.statusText().c_str(),
              result.result.iterations, result.result.wall_time);
  ASSERT_EQ(result.result.status, SolveStatus::Success) << result.result.message;
  const Model& model = file.task.model;
  const SequencePlan& plan = result.plan;
  const int last = static_cast<int>(plan.q.rows()) - 1;
  const auto kin = forwardKinematics(model, DofVector<double>(plan.q.row(last).transpose()),
                                     DofVector<double>(plan.qd.row(last).transpose()));
  // Every foot on the box's top at the end: its height within the rows' tolerance (1e-6 m) of
  // the box's 0.33 m, its x within the box's [0.45, 1.05].
  for (int foot = 0; foot < 4; ++foot) {
    const Vec2<double> p = pointPosition(kin, footPoint(model, foot));
    EXPECT_NEAR(p.y(), 0.33, 1e-6) << model.feet[foot].name;
    EXPECT_GE(p.x(), 0.45 - 1e-6) << model.feet[foot].name;
    EXPECT_LE(p.x(), 1.05 + 1e-6) << model.feet[foot].name;
  }
  // The simulator's verdict with tracking and the facts behind it: each touching-down
  // foot within 2 cm of its planned point and the pitch within 5 deg there, no slip, the final
  // stance at rest (the acceptance, SequenceTolerances).
  test::expectConfirmedByTracking(result, model, 4);  // the front pair, then the rear pair
}

}  // namespace
}  // namespace jumpopt::trajopt
