// The contact forces a solved sequence plan asks of the ground at its knots and between them
// (issue 21): where the NLP holds the cone only at the knots, does the plan itself leave it in
// between? For each stance interval of the phases named, the knots' forces (the NLP's own, by
// eq. 28: trajopt::knotContactForces) and the forces at `samples` points inside the interval,
// eq. 28 at a state interpolated from its two knots and the torque interpolated linearly (the
// plan's torque law between knots, sim::PlanTorque). Two interpolations of the state:
//   cubic:   q the cubic Hermite of (q, q̇) at the two knots, q̇ its derivative (what the
//            tracking's cubic reference follows);
//   quintic: q the cubic Hermite of (q, q̇), q̇ the cubic Hermite of (q̇, q̈), q̈ the knots' own
//            (eq. 28), so that q̇ is C¹ through the knots' accelerations.
// The table of bench/README.md, "The forward jump with the simulator's check", branch forces6.
//
//   build/bench/sequence_forces TASK.yaml RESULT_DIR [PHASE [SAMPLES [SPACING]]]
//
// RESULT_DIR is `jumpopt solve TASK.yaml -o RESULT_DIR`'s folder (its sequence.json); PHASE a
// phase's name (default, or "": every stance phase); SAMPLES the points inside each interval
// (7). Then the simulator's two runs of the plan (verifySequence with the task's options, as
// `jumpopt solve` runs them) in those phases, a history sample every SPACING s (0.001): their
// forces against the plan's at the same time, and the applied torque less the plan's.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "jumpopt/trajopt/sequence_forces.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "jumpopt/trajopt/sequence_verification.hpp"

