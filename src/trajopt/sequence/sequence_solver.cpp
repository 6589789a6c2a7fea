// solveSequence: the SequenceProblem from each start's guess, one solve after the other, the
// best start kept, and the plan's figures from its knots.
#include "jumpopt/trajopt/sequence_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "jumpopt/trajopt/contact_phases.hpp"

namespace jumpopt::trajopt {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// ∫ |τ θ̇| dt over one phase's knots by the trapezoid rule, summed over the actuators: the
/// rule of eq. (13), phase by phase, so a touch-down's jump in θ̇ is not smeared across it.
double phaseEnergy(const Model& model, const SequencePlan& plan, int first, int last) {
  double energy = 0.0;
  const std::vector<int> actuated = model.actuatedJoints();
  for (int k = first; k < last; ++k) {
    const double h = plan.t[k + 1] - plan.t[k];
    for (int a = 0; a < static_cast<int>(actuated.size()); ++a) {
      const int i = model.joints[actuated[a]].index;
      const double p0 = std::abs(plan.tau(k, a) * plan.qd(k, i));
      const double p1 = std::abs(plan.tau(k + 1, a) * plan.qd(k + 1, i));
      energy += 0.5 * h * (p0 + p1);
    }
  }
  return energy;
}

/// Better of two starts: success first, then lower objective (a NaN objective last).
bool better(const SolveResult& a, const SolveResult& b) {
  if (a.success() != b.success()) return a.success();
  if (std::isnan(b.objective)) return !std::isnan(a.objective);
  return a.objective < b.objective;
}

}  // namespace

std::vector<double> multistartFlightSpeeds(int starts) {
  std::vector<double> speeds;
  for (int i = 0; i < std::max(1, starts); ++i) speeds.push_back(0.5 * (i + 1));
  return speeds;
}

SequenceFigures sequenceFigures(const JumpTask& task, const SequencePlan& plan) {
  const Model& model = task.model;
  SequenceFigures out;
  out.durations = plan.durations;
  const int knots = static_cast<int>(plan.t.size());
  const int ix = model.bodyIndex(BodyAxis::X), iz = model.bodyIndex(BodyAxis::Z);
  out.distance = ix >= 0 && knots > 0 ? plan.q(knots - 1, ix) - plan.q(0, ix) : kNaN;
  out.apex = iz >= 0 && knots > 0 ? plan.q.col(iz).maxCoeff() : kNaN;
  for (std::size_t p = 0; p < task.phases.size() && p < plan.durations.size(); ++p)
    if (task.phases[p].isFlight()) out.flight_time += plan.durations[p];
  const PhaseKnots phase_knots(task.phases);
  if (phase_knots.totalKnots() != knots) return out;  // not this task's plan: no energy
  for (int p = 0; p < phase_knots.phaseCount(); ++p)
    out.energy += phaseEnergy(model, plan, phase_knots.firstKnot(p), phase_knots.lastKnot(p));
  return out;
}

std::string SequenceResult::statusText() const {
  if (contradicted()) return "contradicted";
  return success() ? "solved" : std::string(toString(result.status));
}

SequenceResult solveSequence(const JumpTask& task, const SequenceSolveOptions& options) {
  if (!options.nlp_solver)
    throw std::invalid_argument("solveSequence: SequenceSolveOptions::nlp_solver is null");
  if (options.flight_speeds.empty())
    throw std::invalid_argument("solveSequence: SequenceSolveOptions::flight_speeds is empty");
  SequenceProblem problem(task);  // throws InputError for what it cannot transcribe
  SequenceResult out;
  out.variables = problem.numVariables();
  out.constraints = problem.numConstraints();
  std::vector<SolveResult> results;
  for (std::size_t s = 0; s < options.flight_speeds.size(); ++s) {
    const double speed = options.flight_speeds[s];
    const bool warm = s == 0 && options.warm_start;
    const Eigen::VectorXd start =
        warm ? problem.initialGuessFrom(*options.warm_start) : problem.guess(speed);
    problem.setInitialPoint(start);
    // A primal warm start (IPOPT's bound push 1e-2, barrier primal_warm_start_mu_init), as the
    // single stance's: from the quadruped's optimum with one bound added it took 109 iterations,
    // where IPOPT's warm start with zero multipliers (bound push 1e-9, barrier 1e-6) took 735 to
    // a worse plan, although that one is faster back to an unchanged task's optimum (12 against
    // 42 iterations on the short forward jump; bench/README.md, branch quad7).
    SolverOptions solver = options.solver;
    solver.primal_warm_start = solver.primal_warm_start || warm;
    SolveResult result = options.nlp_solver->solve(problem, solver);
    // A solve that never produced a point (an invalid option) keeps its start as its plan.
    if (result.x.size() != problem.numVariables()) result.x = start;
    out.starts.push_back({speed, warm, result.status, result.iterations, result.wall_time,
                          result.objective, result.constraint_violation});
    if (result.success()) ++out.converged_starts;
    results.push_back(std::move(result));
  }
  // The best start, and with the simulator's check the best one it confirms.
  std::vector<int> order(results.size());
  for (std::size_t s = 0; s < order.size(); ++s) order[s] = static_cast<int>(s);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return better(results[a], results[b]); });
  int best_start = order.front();
  std::optional<SequenceVerification> best_check;
  for (int s : order) {
    if (!options.verify || !results[s].success()) break;
    SequenceVerification check =
        verifySequence(task, problem.plan(results[s].x), options.verification);
    out.starts[s].verification = check.status;
    const bool confirmed = check.status == VerificationStatus::Verified;
    if (confirmed) ++out.confirmed_starts;
    const bool first_confirmed = confirmed && out.confirmed_starts == 1;
    if (!best_check || first_confirmed) {
      best_start = s;
      best_check = std::move(check);
    }
  }
  out.best_start = best_start;
  out.plan = problem.plan(results[best_start].x);
  out.result = std::move(results[best_start]);
  out.figures = sequenceFigures(task, out.plan);
  if (best_check) {
    out.verification = best_check->status;
    out.verification_reason = best_check->reason;
    out.simulation = std::move(best_check);
  }
  return out;
}

}  // namespace jumpopt::trajopt
