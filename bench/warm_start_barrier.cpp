// Iterations of a solve started from a previous solution's trajectory without its multipliers
// (what `jumpopt solve --warm-start` does) against the barrier IPOPT starts at
// (IpoptOptions::primal_warm_start_mu_init), for the shipped tasks: each task solved cold, then
// warm from that solution, on the task itself and on a neighbouring one (one parameter changed).
// The table of bench/README.md, "Warm starts from a previous solution".
//
//   build/bench/warm_start_barrier            # all cases (about a minute)
//   build/bench/warm_start_barrier gait       # the cases whose task name contains "gait"
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/trajopt/jump_solver.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace {

using namespace jumpopt;

struct Case {
  const char* task;
  const char* parameter;  // empty: the task itself
  double value;
};

const std::vector<Case> kCases = {
    {"single_leg_max_height", "", 0},
    {"single_leg_max_height", "guide_friction", 9.126},
    {"single_leg_min_energy", "", 0},
    {"single_leg_min_energy", "goal_height", 0.85},
    {"single_leg_min_cost_of_transport", "", 0},
    {"single_leg_design", "", 0},
    {"single_leg_design", "body_mass", 0.5},
    {"two_dof_leg_vertical_flat", "", 0},
    {"two_dof_leg_vertical_flat", "slope", 10},
    {"two_dof_leg_gait", "", 0},
    {"two_dof_leg_gait", "body_mass", 1.05},
    {"two_dof_leg_gait", "mu", 0.8},
    {"biped_vertical_flat", "", 0},
    {"biped_vertical_flat", "gear_ratio", 20},
    {"quadruped_vertical_slope10", "", 0},
};

trajopt::JumpSolution solveFrom(const trajopt::JumpTask& task,
                                const trajopt::JumpSolveOptions& base,
                                const trajopt::JumpTrajectory& previous, IpoptOptions ipopt,
                                double mu) {
  trajopt::JumpSolveOptions options = base;
  options.warm_start = previous;
  ipopt.primal_warm_start_mu_init = mu;
  options.nlp_solver = std::make_shared<const IpoptNlpSolver>(ipopt);
  return trajopt::solveJump(task, options);
}

/// Iterations, negative for a failed solve.
int iterations(const trajopt::JumpSolution& s) {
  return s.success() ? s.result.iterations : -s.result.iterations;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string filter = argc > 1 ? argv[1] : "";
  const std::vector<double> barriers = {0.1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
  std::printf("| task | change | cold | task's mu_init |");
  for (double mu : barriers) std::printf(" %.0e |", mu);
  std::printf(" objective at 1e-4 vs cold |\n");
  for (const Case& c : kCases) {
    if (std::string(c.task).find(filter) == std::string::npos) continue;
    const TaskFile file =
        loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + c.task + ".yaml");
    trajopt::JumpSolveOptions options = solveOptions(file);
    options.verify = false;
    const trajopt::JumpSolution previous = trajopt::solveJump(file.task, options);
    TaskFile target = file;
    std::string change = "none";
    if (*c.parameter) {
      trajopt::applySweepParameter(target, c.parameter, c.value);
      change = std::string(c.parameter) + " = " + std::to_string(c.value).substr(0, 5);
    }
    options = solveOptions(target);
    options.verify = false;
    const trajopt::JumpSolution cold = trajopt::solveJump(target.task, options);
    std::printf("| %s | %s | %d | %d |", c.task, change.c_str(), cold.result.iterations,
                iterations(solveFrom(target.task, options, previous.trajectory, target.ipopt,
                                     file.ipopt.mu_init)));
    double relative = 0.0;
    for (double mu : barriers) {
      const trajopt::JumpSolution s =
          solveFrom(target.task, options, previous.trajectory, target.ipopt, mu);
      if (mu == 1e-4)
        relative = (s.result.objective - cold.result.objective) / std::abs(cold.result.objective);
      std::printf(" %d |", iterations(s));
    }
    std::printf(" %+.1e |\n", relative);
    std::fflush(stdout);
  }
}
