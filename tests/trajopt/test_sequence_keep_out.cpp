// The biped over the keep-out box (issue 21's example, examples/tasks/biped_over_keep_out.yaml):
// solved through the library as `jumpopt solve` solves it and confirmed by the simulator with
// joint tracking. Long (tens of seconds on a loaded machine): every test here has the label.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/model/terrain.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kTask =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/biped_over_keep_out.yaml";

// Disabled: main's NLP does not converge on it (3000 iterations); with the flight's boundary
// clearance rows dropped (not merged: bench/README.md) it solves (491 iterations) and the
// tracking run lands 4.5 mm from the plan's point, but the simulator contradicts it at the
// touch-down: the feet land 8 µs apart, and the stance
// law for two feet, switched on at the first contact, pushes that foot out of its cone (58 N
// normal, 48 N tangential; bench/README.md, "The biped over the keep-out box").
// Run it with --gtest_also_run_disabled_tests.
TEST(SequenceKeepOutLong, DISABLED_BipedJumpsOverTheKeepOutBoxToItsTarget) {
  // Solved as `jumpopt solve` solves it: the task file's options and starts, the first guess's
  // flight carrying the body to the target (sequenceFlightSpeeds), then the simulator's check.
  const TaskFile file = loadTaskFile(kTask);
  const SequenceResult result = solveSequence(file.task, study::sequenceSolveOptions(file));
  std::printf("biped over the keep-out box: %s, %d iterations, %.2f s\n",
              result.statusText().c_str(), result.result.iterations, result.result.wall_time);
  ASSERT_TRUE(result.result.success()) << result.result.message;
  const SequencePlan& plan = result.plan;
  const Model& model = file.task.model;
  const int last = static_cast<int>(plan.q.rows()) - 1;
  // The target row holds the body's x at the end to 0.6 ± 0.02 m (IPOPT's 1e-6 on the row).
  const double end_x = plan.q(last, model.bodyIndex(BodyAxis::X));
  EXPECT_GE(end_x, 0.58 - 1e-6);
  EXPECT_LE(end_x, 0.62 + 1e-6);
  // No foot or joint inside the box at a knot (its true shape, not the smooth one).
  const TerrainBox& box = file.task.terrain.keep_out[0];
  for (int k = 0; k <= last; ++k) {
    const auto kin = forwardKinematics(model, DofVector<double>(plan.q.row(k).transpose()),
                                       DofVector<double>(plan.qd.row(k).transpose()));
    for (int foot = 0; foot < 2; ++foot) {
      const Vec2<double> p = pointPosition(kin, footPoint(model, foot));
      EXPECT_GT(box.outside(p.x(), p.y()), 0.0) << "knot " << k << " " << model.feet[foot].name;
    }
    for (int frame = 0; frame < model.frameCount(); ++frame)
      EXPECT_GT(box.outside(kin.origin(0, frame), kin.origin(1, frame)), 0.0)
          << "knot " << k << " frame " << frame;
  }
  // The simulator with joint tracking confirms it: nothing enters the box between the knots
  // either (a collision ends the run), both feet land within 2 cm of the plan's points with the
  // body's pitch within 5°, no foot slips and the final stance comes to rest (the facts).
  test::expectConfirmedByTracking(result, model, 2);
  EXPECT_EQ(result.simulation->tracking.simulation.status, sim::SimulationStatus::Completed)
      << result.simulation->tracking.simulation.message;
}

}  // namespace
}  // namespace jumpopt::trajopt
