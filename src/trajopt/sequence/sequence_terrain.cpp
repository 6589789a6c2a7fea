// A contact sequence on terrain (issue 21): where touch-downs land, the friction of the surface
// a stance foot stands on, the robot clear of the steps and keep-out boxes at every knot, and
// landing targets. docs/method.md, "Terrain and keep-out boxes", argues the smooth clearance.
#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "jumpopt/input_error.hpp"
#include "jumpopt/trajopt/sequence_solver.hpp"
#include "sequence_terms.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// An obstacle as the clearance rows see it: over [x0, x1] a point must be at least `top` high.
struct Obstacle {
  double x0 = 0.0, x1 = 0.0, top = 0.0;
  std::string name;
  bool keep_out = false;  ///< a keep-out box, not a step
};

/// A point of the robot: a foot (its contact point) or a frame's origin (body, joints).
struct RobotPoint {
  int foot = -1;   ///< ≥ 0: this foot
  int frame = -1;  ///< else this frame
};

template <class S>
Vec2<S> positionOf(const ModelTpl<S>& model, const FrameKinematics<S>& kin, RobotPoint p) {
  if (p.foot >= 0) return pointPosition(kin, footPoint(model, p.foot));
  return Vec2<S>(kin.origin.col(p.frame));
}

/// The algebraic sigmoid's tail falls as 1 / (4 s²), not exponentially: b is 2e-4 at 18 cm beyond
/// the smooth wall, so without this floor a foot standing on the ground there (z = 0) violated
/// its row by top · b = 2e-5 m, above IPOPT's tolerance 1e-6, and the biped over the keep-out
/// box ended locally infeasible. With β = 0.01, b̃ < 0 (the row slack at z = 0) from 4.9 w
/// beyond the smooth wall on, δ + 4.9 w from the true one (4.5 cm with δ = 4 w, w = 5 mm).
constexpr double kTailFloor = 0.01;

/// How far a step's smooth top may dip below the true one at a riser (and anywhere over its top).
/// With the fixed shift δ = 4 w it dipped (1 − σ(4)) top ≈ 0.015 top, 5 mm for the quadruped's
/// 0.33 m box, and the plan's front foot passed the corner that low and hit the riser.
constexpr double kRiserDip = 1e-3;

/// The algebraic sigmoid σ(s) = (1 + s / √(1 + s²)) / 2 of the obstacle rows' profile. Its
/// derivative, 1 / (2 (1 + s²)^{3/2}), never rounds to zero, so the evaluator's sparsity analysis
/// (two generic points, exact zeros taken as structural) keeps the row's x-entries wherever the
/// analysis points lie (tanh' is 0.0 in double beyond |s| ≈ 19: entries went missing).
template <class S>
S algebraicSigmoid(const S& s) {
  using std::sqrt;
  return 0.5 * (1.0 + s / sqrt(1.0 + s * s));
}

/// σ inverted: the s with σ(s) = t, 0 < t < 1.
double sigmoidInverse(double t) {
  const double r = 2.0 * t - 1.0;
  return r / std::sqrt(1.0 - r * r);
}

/// The shift δ / w of the smooth wall outside the true one: the least that keeps the row's
/// profile top · b̃ at or above top − kRiserDip at x0 and x1, so over all of [x0, x1] (b is least
/// at the ends). At x0, b = σ(δ / w) σ((x1 − x0 + δ) / w) ≥ σ(δ / w) σ((x1 − x0) / w), so it is
/// enough that σ(δ / w) ≥ t = (β + (1 − β)(1 − ε / top)) / σ((x1 − x0) / w). σ's tail is
/// algebraic (1 − σ(s) ≈ 1 / (4 s²)), so δ / w ≈ √(top / (4 ε)): 9.1 for the 0.33 m box (the
/// smooth wall 4.6 cm outside the riser), 5.5 for the biped's 0.12 m hurdle. Never below the
/// former fixed 4 (a low obstacle keeps its wall where it was); the price, a little height asked
/// just outside the obstacle, is conservative. A keep-out box keeps δ = 4 w: its rows hold the
/// stance feet too, and with the wider wall (5.5 w) the biped over the keep-out box ended
/// locally infeasible (1202 iterations).
double wallShift(const Obstacle& o, double width) {
  if (o.keep_out) return 4.0 * width;
  const double far = algebraicSigmoid((o.x1 - o.x0) / width);
  const double t = (kTailFloor + (1.0 - kTailFloor) * (1.0 - kRiserDip / o.top)) / far;
  // An obstacle too narrow for its height at this smoothing: the widest wall considered.
  constexpr double kMaxShift = 40.0;
  if (!(t < algebraicSigmoid(kMaxShift))) return kMaxShift * width;
  return std::max(4.0, sigmoidInverse(t)) * width;
}

