// The guess of a contact sequence from its phases (issue 21): key body states at the events,
// postures from the feet's inverse kinematics, the flight's CoM a projectile.
//
// The body's (x, z, α) is planned between key states: at rest crouched at the start (the seed
// posture at initial_body_height, the feet at feet.x); at each lift-off into a flight extended
// (85 % of the way from the crouch to the highest height the stance feet reach), moving forward at
// the flight speed and up at g T_f / 2, pitching at Δα / T_f; at each touch-down the lift-off
// posture carried forward by the flight, rotated by Δα, raised by the rise of the surface, its
// landing feet put on the surface they land on; at the end of a final stance at rest halfway
// between crouch and extension (on its surface). A flight onto a step is carried far enough that
// the feet standing on it next land on it (guessFlightAdvance), and its lift-off rises faster by
// the step's height over T_f. A run of stance phases
// between two key states is a cubic Hermite in time, the joints solved at every knot for the
// feet in contact (the other legs keep their posture). In a flight the joints go from the
// lift-off posture to the tucked crouch at mid-flight and on to the landing posture, α moves
// linearly, and the body is placed so that the CoM follows the parabola between its lift-off and
// touch-down points exactly. Velocities and accelerations are finite differences of the knots
// within each phase; the stance feet share the weight; torques, impulses and the power split
// start at zero.
#include "sequence_guess.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/simulator.hpp"
#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// The body's planar pose and its rates (x, z, α and their derivatives).
struct BodyState {
  double pose[3] = {0, 0, 0};
  double rate[3] = {0, 0, 0};
};

class GuessBuilder {
 public:
  GuessBuilder(const JumpTask& task, const SequenceLayout& layout,
               const SequenceGuessOptions& options)
      : task_(task),
        model_(task.model),
        layout_(layout),
        options_(options),
        knots_(layout.knots()),
        q_(knots_.totalKnots(), model_.dof()),
        feet_(model_.feet.size(), Vec2<double>(0.0, 0.0)) {
    for (int i = 0; i < 3; ++i) axis_[i] = model_.bodyIndex(static_cast<BodyAxis>(i));
    for (int p = 0; p < knots_.phaseCount(); ++p) {
      const DesignValue& T = task.phases[p].duration;
      const double scale = task.phases[p].isFlight() ? options.flight_time_scale : 1.0;
      durations_.push_back(T.free ? std::clamp(T.initial * scale, T.lower, T.upper) : T.initial);
    }
    times_ = knots_.knotTimes(durations_);
  }

  Eigen::VectorXd build();

 private:
  double get(const DofVector<double>& q, int axis) const {
    return axis_[axis] >= 0 ? q[axis_[axis]] : 0.0;
  }
  void set(DofVector<double>& q, int axis, double value) const {
    if (axis_[axis] >= 0) q[axis_[axis]] = value;
  }
  bool solveFeet(const std::vector<int>& feet, DofVector<double>& q) const;
  double extendedHeight(const std::vector<int>& feet, DofVector<double> q) const;
  void planStances(int first, int last, const BodyState& start, const BodyState& end,
                   DofVector<double>& posture);
  BodyState liftOffState(int last_stance, const BodyState& start, DofVector<double> posture);
  void planFlight(int p, const DofVector<double>& lift_off, DofVector<double>& posture);
  double flightAdvance(int p) const;
  double surfaceAfter(int p, int foot) const;
  void differentiate(Eigen::MatrixXd& qd, Eigen::MatrixXd& qdd) const;
  void perturb();
  Eigen::VectorXd pack(const Eigen::MatrixXd& qd, const Eigen::MatrixXd& qdd) const;

  const JumpTask& task_;
  const Model& model_;
  const SequenceLayout& layout_;
  const SequenceGuessOptions& options_;
  const PhaseKnots& knots_;
  int axis_[3] = {-1, -1, -1};  ///< q index of the body's x, z, α (-1: not a coordinate)
  std::vector<double> durations_, times_;
  Eigen::MatrixXd q_;               ///< knots x dof
  std::vector<Vec2<double>> feet_;  ///< where each foot stands (last put down)
  DofVector<double> crouch_;
};

