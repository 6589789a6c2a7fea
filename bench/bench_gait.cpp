// A 50-jump gait simulation of the two-DOF leg (issue 7's budget: under 50 ms), on the
// virtual-leg hopper's periodic plan (tests/gait_test_plan.hpp), closed loop, with and without
// the history (the paths of Fig. 11 need it; counting jumps does not), at rtol 1e-6 (the gait
// run's default, GaitSimulationOptions::defaultBase) and 1e-8 (the simulator's).
#include <benchmark/benchmark.h>

#include <cmath>

#include "../tests/gait_test_plan.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/sim/gait.hpp"

namespace {

using namespace jumpopt;

struct Fixture {
  Model model = loadRobotFile(std::string(JUMPOPT_SOURCE_DIR) + "/robots/two_dof_leg.yaml");
  sim::GaitPlan plan = test::hopperPlan(model);
  sim::GaitSimulationOptions options(bool closed_loop, bool history, double rtol) const {
    sim::GaitSimulationOptions o;
    const test::HopperGains hopper;
    o.closed_loop = closed_loop;
    o.base.ground.mu = std::numeric_limits<double>::infinity();
    o.base.record_history = history;
    o.base.relative_tolerance = rtol;
    o.base.absolute_tolerance = 1e-2 * rtol;
    o.flight_kp = hopper.flight_kp;
    o.flight_kd = hopper.flight_kd;
    o.flight_target = test::hopperPosture(model, hopper.touchdown_phi).tail(2);
    return o;
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_Gait50Jumps(benchmark::State& state) {
  const Fixture& f = fixture();
  const sim::GaitSimulationOptions o =
      f.options(true, state.range(0) != 0, std::pow(10.0, -static_cast<double>(state.range(1))));
  int jumps = 0, steps = 0, evaluations = 0;
  for (auto _ : state) {
    const sim::GaitSimulationResult r = sim::simulateGait(f.model, f.plan, o);
    benchmark::DoNotOptimize(r.jumps_completed);
    jumps = r.jumps_completed, steps = r.simulation.steps,
    evaluations = r.simulation.rhs_evaluations;
  }
  state.counters["jumps"] = jumps;
  state.counters["steps"] = steps;
  state.counters["rhs_evaluations"] = evaluations;
}
// Arguments: history (1/0), −log10 of the relative tolerance (6: the gait default, 8).
BENCHMARK(BM_Gait50Jumps)
    ->Args({1, 8})
    ->Args({0, 8})
    ->Args({1, 6})
    ->Args({0, 6})
    ->ArgNames({"history", "rtol_exp"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
