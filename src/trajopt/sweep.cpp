#include "jumpopt/trajopt/sweep.hpp"
#include "jumpopt/io/csv.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::trajopt {

namespace {

constexpr double kPi = 3.14159265358979323846;

double number(const std::string& text, const std::string& field, const std::string& what) {
  return io::requireFiniteNumber(text, field, what);
}

/// Shortest text that reads back as the same double; "nan" for NaN.
InputError badValue(const std::string& name, const std::string& message) {
  return InputError("--vary", name, message);
}

int wholeNumber(const std::string& name, double value, int lowest, int highest) {
  if (value != std::floor(value) || value < lowest || value > highest)
    throw badValue(name, fmt::format("expected a whole number from {} to {}, got {}", lowest,
                                     highest, value));
  return static_cast<int>(value);
}

void requirePositive(const std::string& name, double value, const char* unit) {
  if (!(value > 0))
    throw badValue(name, fmt::format("expected a positive value [{}], got {}", unit, value));
}

std::string validNames(const TaskFile& file) {
  std::string all;
  for (const auto& n : sweepParameterNames(file)) all += (all.empty() ? "" : ", ") + n;
  return all;
}

}  // namespace

std::vector<int> SweepSpec::shardPoints() const {
  std::vector<int> out;
  for (int k = 0; k < static_cast<int>(values.size()); ++k)
    if (k % shard_count == shard_index - 1) out.push_back(k);
  return out;
}

std::vector<double> sweepGrid(double start, double stop, double step, const std::string& what) {
  if (!std::isfinite(start) || !std::isfinite(stop) || !std::isfinite(step))
    throw InputError(what, "", "expected finite START:STOP:STEP");
  if (start == stop) return {start};
  if (step == 0.0) throw InputError(what, "", "the step is zero");
  const double intervals = (stop - start) / step;
  if (intervals < 0)
    throw InputError(what, "",
                     fmt::format("the step {} points away from STOP ({} to {})", step, start,
                                 stop));
  // STOP is on the grid when it is within 1e-9 of a step of a grid point: 0.30:1.05:0.025 is 30
  // intervals whatever the rounding of 0.025 (it computes as 29.999999999999996).
  const double rounded = std::round(intervals);
  const bool on_grid = std::abs(intervals - rounded) <= 1e-9 * std::max(1.0, rounded);
  const double count = (on_grid ? rounded : std::floor(intervals)) + 1;
  if (count > 100000) throw InputError(what, "", fmt::format("{} values: more than 100000", count));
  std::vector<double> values;
  // START + k STEP rounded to 12 significant digits: 0 + 3 × 0.2 is 0.6, not 0.6000000000000001
  // (the values name the point folders and must read back equal from sweep.csv).
  for (int k = 0; k < static_cast<int>(count); ++k)
    values.push_back(std::stod(fmt::format("{:.12g}", start + k * step)));
  if (on_grid) values.back() = stop;
  return values;
}

SweepSpec parseSweepSpec(const std::string& vary) {
  const auto eq = vary.find('=');
  if (eq == std::string::npos || io::trim(vary.substr(0, eq)).empty())
    throw InputError("--vary", "",
                     "expected NAME=START:STOP:STEP or NAME=V1,V2,..., got '" + vary + "'");
  SweepSpec spec;
  spec.parameter = io::trim(vary.substr(0, eq));
  const std::string range = vary.substr(eq + 1);
  if (range.find(':') != std::string::npos) {
    const io::RangeText r = io::parseRangeText(range, "--vary", spec.parameter);
    spec.values = sweepGrid(r.start, r.stop, r.step, "--vary");
  } else {
    for (const auto& part : io::split(range, ','))
      spec.values.push_back(number(part, "--vary", "a value"));
  }
  return spec;
}

void parseShard(const std::string& text, SweepSpec& spec) {
  const auto parts = io::split(text, '/');
  const auto fail = [&]() {
    return InputError("--shard", "",
                      "expected i/n with 1 <= i <= n (shards count from 1), got '" + text + "'");
  };
  if (parts.size() != 2) throw fail();
  double i = 0, n = 0;
  try {
    i = number(parts[0], "--shard", "i");
    n = number(parts[1], "--shard", "n");
  } catch (const InputError&) {
    throw fail();
  }
  if (i != std::floor(i) || n != std::floor(n) || n < 1 || i < 1 || i > n || n > 100000)
    throw fail();
  spec.shard_index = static_cast<int>(i);
  spec.shard_count = static_cast<int>(n);
}

