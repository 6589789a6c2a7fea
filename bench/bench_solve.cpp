// The trajectory optimizer: the paper's single-leg max-height solve (Sec. IV-B, N = 15, S = 5)
// and its growth with N, plus the cost of one derivative evaluation. Counters: IPOPT iterations,
// time per iteration, and the problem size.
#include <benchmark/benchmark.h>

#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/jump_problem.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace {

using namespace jumpopt;

TaskFile paperTaskFile(int knots) {
  TaskFile file =
      loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/single_leg_max_height.yaml");
  file.task.knots = knots;
  return file;
}

trajopt::JumpTask paperTask(int knots) { return paperTaskFile(knots).task; }

/// One IPOPT solve from the default guess with the task file's solver options (the problem and
/// its guess built outside the timing).
void solveRepeatedly(benchmark::State& state, const TaskFile& file) {
  trajopt::JumpProblem problem(file.task);
  SolveResult result;
  for (auto _ : state) {
    result = solveWithIpopt(problem, file.solver, file.ipopt);
    benchmark::DoNotOptimize(result.objective);
  }
  if (!result.success()) state.SkipWithError("the solve failed");
  state.counters["iterations"] = result.iterations;
  state.counters["ms_per_iteration"] = 1e3 * result.wall_time / std::max(1, result.iterations);
  state.counters["variables"] = problem.numVariables();
}

void BM_SolveSingleLegMaxHeight(benchmark::State& state) {
  solveRepeatedly(state, paperTaskFile(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_SolveSingleLegMaxHeight)
    ->Arg(15)
    ->Arg(30)
    ->Arg(60)
    ->Arg(120)
    ->Arg(240)
    ->Unit(benchmark::kMillisecond);

/// The same task with `scheme: hermite_simpson`.
void BM_SolveSingleLegMaxHeightHermiteSimpson(benchmark::State& state) {
  TaskFile file = paperTaskFile(static_cast<int>(state.range(0)));
  file.task.scheme = trajopt::Scheme::HermiteSimpson;
  solveRepeatedly(state, file);
}
BENCHMARK(BM_SolveSingleLegMaxHeightHermiteSimpson)
    ->Arg(15)
    ->Arg(30)
    ->Arg(60)
    ->Arg(120)
    ->Unit(benchmark::kMillisecond);

/// Building the problem: terms, sparsity probing, and the simulated max-torque guess.
void BM_BuildSingleLegProblem(benchmark::State& state) {
  const trajopt::JumpTask task = paperTask(15);
  for (auto _ : state) {
    trajopt::JumpProblem problem(task);
    benchmark::DoNotOptimize(problem.numVariables());
  }
}
BENCHMARK(BM_BuildSingleLegProblem)->Unit(benchmark::kMillisecond);

/// One evaluation of the Jacobian and the Hessian of the Lagrangian (the jets), N = 15.
void BM_DerivativesSingleLeg(benchmark::State& state) {
  trajopt::JumpProblem problem(paperTask(15));
  Eigen::VectorXd x(problem.numVariables());
  problem.initialPoint(x);
  Eigen::VectorXd jac(problem.jacobianSparsity().size()), hess(problem.hessianSparsity().size());
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(problem.numConstraints());
  for (auto _ : state) {
    x[0] += 1e-12;  // a new point each time: no cache hit
    problem.jacobianValues(x, jac);
    problem.hessianValues(x, 1.0, lambda, hess);
    benchmark::DoNotOptimize(hess.data());
  }
}
BENCHMARK(BM_DerivativesSingleLeg)->Unit(benchmark::kMicrosecond);

/// The example tasks of the robots with more joints, as shipped (Hermite–Simpson, N = 30): the
/// growth of the solve with the robot, beside BM_SolveSingleLegMaxHeightHermiteSimpson/30.
/// Argument: 0 the two-DOF leg (n = 4), 1 the biped (7), 2 the quadruped (11).
const char* const kVerticalFlatTasks[] = {"two_dof_leg_vertical_flat.yaml",
                                          "biped_vertical_flat.yaml",
                                          "quadruped_vertical_flat.yaml"};

TaskFile exampleTaskFile(const char* name) {
  return loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + name);
}

void BM_SolveVerticalFlat(benchmark::State& state) {
  solveRepeatedly(state, exampleTaskFile(kVerticalFlatTasks[state.range(0)]));
}
BENCHMARK(BM_SolveVerticalFlat)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

/// One Jacobian + Hessian evaluation round of the same three tasks at their default guess (what
/// IPOPT asks for once an iteration).
void BM_DerivativesVerticalFlat(benchmark::State& state) {
  trajopt::JumpProblem problem(exampleTaskFile(kVerticalFlatTasks[state.range(0)]).task);
  Eigen::VectorXd x(problem.numVariables());
  problem.initialPoint(x);
  Eigen::VectorXd jac(problem.jacobianSparsity().size()), hess(problem.hessianSparsity().size());
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(problem.numConstraints());
  for (auto _ : state) {
    x[0] += 1e-12;  // a new point each time: no cache hit
    problem.jacobianValues(x, jac);
    problem.hessianValues(x, 1.0, lambda, hess);
    benchmark::DoNotOptimize(hess.data());
  }
  state.counters["variables"] = problem.numVariables();
}
BENCHMARK(BM_DerivativesVerticalFlat)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

/// The two-DOF leg's periodic gait (paper Sec. V, examples/tasks/two_dof_leg_gait.yaml, N = 15).
void BM_SolveTwoDofGait(benchmark::State& state) {
  solveRepeatedly(state, loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) +
                                      "/examples/tasks/two_dof_leg_gait.yaml"));
}
BENCHMARK(BM_SolveTwoDofGait)->Unit(benchmark::kMillisecond);

/// A solve from a previous solution's trajectory without its multipliers (what `jumpopt solve
/// --warm-start` does), at IpoptOptions::primal_warm_start_mu_init: the gait again, from its
/// own solution (argument 0) and with the body 5 % heavier (1), and the max-height task (N = 15)
/// with d_f = 9.126 N from its d_f = 0 solution (2). The previous solve and the problem's
/// construction (which simulates the default guess) are outside the timing; the verification
/// simulation is left out.
void BM_WarmStartFromASolution(benchmark::State& state) {
  const char* names[] = {"two_dof_leg_gait.yaml", "two_dof_leg_gait.yaml",
                         "single_leg_max_height.yaml"};
  const TaskFile file =
      loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + names[state.range(0)]);
  trajopt::JumpSolveOptions options = solveOptions(file);
  options.verify = false;
  const trajopt::JumpSolution previous = trajopt::solveJump(file.task, options);
  TaskFile changed = file;
  if (state.range(0) == 1)
    trajopt::applySweepParameter(changed, "body_mass", 1.05 * file.task.model.body.mass);
  if (state.range(0) == 2) trajopt::applySweepParameter(changed, "guide_friction", 9.126);
  trajopt::JumpProblem problem(changed.task);
  problem.setInitialPoint(problem.initialGuessFrom(previous.trajectory));
  SolverOptions solver = file.solver;
  solver.primal_warm_start = true;  // as solveJump does for a warm start without multipliers
  SolveResult result;
  for (auto _ : state) {
    result = solveWithIpopt(problem, solver, file.ipopt);
    benchmark::DoNotOptimize(result.objective);
  }
  if (!previous.success() || !result.success()) state.SkipWithError("a solve failed");
  state.counters["iterations"] = result.iterations;
  state.counters["ms_per_iteration"] = 1e3 * result.wall_time / std::max(1, result.iterations);
}
BENCHMARK(BM_WarmStartFromASolution)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