/// The joints that put `feet` where they stand, the body held; false (q unchanged) if the
/// inverse kinematics does not converge.
bool GuessBuilder::solveFeet(const std::vector<int>& feet, DofVector<double>& q) const {
  if (feet.empty()) return true;
  std::vector<Vec2<double>> targets;
  for (int foot : feet) targets.push_back(feet_[foot]);
  DofVector<double> trial = q;
  if (!sim::solveStancePosture(model_, feet, targets, trial)) return false;
  q = trial;
  return true;
}

/// The highest body height at which the feet still reach where they stand, by bisection
/// (q's body x and α held, its height a height they reach).
double GuessBuilder::extendedHeight(const std::vector<int>& feet, DofVector<double> q) const {
  double reached = get(q, 1), missed = reached + 2.0;
  for (int i = 0; i < 40 && missed - reached > 1e-4; ++i) {
    DofVector<double> trial = q;
    set(trial, 1, 0.5 * (reached + missed));
    (solveFeet(feet, trial) ? reached : missed) = get(trial, 1);
  }
  return reached;
}

/// Knots of the stance phases first..last: the body a cubic Hermite from `start` to `end` over
/// their time, each knot's joints solved for its feet from the previous knot's.
void GuessBuilder::planStances(int first, int last, const BodyState& start, const BodyState& end,
                               DofVector<double>& posture) {
  const double t0 = times_[knots_.firstKnot(first)], T = times_[knots_.lastKnot(last)] - t0;
  for (int k = knots_.firstKnot(first); k <= knots_.lastKnot(last); ++k) {
    const double s = T > 0.0 ? (times_[k] - t0) / T : 0.0;
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    for (int a = 0; a < 3; ++a)
      set(posture, a,
          h00 * start.pose[a] + h10 * T * start.rate[a] + h01 * end.pose[a] +
              h11 * T * end.rate[a]);
    solveFeet(task_.phases[knots_.phaseOf(k)].contacts, posture);
    q_.row(k) = posture.transpose();
  }
}

/// The state at the end of the stances before flight last_stance + 1: forward at the flight
/// speed, extended, up at g T_f / 2, pitching at Δα / T_f.
BodyState GuessBuilder::liftOffState(int last_stance, const BodyState& start,
                                     DofVector<double> posture) {
  const int flight = last_stance + 1;
  const double T_f = durations_[flight];
  double T = 0.0;  // of the run of stances that ends here
  for (int p = last_stance; p >= 0 && !task_.phases[p].isFlight(); --p) T += durations_[p];
  BodyState out;
  out.rate[0] = flightAdvance(flight) / T_f;
  // Up at g T_f / 2, and faster by the rise to a higher surface.
  out.rate[1] = 0.5 * model_.gravity * T_f +
                (guessLift(task_, flight, 1.0) - guessLift(task_, flight, 0.0)) / T_f;
  out.rate[2] = task_.phases[flight].rotation.value_or(0.0) / T_f;
  out.pose[0] = start.pose[0] + 0.5 * (start.rate[0] + out.rate[0]) * T;
  out.pose[2] = start.pose[2];
  set(posture, 0, out.pose[0]);
  set(posture, 2, out.pose[2]);
  const double reach = extendedHeight(task_.phases[last_stance].contacts, posture);
  out.pose[1] = start.pose[1] + 0.85 * (reach - start.pose[1]);
  return out;
}