std::vector<std::string> sweepParameterNames(const TaskFile& file) {
  const Model& model = file.task.model;
  std::vector<std::string> names = {"goal_height [m]", "guide_friction [N]",
                                    "slope [deg]",     "mu [-]",
                                    "gravity [m/s^2]", "min_takeoff_velocity [m/s]"};
  if (model.actuatorCount() > 0) names.push_back("gear_ratio [-]");
  for (int j : model.actuatedJoints())
    names.push_back("gear_ratio." + model.joints[j].name + " [-]");
  for (const auto& joint : model.joints) names.push_back("link_length." + joint.link.name + " [m]");
  names.push_back("body_mass [kg]");
  for (const auto& joint : model.joints) names.push_back("link_mass." + joint.link.name + " [kg]");
  names.push_back("knots [-]");
  names.push_back("order [-]");
  if (file.task.stance_feet.size() == 1) names.push_back("p [m]");
  for (int f : file.task.stance_feet) names.push_back("foot_x." + model.feet[f].name + " [m]");
  if (model.bodyIndex(BodyAxis::Z) >= 0) names.push_back("z1 [m]");
  names.push_back("duration [s]");
  names.push_back("torque_regularization [-]");
  return names;
}

void checkSweepParameter(const TaskFile& file, const std::string& name) {
  for (const auto& entry : sweepParameterNames(file))
    if (entry.substr(0, entry.rfind(" [")) == name) return;  // "NAME [unit]": NAME may hold spaces
  throw badValue(name, "unknown parameter; valid ones for this task: " + validNames(file));
}

void applySweepParameter(TaskFile& file, const std::string& name, double value) {
  JumpTask& task = file.task;
  Model& model = task.model;
  if (!std::isfinite(value)) throw badValue(name, "expected a finite value");
  const auto dot = name.find('.');
  const std::string head = name.substr(0, dot);
  const std::string tail = dot == std::string::npos ? std::string() : name.substr(dot + 1);
  const auto unknown = [&]() {
    return badValue(name, "unknown parameter; valid ones for this task: " + validNames(file));
  };
  const auto hold = [&](DesignValue& v) {
    v.initial = value;
    v.free = false;
    v.lower = std::min(v.lower, value);
    v.upper = std::max(v.upper, value);
  };
  const auto linkJoint = [&]() -> Joint<double>& {
    for (auto& joint : model.joints)
      if (joint.link.name == tail) return joint;
    throw unknown();
  };

  if (name == "goal_height") {
    task.goal_height = value;
  } else if (name == "guide_friction") {
    if (model.bodyIndex(BodyAxis::Z) < 0 || model.body.coordinates[1].mode != CoordinateMode::Free)
      throw badValue(name,
                     "the body's z is not a free coordinate: there is no z rail to have friction");
    if (value < 0) throw badValue(name, fmt::format("expected d_f >= 0 [N], got {}", value));
    model.body.coordinates[1].friction = value;
  } else if (name == "slope") {
    if (!(std::abs(value) < 90))
      throw badValue(name,
                     fmt::format("expected a slope in degrees between -90 and 90, got {}", value));
    task.slope = value * kPi / 180.0;
  } else if (name == "mu") {
    requirePositive(name, value, "-");
    task.friction_mu = value;
  } else if (name == "gravity") {
    requirePositive(name, value, "m/s^2");
    model.gravity = value;
  } else if (name == "min_takeoff_velocity") {
    task.min_takeoff_velocity = value;
  } else if (head == "gear_ratio") {
    requirePositive(name, value, "-");
    bool found = false;
    for (int j : model.actuatedJoints())
      if (tail.empty() || model.joints[j].name == tail) {
        model.joints[j].motor->gear_ratio = value;
        found = true;
      }
    if (!found) throw unknown();
  } else if (head == "link_length" && !tail.empty()) {
    requirePositive(name, value, "m");
    Joint<double>& joint = linkJoint();
    if (!(joint.link.length > 0)) throw badValue(name, "the link has no length to scale");
    const double s = value / joint.link.length;
    const int frame = model.findFrame(tail);
    joint.link.length = value;
    joint.link.com *= s;
    joint.link.inertia *= s * s;
    for (auto& child : model.joints)
      if (child.parent_frame == frame) child.position *= s;
    for (auto& foot : model.feet)
      if (foot.frame == frame) foot.position *= s;
  } else if (name == "body_mass") {
    requirePositive(name, value, "kg");
    if (model.body.mass > 0) model.body.inertia *= value / model.body.mass;
    model.body.mass = value;
  } else if (head == "link_mass" && !tail.empty()) {
    requirePositive(name, value, "kg");
    Joint<double>& joint = linkJoint();
    if (joint.link.mass > 0) joint.link.inertia *= value / joint.link.mass;
    joint.link.mass = value;
  } else if (name == "knots") {
    task.knots = wholeNumber(name, value, 2, 2000);
  } else if (name == "order") {
    task.order = wholeNumber(name, value, 0, 2000);
  } else if (name == "p" && task.stance_feet.size() == 1) {
    hold(task.foot_x[0]);
  } else if (head == "foot_x" && !tail.empty()) {
    bool found = false;
    for (std::size_t s = 0; s < task.stance_feet.size(); ++s)
      if (model.feet[task.stance_feet[s]].name == tail) {
        hold(task.foot_x[s]);
        found = true;
      }
    if (!found) throw unknown();
  } else if (name == "z1" && model.bodyIndex(BodyAxis::Z) >= 0) {
    hold(task.initial_body_height);
  } else if (name == "duration") {
    requirePositive(name, value, "s");
    hold(task.duration);
  } else if (name == "torque_regularization") {
    if (value < 0) throw badValue(name, fmt::format("expected a value >= 0, got {}", value));
    task.torque_regularization = value;
  } else {
    throw unknown();
  }
}