namespace {

using namespace jumpopt;

/// The plan of a sequence.json, in the task's coordinates and actuators.
trajopt::SequencePlan planOf(const trajopt::JumpTask& task, const files::SequenceData& d) {
  const Model& model = task.model;
  trajopt::SequencePlan plan;
  plan.t = d.t;
  plan.phase = d.phase;
  for (const files::SequencePhaseData& p : d.phases) plan.durations.push_back(p.duration_s);
  const auto knots = static_cast<Eigen::Index>(d.t.size());
  plan.q.resize(knots, model.dof());
  plan.qd.resize(knots, model.dof());
  plan.tau.resize(knots, model.actuatorCount());
  const std::vector<std::string> coordinates = model.coordinateNames();
  for (Eigen::Index k = 0; k < knots; ++k) {
    const auto i = static_cast<std::size_t>(k);
    for (int c = 0; c < model.dof(); ++c) {
      plan.q(k, c) = d.q.at(coordinates[c])[i];
      plan.qd(k, c) = d.qd.at(coordinates[c])[i];
    }
    for (int a = 0; a < model.actuatorCount(); ++a)
      plan.tau(k, a) = d.tau.at(model.joints[model.actuatedJoints()[a]].name)[i];
  }
  return plan;
}

/// The cubic Hermite interpolant of values y0, y1 with slopes v0, v1 over an interval h, at
/// s in [0, 1]: its value and its derivative in time.
struct Hermite {
  double value, rate;
};
Hermite hermite(double y0, double v0, double y1, double v1, double h, double s) {
  const double s2 = s * s, s3 = s2 * s;
  const double value = (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * v0 +
                       (-2 * s3 + 3 * s2) * y1 + (s3 - s2) * h * v1;
  const double rate = ((6 * s2 - 6 * s) * y0 + (3 * s2 - 4 * s + 1) * h * v0 +
                       (-6 * s2 + 6 * s) * y1 + (3 * s2 - 2 * s) * h * v1) /
                      h;
  return {value, rate};
}

/// |f_t| / f_n of one foot (infinity for f_n <= 0: outside every cone).
double coneUse(double normal, double tangential) {
  return normal > 0 ? std::abs(tangential) / normal : INFINITY;
}

/// The largest cone use seen on a loaded foot: below 5 % of the weight the simulator takes a
/// foot leaving its cone for a lift-off, not a slip (Run::unloadedFoot), and a lift-off knot's
/// force is zero (a bound), its ratio 0/0.
struct Worst {
  double loaded = 0.0;  ///< 5 % of the robot's weight [N]
  double use = 0.0, t = 0.0, normal = 0.0, tangential = 0.0;
  void see(double u, double time, double fn, double ft) {
    if (fn > loaded && u > use) *this = {loaded, u, time, fn, ft};
  }
};

/// The plan's state and torque at s in [0, 1] of the interval from knot k to k + 1 (one
/// phase): q the cubic Hermite of (q, q̇), q̇ its derivative or with `quintic` the cubic of
/// (q̇, q̈), τ linear.
struct PlanPoint {
  DofVector<double> q, qd;
  ActuatorVector<double> tau;
};
PlanPoint pointBetween(const trajopt::JumpTask& task, const trajopt::SequencePlan& plan,
                       const std::vector<Acceleration<double>>& dynamics, int k, double s,
                       bool quintic) {
  const int n = task.model.dof();
  const double h = plan.t[k + 1] - plan.t[k];
  PlanPoint out{DofVector<double>(n), DofVector<double>(n),
                ((1 - s) * plan.tau.row(k) + s * plan.tau.row(k + 1)).transpose()};
  for (int c = 0; c < n; ++c) {
    const Hermite hq =
        hermite(plan.q(k, c), plan.qd(k, c), plan.q(k + 1, c), plan.qd(k + 1, c), h, s);
    out.q[c] = hq.value;
    out.qd[c] = quintic ? hermite(plan.qd(k, c), dynamics[k].qdd[c], plan.qd(k + 1, c),
                                  dynamics[k + 1].qdd[c], h, s)
                              .value
                        : hq.rate;
  }
  return out;
}

/// The plan's feet forces there: eq. 28 at that state and torque.
trajopt::FootForces forcesBetween(const trajopt::JumpTask& task, const trajopt::SequencePlan& plan,
                                  const std::vector<Acceleration<double>>& dynamics, int k,
                                  double s, bool quintic) {
  const PlanPoint x = pointBetween(task, plan, dynamics, k, s, quintic);
  const ConstraintSet contacts(task.model, task.phases[plan.phase[k]].contacts);
  return trajopt::footForcesAt(task, contacts, x.q, x.qd, x.tau);
}

void printInterval(const trajopt::JumpTask& task, const trajopt::SequencePlan& plan,
                   const std::vector<Acceleration<double>>& dynamics, int k, int samples,
                   Worst& worst_cubic, Worst& worst_quintic) {
  const double h = plan.t[k + 1] - plan.t[k];
  for (int i = 1; i <= samples; ++i) {
    const double s = static_cast<double>(i) / (samples + 1);
    const trajopt::FootForces cubic = forcesBetween(task, plan, dynamics, k, s, false);
    const trajopt::FootForces quintic = forcesBetween(task, plan, dynamics, k, s, true);
    const double time = plan.t[k] + s * h;
    for (int foot : task.phases[plan.phase[k]].contacts) {
      const auto f = static_cast<std::size_t>(foot);
      const double uc = coneUse(cubic.normal[f], cubic.tangential[f]);
      const double uq = coneUse(quintic.normal[f], quintic.tangential[f]);
      worst_cubic.see(uc, time, cubic.normal[f], cubic.tangential[f]);
      worst_quintic.see(uq, time, quintic.normal[f], quintic.tangential[f]);
      std::printf("  %8.4f  %-10s  between  cubic f_n %8.3f f_t %8.3f |f_t|/f_n %6.3f"
                  "   quintic f_n %8.3f f_t %8.3f |f_t|/f_n %6.3f\n",
                  time, task.model.feet[f].name.c_str(), cubic.normal[f], cubic.tangential[f], uc,
                  quintic.normal[f], quintic.tangential[f], uq);
    }
  }
}

/// The interval of phase p holding time t (its last one at the phase's end), or -1.
int intervalAt(const trajopt::SequencePlan& plan, int p, double t) {
  const int count = static_cast<int>(plan.t.size());
  for (int k = 0; k + 1 < count; ++k)
    if (plan.phase[k] == p && plan.phase[k + 1] == p && plan.t[k] <= t && t <= plan.t[k + 1])
      return k;
  return -1;
}

/// Each interval of phase p integrated alone from its first knot (RK4, 400 steps, the phase's
/// constrained dynamics under the torque linear between its knots) against its second knot: the
/// joints' error [mrad] and rate error [rad/s] the plan's transcription leaves over one interval,
/// what a tracking controller has to correct there.
void printIntervalDefects(const trajopt::JumpTask& task, const trajopt::SequencePlan& plan, int p) {
  const Model& model = task.model;
  const ConstraintSet contacts(model, task.phases[p].contacts);
  const int n = model.dof(), count = static_cast<int>(plan.t.size());
  constexpr int kSteps = 400;
  for (int k = 0; k + 1 < count; ++k) {
    if (plan.phase[k] != p || plan.phase[k + 1] != p) continue;
    const double h = (plan.t[k + 1] - plan.t[k]) / kSteps;
    Eigen::VectorXd x(2 * n);
    x << plan.q.row(k).transpose(), plan.qd.row(k).transpose();
    const auto rate = [&](const Eigen::VectorXd& y, double s) {
      const ActuatorVector<double> tau =
          ((1 - s) * plan.tau.row(k) + s * plan.tau.row(k + 1)).transpose();
      const Acceleration<double> a = forwardDynamics(model, DofVector<double>(y.head(n)),
                                                     DofVector<double>(y.tail(n)), tau, contacts);
      Eigen::VectorXd out(2 * n);
      out << y.tail(n), Eigen::VectorXd(a.qdd);
      return out;
    };
    for (int i = 0; i < kSteps; ++i) {
      const double s0 = static_cast<double>(i) / kSteps, ds = 1.0 / kSteps;
      const Eigen::VectorXd k1 = rate(x, s0), k2 = rate(x + 0.5 * h * k1, s0 + 0.5 * ds);
      const Eigen::VectorXd k3 = rate(x + 0.5 * h * k2, s0 + 0.5 * ds),
                            k4 = rate(x + h * k3, s0 + ds);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    std::printf("  interval %3d-%3d  %.4f-%.4f s  integrated - knot:", k, k + 1, plan.t[k],
                plan.t[k + 1]);
    for (int a = 0; a < model.actuatorCount(); ++a) {
      const int j = model.joints[model.actuatedJoints()[a]].index;
      std::printf("  %s %+7.1f mrad %+7.3f rad/s",
                  model.joints[model.actuatedJoints()[a]].name.c_str(),
                  1e3 * (x[j] - plan.q(k + 1, j)), x[n + j] - plan.qd(k + 1, j));
    }
    std::printf("\n");
  }
}

/// The applied torque less the plan's, the joints' errors and the body's (its free coordinates,
/// first in q: x and z in mm, the pitch in mrad) from the plan's point `x`, a line's end. The
/// body's error is what joint feedback cannot correct in a flight: where a landing ends up.
void printFeedback(const Model& model, const sim::Sample& sample, const PlanPoint& x) {
  std::printf("tau - plan's");
  for (int a = 0; a < model.actuatorCount(); ++a) std::printf(" %+7.3f", sample.tau[a] - x.tau[a]);
  std::printf(" N m; joints - plan's");
  for (int a = 0; a < model.actuatorCount(); ++a) {
    const int j = model.joints[model.actuatedJoints()[a]].index;
    std::printf(" %+6.1f mrad %+6.3f rad/s", 1e3 * (sample.q[j] - x.q[j]), sample.qd[j] - x.qd[j]);
  }
  const std::vector<std::string> names = model.coordinateNames();
  const int body_coordinates = model.dof() - static_cast<int>(model.joints.size());
  std::printf("; body - plan's");
  for (int c = 0; c < body_coordinates; ++c)
    std::printf(" %s %+6.1f %+6.3f/s", names[static_cast<std::size_t>(c)].c_str(),
                1e3 * (sample.q[c] - x.q[c]), sample.qd[c] - x.qd[c]);
  std::printf("\n");
}

/// The simulated run's forces (the simulator's own, in its frame; the cone use |f_t|/f_n in
/// brackets) against the plan's at the same time in phase p, the forces the plan's torque alone
/// would give at the run's state (eq. 28 there), the applied torque's departure from the plan's
/// (what the tracking's feedback adds) and the joints' errors from the plan's cubic, every
/// `spacing` seconds of the history in the phase.
void printRun(const trajopt::JumpTask& task, const trajopt::SequencePlan& plan,
              const std::vector<Acceleration<double>>& dynamics, const trajopt::SequenceRun& run,
              int p, double spacing) {
  const Model& model = task.model;
  const sim::Ground& ground = run.simulation.ground;
  const double start = trajopt::phaseStartTimes(plan.durations)[static_cast<std::size_t>(p)];
  const double end = start + plan.durations[static_cast<std::size_t>(p)];
  std::printf("%s: %s\n", run.name.c_str(), run.simulation.message.c_str());
  double next = start;
  for (const sim::Sample& sample : run.simulation.history) {
    if (sample.time < next || sample.time > end) continue;
    next = sample.time + spacing;
    const int k = intervalAt(plan, p, sample.time);
    if (k < 0) continue;
    const double s = (sample.time - plan.t[k]) / (plan.t[k + 1] - plan.t[k]);
    const PlanPoint x = pointBetween(task, plan, dynamics, k, s, false);
    const trajopt::FootForces planned = forcesBetween(task, plan, dynamics, k, s, false);
    const ActuatorVector<double>& tau = x.tau;
    // The run's state under the plan's torque alone: what the feedback did not add.
    const trajopt::FootForces unfed =
        trajopt::footForcesAt(task, ConstraintSet(model, task.phases[p].contacts), sample.q,
                              sample.qd, tau);
    for (int foot : task.phases[p].contacts) {
      const auto f = static_cast<std::size_t>(foot);
      const Vec2<double> force(sample.foot_forces[2 * foot], sample.foot_forces[2 * foot + 1]);
      const double fn = ground.normal().dot(force), ft = ground.tangent().dot(force);
      std::printf("  %8.4f  %-10s  run f_n %7.3f f_t %7.3f (%5.3f)  plan %7.3f %7.3f (%5.3f)  "
                  "run's state, plan's tau %7.3f %7.3f (%5.3f)  ",
                  sample.time, model.feet[f].name.c_str(), fn, ft, coneUse(fn, ft),
                  planned.normal[f], planned.tangential[f],
                  coneUse(planned.normal[f], planned.tangential[f]), unfed.normal[f],
                  unfed.tangential[f], coneUse(unfed.normal[f], unfed.tangential[f]));
      printFeedback(model, sample, x);
    }
    if (task.phases[p].isFlight()) {
      std::printf("  %8.4f  (flight)  ", sample.time);
      printFeedback(model, sample, x);
    }
  }
}

int run(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s TASK.yaml RESULT_DIR [PHASE [SAMPLES [SPACING]]]\n", argv[0]);
    return 2;
  }
  const TaskFile file = loadTaskFile(argv[1]);
  const trajopt::JumpTask& task = file.task;
  const files::SequenceData d = files::readSequenceJson(std::string(argv[2]) + "/sequence.json");
  const std::string only = argc > 3 ? argv[3] : "";
  const int samples = argc > 4 ? std::stoi(argv[4]) : 7;
  const double spacing = argc > 5 ? std::stod(argv[5]) : 0.001;
  const trajopt::SequencePlan plan = planOf(task, d);
  const std::vector<Acceleration<double>> dynamics = trajopt::knotDynamics(task, plan);
  const trajopt::KnotContactForces forces = trajopt::knotContactForces(task, plan);
  std::printf("mu %.3f, the NLP's cone at the knots mu (1 - %.3f) = %.4f\n", task.friction_mu,
              task.friction_margin, task.friction_mu * (1 - task.friction_margin));
  const double loaded = 0.05 * task.model.totalMass() * task.model.gravity;
  Worst knots_worst{loaded}, cubic_worst{loaded}, quintic_worst{loaded};
  const int count = static_cast<int>(plan.t.size());
  for (int k = 0; k < count; ++k) {
    const int p = plan.phase[k];
    const std::string name = trajopt::phaseLabel(task.phases, p);
    if (task.phases[p].isFlight() || (!only.empty() && name != only)) continue;
    for (int foot : task.phases[p].contacts) {
      const double fn = forces.normal(k, foot), ft = forces.tangential(k, foot);
      knots_worst.see(coneUse(fn, ft), plan.t[k], fn, ft);
      std::printf("%8.4f  %-10s  knot %3d  f_n %8.3f f_t %8.3f |f_t|/f_n %6.3f   (%s)\n", plan.t[k],
                  task.model.feet[foot].name.c_str(), k, fn, ft, coneUse(fn, ft), name.c_str());
    }
    if (k + 1 < count && plan.phase[k + 1] == p)
      printInterval(task, plan, dynamics, k, samples, cubic_worst, quintic_worst);
  }
  std::printf("worst |f_t|/f_n: knots %.4f at %.4f s (f_n %.3f, f_t %.3f); between, cubic %.4f "
              "at %.4f s (f_n %.3f, f_t %.3f); quintic %.4f at %.4f s (f_n %.3f, f_t %.3f)\n",
              knots_worst.use, knots_worst.t, knots_worst.normal, knots_worst.tangential,
              cubic_worst.use, cubic_worst.t, cubic_worst.normal, cubic_worst.tangential,
              quintic_worst.use, quintic_worst.t, quintic_worst.normal, quintic_worst.tangential);
  // The simulator's runs of the plan (the CLI's verification options), against the plan.
  const trajopt::SequenceSolveOptions options = study::sequenceSolveOptions(file);
  const trajopt::SequenceVerification v = trajopt::verifySequence(task, plan, options.verification);
  for (int p = 0; p < static_cast<int>(task.phases.size()); ++p) {
    const std::string name = trajopt::phaseLabel(task.phases, p);
    // A flight's run only when it is named: its joints' errors, no forces.
    if ((task.phases[p].isFlight() && only != name) || (!only.empty() && name != only)) continue;
    printIntervalDefects(task, plan, p);
    printRun(task, plan, dynamics, v.open_loop, p, spacing);
    printRun(task, plan, dynamics, v.tracking, p, spacing);
  }
  for (Eigen::Index a = 0; a < v.kp.size(); ++a)
    std::printf("tracking gains of %s: kp %.3f N m/rad, kd %.4f N m s/rad\n",
                task.model.joints[task.model.actuatedJoints()[a]].name.c_str(), v.kp[a], v.kd[a]);
  std::printf("%s\n%s\nverdict %s: %s\n", trajopt::describe(v.open_loop).c_str(),
              trajopt::describe(v.tracking).c_str(), trajopt::toString(v.status), v.reason.c_str());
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