/// Flight p: the joints from the lift-off posture to the tuck at mid-flight to the landing
/// posture, α linear, the body placed to put the CoM on its parabola. `posture` becomes the
/// touch-down posture; the landing feet are put where it puts them, on the ground.
void GuessBuilder::planFlight(int p, const DofVector<double>& lift_off,
                              DofVector<double>& posture) {
  const double T = durations_[p], rotation = task_.phases[p].rotation.value_or(0.0);
  const DofVector<double> zero = DofVector<double>::Zero(model_.dof());
  const auto com = [&](const DofVector<double>& q) {
    return comPosition(model_, forwardKinematics(model_, q, zero));
  };
  const double advance = flightAdvance(p);
  DofVector<double> landing = lift_off;
  set(landing, 0, get(lift_off, 0) + advance);
  set(landing, 1, get(lift_off, 1) + guessLift(task_, p, 1.0) - guessLift(task_, p, 0.0));
  set(landing, 2, get(lift_off, 2) + rotation);
  const bool lands = p + 1 < knots_.phaseCount();
  if (lands) {
    // Every foot flies with the body; each is put on the surface it stands on next.
    for (std::size_t foot = 0; foot < feet_.size(); ++foot)
      feet_[foot] = Vec2<double>(feet_[foot].x() + advance, surfaceAfter(p, int(foot)));
    const std::vector<int>& arriving = task_.phases[p + 1].contacts;
    solveFeet(arriving, landing);
    const auto kin = forwardKinematics(model_, landing, zero);
    for (int foot : arriving) feet_[foot].x() = pointPosition(kin, footPoint(model_, foot)).x();
  }
  const Vec2<double> c0 = com(lift_off), c1 = com(landing);
  for (int k = knots_.firstKnot(p); k <= knots_.lastKnot(p); ++k) {
    const double t = times_[k] - times_[knots_.firstKnot(p)], s = T > 0.0 ? t / T : 0.0;
    // Joints: lift-off → tuck (the crouch) → landing, linear in each half.
    const double w = s < 0.5 ? 2 * s : 2 * s - 1;
    DofVector<double> q = s < 0.5 ? DofVector<double>((1 - w) * lift_off + w * crouch_)
                                  : DofVector<double>((1 - w) * crouch_ + w * landing);
    set(q, 2, get(lift_off, 2) + rotation * s);
    const Vec2<double> c =
        c0 + (c1 - c0) * s + Vec2<double>(0.0, 0.5 * model_.gravity * t * (T - t));
    set(q, 0, 0.0);
    set(q, 1, 0.0);
    const Vec2<double> offset = com(q);  // the CoM relative to the body point
    set(q, 0, c.x() - offset.x());
    set(q, 1, c.y() - offset.y());
    q_.row(k) = q.transpose();
  }
  posture = q_.row(knots_.lastKnot(p)).transpose();
}

/// How far flight p carries the body (guessFlightAdvance from where the feet stand).
double GuessBuilder::flightAdvance(int p) const {
  std::vector<double> foot_x;
  for (const Vec2<double>& foot : feet_) foot_x.push_back(foot.x());
  return guessFlightAdvance(task_, p, options_.flight_speed, durations_[p], foot_x);
}

/// The height of the surface `foot` stands on in the first phase after p that it is down in
/// (flat ground if none) [m].
double GuessBuilder::surfaceAfter(int p, int foot) const {
  for (int q = p + 1; q < knots_.phaseCount(); ++q)
    if (std::count(task_.phases[q].contacts.begin(), task_.phases[q].contacts.end(), foot) > 0)
      return footSurfaceHeight(task_, q, foot);
  return 0.0;
}