/// For each (point, obstacle) pair a row z_p − top · b̃(x_p) ≥ 0, b̃ the smooth indicator of the
/// obstacle's interval: b̃ = (b − β) / (1 − β), b(x) = σ((x − x0 + δ) / w) σ((x1 + δ − x) / w)
/// with σ(s) = (1 + s / √(1 + s²)) / 2, w the terrain's smoothing, δ = wallShift(obstacle) and
/// β = kTailFloor. b̃ ≤ 1 everywhere, so a point on the top (z = top) meets its row anywhere over
/// [x0, x1]; top · b̃ ≥ top − kRiserDip over [x0, x1] and b(x0 − δ) = 1/2, so the smooth wall lies
/// outside the true one by about δ. u = (q).
class ObstacleClearance final : public TermOf<ObstacleClearance> {
 public:
  struct Pair {
    RobotPoint point;
    Obstacle obstacle;
  };
  ObstacleClearance(TermShape shape, std::vector<Pair> pairs, double width)
      : TermOf(std::move(shape)), pairs_(std::move(pairs)), width_(width) {
    for (const Pair& pair : pairs_) shifts_.push_back(wallShift(pair.obstacle, width_));
  }

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* /*G*/) const {
    const ModelTpl<S>& model = e.model();
    const auto kin = knotPositionKinematics(model, u);
    const auto sigma = [&](const S& d) { return algebraicSigmoid<S>(d * (1.0 / width_)); };
    for (std::size_t i = 0; i < pairs_.size(); ++i) {
      const Obstacle& o = pairs_[i].obstacle;
      const Vec2<S> p = positionOf(model, kin, pairs_[i].point);
      const double shift = shifts_[i];
      const S inside = sigma(p.x() - (o.x0 - shift)) * sigma((o.x1 + shift) - p.x());
      f[i] = p.y() - o.top * ((inside - kTailFloor) * (1.0 / (1.0 - kTailFloor)));
    }
  }

 private:
  std::vector<Pair> pairs_;
  double width_ = 0.005;
  std::vector<double> shifts_;  ///< each pair's δ
};

/// A point's x and z at a knot, for landing targets and a touch-down's interval. u = (q).
class PointPosition final : public TermOf<PointPosition> {
 public:
  struct Output {
    RobotPoint point;
    int axis = 0;  ///< 0: x, 1: z
  };
  PointPosition(TermShape shape, std::vector<Output> outputs)
      : TermOf(std::move(shape)), outputs_(std::move(outputs)) {}

  template <class S>
  void compute(Evaluation<S>& e, const S* u, S* f, S* /*G*/) const {
    const ModelTpl<S>& model = e.model();
    const auto kin = knotPositionKinematics(model, u);
    for (std::size_t i = 0; i < outputs_.size(); ++i) {
      const Vec2<S> p = positionOf(model, kin, outputs_[i].point);
      f[i] = outputs_[i].axis == 0 ? p.x() : p.y();
    }
  }

 private:
  std::vector<Output> outputs_;
};

void appendQ(const SequenceLayout& layout, int k, std::vector<int>& out) {
  for (int i = 0; i < layout.dof(); ++i) out.push_back(layout.q(k, i));
}

bool contains(const std::vector<int>& set, int value) {
  return std::find(set.begin(), set.end(), value) != set.end();
}

std::string knotField(const char* what, int k) {
  return std::string(what) + "[" + std::to_string(k) + "].";
}

