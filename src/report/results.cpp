#include "jumpopt/report/results.hpp"
#include "jumpopt/io/csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jumpopt/input_error.hpp"

namespace jumpopt::report {

namespace {

using json = nlohmann::json;

std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

json parseJson(const std::filesystem::path& file) {
  try {
    return json::parse(readText(file));
  } catch (const json::parse_error& e) {
    throw InputError(file.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

/// Reads fields of one JSON document, naming the file and the field in every error.
class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& expected) const {
    throw InputError(file_.string(), field, expected);
  }
  const json& require(const json& object, const std::string& key, const std::string& field) const {
    if (!object.is_object()) fail(parentOf(field), "expected an object");
    auto it = object.find(key);
    if (it == object.end()) fail(field, "missing (expected " + std::string(expectedFor(key)) + ")");
    return *it;
  }
  /// A number; null (NaN written by the library) and an absent key read as NaN.
  double number(const json& object, const std::string& key, const std::string& field) const {
    if (!object.is_object()) return kNaN;
    auto it = object.find(key);
    if (it == object.end() || it->is_null()) return kNaN;
    if (!it->is_number()) fail(field, "expected a number or null");
    return it->get<double>();
  }
  std::string string(const json& object, const std::string& key, const std::string& field) const {
    if (!object.is_object()) return {};
    auto it = object.find(key);
    if (it == object.end() || it->is_null()) return {};
    if (!it->is_string()) fail(field, "expected a string");
    return it->get<std::string>();
  }
  std::vector<std::string> strings(const json& value, const std::string& field) const {
    if (!value.is_array()) fail(field, "expected an array of strings");
    std::vector<std::string> out;
    for (const json& item : value) {
      if (!item.is_string()) fail(field, "expected an array of strings");
      out.push_back(item.get<std::string>());
    }
    return out;
  }
  std::vector<double> numbers(const json& value, const std::string& field) const {
    if (!value.is_array()) fail(field, "expected an array of numbers");
    std::vector<double> out;
    out.reserve(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) {
      const json& item = value[i];
      if (item.is_null()) out.push_back(kNaN);
      else if (item.is_number()) out.push_back(item.get<double>());
      else fail(fmt::format("{}[{}]", field, i), "expected a number or null");
    }
    return out;
  }
  /// An object of named arrays of numbers, each of length `size`.
  std::map<std::string, std::vector<double>> series(const json& value, const std::string& field,
                                                    std::size_t size) const {
    std::map<std::string, std::vector<double>> out;
    if (value.is_null()) return out;
    if (!value.is_object()) fail(field, "expected an object of arrays of numbers");
    for (const auto& [name, array] : value.items()) {
      std::vector<double> values = numbers(array, field + "." + name);
      if (values.size() != size)
        fail(field + "." + name, fmt::format("expected {} values (one per sample), got {}", size,
                                             values.size()));
      out[name] = std::move(values);
    }
    return out;
  }
  void checkFormat(const json& doc, const std::string& format) const {
    if (!doc.is_object()) fail("", "expected a JSON object");
    const std::string got = string(doc, "format", "format");
    if (got != format) fail("format", "expected \"" + format + "\", got \"" + got + "\"");
    const double version = number(doc, "version", "version");
    if (version != 1) fail("version", "expected version 1");
  }

 private:
  static std::string parentOf(const std::string& field) {
    const auto dot = field.rfind('.');
    return dot == std::string::npos ? std::string() : field.substr(0, dot);
  }
  static const char* expectedFor(const std::string& key) {
    if (key == "history" || key == "knots" || key == "summary") return "an object";
    if (key == "coordinates" || key == "actuators") return "an array of names";
    return "a value";
  }
  std::filesystem::path file_;
};

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

/// A CSV number; an empty field or "nan" is NaN.
double csvNumber(const std::string& text, const std::filesystem::path& file, int line,
                 const std::string& column) {
  const std::string t = trim(text);
  if (t.empty() || t == "nan" || t == "NaN" || t == "null") return kNaN;
  std::size_t used = 0;
  double value = kNaN;
  try {
    value = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != t.size())
    throw InputError(file.string(), fmt::format("line {}, column {}", line, column),
                     "expected a number, got '" + t + "'");
  return value;
}

/// Column name without its unit: "p [m]" → "p".
std::string bareName(const std::string& header) {
  const auto bracket = header.find(" [");
  return trim(bracket == std::string::npos ? header : header.substr(0, bracket));
}

SearchPoint searchPoint(const Reader& r, const json& object, const std::string& field) {
  SearchPoint point;
  if (!object.is_object()) return point;
  point.p = r.number(object, "p", field + ".p");
  point.z1 = r.number(object, "z1", field + ".z1");
  point.feasible = object.value("feasible", false);
  point.h_com = r.number(object, "h_max_com", field + ".h_max_com");
  point.h_body = r.number(object, "h_max_body", field + ".h_max_body");
  point.take_off_time = r.number(object, "take_off_time", field + ".take_off_time");
  return point;
}

}  // namespace

const std::vector<double>* SimulationData::column(const std::string& name) const {
  auto it = history.find(name);
  return it == history.end() ? nullptr : &it->second;
}

std::size_t SimulationData::samples() const {
  const std::vector<double>* t = column("t");
  return t ? t->size() : 0;
}

int SimulationData::stancePhaseCount() const {
  int count = 0;
  for (const SimulationPhase& phase : phases) count += phase.kind == "stance";
  return count;
}

SimulationData loadSimulation(const std::filesystem::path& file) {
  const json doc = parseJson(file);
  const Reader r(file);
  r.checkFormat(doc, "jumpopt-simulation");
  SimulationData sim;
  sim.file = file;
  sim.robot = r.string(doc, "robot", "robot");
  sim.status = r.string(doc, "status", "status");
  sim.message = r.string(doc, "message", "message");
  sim.coordinates = r.strings(r.require(doc, "coordinates", "coordinates"), "coordinates");
  sim.actuators = r.strings(r.require(doc, "actuators", "actuators"), "actuators");
  const json& history = r.require(doc, "history", "history");
  if (!history.is_object()) r.fail("history", "expected an object of arrays");
  const json& t = r.require(history, "t", "history.t");
  sim.history = r.series(history, "history", t.is_array() ? t.size() : 0);
  for (const std::string& c : sim.coordinates)
    for (const char* prefix : {"q.", "qd."})
      if (!sim.history.count(prefix + c))
        r.fail(std::string("history.") + prefix + c, "missing (a column for every coordinate)");
  if (doc.contains("units") && doc["units"].is_object() && doc["units"].contains("history") &&
      doc["units"]["history"].is_object())
    for (const auto& [name, unit] : doc["units"]["history"].items())
      if (unit.is_string()) sim.units[name] = unit.get<std::string>();
  if (doc.contains("phases")) {
    const json& phases = doc["phases"];
    if (!phases.is_array()) r.fail("phases", "expected an array");
    for (std::size_t i = 0; i < phases.size(); ++i) {
      const std::string field = fmt::format("phases[{}]", i);
      SimulationPhase phase;
      phase.kind = r.string(phases[i], "kind", field + ".kind");
      phase.start_time = r.number(phases[i], "start_time", field + ".start_time");
      phase.end_time = r.number(phases[i], "end_time", field + ".end_time");
      if (phases[i].contains("stance_feet"))
        phase.stance_feet = r.strings(phases[i]["stance_feet"], field + ".stance_feet");
      phase.body_apex_height = r.number(phases[i], "body_apex_height", field + ".body_apex_height");
      phase.body_apex_time = r.number(phases[i], "body_apex_time", field + ".body_apex_time");
      sim.phases.push_back(phase);
    }
  }
  if (doc.contains("events") && doc["events"].is_array())
    for (std::size_t i = 0; i < doc["events"].size(); ++i) {
      const json& e = doc["events"][i];
      sim.events.push_back({r.string(e, "kind", fmt::format("events[{}].kind", i)),
                            r.number(e, "time", fmt::format("events[{}].time", i))});
    }
  if (doc.contains("take_off") && doc["take_off"].is_object()) {
    const json& take_off = doc["take_off"];
    sim.take_off_time = r.number(take_off, "time", "take_off.time");
    sim.ballistic_body_apex = r.number(take_off, "ballistic_body_apex", "take_off.ballistic_body_apex");
    sim.ballistic_com_apex = r.number(take_off, "ballistic_com_apex", "take_off.ballistic_com_apex");
  }
  if (doc.contains("apex")) {
    sim.body_apex = r.number(doc["apex"], "body", "apex.body");
    sim.com_apex = r.number(doc["apex"], "com", "apex.com");
    sim.vertical_guide_friction =
        r.number(doc["apex"], "vertical_guide_friction", "apex.vertical_guide_friction");
  }
  if (doc.contains("ground") && doc["ground"].is_object()) {
    const double mu = r.number(doc["ground"], "mu", "ground.mu");
    if (std::isfinite(mu)) sim.mu = mu;
    sim.ground_slope = r.number(doc["ground"], "slope", "ground.slope");
  }
  if (doc.contains("energy") && doc["energy"].is_object() &&
      doc["energy"].contains("motor_energy") && doc["energy"]["motor_energy"].is_object())
    for (const auto& [name, value] : doc["energy"]["motor_energy"].items())
      sim.motor_energy[name] = value.is_number() ? value.get<double>() : kNaN;
  return sim;
}

SearchData loadSearch(const std::filesystem::path& file) {
  const json doc = parseJson(file);
  const Reader r(file);
  r.checkFormat(doc, "jumpopt-search");
  SearchData out;
  out.file = file;
  out.robot = r.string(doc, "robot", "robot");
  out.metric = r.string(doc, "metric", "metric");
  if (out.metric != "com" && out.metric != "body") r.fail("metric", "expected \"com\" or \"body\"");
  const json& search = r.require(doc, "search", "search");
  out.friction = r.number(search, "friction", "search.friction");
  out.grid_seconds = r.number(search, "grid_seconds", "search.grid_seconds");
  out.refine_seconds = r.number(search, "refine_seconds", "search.refine_seconds");
  out.feasible = static_cast<int>(r.number(search, "feasible", "search.feasible"));
  out.best = searchPoint(r, search.value("best", json()), "search.best");
  out.refined = searchPoint(r, search.value("refined", json()), "search.refined");
  std::string csv_name = r.string(search, "csv", "search.csv");
  if (csv_name.empty()) csv_name = "search.csv";
  const std::filesystem::path csv = file.parent_path() / csv_name;
  std::ifstream in(csv);
  if (!in) throw InputError(csv.string(), "", "cannot open the grid of " + file.string());
  std::string line;
  int line_number = 0;
  std::map<std::string, std::size_t> index;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = io::splitCsvLine(line);
    if (index.empty()) {
      for (std::size_t c = 0; c < fields.size(); ++c) index[bareName(fields[c])] = c;
      for (const char* name : {"p", "z1", "feasible", "h_max_com", "h_max_body", "T"})
        if (!index.count(name))
          throw InputError(csv.string(), "line 1", std::string("expected a column '") + name + "'");
      continue;
    }
    auto get = [&](const char* name) {
      const std::size_t c = index[name];
      if (c >= fields.size())
        throw InputError(csv.string(), fmt::format("line {}", line_number),
                         fmt::format("expected {} fields, got {}", index.size(), fields.size()));
      return csvNumber(fields[c], csv, line_number, name);
    };
    SearchPoint point;
    point.p = get("p");
    point.z1 = get("z1");
    point.feasible = get("feasible") == 1.0;
    point.h_com = get("h_max_com");
    point.h_body = get("h_max_body");
    point.take_off_time = get("T");
    out.points.push_back(point);
  }
  if (out.points.empty()) throw InputError(csv.string(), "", "no grid points");
  return out;
}

SolutionData loadSolution(const std::filesystem::path& file) {
  const json doc = parseJson(file);
  const Reader r(file);
  r.checkFormat(doc, "jumpopt-solution");
  SolutionData s;
  s.file = file;
  s.robot = r.string(doc, "robot", "robot");
  const json& summary = r.require(doc, "summary", "summary");
  s.status = r.string(summary, "status", "summary.status");
  s.message = r.string(summary, "message", "summary.message");
  s.objective_name = r.string(summary, "objective_name", "summary.objective_name");
  const double iterations = r.number(summary, "iterations", "summary.iterations");
  s.iterations = std::isfinite(iterations) ? static_cast<int>(iterations) : -1;
  s.solve_time_s = r.number(summary, "solve_time_s", "summary.solve_time_s");
  s.objective = r.number(summary, "objective", "summary.objective");
  s.h_max_predicted = r.number(summary, "h_max_predicted", "summary.h_max_predicted");
  s.h_max_simulated = r.number(summary, "h_max_simulated", "summary.h_max_simulated");
  s.p = r.number(summary, "p", "summary.p");
  s.z1 = r.number(summary, "z1", "summary.z1");
  s.T = r.number(summary, "T", "summary.T");
  s.energy = r.number(summary, "energy_J", "summary.energy_J");
  if (doc.contains("gait") && doc["gait"].is_object())
    s.gait_flight_time = r.number(doc["gait"], "flight_time_s", "gait.flight_time_s");
  s.coordinates = r.strings(r.require(doc, "coordinates", "coordinates"), "coordinates");
  s.actuators = r.strings(r.require(doc, "actuators", "actuators"), "actuators");
  if (doc.contains("constraint_rows"))
    s.constraint_rows = r.strings(doc["constraint_rows"], "constraint_rows");
  const json& knots = r.require(doc, "knots", "knots");
  s.t = r.numbers(r.require(knots, "t", "knots.t"), "knots.t");
  const std::size_t n = s.t.size();
  s.q = r.series(knots.value("q", json()), "knots.q", n);
  s.qd = r.series(knots.value("qd", json()), "knots.qd", n);
  s.tau = r.series(knots.value("tau", json()), "knots.tau", n);
  s.force = r.series(knots.value("force", json()), "knots.force", n);
  for (const std::string& c : s.coordinates)
    if (!s.q.count(c)) r.fail("knots.q." + c, "missing (one array per coordinate)");
  if (doc.contains("tau_polynomial") && doc["tau_polynomial"].is_object()) {
    const json& coefficients =
        r.require(doc["tau_polynomial"], "coefficients", "tau_polynomial.coefficients");
    if (!coefficients.is_object())
      r.fail("tau_polynomial.coefficients", "expected an object of arrays");
    for (const auto& [name, array] : coefficients.items())
      s.tau_coefficients[name] = r.numbers(array, "tau_polynomial.coefficients." + name);
  }
  if (doc.contains("motors") && doc["motors"].is_object())
    for (const auto& [name, motor] : doc["motors"].items()) {
      const std::string field = "motors." + name;
      SolutionData::MotorLimits limits{r.number(motor, "tau_peak", field + ".tau_peak"),
                                       r.number(motor, "omega_c", field + ".omega_c"),
                                       r.number(motor, "omega_max", field + ".omega_max")};
      if (!(limits.tau_peak > 0 && limits.omega_c >= 0 && limits.omega_max > limits.omega_c))
        r.fail(field, "expected tau_peak > 0 and 0 <= omega_c < omega_max");
      // Absent in files written before the motors' braking was modelled: the default.
      if (const std::string braking = r.string(motor, "braking", field + ".braking"); !braking.empty()) {
        if (braking == motorBrakingName(MotorBraking::Mirrored)) limits.braking = MotorBraking::Mirrored;
        else if (braking != motorBrakingName(MotorBraking::CurrentLimit))
          r.fail(field + ".braking", "expected current_limit or mirrored, got '" + braking + "'");
      }
      s.motors[name] = limits;
    }
  if (const std::string envelope = r.string(doc, "motor_envelope", "motor_envelope"); !envelope.empty()) {
    if (envelope != "paper" && envelope != "robot")
      r.fail("motor_envelope", "expected paper or robot, got '" + envelope + "'");
    s.robot_motor_envelope = envelope == "robot";
  }
  return s;
}

SweepData loadSweep(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot open the file");
  SweepData sweep;
  sweep.file = file;
  std::string line;
  int line_number = 0;
  std::map<std::string, std::size_t> index;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string text = trim(line);
    if (text.empty()) continue;
    if (text[0] == '#') {
      const auto colon = text.find(':');
      if (colon != std::string::npos && trim(text.substr(1, colon - 1)) == "parameter")
        sweep.parameter = trim(text.substr(colon + 1));
      continue;
    }
    const std::vector<std::string> fields = io::splitCsvLine(text);
    if (index.empty()) {
      for (std::size_t c = 0; c < fields.size(); ++c) index[bareName(fields[c])] = c;
      for (const char* name : {"value", "status", "energy", "eta"})
        if (!index.count(name))
          throw InputError(file.string(), fmt::format("line {}", line_number),
                           std::string("expected a header with a column '") + name +
                               "' (value,status,objective,energy,eta,T,iterations,time_s,"
                               "simulated_apex)");
      continue;
    }
    auto field = [&](const char* name) -> std::string {
      auto it = index.find(name);
      if (it == index.end()) return {};
      if (it->second >= fields.size())
        throw InputError(file.string(), fmt::format("line {}", line_number),
                         fmt::format("expected {} fields, got {}", index.size(), fields.size()));
      return fields[it->second];
    };
    auto num = [&](const char* name) { return csvNumber(field(name), file, line_number, name); };
    SweepData::Row row;
    row.value = num("value");
    if (!std::isfinite(row.value))
      throw InputError(file.string(), fmt::format("line {}, column value", line_number),
                       "expected a finite parameter value");
    row.status = trim(field("status"));
    row.objective = num("objective");
    row.energy = num("energy");
    row.eta = num("eta");
    row.T = num("T");
    const double iterations = num("iterations");
    row.iterations = std::isfinite(iterations) ? static_cast<int>(iterations) : -1;
    row.time_s = num("time_s");
    row.simulated_apex = num("simulated_apex");
    sweep.rows.push_back(row);
  }
  if (index.empty()) throw InputError(file.string(), "", "expected a header line and rows");
  if (sweep.parameter.empty()) sweep.parameter = "value";
  return sweep;
}

