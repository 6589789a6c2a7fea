// Parameter sweeps (trajopt/sweep.hpp): a chain of points each warm-started from its neighbour's
// solution and multipliers, against cold solves from the default guess. Paper Sec. IV-C: the
// least-energy jump (examples/tasks/single_leg_min_energy.yaml, N = 60 as shipped, and N = 30)
// over the 31 goal heights 0.30 … 1.05 m; and
// the max-height task over the guide friction d_f. The verification simulations are left out
// (verify = false): they time the simulator, not the sweep. Counters: per-point time, iterations.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace {

using namespace jumpopt;

TaskFile example(const char* name) {
  return loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + name);
}

/// A warm-started chain over `values`: the first point is solved cold outside the timing, then
/// every other point starts from its predecessor.
void warmChain(benchmark::State& state, const TaskFile& file, const std::string& parameter,
               const std::vector<double>& values) {
  trajopt::SweepPointOptions options;
  options.verify = false;
  const auto first = trajopt::solveSweepPoint(file, parameter, 0, values[0], nullptr, options);
  if (!first.row.solved()) {
    state.SkipWithError(("the first point failed: " + first.row.message).c_str());
    return;
  }
  int iterations = 0, solved = 0, chains = 0;
  const auto started = std::chrono::steady_clock::now();
  for (auto _ : state) {
    ++chains;
    iterations = solved = 0;
    trajopt::SweepWarmStart warm = trajopt::warmStartFrom(*first.solution);
    for (std::size_t k = 1; k < values.size(); ++k) {
      const auto p =
          trajopt::solveSweepPoint(file, parameter, static_cast<int>(k), values[k], &warm, options);
      iterations += p.row.iterations;
      if (p.row.solved()) {
        ++solved;
        warm = trajopt::warmStartFrom(*p.solution);
      }
    }
  }
  const double points = static_cast<double>(values.size() - 1);
  state.counters["points"] = points;
  state.counters["solved"] = solved;
  state.counters["iterations_per_point"] = iterations / points;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  state.counters["ms_per_point"] = 1e3 * seconds / (chains * points);
}

/// The 31 goal heights 0.30 … 1.05 m of issue 5 (the README's sweep), N as the argument.
void BM_WarmSweepGoalHeight(benchmark::State& state) {
  TaskFile file = example("single_leg_min_energy.yaml");
  file.task.knots = static_cast<int>(state.range(0));
  warmChain(state, file, "goal_height", trajopt::sweepGrid(0.30, 1.05, 0.025));
}
BENCHMARK(BM_WarmSweepGoalHeight)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond)->Iterations(3);

/// The same with the tie-break `torque_regularization: 1e-6` (README, "Minimum energy").
void BM_WarmSweepGoalHeightTieBreak(benchmark::State& state) {
  TaskFile file = example("single_leg_min_energy.yaml");
  file.task.knots = static_cast<int>(state.range(0));
  file.task.torque_regularization = 1e-6;
  warmChain(state, file, "goal_height", trajopt::sweepGrid(0.30, 1.05, 0.025));
}
BENCHMARK(BM_WarmSweepGoalHeightTieBreak)
    ->Arg(30)
    ->Arg(60)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

/// 31 values of d_f on the max-height task (0 … 7.5 N).
void BM_WarmSweepGuideFriction(benchmark::State& state) {
  warmChain(state, example("single_leg_max_height.yaml"), "guide_friction",
            trajopt::sweepGrid(0, 7.5, 0.25));
}
BENCHMARK(BM_WarmSweepGuideFriction)->Unit(benchmark::kMillisecond)->Iterations(3);

/// One cold point: the goal height in cm as the argument.
void BM_ColdPointGoalHeight(benchmark::State& state) {
  const TaskFile file = example("single_leg_min_energy.yaml");
  trajopt::SweepPointOptions options;
  options.verify = false;
  trajopt::SweepPointResult p;
  for (auto _ : state)
    p = trajopt::solveSweepPoint(file, "goal_height", 0, state.range(0) / 100.0, nullptr, options);
  if (!p.row.solved()) state.SkipWithError("the solve failed");
  state.counters["iterations"] = p.row.iterations;
}
BENCHMARK(BM_ColdPointGoalHeight)
    ->DenseRange(50, 100, 10)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// One cold point of the d_f sweep.
void BM_ColdPointGuideFriction(benchmark::State& state) {
  const TaskFile file = example("single_leg_max_height.yaml");
  trajopt::SweepPointOptions options;
  options.verify = false;
  trajopt::SweepPointResult p;
  for (auto _ : state)
    p = trajopt::solveSweepPoint(file, "guide_friction", 0, static_cast<double>(state.range(0)),
                                 nullptr, options);
  if (!p.row.solved()) state.SkipWithError("the solve failed");
  state.counters["iterations"] = p.row.iterations;
}
BENCHMARK(BM_ColdPointGuideFriction)
    ->DenseRange(0, 7, 1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
