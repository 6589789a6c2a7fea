// Timings of the simulator and of the paper's Fig. 7 grid search on the shipped single-DOF leg
// (robots/single_dof_leg.yaml):
//   BM_StanceToTakeOff  one max-torque stance simulation from p = 7.75 cm, z1 = 3 cm to take-off
//                       (rtol 1e-8, record_history = false); counters: steps and right-hand-side
//                       evaluations per simulation (those computed: a repeated (t, x) reuses the
//                       last one)
//   BM_EvaluateJump     the same through evaluateJump(): inverse kinematics, push directions,
//                       simulation, ballistic apexes (one grid point)
//   BM_FullJump         stance, take-off and flight to the apexes of body and CoM, with history
//   BM_GridSearch       the whole grid, p = 0:0.1992:0.0008 m (250 values) x z1 =
//                       0.03:0.2775:0.0025 m (100 values) = 25 000 points, on all cores, plus
//                       the refinement of its best point; wall-clock time, one iteration
// See bench/README.md for how to run and for measured timings.

#include <benchmark/benchmark.h>

#include <stdexcept>
#include <string>
#include <thread>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/sim/grid_search.hpp"
#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::sim {
namespace {

const Model& singleLeg() {
  static const Model model =
      loadRobotFile(std::string(JUMPOPT_SOURCE_DIR) + "/robots/single_dof_leg.yaml");
  return model;
}

State paperStart() {
  const StartPosture posture = startPosture(singleLeg(), 0.0775, 0.03, JumpSearchOptions{});
  if (!posture.ok) throw std::runtime_error("no start posture: " + posture.reason);
  return posture.state;
}

void runSimulation(benchmark::State& state, const SimulationOptions& options) {
  const Model& model = singleLeg();
  const State start = paperStart();
  const MaxTorque push(model, pushDirections(model, start, {0}));
  const ZeroTorque off(model);
  double steps = 0;
  double evaluations = 0;
  for (auto _ : state) {
    SimulationResult result = simulate(model, start, {0}, push, off, options);
    if (!result.ok()) state.SkipWithError(result.message.c_str());
    steps = result.steps;
    evaluations = result.rhs_evaluations;
    benchmark::DoNotOptimize(result);
  }
  state.counters["steps"] = steps;
  state.counters["rhs_evaluations"] = evaluations;
}

void BM_StanceToTakeOff(benchmark::State& state) {
  SimulationOptions options;
  options.relative_tolerance = 1e-8;
  options.stop = StopAt::TakeOff;
  options.record_history = false;
  runSimulation(state, options);
}
BENCHMARK(BM_StanceToTakeOff)->Unit(benchmark::kMicrosecond);

void BM_EvaluateJump(benchmark::State& state) {
  const Model& model = singleLeg();
  const JumpSearchOptions options;
  for (auto _ : state) {
    JumpPoint point = evaluateJump(model, 0.0775, 0.03, options);
    if (!point.feasible) state.SkipWithError(point.reason.c_str());
    benchmark::DoNotOptimize(point);
  }
}
BENCHMARK(BM_EvaluateJump)->Unit(benchmark::kMicrosecond);

void BM_FullJump(benchmark::State& state) {
  SimulationOptions options;
  options.relative_tolerance = 1e-8;
  options.stop = StopAt::Apex;
  options.record_history = true;
  runSimulation(state, options);
}
BENCHMARK(BM_FullJump)->Unit(benchmark::kMillisecond);

void BM_GridSearch(benchmark::State& state) {
  const Model& model = singleLeg();
  const GridRange p{0.0, 0.1992, 0.0008};
  const GridRange z1{0.03, 0.2775, 0.0025};
  JumpSearchOptions options;
  options.threads = 0;  // all cores
  int points = 0;
  for (auto _ : state) {
    GridSearchResult result = gridSearch(model, p, z1, options);
    points = static_cast<int>(result.points.size());
    benchmark::DoNotOptimize(result);
  }
  state.counters["points"] = points;
  state.counters["threads"] = std::thread::hardware_concurrency();
  state.counters["points_per_second"] =
      benchmark::Counter(points, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GridSearch)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace jumpopt::sim

BENCHMARK_MAIN();