MujocoTrajectory loadMujocoTrajectory(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot open the file");
  MujocoTrajectory columns;
  std::vector<std::string> names;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (trim(line).empty()) continue;
    const std::vector<std::string> fields = io::splitCsvLine(line);
    if (names.empty()) {
      for (const std::string& header : fields) names.push_back(bareName(header));
      if (names.front() != "t")
        throw InputError(file.string(), "line 1", "expected a header starting with 't [s]'");
      continue;
    }
    if (fields.size() != names.size())
      throw InputError(file.string(), fmt::format("line {}", line_number),
                       fmt::format("expected {} fields, got {}", names.size(), fields.size()));
    for (std::size_t c = 0; c < fields.size(); ++c)
      columns[names[c]].push_back(csvNumber(fields[c], file, line_number, names[c]));
  }
  if (names.empty()) throw InputError(file.string(), "", "expected a header line and rows");
  return columns;
}

ResultFolder loadResultFolder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir.string(), "", "not a directory (expected a result folder)");
  ResultFolder folder;
  folder.dir = dir;
  auto has = [&](const char* name) { return std::filesystem::is_regular_file(dir / name, ec); };
  if (has("simulation.json")) folder.simulation = loadSimulation(dir / "simulation.json");
  if (has("search.json")) folder.search = loadSearch(dir / "search.json");
  if (has("solution.json")) folder.solution = loadSolution(dir / "solution.json");
  if (has("sweep.csv")) folder.sweep = loadSweep(dir / "sweep.csv");
  if (has("mujoco.csv")) folder.mujoco = loadMujocoTrajectory(dir / "mujoco.csv");
  return folder;
}

}  // namespace jumpopt::report
