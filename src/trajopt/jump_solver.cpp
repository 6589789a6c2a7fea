#include "jumpopt/trajopt/jump_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <stdexcept>
#include <thread>

#include "jumpopt/sim/controllers.hpp"
#include "jumpopt/trajopt/verification_verdict.hpp"
#include "start_processes.hpp"

namespace jumpopt::trajopt {

namespace {

/// The task with its free design values moved to a random point near their defaults: a
/// different crouch, foot position and push duration give a different simulated guess.
JumpTask perturbedTask(const JumpTask& task, double perturbation, std::mt19937& random) {
  JumpTask out = task;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto perturb = [&](DesignValue& v, double scale) {
    if (!v.free) return;
    const double range = std::isfinite(v.upper - v.lower) ? v.upper - v.lower : scale;
    v.initial = std::clamp(v.initial + perturbation * range * unit(random), v.lower, v.upper);
  };
  perturb(out.duration, 0.1);
  for (auto& x : out.foot_x) perturb(x, 0.05);
  // The crouch: perturb upward only by a fraction of the range (higher starts fall first).
  perturb(out.initial_body_height, 0.05);
  for (auto& g : out.gear_ratio) perturb(g, 1.0);
  for (auto& l : out.link_lengths) perturb(l.length, 0.05);
  perturb(out.initial_body_pitch, 0.1);
  return out;
}

double constraintDrift(const JumpTask& task, const JumpTrajectory& t) {
  const Model model = designedModel(task, t);
  const ConstraintSet cs(model, task.stance_feet);
  double worst = 0.0;
  for (int k = 0; k < t.q.cols(); ++k) {
    const DofVector<double> q = t.q.col(k);
    const auto kin =
        forwardKinematics(model, q, DofVector<double>(DofVector<double>::Zero(model.dof())));
    const ConstraintVector<double> h = constraintValues(model, kin, cs);
    for (int r = 0; r < cs.size(); ++r) {
      const ConstraintRow& row = cs.rows()[r];
      double target = 0.0;
      if (row.kind == ConstraintRow::Kind::BodyGuide) {
        target = model.body.coordinates[static_cast<int>(row.axis)].value;
      } else {
        const auto s = std::find(task.stance_feet.begin(), task.stance_feet.end(), row.foot) -
                       task.stance_feet.begin();
        const double x = t.foot_x[s];
        target = row.axis == BodyAxis::X ? x : x * std::tan(task.slope);
      }
      worst = std::max(worst, std::abs(h[r] - target));
    }
  }
  return worst;
}

struct StartResult {
  SolveResult result;
  JumpTrajectory trajectory;
  double apex = 0.0;
};

/// The task of a start: start 0 is the task itself, the others draw their perturbation from a
/// generator seeded per start (so that any process rebuilds the same one).
JumpTask startTask(const JumpTask& task, const JumpSolveOptions& options, int start) {
  if (start == 0) return task;
  std::mt19937 random(options.seed + 7919u * static_cast<unsigned>(start));
  return perturbedTask(task, options.perturbation, random);
}

/// The chosen solver on a start's problem, from its guess (start 0: the warm start if given).
SolveResult solveStartProblem(JumpProblem& problem, const JumpSolveOptions& options, int start) {
  const NlpSolver& solver = *options.nlp_solver;
  if (start != 0 || !options.warm_start) return solver.solve(problem, options.solver);
  problem.setInitialPoint(problem.initialGuessFrom(*options.warm_start));
  SolverOptions from_solution = options.solver;
  from_solution.primal_warm_start = true;  // ignored by the solver if warm_start (multipliers)
  return solver.solve(problem, from_solution);
}

/// A start's trajectory and apex from its solve.
StartResult finishStart(const JumpTask& task, const JumpProblem& problem, SolveResult result) {
  StartResult out;
  out.result = std::move(result);
  Eigen::VectorXd x = out.result.x;
  if (x.size() != problem.numVariables()) {
    x.resize(problem.numVariables());
    problem.initialPoint(x);  // the solver never produced a point: report the guess
  }
  out.trajectory = problem.trajectory(x);
  out.apex = predictedApex(task, out.trajectory);
  return out;
}

/// `prebuilt`: start 0's problem if the caller has built it already (building includes the
/// simulated default guess).
StartResult solveStart(const JumpTask& task, const JumpSolveOptions& options, int start,
                       JumpProblem* prebuilt = nullptr) {
  std::optional<JumpProblem> built;
  if (!prebuilt) built.emplace(startTask(task, options, start));
  JumpProblem& problem = prebuilt ? *prebuilt : *built;
  SolveResult result = solveStartProblem(problem, options, start);
  return finishStart(task, problem, std::move(result));
}

/// The starts in child processes: each child builds and solves its start; the parent rebuilds
/// the (deterministic) problem of each start to turn the returned x into a trajectory.
std::vector<StartResult> solveStartsInProcesses(const JumpTask& task,
                                                const JumpSolveOptions& options,
                                                JumpProblem& first_problem,
                                                std::vector<std::string>& errors) {
  const int starts = static_cast<int>(errors.size());
  const std::vector<SolveResult> solved =
      detail::solveInChildProcesses(starts, options.processes, [&](int start) {
        if (start == 0) return solveStartProblem(first_problem, options, 0);
        JumpProblem problem(startTask(task, options, start));
        return solveStartProblem(problem, options, start);
      });
  std::vector<StartResult> results(starts);
  for (int start = 0; start < starts; ++start) {
    if (solved[start].status == SolveStatus::InternalError && solved[start].x.size() == 0) {
      errors[start] = solved[start].message;
      results[start].result = solved[start];
      continue;
    }
    if (start == 0) {
      results[0] = finishStart(task, first_problem, solved[0]);
    } else {
      const JumpProblem problem(startTask(task, options, start));
      results[start] = finishStart(task, problem, solved[start]);
    }
  }
  return results;
}

/// Better of two starts: success first, then lower objective.
bool better(const StartResult& a, const StartResult& b) {
  if (a.result.success() != b.result.success()) return a.result.success();
  return a.result.objective < b.result.objective;
}

}  // namespace

std::vector<std::string> solutionWarnings(const JumpTask& /*task*/, const JumpTrajectory& t) {
  std::vector<std::string> out;
  if (t.gait) {
    const double clearance = t.gait->foot_clearance;
    if (t.gait->flight_time < 0.02 || clearance < 0.005)
      out.push_back("degenerate gait: flight " + std::to_string(1e3 * t.gait->flight_time) +
                    " ms, foot clearance " + std::to_string(1e3 * clearance) +
                    " mm: the cost of transport is that of shuffling, not of a hop "
                    "(set gait.min_flight_time and gait.min_foot_clearance)");
  }
  return out;
}

sim::GaitPlan gaitPlan(const JumpTask& task, const JumpTrajectory& t) {
  if (!t.gait) throw std::invalid_argument("gaitPlan: the trajectory is not a gait's");
  sim::GaitPlan plan;
  plan.stance_feet = task.stance_feet;
  plan.knot_time = t.time;
  plan.q = t.q;
  plan.qd = t.qd;
  plan.tau = t.tau;
  plan.tau_coefficients = t.tau_coefficients;
  plan.duration = t.duration;
  plan.touchdown_posture = t.q.col(0);
  plan.post_impact_qd = t.qd.col(0);
  plan.flight_time = t.gait->flight_time;
  plan.step_length = t.gait->step_length;
  plan.cost_of_transport = t.gait->cost_of_transport;
  plan.desired_velocity = task.gait.desired_velocity;
  return plan;
}

double predictedApex(const JumpTask& task, const JumpTrajectory& trajectory) {
  return task.height_metric == HeightMetric::Body ? trajectory.body_apex : trajectory.com_apex;
}

Model designedModel(const JumpTask& task, const JumpTrajectory& t) {
  std::vector<double> gears, lengths;
  for (const DesignValue& g : task.gear_ratio) gears.push_back(g.initial);
  for (const LinkLengthDesign& l : task.link_lengths) lengths.push_back(l.length.initial);
  if (t.gear_ratio.size() == static_cast<std::size_t>(task.model.actuatorCount()))
    gears = t.gear_ratio;
  if (t.link_length.size() == task.link_lengths.size()) lengths = t.link_length;
  return applyDesign(task.model, task, gears, lengths);
}

Verification verifyBySimulation(const JumpTask& task, const JumpTrajectory& t) {
  // The optimized robot: its motors' γ and its links' lengths are the trajectory's.
  const Model model = designedModel(task, t);
  Verification v;
  v.predicted_apex = predictedApex(task, t);
  // Past T the stance torque is held at τ(T) until the simulated foot leaves: the NLP ends the
  // stance where the normal force reaches zero, and cutting the torque there would press the foot
  // back down (the force touches zero and rises again), delaying the take-off the plan has.
  std::unique_ptr<sim::Controller> stance;
  if (t.tau_coefficients.size() > 0) {
    stance = std::make_unique<sim::PolynomialTorque>(t.tau_coefficients, t.duration, false);
  } else {
    std::vector<double> times(t.time.data(), t.time.data() + t.time.size());
    stance = std::make_unique<sim::SampledTorque>(times, t.tau.transpose(), false);
  }
  const sim::ZeroTorque flight(model);
  sim::SimulationOptions options;
  options.stop = sim::StopAt::Apex;
  options.ground.slope = task.slope;
  options.ground.mu = task.friction_mu;
  options.ground.terrain = task.terrain;
  options.end_time = 5.0;
  const sim::State start{t.q.col(0), t.qd.col(0)};
  v.simulation = sim::simulate(model, start, task.stance_feet, *stance, flight, options);
  v.ran = true;
  const bool body = task.height_metric == HeightMetric::Body && model.bodyIndex(BodyAxis::Z) >= 0;
  v.simulated_apex = std::numeric_limits<double>::quiet_NaN();
  if (const sim::PhaseSummary* s = v.simulation.firstStance()) {
    // The stance is every phase up to the take-off: a multi-foot robot whose feet lift off one
    // after the other has a stance phase per set of feet still down.
    const auto& phases = v.simulation.phases;
    v.simulated_stance = s->end_time - phases.front().start_time;
    v.simulated_energy = 0.0;
    for (const sim::PhaseSummary& phase : phases) {
      if (phase.motor_energy.size() > 0) v.simulated_energy += phase.motor_energy.sum();
      if (&phase == s) break;
    }
    v.simulated_apex =
        body ? sim::ballisticBodyApex(model, s->end) : sim::ballisticComApex(model, s->end);
  }
  v.simulated_flight_apex = body ? v.simulation.bodyApex() : v.simulation.comApex();
  const VerificationVerdict verdict = judgeVerification(task, t, v);
  v.status = verdict.status;
  v.reason = verdict.reason;
  return v;
}

JumpSolution solveJump(const JumpTask& task, const JumpSolveOptions& options) {
  if (!options.nlp_solver)
    throw std::invalid_argument("solveJump: JumpSolveOptions::nlp_solver is null");
  const int starts = std::max(1, options.starts);
  std::vector<StartResult> results(starts);
  std::vector<std::string> errors(starts);
  // Built here: a bad task throws InputError before any thread starts, the counts come from it,
  // and start 0 solves in it.
  JumpProblem first_problem(task);
  const TranscriptionCounts counts = first_problem.counts();
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, starts);
  std::mutex next_mutex;
  int next = 0;
  const auto worker = [&]() {
    for (;;) {
      int start;
      {
        std::lock_guard<std::mutex> lock(next_mutex);
        if (next >= starts) return;
        start = next++;
      }
      try {
        results[start] = solveStart(task, options, start, start == 0 ? &first_problem : nullptr);
      } catch (const std::exception& e) {
        errors[start] = e.what();
        results[start].result.status = SolveStatus::InternalError;
        results[start].result.message = e.what();
      }
    }
  };
  if (options.processes > 1 && starts > 1) {
    results = solveStartsInProcesses(task, options, first_problem, errors);
  } else if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int i = 0; i < threads; ++i) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  JumpSolution solution;
  int best = -1;
  for (int s = 0; s < starts; ++s) {
    const StartResult& r = results[s];
    solution.starts.push_back({r.result.status, r.result.iterations, r.result.wall_time,
                               r.result.objective, r.result.constraint_violation, r.apex});
    if (errors[s].empty() && (best < 0 || better(r, results[best]))) best = s;
  }
  if (best < 0) throw std::runtime_error("every start failed: " + errors[0]);
  solution.best_start = best;
  solution.result = std::move(results[best].result);
  solution.trajectory = std::move(results[best].trajectory);
  solution.counts = counts;
  solution.max_constraint_drift = constraintDrift(task, solution.trajectory);
  solution.predicted_apex = predictedApex(task, solution.trajectory);
  if (options.verify) solution.verification = verifyBySimulation(task, solution.trajectory);
  solution.warnings = solutionWarnings(task, solution.trajectory);
  if (solution.verification.contradicted())
    solution.warnings.push_back("the open-loop simulation contradicts the plan: " +
                                solution.verification.reason);
  return solution;
}

}  // namespace jumpopt::trajopt