Eigen::VectorXd GuessBuilder::build() {
  const DofVector<double> zero = DofVector<double>::Zero(model_.dof());
  crouch_ = task_.seed_posture;
  set(crouch_, 1, task_.initial_body_height.initial);
  set(crouch_, 2, task_.initial_body_pitch.initial);
  const auto crouch_kin = forwardKinematics(model_, crouch_, zero);
  for (std::size_t f = 0; f < feet_.size(); ++f)
    feet_[f] = Vec2<double>(pointPosition(crouch_kin, footPoint(model_, int(f))).x(), 0.0);
  for (std::size_t s = 0; s < task_.stance_feet.size() && s < task_.foot_x.size(); ++s)
    feet_[task_.stance_feet[s]] = Vec2<double>(task_.foot_x[s].initial, 0.0);
  solveFeet(task_.phases.front().contacts, crouch_);
  BodyState state;
  for (int a = 0; a < 3; ++a) state.pose[a] = get(crouch_, a);
  const double crouched = state.pose[1];
  DofVector<double> posture = crouch_;
  for (int p = 0; p < knots_.phaseCount();) {
    if (task_.phases[p].isFlight()) {
      const DofVector<double> lift_off = posture;
      const double advance = flightAdvance(p);  // before planFlight moves the feet
      planFlight(p, lift_off, posture);
      // After the impact: the body carried on forward, its fall stopped by the landing legs.
      for (int a = 0; a < 3; ++a) state.pose[a] = get(posture, a);
      state.rate[0] = advance / durations_[p];
      state.rate[1] = state.rate[2] = 0.0;
      ++p;
      continue;
    }
    int last = p;
    while (last + 1 < knots_.phaseCount() && !task_.phases[last + 1].isFlight()) ++last;
    BodyState end;
    if (last + 1 < knots_.phaseCount()) {
      end = liftOffState(last, state, posture);
    } else {  // the final stance: at rest, halfway between crouched and extended
      double T = 0.0;
      for (int r = p; r <= last; ++r) T += durations_[r];
      end.pose[0] = state.pose[0] + 0.5 * state.rate[0] * T;
      end.pose[1] = 0.5 * (crouched + guessLift(task_, last, 1.0) + state.pose[1]);
      end.pose[2] = state.pose[2];
    }
    planStances(p, last, state, end, posture);
    state = end;
    p = last + 1;
  }
  perturb();
  Eigen::MatrixXd qd, qdd;
  differentiate(qd, qdd);
  return pack(qd, qdd);
}

/// Second-order finite differences along each phase's knots (one-sided at its ends).
void GuessBuilder::differentiate(Eigen::MatrixXd& qd, Eigen::MatrixXd& qdd) const {
  const auto derivative = [&](const Eigen::MatrixXd& y) {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(y.rows(), y.cols());
    for (int p = 0; p < knots_.phaseCount(); ++p) {
      const int a = knots_.firstKnot(p), b = knots_.lastKnot(p);
      const double h = durations_[p] / (b - a);
      if (b - a < 2) {
        out.row(a) = out.row(b) = (y.row(b) - y.row(a)) / h;
        continue;
      }
      out.row(a) = (-3 * y.row(a) + 4 * y.row(a + 1) - y.row(a + 2)) / (2 * h);
      out.row(b) = (3 * y.row(b) - 4 * y.row(b - 1) + y.row(b - 2)) / (2 * h);
      for (int k = a + 1; k < b; ++k) out.row(k) = (y.row(k + 1) - y.row(k - 1)) / (2 * h);
    }
    return out;
  };
  qd = derivative(q_);
  qdd = derivative(qd);
}

