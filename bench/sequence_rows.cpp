// Which rows of a sequence's NLP a solve ends on (issue 21): when IPOPT stops at a local
// infeasibility, the CLI reports only the status; this names the rows. It solves the task as
// `jumpopt solve` does (the task's solver options, the first start's guess, no simulator), then
// at the last iterate prints the most violated rows, the rows of largest multiplier, every row
// whose name contains one of FILTER, the phases' durations, and per knot of the final stance the feet's x, the CoM's
// x and the body's (x, z, pitch) and velocity (ẋ, ż).
//
//   build/bench/sequence_rows TASK.yaml [TOP [FILTER...]]
//
// TOP the rows printed per list (12). Used by bench/README.md, "The bipeds' landings".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numeric>
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"

namespace {

using namespace jumpopt;

/// How far row r's value is outside its bounds (0 inside).
double violation(double value, double lower, double upper) {
  return std::max({0.0, lower - value, value - upper});
}

struct RowTable {
  const trajopt::SequenceProblem& problem;
  Eigen::VectorXd g, lower, upper, lambda;

  void print(int r) const {
    std::printf("  %-48s %12.5g in [%10.4g, %10.4g]  viol %9.3g  lambda %10.4g\n",
                problem.constraintName(r).c_str(), g[r], lower[r], upper[r],
                violation(g[r], lower[r], upper[r]), lambda.size() > r ? lambda[r] : NAN);
  }
  /// The `top` rows of largest key(r), largest first.
  template <class Key>
  void printTop(const char* title, int top, Key key) const {
    std::vector<int> order(static_cast<std::size_t>(g.size()));
    std::iota(order.begin(), order.end(), 0);
    const auto n = std::min<std::size_t>(static_cast<std::size_t>(top), order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), order.end(),
                      [&](int a, int b) { return key(a) > key(b); });
    std::printf("%s\n", title);
    for (std::size_t i = 0; i < n; ++i) print(order[i]);
  }
};

/// The final stance's knots: each foot's x and z, the CoM's x, the body's x, z and pitch.
void printFinalStance(const trajopt::JumpTask& task, const trajopt::SequencePlan& plan) {
  const Model& model = task.model;
  const int last = static_cast<int>(task.phases.size()) - 1;
  const int ix = model.bodyIndex(BodyAxis::X), iz = model.bodyIndex(BodyAxis::Z),
            ia = model.bodyIndex(BodyAxis::Alpha);
  std::printf("final stance (phase %d):\n", last);
  for (int k = 0; k < static_cast<int>(plan.t.size()); ++k) {
    if (plan.phase[k] != last &&
        !(k + 1 < static_cast<int>(plan.t.size()) && plan.phase[k + 1] == last))
      continue;
    const DofVector<double> q = plan.q.row(k).transpose();
    const auto kin =
        forwardKinematics(model, q, DofVector<double>(DofVector<double>::Zero(q.size())));
    std::printf(
        "  knot %3d t %7.4f  com x %8.4f  body x %8.4f z %7.4f pitch %8.4f  xd %7.3f zd %7.3f |", k,
        plan.t[k], comPosition(model, kin).x(), ix >= 0 ? q[ix] : NAN, iz >= 0 ? q[iz] : NAN,
        ia >= 0 ? q[ia] : NAN, ix >= 0 ? plan.qd(k, ix) : NAN, iz >= 0 ? plan.qd(k, iz) : NAN);
    for (int f = 0; f < static_cast<int>(model.feet.size()); ++f) {
      const auto p = pointPosition(kin, footPoint(model, f));
      std::printf("  %s (%.4f, %.4f)", model.feet[f].name.c_str(), p.x(), p.y());
    }
    std::printf("\n");
  }
}

/// Each phase's duration and, when free, the multipliers of its bounds. The duration's variable
/// is found as the one whose bounds are the phase's and whose value is the plan's T_p.
void printDurations(const trajopt::SequenceProblem& problem, const SolveResult& result,
                    const trajopt::SequencePlan& plan) {
  const int n = problem.numVariables();
  Eigen::VectorXd lower(n), upper(n);
  problem.variableBounds(lower, upper);
  const auto& phases = problem.task().phases;
  for (std::size_t p = 0; p < phases.size() && p < plan.durations.size(); ++p) {
    const auto& d = phases[p].duration;
    std::printf("phase %zu %-8s T %.4f s in [%.3f, %.3f]", p, phases[p].name.c_str(),
                plan.durations[p], d.lower, d.upper);
    for (int i = 0; i < n; ++i)
      if (lower[i] == d.lower && upper[i] == d.upper && result.x[i] == plan.durations[p] &&
          result.z_lower.size() == n)
        std::printf("  z_lower %.4g z_upper %.4g", result.z_lower[i], result.z_upper[i]);
    std::printf("\n");
  }
}

int run(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s TASK.yaml [TOP [FILTER...]]\n", argv[0]);
    return 2;
  }
  const TaskFile file = loadTaskFile(argv[1]);
  const int top = argc > 2 ? std::stoi(argv[2]) : 12;
  const trajopt::SequenceSolveOptions options = study::sequenceSolveOptions(file);
  trajopt::SequenceProblem problem(file.task);
  problem.setInitialPoint(problem.guess(options.flight_speeds.front()));
  const SolveResult result = options.nlp_solver->solve(problem, options.solver);
  std::printf("%s (%s), %d iterations, %.1f s, objective %.6g, violation %.3g\n",
              std::string(toString(result.status)).c_str(), result.solver_status.c_str(),
              result.iterations, result.wall_time, result.objective, result.constraint_violation);
  if (result.x.size() != problem.numVariables()) return 1;
  const int m = problem.numConstraints();
  RowTable rows{problem, Eigen::VectorXd(m), Eigen::VectorXd(m), Eigen::VectorXd(m), result.lambda};
  problem.constraints(result.x, rows.g);
  problem.constraintBounds(rows.lower, rows.upper);
  rows.printTop("most violated rows:", top,
                [&](int r) { return violation(rows.g[r], rows.lower[r], rows.upper[r]); });
  if (rows.lambda.size() == m)
    rows.printTop("largest |lambda|:", top, [&](int r) { return std::abs(rows.lambda[r]); });
  for (int a = 3; a < argc; ++a) {
    std::printf("rows containing \"%s\":\n", argv[a]);
    for (int r = 0; r < m; ++r)
      if (problem.constraintName(r).find(argv[a]) != std::string::npos) rows.print(r);
  }
  const trajopt::SequencePlan plan = problem.plan(result.x);
  printDurations(problem, result, plan);
  printFinalStance(file.task, plan);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