/// Every knot's (and Hermite–Simpson midpoint's) clearance rows: the feet in the air over each step, the body and the joints over
/// each step, and every foot, the body and the joints over each keep-out box (a box's
/// x-interval with its top: under a box nothing passes).
void addObstacleRows(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  const Model& model = task.model;
  std::vector<Obstacle> steps, boxes;
  for (const TerrainStep& s : task.terrain.steps) steps.push_back({s.x0, s.x1, s.height, s.name});
  for (const TerrainBox& b : task.terrain.keep_out)
    boxes.push_back({b.x0, b.x1, b.z1, b.name, true});
  const int feet = static_cast<int>(model.feet.size());
  for (const SequencePoint at : layout.points()) {  // with Hermite–Simpson the midpoints too
    const std::vector<int>& contacts = task.phases[layout.phaseOf(at)].contacts;
    std::vector<ObstacleClearance::Pair> pairs;
    TermShape shape;
    const std::string field = "obstacle[" + SequenceLayout::label(at) + "].";
    const auto add = [&](RobotPoint point, const Obstacle& o, const std::string& label) {
      pairs.push_back({point, o});
      shape.rows.push_back(out.rows.add(field + label + "." + o.name, 0.0, kInfinity));
    };
    for (int foot = 0; foot < feet; ++foot) {
      if (!contains(contacts, foot))
        for (const Obstacle& o : steps) add({foot, -1}, o, model.feet[foot].name);
      for (const Obstacle& o : boxes) add({foot, -1}, o, model.feet[foot].name);
    }
    // The body and the joints over the steps too: a knee must not pass through a riser either.
    for (int frame = 0; frame < model.frameCount(); ++frame) {
      const std::string name = frame == 0 ? "body" : model.joints[frame - 1].name;
      for (const Obstacle& o : steps) add({-1, frame}, o, name);
      for (const Obstacle& o : boxes) add({-1, frame}, o, name);
    }
    if (pairs.empty()) continue;
    for (int i = 0; i < layout.dof(); ++i) shape.nonlinear.push_back(layout.qAt(at, i));
    out.terms.push_back(std::make_unique<ObstacleClearance>(std::move(shape), std::move(pairs),
                                                            task.terrain.smoothing));
  }
}

/// A foot touching down on a step lands within its x-interval.
void addLandingIntervals(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  for (const PhaseBoundary& b : layout.boundaries()) {
    const int after = b.before + 1;
    const int surface = task.phases[after].surface;
    if (b.touch_down.empty() || surface == kBaseGround) continue;
    const TerrainStep& step = task.terrain.steps[surface];
    const int k = layout.knots().firstKnot(after);
    TermShape shape;
    std::vector<PointPosition::Output> outputs;
    for (int foot : b.touch_down) {
      outputs.push_back({{foot, -1}, 0});
      shape.rows.push_back(
          out.rows.add(knotField("on_surface", k) + task.model.feet[foot].name + "." + step.name,
                       step.x0, step.x1));
    }
    appendQ(layout, k, shape.nonlinear);
    out.terms.push_back(std::make_unique<PointPosition>(std::move(shape), std::move(outputs)));
  }
}

void addLandingTargets(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  for (const LandingTarget& target : task.landing_targets) {
    const int k =
        target.phase < 0 ? layout.knots().totalKnots() - 1 : layout.knots().firstKnot(target.phase);
    const RobotPoint point{target.foot, target.foot < 0 ? 0 : -1};
    const std::string label =
        knotField("target", k) + (target.foot < 0 ? "body" : task.model.feet[target.foot].name);
    TermShape shape;
    std::vector<PointPosition::Output> outputs;
    for (const auto& [axis, value, name] :
         {std::tuple{0, target.x, ".x"}, std::tuple{1, target.z, ".z"}}) {
      if (std::isnan(value)) continue;
      outputs.push_back({point, axis});
      shape.rows.push_back(
          out.rows.add(label + name, value - target.tolerance, value + target.tolerance));
    }
    appendQ(layout, k, shape.nonlinear);
    out.terms.push_back(std::make_unique<PointPosition>(std::move(shape), std::move(outputs)));
  }
}

}  // namespace

