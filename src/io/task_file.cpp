#include "jumpopt/io/task_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <string_view>
#include <utility>

#include "jumpopt/io/names.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "task_terrain.hpp"
#include "yaml_reader.hpp"

namespace jumpopt {

namespace {

using io::YamlMap;
using io::YamlValue;
using trajopt::DesignValue;

DesignValue parseDesignValue(const YamlValue& value, const DesignValue& fallback,
                             std::string_view unit) {
  // A plain number holds the value; a map makes it a decision variable with bounds.
  // Angles ("rad") also take units, like "5 deg".
  const bool angle = unit == "rad";
  const auto number = [&](const YamlValue& v) { return angle ? v.angle() : v.number(unit); };
  DesignValue out = fallback;
  if (value.node().IsScalar()) {
    // Held at the number. The default bounds stay, widened to it (as a sweep holds a value), so
    // that code reading them (the guess's push ends by duration.upper) sees a range holding it.
    out.initial = number(value);
    out.free = false;
    out.lower = std::min(out.lower, out.initial);
    out.upper = std::max(out.upper, out.initial);
    return out;
  }
  const YamlMap map = value.map({"initial", "x", "free", "bounds"});
  if (auto v = map.optional("initial")) out.initial = number(*v);
  if (auto v = map.optional("x")) out.initial = number(*v);
  if (auto v = map.optional("free")) out.free = v->choice({"false", "true"}) == 1;
  if (auto v = map.optional("bounds")) {
    const auto [lower, upper] = angle ? v->anglePair() : v->numberPair(unit);
    if (!(lower <= upper)) v->fail("expected [lower, upper] with lower <= upper");
    out.lower = lower;
    out.upper = upper;
  }
  if (out.free && !(out.initial >= out.lower && out.initial <= out.upper))
    value.fail("the initial value " + std::to_string(out.initial) + " is outside its bounds");
  return out;
}

/// `gear_ratio:` — one value or DesignValue map for every actuated joint (each then optimized on
/// its own), or a map from actuated joint names to values. Defaults: the motors' ratios, held.
std::vector<DesignValue> parseGearRatios(const YamlValue& value, const Model& model) {
  std::vector<DesignValue> out;
  for (int j : model.actuatedJoints()) {
    const double ratio = model.joints[j].motor->gear_ratio;
    out.push_back({ratio, -trajopt::kInfinity, trajopt::kInfinity, false});
  }
  const auto check = [](const YamlValue& item, const DesignValue& g) {
    if (!(g.initial > 0.0)) item.fail("a gear ratio must be positive");
    if (g.free && !(g.lower > 0.0 && std::isfinite(g.upper)))
      item.fail("a free gear ratio needs bounds: [lower, upper] with lower > 0");
  };
  const auto jointIndex = [&](const std::string& name) {
    int a = 0;
    while (a < model.actuatorCount() && model.joints[model.actuatedJoints()[a]].name != name) ++a;
    return a;
  };
  // One value for all joints: a number, or a map of a design value's keys (whose own unknown
  // keys DesignValue's reader names); a map of joint names otherwise.
  bool shared = value.node().IsScalar();
  if (value.node().IsMap()) {
    bool design_key = false, joint_key = false;
    for (auto it = value.node().begin(); it != value.node().end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
      design_key = design_key || key == "initial" || key == "x" || key == "free" || key == "bounds";
      joint_key = joint_key || jointIndex(key) < model.actuatorCount();
    }
    shared = design_key && !joint_key;
  } else if (!shared) {
    value.fail(
        "expected a gear ratio, {initial, free, bounds} for every actuated joint, or a map from "
        "actuated joint names to those");
  }
  if (shared) {
    for (DesignValue& g : out) {
      g = parseDesignValue(value, g, "");
      check(value, g);
    }
    return out;
  }
  for (const auto& [key, item] : value.namedEntries("a map from actuated joint names to ratios")) {
    const int a = jointIndex(key);
    if (a == model.actuatorCount()) {
      std::string names;
      for (int j : model.actuatedJoints())
        names += (names.empty() ? "" : ", ") + model.joints[j].name;
      item.fail("no actuated joint named '" + key + "' (the robot's are: " + names + ")");
    }
    out[a] = parseDesignValue(item, out[a], "");
    check(item, out[a]);
  }
  return out;
}

/// `link_lengths:` — a map from link names to lengths (values or DesignValue maps) [m].
std::vector<trajopt::LinkLengthDesign> parseLinkLengths(const YamlValue& value,
                                                        const Model& model) {
  std::vector<trajopt::LinkLengthDesign> out;
  for (const auto& [key, item] : value.namedEntries("a map from link names to lengths")) {
    const int frame = model.findFrame(key);
    if (frame <= 0) {
      std::string names;
      for (const auto& joint : model.joints) names += (names.empty() ? "" : ", ") + joint.link.name;
      item.fail("no link named '" + key + "' (the robot's links are: " + names + ")");
    }
    const double length = model.joints[frame - 1].link.length;
    if (!(length > 0.0))
      item.fail("the link has length 0 in the robot file: there is nothing to scale");
    trajopt::LinkLengthDesign design{key, {length, -trajopt::kInfinity, trajopt::kInfinity, false}};
    design.length = parseDesignValue(item, design.length, "m");
    if (!(design.length.initial > 0.0)) item.fail("a link length must be positive");
    if (design.length.free && !(design.length.lower > 0.0))
      item.fail("a free link length needs bounds: [lower, upper] with lower > 0");
    out.push_back(design);
  }
  return out;
}

/// The `solver:` section: one map in the file, the solver-independent keys into `solver`,
/// IPOPT's and MUMPS's into `ipopt`.
void parseSolver(const YamlValue& value, SolverOptions& solver, IpoptOptions& ipopt) {
  const YamlMap map = value.map({"tolerance", "constraint_tolerance", "max_iterations", "hessian",
                                 "print_level", "max_wall_time", "mu_strategy", "mu_init",
                                 "primal_warm_start_mu_init", "linear_solver_scaling"});
  if (auto v = map.optional("mu_strategy"))
    ipopt.mu_strategy =
        v->choice({"monotone", "adaptive"}) == 0 ? MuStrategy::Monotone : MuStrategy::Adaptive;
  if (auto v = map.optional("mu_init")) ipopt.mu_init = v->positive();
  if (auto v = map.optional("primal_warm_start_mu_init"))
    ipopt.primal_warm_start_mu_init = v->positive();
  if (auto v = map.optional("linear_solver_scaling"))
    ipopt.linear_solver_scaling = v->choice({"false", "true"}) == 1;
  if (auto v = map.optional("tolerance")) solver.tolerance = v->positive();
  if (auto v = map.optional("constraint_tolerance")) solver.constraint_tolerance = v->positive();
  if (auto v = map.optional("max_iterations")) {
    const double n = v->positive();
    if (n != std::floor(n) || n > 1e7) v->fail("expected a whole number of iterations");
    solver.max_iterations = static_cast<int>(n);
  }
  if (auto v = map.optional("hessian"))
    solver.hessian = v->choice({"exact", "limited-memory"}) == 0 ? HessianMode::Exact
                                                                 : HessianMode::LimitedMemory;
  if (auto v = map.optional("print_level")) {
    const double n = v->nonNegative();
    if (n != std::floor(n) || n > 12) v->fail("expected a whole number from 0 to 12");
    solver.print_level = static_cast<int>(n);
  }
  if (auto v = map.optional("max_wall_time")) solver.max_wall_time = v->positive("s");
}

/// One of a name table's enumerators (trajopt::kTranscriptionNames, ...); a wrong name's error
/// lists the names in the table's order.
template <class Enum, std::size_t N>
Enum namedChoice(const YamlValue& value, const trajopt::NamedEnumerator<Enum> (&table)[N]) {
  std::array<std::string_view, N> names;
  for (std::size_t i = 0; i < N; ++i) names[i] = table[i].name;
  return table[value.choice(names)].value;
}

int wholeNumber(const YamlValue& v, int lowest, int highest) {
  const double n = v.number();
  if (n != std::floor(n) || n < lowest || n > highest)
    v.fail("expected a whole number from " + std::to_string(lowest) + " to " +
           std::to_string(highest));
  return static_cast<int>(n);
}

/// A phase's `duration:` [s]: as the top-level `duration` (a number: held; a design value's
/// {initial, free, bounds}, free by default within JumpTask's default bounds), or {min, max} with
/// an optional `initial` (free between them, from their mean by default).
DesignValue parsePhaseDuration(const YamlValue& value) {
  bool min_max = false;
  if (value.node().IsMap())
    for (auto it = value.node().begin(); it != value.node().end(); ++it)
      min_max = min_max || (it->first.IsScalar() &&
                            (it->first.Scalar() == "min" || it->first.Scalar() == "max"));
  if (!min_max) {
    const DesignValue out = parseDesignValue(value, trajopt::kDefaultDuration, "s");
    if (!(out.initial > 0.0 && out.lower > 0.0))
      value.fail("a phase's duration must be positive (its bounds too)");
    return out;
  }
  const YamlMap map = value.map({"min", "max", "initial"});
  DesignValue out;
  out.lower = map.required("min").positive("s");
  out.upper = map.required("max").positive("s");
  if (!(out.lower <= out.upper)) value.fail("expected min <= max");
  out.initial = map.numberOr("initial", 0.5 * (out.lower + out.upper), "s");
  out.free = true;
  if (!(out.initial >= out.lower && out.initial <= out.upper))
    map.required("initial").fail("expected an initial duration between min and max");
  return out;
}

/// A map from joint names to [lower, upper] angles, per joint of the model (NaN: not given).
/// Their order is the caller's to check: a phase's is checkSequence's rule.
std::vector<std::pair<double, double>> parseJointBounds(const YamlValue& value,
                                                        const Model& model) {
  std::vector<std::pair<double, double>> out(model.joints.size(), {std::nan(""), std::nan("")});
  for (const auto& [key, item] :
       value.namedEntries("a map from joint names to [lower, upper] angles")) {
    std::size_t j = 0;
    while (j < model.joints.size() && model.joints[j].name != key) ++j;
    if (j == model.joints.size()) item.fail("no joint named '" + key + "'");
    out[j] = item.anglePair();
  }
  return out;
}

/// The keys of one entry of `phases:`.
const std::initializer_list<std::string_view> kPhaseKeys = {"name",          "contacts",
                                                            "duration",      "knots",
                                                            "surface",       "rotation",
                                                            "torque_margin", "touch_down_posture"};

/// One entry of `phases:`: {name, contacts, duration, knots, surface, rotation, torque_margin,
/// touch_down_posture}. The values are read here; the rules between them (a foot listed twice, a
/// margin in [0, 1), a posture's lower <= upper and its touch-down) are checkSequence's.
trajopt::ContactPhase parsePhase(const YamlValue& value, const Model& model,
                                 const std::string& robot_path) {
  const YamlMap map = value.map(kPhaseKeys);
  trajopt::ContactPhase phase;
  phase.name = map.nameOr("name", "");
  const YamlValue contacts = map.required("contacts");
  if (!contacts.node().IsSequence())
    contacts.fail("expected a list of foot names, [] for a flight, got " + contacts.describe());
  for (const YamlValue& item : contacts.list()) {
    const int foot = model.findFoot(item.text());
    if (foot < 0) item.fail("no foot named '" + item.text() + "' in " + robot_path);
    phase.contacts.push_back(foot);
  }
  phase.duration = parsePhaseDuration(map.required("duration"));
  if (auto v = map.optional("knots")) phase.knots = wholeNumber(*v, 2, 2000);
  if (auto v = map.optional("rotation")) {  // seqflip: the body's pitch change over the phase
    if (model.bodyIndex(BodyAxis::Alpha) < 0)
      v->fail("a rotation needs the body's pitch alpha as a free coordinate in " + robot_path);
    phase.rotation = v->angle();
  }
  if (auto v = map.optional("torque_margin")) phase.torque_margin = v->number();
  if (auto v = map.optional("touch_down_posture"))
    phase.touch_down_joint_bounds = parseJointBounds(*v, model);
  return phase;
}

/// Fails `value`, a key that only a sequence has, unless the task is one; `what` says what the
/// key is about ("a sequence's landing feet").
void requireSequence(const trajopt::JumpTask& task, const YamlValue& value,
                     const std::string& what) {
  if (!task.isSequence()) value.fail(what + ": needs two or more phases");
}

/// `final_stance: {static, torque_margin, support_margin}`: the last knot of a sequence that ends
/// in a stance in equilibrium, its torque within (1 − margin) of the motors, its CoM at least
/// support_margin inside its back and front feet (two feet or more). What the values must be,
/// and that the sequence ends in a stance, are checkSequence's rules.
void readFinalStance(const YamlValue& value, trajopt::JumpTask& task) {
  requireSequence(task, value, "the last knot of a sequence's final stance");
  const YamlMap map = value.map({"static", "torque_margin", "support_margin"});
  if (auto v = map.optional("static")) task.final_static = v->choice({"false", "true"}) == 1;
  if (auto v = map.optional("torque_margin")) task.final_torque_margin = v->number();
  if (auto v = map.optional("support_margin")) task.final_support_margin = v->number("m");
}

/// `phases:`, an ordered list of at least one phase. What makes it a sequence (it starts on the
/// ground, no two flights in a row, its caps) is checkSequence's to say.
std::vector<trajopt::ContactPhase> parsePhases(const YamlValue& value, const Model& model,
                                               const std::string& robot_path) {
  std::vector<trajopt::ContactPhase> out;
  const std::vector<YamlValue> items = value.list();
  if (items.empty()) value.fail("expected at least one phase");
  for (const YamlValue& item : items) out.push_back(parsePhase(item, model, robot_path));
  return out;
}

/// A single stance's feet (`stance_feet`, or a one-phase list's contacts) each once, `items` the
/// list they were read from. Only the reader checks them (checkSequence sees a sequence's).
/// The first repeat comes by the (feet + 1)-th entry, so a long list costs little.
void requireDistinctFeet(const std::vector<YamlValue>& items, const std::vector<int>& feet) {
  for (std::size_t i = 1; i < feet.size(); ++i)
    if (std::find(feet.begin(), feet.begin() + i, feet[i]) != feet.begin() + i)
      items[i].fail("foot listed twice");
}

/// A one-phase `phases:` as today's single stance: its contacts, knots and duration. checkSequence
/// never sees it (the task has no sequence), so the reader checks what a single stance cannot
/// take: a sequence's per-phase keys, and a foot listed twice.
void readSinglePhase(const YamlValue& item, const trajopt::ContactPhase& phase,
                     trajopt::JumpTask& task) {
  const YamlMap map = item.map(kPhaseKeys);
  if (phase.torque_margin != 0.0)
    map.required("torque_margin").fail("a sequence's phase margin: needs two or more phases");
  if (map.has("touch_down_posture"))
    map.required("touch_down_posture")
        .fail("no foot touches down at this phase's start: there is no touch-down posture");
  requireDistinctFeet(map.required("contacts").list(), phase.contacts);
  task.knots = phase.knots;
  task.duration = phase.duration;
}

/// Reads `phases:` into the task. One phase is today's single stance: its contacts, knots and
/// duration go to the task's stance_feet, knots and duration, and the task has no sequence, so it
/// is the same NLP as the file without `phases:`. The keys a phase gives per phase are errors at
/// the top level beside it, and a gait is its own sequence.
void readPhases(const YamlValue& value, const YamlMap& root, trajopt::JumpTask& task,
                const std::string& robot_path) {
  for (const char* key : {"knots", "duration", "stance_feet"})
    if (root.has(key))
      root.required(key).fail(std::string("with phases: each phase gives its own (phases[i].") +
                              (std::string_view(key) == "stance_feet" ? "contacts" : key) + ")");
  if (root.has("gait"))
    root.required("gait").fail("a gait is its own sequence (stance, flight, impact): it takes no "
                               "phases");
  std::vector<trajopt::ContactPhase> phases = parsePhases(value, task.model, robot_path);
  task.stance_feet = phases.front().contacts;
  if (phases.size() == 1) {
    readSinglePhase(value.list().front(), phases.front(), task);
    return;
  }
  task.phases = std::move(phases);
}

/// The sequence's rules (trajopt::checkSequence, the one place they are written, which a task
/// built in code meets too), a broken one reported at its field's line in the file.
void checkSequenceAt(const YamlValue& root, const trajopt::JumpTask& task) {
  try {
    trajopt::checkSequence(task);
  } catch (const InputError& e) {
    root.failAt(e.field(), e.message());
  }
}

/// `verification:` of a sequence: how the simulator's tracking run follows the plan.
TaskVerification parseVerification(const YamlValue& value, const trajopt::JumpTask& task) {
  requireSequence(task, value, "the simulator's check of a sequence");
  const YamlMap map =
      value.map({"quintic_reference", "tracking_bandwidth", "feedback_within_cone"});
  TaskVerification out;
  if (auto v = map.optional("quintic_reference"))
    out.quintic_reference = v->choice({"false", "true"}) == 1;
  if (auto v = map.optional("tracking_bandwidth")) out.tracking_bandwidth = v->positive();
  if (auto v = map.optional("feedback_within_cone"))
    out.feedback_within_cone = v->choice({"false", "true"}) == 1;
  return out;
}

}  // namespace

TaskFile parseTaskFile(const std::string& yaml_text, const std::string& file_label,
                       const std::string& base_directory) {
  const YamlValue root = io::parseYamlDocument(yaml_text, file_label);
  const YamlMap map = root.map({"name",
                                "robot",
                                "knots",
                                "order",
                                "transcription",
                                "scheme",
                                "objective",
                                "height_metric",
                                "goal_height",
                                "stance_feet",
                                "feet",
                                "duration",
                                "initial_body_height",
                                "initial_body_pitch",
                                "seed_posture",
                                "guide_friction",
                                "ground",
                                "min_takeoff_velocity",
                                "static_start",
                                "solver",
                                "starts",
                                "energy_model",
                                "gait",
                                "gear_ratio",
                                "link_lengths",
                                "torque_regularization",
                                "continuous_torque",
                                "flight_boundary_clearance",
                                "final_stance",
                                "motor_envelope",
                                "phases",
                                "terrain",
                                "landing_targets",
                                "verification"});
  TaskFile out;
  trajopt::JumpTask& task = out.task;
  const YamlValue robot = map.required("robot");
  std::filesystem::path robot_path(robot.text());
  if (robot_path.is_relative()) robot_path = std::filesystem::path(base_directory) / robot_path;
  out.robot_path = robot_path.lexically_normal().string();
  try {
    task.model = loadRobotFile(out.robot_path);
  } catch (const InputError& e) {
    robot.fail(std::string("the robot file could not be loaded: ") + e.what());
  }
  // The design first: the model is the initial design for everything below (feet defaults).
  if (auto v = map.optional("gear_ratio")) task.gear_ratio = parseGearRatios(*v, task.model);
  if (auto v = map.optional("link_lengths")) task.link_lengths = parseLinkLengths(*v, task.model);
  task.model = trajopt::initialDesignModel(task);
  const Model& model = task.model;
  task.name = map.nameOr("name", std::filesystem::path(file_label).stem().string());
  // The default, the file's stem, is a name too (a file name may hold any byte but '/').
  if (const std::string problem = io::nameProblem(task.name); !problem.empty())
    throw InputError(file_label, "name", "the task's name (the file's stem by default) " + problem);
  if (auto v = map.optional("knots")) task.knots = wholeNumber(*v, 2, 2000);
  if (auto v = map.optional("order")) task.order = wholeNumber(*v, 0, 2000);
  if (auto v = map.optional("transcription"))
    task.transcription = namedChoice(*v, trajopt::kTranscriptionNames);
  if (auto v = map.optional("scheme")) {
    if (namedChoice(*v, trajopt::kSchemeNames) == trajopt::Scheme::HermiteSimpson) {
      task.scheme = trajopt::Scheme::HermiteSimpson;
      if (task.transcription != trajopt::Transcription::AccelerationLevel)
        v->fail("hermite_simpson needs transcription: acceleration (the default)");
    }
  }
  if (auto v = map.optional("objective")) {
    const YamlMap objective =
        v->map({"body_height", "com_height", "energy", "cost_of_transport", "distance", "time"});
    task.objective.body_height = objective.numberOr("body_height", 0.0);
    task.objective.com_height = objective.numberOr("com_height", 0.0);
    task.objective.energy = objective.numberOr("energy", 0.0);
    task.objective.cost_of_transport = objective.numberOr("cost_of_transport", 0.0);
    task.objective.distance = objective.numberOr("distance", 0.0);
    if (task.objective.distance != 0.0 && !map.has("phases"))
      objective.required("distance").fail("the distance is a sequence's objective (phases:)");
    // seqflip: a sequence's time, Σ T_p.
    task.objective.time = objective.numberOr("time", 0.0);
    if (task.objective.time != 0.0 && !map.has("phases"))
      objective.required("time").fail("the time is a sequence's objective (phases:)");
    if (task.objective.body_height == 0.0 && task.objective.com_height == 0.0 &&
        task.objective.energy == 0.0 && task.objective.cost_of_transport == 0.0 &&
        task.objective.distance == 0.0 && task.objective.time == 0.0 && !map.has("goal_height"))
      v->fail("every weight is zero and there is no goal_height: nothing to optimize");
  }
  if (auto v = map.optional("height_metric"))
    task.height_metric = v->choice({sim::toString(trajopt::HeightMetric::Body),
                                    sim::toString(trajopt::HeightMetric::CentreOfMass)}) == 0
                             ? trajopt::HeightMetric::Body
                             : trajopt::HeightMetric::CentreOfMass;
  if (model.bodyIndex(BodyAxis::Z) < 0 && !map.has("height_metric"))
    task.height_metric = trajopt::HeightMetric::CentreOfMass;
  if (auto v = map.optional("goal_height")) task.goal_height = v->number("m");
  if (auto v = map.optional("torque_regularization")) task.torque_regularization = v->nonNegative();
  if (auto v = map.optional("motor_envelope"))
    task.motor_envelope =
        v->choice({trajopt::motorEnvelopeName(trajopt::MotorEnvelope::Paper),
                   trajopt::motorEnvelopeName(trajopt::MotorEnvelope::Robot)}) == 0
            ? trajopt::MotorEnvelope::Paper
            : trajopt::MotorEnvelope::Robot;
  if (auto v = map.optional("energy_model")) {
    static constexpr trajopt::EnergyModel models[] = {trajopt::EnergyModel::Mechanical,
                                                      trajopt::EnergyModel::MechanicalPaper,
                                                      trajopt::EnergyModel::Electrical};
    task.energy_model = models[v->choice({"mechanical", "paper", "electrical"})];
  }

  if (auto v = map.optional("phases")) {
    readPhases(*v, map, task, out.robot_path);
  } else if (auto v = map.optional("stance_feet")) {
    const std::vector<YamlValue> items = v->list();
    for (const YamlValue& item : items) {
      const int foot = model.findFoot(item.text());
      if (foot < 0) item.fail("no foot named '" + item.text() + "' in " + out.robot_path);
      task.stance_feet.push_back(foot);
    }
    requireDistinctFeet(items, task.stance_feet);
    if (task.stance_feet.empty()) v->fail("expected at least one foot");
  } else {
    for (int f = 0; f < static_cast<int>(model.feet.size()); ++f) task.stance_feet.push_back(f);
  }
  if (auto v = map.optional("final_stance")) readFinalStance(*v, task);
  checkSequenceAt(root, task);
  if (task.stance_feet.empty()) root.fail("the robot has no foot to stand on");

  // Feet x positions: default where the robot's seed posture puts them.
  task.seed_posture = DofVector<double>::Zero(model.dof());
  const std::vector<std::string> names = model.coordinateNames();
  if (auto v = map.optional("seed_posture")) {
    for (const auto& [key, item] : v->namedEntries("a map from coordinate names to values")) {
      const auto pos = std::find(names.begin(), names.end(), key);
      if (pos == names.end())
        item.fail("no coordinate named '" + key + "' (the robot has: " + [&] {
          std::string all;
          for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
          return all;
        }() + ")");
      const int index = static_cast<int>(pos - names.begin());
      const bool angle = key != "x" && key != "z";
      task.seed_posture[index] = angle ? item.angle() : item.number("m");
    }
  }
  for (int a = 0; a < 3; ++a) {
    const int index = model.body.coordinates[a].index;
    if (index >= 0 && model.body.coordinates[a].mode == CoordinateMode::Guided)
      task.seed_posture[index] = model.body.coordinates[a].value;
  }
  // Every listed foot's value is read (and so checked), a foot out of the stance too.
  std::map<std::string, DesignValue> given_x;
  if (auto v = map.optional("feet")) {
    for (const auto& [key, item] : v->namedEntries("a map from foot names to positions")) {
      if (model.findFoot(key) < 0) item.fail("no foot named '" + key + "'");
      given_x[key] =
          parseDesignValue(item, {0.0, -trajopt::kInfinity, trajopt::kInfinity, false}, "m");
    }
  }
  for (int foot : task.stance_feet) {
    DesignValue x{0.0, -trajopt::kInfinity, trajopt::kInfinity, false};
    if (const auto it = given_x.find(model.feet[foot].name); it != given_x.end()) {
      x = it->second;
    } else {
      // Where the seed posture puts the foot.
      const auto kin = forwardKinematics(model, task.seed_posture,
                                         DofVector<double>(DofVector<double>::Zero(model.dof())));
      x.initial = pointPosition(kin, footPoint(model, foot)).x();
    }
    task.foot_x.push_back(x);
  }
  if (auto v = map.optional("duration")) task.duration = parseDesignValue(*v, task.duration, "s");
  if (task.duration.initial <= 0 || task.duration.lower <= 0)
    map.required("duration").fail("the stance duration must be positive");
  if (auto v = map.optional("initial_body_height"))
    task.initial_body_height = parseDesignValue(*v, task.initial_body_height, "m");
  if (const int iz = model.bodyIndex(BodyAxis::Z); iz >= 0 && !map.has("initial_body_height")) {
    task.initial_body_height = {task.seed_posture[iz], -trajopt::kInfinity, trajopt::kInfinity,
                                false};
  }
  // The body pitch at the first knot: held at the seed posture's unless the task frees it.
  if (const int ia = model.bodyIndex(BodyAxis::Alpha);
      ia >= 0 &&
      model.body.coordinates[static_cast<int>(BodyAxis::Alpha)].mode == CoordinateMode::Free) {
    task.initial_body_pitch = {task.seed_posture[ia], -trajopt::kInfinity, trajopt::kInfinity,
                               false};
    if (auto v = map.optional("initial_body_pitch"))
      task.initial_body_pitch = parseDesignValue(*v, task.initial_body_pitch, "rad");
  } else if (auto v = map.optional("initial_body_pitch")) {
    v->fail("the body's alpha is not a free coordinate of this robot: there is no pitch to set");
  }
  if (auto v = map.optional("guide_friction")) {
    const int iz = model.bodyIndex(BodyAxis::Z);
    if (iz < 0 || model.body.coordinates[1].mode != CoordinateMode::Free)
      v->fail("the body's z is not a free coordinate: there is no z rail to have friction");
    task.model.body.coordinates[1].friction = v->nonNegative("N");
  }
  if (auto v = map.optional("ground")) {
    const YamlMap ground = v->map({"slope", "mu", "friction_margin", "lift_off_friction_margin",
                                   "touch_down_speed", "touch_down_tangential_speed",
                                   "min_normal_force", "joint_clearance", "max_touch_down_speed"});
    if (auto s = ground.optional("slope")) {
      task.slope = s->angle();
      if (std::abs(task.slope) >= M_PI / 2) s->fail("expected a slope between -90 and 90 degrees");
    }
    if (auto m = ground.optional("mu")) task.friction_mu = m->positive();
    if (auto m = ground.optional("friction_margin")) {
      task.friction_margin = m->nonNegative();
      if (!(task.friction_margin < 1.0))
        m->fail("expected a fraction of mu in [0, 1): the plan uses mu (1 - margin)");
    }
    if (auto m = ground.optional("lift_off_friction_margin")) {
      requireSequence(task, *m, "a sequence's margin at lift-off");
      task.lift_off_friction_margin = m->nonNegative();
      if (!(task.lift_off_friction_margin < 1.0))
        m->fail("expected a fraction of mu in [0, 1): the plan uses mu (1 - margin) at lift-off");
    }
    if (auto speed = ground.optional("touch_down_speed")) {
      requireSequence(task, *speed, "a sequence's landing feet");
      task.touch_down_speed = speed->nonNegative("m/s");
    }
    if (auto speed = ground.optional("max_touch_down_speed")) {
      requireSequence(task, *speed, "a sequence's landing feet");
      task.max_touch_down_speed = speed->nonNegative("m/s");
      if (!(task.max_touch_down_speed >= task.touch_down_speed))
        speed->fail("expected m/s >= ground.touch_down_speed, the least downward speed");
    }
    if (auto speed = ground.optional("touch_down_tangential_speed")) {
      requireSequence(task, *speed, "a sequence's landing feet");
      task.touch_down_tangential_speed = speed->nonNegative("m/s");
    }
    if (auto f = ground.optional("min_normal_force")) {
      requireSequence(task, *f, "a sequence's least stance force");
      task.min_normal_force = f->nonNegative("N");
    }
    if (auto c = ground.optional("joint_clearance")) task.joint_clearance = c->nonNegative("m");
  }
  task.min_takeoff_velocity = map.numberOr("min_takeoff_velocity", 0.0, "m/s");
  if (auto v = map.optional("static_start")) task.static_start = v->choice({"false", "true"}) == 1;
  if (auto v = map.optional("continuous_torque")) {
    task.continuous_torque = v->choice({"false", "true"}) == 1;
    if (task.continuous_torque)
      requireSequence(task, *v, "the torque across a sequence's lift-offs and touch-downs");
  }
  if (auto v = map.optional("flight_boundary_clearance")) {
    task.flight_boundary_clearance = v->choice({"false", "true"}) == 1;
    requireSequence(task, *v, "a sequence's flight clearance rows");
  }
  if (auto v = map.optional("gait")) {
    const YamlMap gait =
        v->map({"desired_velocity", "min_flight_time", "min_foot_clearance", "touchdown_posture"});
    task.gait.enabled = true;
    task.gait.desired_velocity = gait.required("desired_velocity").number("m/s");
    task.gait.min_flight_time = gait.nonNegativeOr("min_flight_time", 0.0, "s");
    task.gait.min_foot_clearance = gait.nonNegativeOr("min_foot_clearance", 0.0, "m");
    task.gait.touchdown_joint_bounds.assign(model.joints.size(), {std::nan(""), std::nan("")});
    if (auto posture = gait.optional("touchdown_posture")) {
      task.gait.touchdown_joint_bounds = parseJointBounds(*posture, model);
      // A gait's posture is the reader's alone to check (checkSequence sees a sequence's).
      for (const auto& [joint, item] : posture->namedEntries("a map from joint names"))
        if (const auto [lower, upper] = item.anglePair(); !(lower <= upper))
          item.fail("expected [lower, upper] with lower <= upper");
    }
  }
  // Terrain, surfaces and landing targets (issue 21; task_terrain.cpp).
  if (auto v = map.optional("terrain")) io::readTerrain(*v, task);
  if (auto v = map.optional("phases")) io::readPhaseSurfaces(*v, task);
  if (auto v = map.optional("landing_targets")) io::readLandingTargets(*v, task);
  if (auto v = map.optional("solver")) parseSolver(*v, out.solver, out.ipopt);
  if (auto v = map.optional("starts")) out.starts = wholeNumber(*v, 1, 10000);
  if (auto v = map.optional("verification")) out.verification = parseVerification(*v, task);
  return out;
}

trajopt::JumpSolveOptions solveOptions(const TaskFile& file) {
  trajopt::JumpSolveOptions options;
  options.solver = file.solver;
  options.nlp_solver = std::make_shared<const IpoptNlpSolver>(file.ipopt);
  options.starts = file.starts;
  return options;
}

TaskFile loadTaskFile(const std::string& path) {
  const std::string directory = std::filesystem::path(path).parent_path().string();
  return parseTaskFile(io::readTextFile(path), path, directory.empty() ? "." : directory);
}

}  // namespace jumpopt