const char* toString(SweepStart start) {
  switch (start) {
    case SweepStart::Cold:
      return "cold";
    case SweepStart::Warm:
      return "warm";
    case SweepStart::ColdFallback:
      return "cold-fallback";
  }
  return "cold";
}

double solutionEnergy(const JumpSolution& solution) { return solution.trajectory.energy; }
double simulatedEnergy(const JumpSolution& solution) {
  return solution.verification.ran ? solution.verification.simulated_energy : kSweepNaN;
}

double costOfTransport(const JumpTask& task, const JumpTrajectory& trajectory, double energy) {
  const int iz = task.model.bodyIndex(BodyAxis::Z);
  if (iz < 0 || !std::isfinite(energy) || trajectory.q.cols() == 0) return kSweepNaN;
  const double h = task.goal_height ? *task.goal_height : predictedApex(task, trajectory);
  const double z1 = trajectory.q(iz, 0);
  return energy / (task.model.totalMass() * task.model.gravity * (h - z1));
}

SweepWarmStart warmStartFrom(const JumpSolution& solution) {
  SweepWarmStart warm;
  warm.trajectory = solution.trajectory;
  if (solution.result.x.size() > 0 && solution.result.lambda.size() > 0) {
    warm.lambda = solution.result.lambda;
    warm.z_lower = solution.result.z_lower;
    warm.z_upper = solution.result.z_upper;
  }
  return warm;
}

std::string multipliersText(const SweepWarmStart& warm) {
  std::string out =
      "# jumpopt sweep warm-start multipliers (IPOPT convention, see solve/result.hpp)\n";
  const auto line = [&](const char* name, const Eigen::VectorXd& v) {
    out += fmt::format("{} {}", name, v.size());
    for (Eigen::Index i = 0; i < v.size(); ++i) out += " " + fmt::format("{}", v[i]);
    out += "\n";
  };
  line("lambda", warm.lambda);
  line("z_lower", warm.z_lower);
  line("z_upper", warm.z_upper);
  return out;
}

void parseMultipliers(const std::string& text, const std::string& file_label,
                      SweepWarmStart& warm) {
  std::istringstream in(text);
  std::string line;
  std::map<std::string, Eigen::VectorXd> found;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string name;
    long long size = -1;
    words >> name >> size;
    if (size < 0 || size > 100000000)
      throw InputError(file_label, name, "expected NAME SIZE VALUES...");
    Eigen::VectorXd v(size);
    for (long long i = 0; i < size; ++i) {
      std::string word;
      words >> word;
      v[i] = number(word, file_label, name + " entry");
    }
    found[name] = v;
  }
  for (const char* name : {"lambda", "z_lower", "z_upper"})
    if (!found.count(name)) throw InputError(file_label, name, "missing");
  warm.lambda = found["lambda"];
  warm.z_lower = found["z_lower"];
  warm.z_upper = found["z_upper"];
}