int footSurface(const JumpTask& task, int phase, int foot) {
  // Back to the phase the foot came down in: its surface, or the first phase's.
  int p = phase;
  while (p > 0 && contains(task.phases[p - 1].contacts, foot)) --p;
  return task.phases[p].surface;
}

double footSurfaceHeight(const JumpTask& task, int phase, int foot) {
  const int surface = footSurface(task, phase, foot);
  return surface == kBaseGround ? 0.0 : task.terrain.steps[surface].height;
}

double footSurfaceSlope(const JumpTask& task, int phase, int foot) {
  return footSurface(task, phase, foot) == kBaseGround ? task.slope : 0.0;
}

double footFriction(const JumpTask& task, int phase, int foot) {
  return task.terrain.surfaceFriction(footSurface(task, phase, foot), task.friction_mu);
}

void checkSequenceTerrain(const JumpTask& task) {
  checkTerrain(task.terrain, "");
  const int phases = static_cast<int>(task.phases.size());
  const int steps = static_cast<int>(task.terrain.steps.size());
  for (int p = 0; p < phases; ++p)
    if (task.phases[p].surface < kBaseGround || task.phases[p].surface >= steps)
      throw InputError("", "phases[" + std::to_string(p) + "].surface",
                       "expected kBaseGround or the index of one of terrain.steps");
  for (std::size_t i = 0; i < task.landing_targets.size(); ++i) {
    const LandingTarget& t = task.landing_targets[i];
    const std::string field = "landing_targets[" + std::to_string(i) + "]";
    if (t.phase < -1 || t.phase >= phases)
      throw InputError("", field + ".at", "expected -1 (the end) or a phase's index");
    if (t.foot < -1 || t.foot >= static_cast<int>(task.model.feet.size()))
      throw InputError("", field + ".point", "expected -1 (the body) or a foot's index");
    if (!(t.tolerance >= 0.0))
      throw InputError("", field + ".tolerance", "expected a tolerance >= 0 in m");
  }
}

double guessLift(const JumpTask& task, int phase, double s) {
  const auto stanceLift = [&](int p) {
    double lift = 0.0;
    for (int foot : task.phases[p].contacts)
      lift = std::max(lift, footSurfaceHeight(task, p, foot));
    return lift;
  };
  if (!task.phases[phase].isFlight()) return stanceLift(phase);
  const double before = stanceLift(phase - 1);
  const double after =
      phase + 1 < static_cast<int>(task.phases.size()) ? stanceLift(phase + 1) : before;
  return (1.0 - s) * before + s * after;
}

void addSequenceTerrain(const JumpTask& task, const SequenceLayout& layout, SequenceTerms& out) {
  if (!task.terrain.flat()) addObstacleRows(task, layout, out);
  addLandingIntervals(task, layout, out);
  addLandingTargets(task, layout, out);
}

}  // namespace jumpopt::trajopt::detail

namespace jumpopt::trajopt {

std::vector<double> sequenceFlightSpeeds(const JumpTask& task, int starts) {
  const int ix = task.model.bodyIndex(BodyAxis::X);
  double flight_time = 0.0;
  for (const ContactPhase& phase : task.phases)
    if (phase.isFlight()) flight_time += phase.duration.initial;
  const auto target = std::find_if(task.landing_targets.begin(), task.landing_targets.end(),
                                   [](const LandingTarget& t) {
                                     return t.foot < 0 && t.phase < 0 && !std::isnan(t.x);
                                   });
  if (ix < 0 || !(flight_time > 0.0) || target == task.landing_targets.end())
    return multistartFlightSpeeds(starts);
  // The held-posture guess moves the body's x in the flights only, from the seed posture's x.
  const double speed = (target->x - task.seed_posture[ix]) / flight_time;
  std::vector<double> speeds{speed};
  for (int i = 1; i < starts; ++i)
    speeds.push_back(speed * std::pow(1.25, i % 2 == 1 ? -(i + 1) / 2 : i / 2));
  return speeds;
}

}  // namespace jumpopt::trajopt
