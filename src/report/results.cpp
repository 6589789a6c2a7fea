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
  const json doc = parseJsonFile(file);
  const Reader r(file);
  r.checkFormat(doc, files::kSimulationJson);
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
  const json doc = parseJsonFile(file);
  const Reader r(file);
  r.checkFormat(doc, files::kSearchJson);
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
  if (has("solution.json")) folder.solution = files::readSolutionJson(dir / "solution.json");
  if (has("sweep.csv")) folder.sweep = files::readSweepCsv(dir / "sweep.csv");
  if (has("mujoco.csv")) folder.mujoco = loadMujocoTrajectory(dir / "mujoco.csv");
  return folder;
}

}  // namespace jumpopt::report