SweepPointResult solveSweepPoint(const TaskFile& base, const std::string& parameter, int index,
                                 double value, const SweepWarmStart* warm,
                                 const SweepPointOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  SweepPointResult out;
  SweepRow& row = out.row;
  row.index = index;
  row.value = value;
  const auto elapsed = [&]() {
    return std::chrono::duration<double>(Clock::now() - started).count();
  };
  TaskFile file = base;
  try {
    applySweepParameter(file, parameter, value);
  } catch (const InputError& e) {
    row.status = "invalid";
    row.message = e.what();
    row.start = toString(SweepStart::Cold);
    row.time_s = elapsed();
    return out;
  }
  JumpSolveOptions solve = solveOptions(file);
  if (options.solver) solve.solver = *options.solver;
  if (options.nlp_solver) solve.nlp_solver = options.nlp_solver;
  if (options.starts) solve.starts = *options.starts;
  solve.threads = 1;
  solve.verify = options.verify;
  std::string warm_note;
  int iterations = 0;
  try {
    SweepStart start = SweepStart::Cold;
    std::optional<JumpSolution> solution;
    if (warm) {
      solve.warm_start = warm->trajectory;
      const bool same_size = parameter != "knots" && parameter != "order";
      // Multistart: the perturbed starts are not near the neighbour's optimum.
      if (options.multipliers && same_size && warm->hasMultipliers() && solve.starts == 1) {
        solve.solver.warm_start = true;
        solve.solver.warm_start_lambda = warm->lambda;
        solve.solver.warm_start_z_lower = warm->z_lower;
        solve.solver.warm_start_z_upper = warm->z_upper;
      }
      solution = solveJump(file.task, solve);
      iterations += solution->result.iterations;
      start = SweepStart::Warm;
      // A warm start the simulation contradicts (a neighbour's crouch that puts the body on
      // the ground) is retried cold too.
      if (!solution->success() || solution->verification.contradicted()) {
        warm_note =
            solution->success()
                ? fmt::format("warm start contradicted ({}); ", solution->verification.reason)
                : fmt::format("warm start failed ({}: {}); ", toString(solution->result.status),
                              solution->result.message);
        solve.warm_start.reset();
        solve.solver = options.solver ? *options.solver : file.solver;
        solution = solveJump(file.task, solve);
        iterations += solution->result.iterations;
        start = SweepStart::ColdFallback;
      }
    } else {
      solution = solveJump(file.task, solve);
      iterations += solution->result.iterations;
    }
    const JumpSolution& s = *solution;
    row.start = toString(start);
    // A plan the simulation contradicts is not a solved point: it is neither counted nor used
    // as the next point's warm start (a resume or --retry-failed solves it again).
    const bool contradicted = s.success() && s.verification.contradicted();
    row.status = contradicted  ? std::string(toString(VerificationStatus::Contradicted))
                 : s.success() ? "solved"
                               : std::string(jumpopt::toString(s.result.status));
    row.message = contradicted  ? warm_note + s.verification.reason
                  : s.success() ? warm_note
                                : warm_note + s.result.message;
    row.objective = s.result.objective;
    row.energy = solutionEnergy(s);
    row.eta = costOfTransport(file.task, s.trajectory, row.energy);
    row.T = s.trajectory.duration;
    row.iterations = iterations;
    row.predicted_apex = predictedApex(file.task, s.trajectory);
    if (s.verification.ran) row.simulated_apex = s.verification.simulated_apex;
    row.simulated_energy = simulatedEnergy(s);
    out.solution = std::move(solution);
  } catch (const InputError& e) {
    row.status = "invalid";
    row.message = warm_note + e.what();
    row.start = toString(warm ? SweepStart::Warm : SweepStart::Cold);
  } catch (const std::exception& e) {
    row.status = std::string(jumpopt::toString(SolveStatus::InternalError));
    row.message = warm_note + e.what();
    row.start = toString(warm ? SweepStart::Warm : SweepStart::Cold);
  }
  row.time_s = elapsed();
  out.file = std::move(file);
  return out;
}

SweepTable mergeSweepTables(const std::vector<SweepTable>& tables,
                            const std::vector<std::string>& labels) {
  if (tables.empty()) throw InputError("merge", "", "nothing to merge");
  SweepTable out;
  out.parameter = tables[0].parameter;
  out.task_fingerprint = tables[0].task_fingerprint;
  out.points = tables[0].points;
  std::map<int, std::pair<SweepRow, std::string>> rows;
  for (std::size_t t = 0; t < tables.size(); ++t) {
    const std::string label = t < labels.size() ? labels[t] : fmt::format("table {}", t + 1);
    if (tables[t].parameter != out.parameter)
      throw InputError(label, "parameter",
                       fmt::format("sweeps '{}', but {} sweeps '{}'", tables[t].parameter,
                                   t < labels.size() ? labels[0] : "the first", out.parameter));
    if (tables[t].task_fingerprint != out.task_fingerprint)
      throw InputError(
          label, "task",
          fmt::format("a different task ({} against {} in {}): not shards of one sweep",
                      tables[t].task_fingerprint, out.task_fingerprint,
                      labels.empty() ? "the first" : labels[0]));
    if (tables[t].points != out.points)
      throw InputError(label, "points",
                       fmt::format("{} points, but the first has {}", tables[t].points,
                                   out.points));
    for (const SweepRow& r : tables[t].rows) {
      auto it = rows.find(r.index);
      if (it == rows.end()) {
        rows.emplace(r.index, std::make_pair(r, label));
        continue;
      }
      const SweepRow& seen = it->second.first;
      if (seen.value != r.value || seen.status != r.status)
        throw InputError(label, fmt::format("point {}", r.index),
                         fmt::format("conflicts with {}: {} = {} ({}) against {} ({})",
                                     it->second.second, out.parameter, r.value, r.status,
                                     seen.value, seen.status));
    }
  }
  for (auto& [index, entry] : rows) out.rows.push_back(entry.first);
  return out;
}

std::string fingerprint(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace jumpopt::trajopt
