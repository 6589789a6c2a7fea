#include "jumpopt/report/results.hpp"
#include "jumpopt/io/csv.hpp"
#include "jumpopt/io/text.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jumpopt/input_error.hpp"
#include "../files/json_reader.hpp"

namespace jumpopt::report {

namespace {

using files::detail::json;
using files::detail::Reader;
using files::detail::parseJsonFile;

using io::trim;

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

}  // namespace

SolutionData loadSolution(const std::filesystem::path& file) {
  const json doc = parseJsonFile(file);
  const Reader r(file);
  r.checkFormat(doc, files::kSolutionJson);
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
  return folder;
}

}  // namespace jumpopt::report