/// Multistart: each coordinate but the body's moved by a smooth random curve of amplitude
/// `perturbation`, Σ_m a_m sin(m π t / t_end), a function of time, so a boundary's two knots move
/// alike and the first knot stays in place.
void GuessBuilder::perturb() {
  if (options_.perturbation == 0.0) return;
  std::mt19937 random(options_.seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const double end = times_.back() > 0.0 ? times_.back() : 1.0;
  for (int i = 0; i < model_.dof(); ++i) {
    if (i == axis_[0] || i == axis_[1] || i == axis_[2]) continue;
    const double a1 = uniform(random), a2 = uniform(random), a3 = uniform(random);
    for (int k = 0; k < q_.rows(); ++k) {
      const double u = std::numbers::pi * times_[k] / end;
      q_(k, i) += options_.perturbation *
                  (a1 * std::sin(u) + a2 * std::sin(2 * u) + a3 * std::sin(3 * u)) / 3.0;
    }
  }
}

Eigen::VectorXd GuessBuilder::pack(const Eigen::MatrixXd& qd, const Eigen::MatrixXd& qdd) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(layout_.variables());
  const double weight = model_.totalMass() * model_.gravity;
  for (int k = 0; k < knots_.totalKnots(); ++k) {
    for (int i = 0; i < model_.dof(); ++i) {
      x[layout_.q(k, i)] = q_(k, i);
      x[layout_.qd(k, i)] = qd(k, i);
      x[layout_.qdd(k, i)] = qdd(k, i);
    }
    // The weight shared by the feet on the ground.
    const ConstraintSet& contacts = layout_.contactsAt(k);
    const int feet = static_cast<int>(contacts.stanceFeet().size());
    for (int r = 0; r < contacts.size(); ++r)
      if (contacts.rows()[r].kind == ConstraintRow::Kind::FootContact &&
          contacts.rows()[r].axis == BodyAxis::Z)
        x[layout_.force(k, r)] = weight / feet;
  }
  for (int p = 0; p < knots_.phaseCount(); ++p)
    if (const int v = layout_.duration(p); v >= 0) x[v] = durations_[p];
  for (std::size_t s = 0; s < task_.foot_x.size(); ++s)
    if (const int v = layout_.footX(static_cast<int>(s)); v >= 0) x[v] = task_.foot_x[s].initial;
  return x;
}

}  // namespace

Eigen::VectorXd sequenceGuess(const JumpTask& task, const SequenceLayout& layout,
                              const SequenceGuessOptions& options) {
  return GuessBuilder(task, layout, options).build();
}

double guessFlightAdvance(const JumpTask& task, int phase, double flight_speed, double duration,
                          const std::vector<double>& foot_x) {
  const double advance = flight_speed * duration;
  double lowest = -std::numeric_limits<double>::infinity();
  double highest = std::numeric_limits<double>::infinity();
  bool short_of_step = false;  // whether flight_speed T lands such a foot before its step
  const int phases = static_cast<int>(task.phases.size());
  for (int q = phase + 1; q < phases && !task.phases[q].isFlight(); ++q)
    for (int foot : task.phases[q].contacts) {
      const int surface = footSurface(task, q, foot);
      if (surface == kBaseGround || foot >= static_cast<int>(foot_x.size())) continue;
      const TerrainStep& step = task.terrain.steps[surface];
      short_of_step = short_of_step || foot_x[foot] + advance < step.x0;
      const double inset = 0.1 * (step.x1 - step.x0);
      lowest = std::max(lowest, step.x0 + inset - foot_x[foot]);
      highest = std::min(highest, step.x1 - inset - foot_x[foot]);
    }
  if (!short_of_step) return advance;
  if (lowest <= highest) return std::clamp(advance, lowest, highest);
  return 0.5 * (lowest + highest);
}

}  // namespace jumpopt::trajopt::detail

namespace jumpopt::trajopt {

std::vector<SequenceGuessOptions> multistartGuesses(int count, unsigned seed) {
  std::vector<SequenceGuessOptions> out;
  // The default, then flight speeds and durations, then perturbed copies of those.
  const double speeds[] = {0.5, 1.0, 1.5, 0.25, 2.0};
  const double scales[] = {1.0, 1.0, 1.0, 0.75, 1.25};
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    SequenceGuessOptions options;
    options.key_postures = i > 0;  // the first: the default guess
    options.flight_speed = speeds[i % 5];
    options.flight_time_scale = scales[i % 5];
    if (i >= 5) {
      options.perturbation = 0.05 + 0.25 * uniform(random);
      options.seed = seed + static_cast<unsigned>(i);
    }
    out.push_back(options);
  }
  return out;
}

}  // namespace jumpopt::trajopt
