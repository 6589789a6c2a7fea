#include "jumpopt/files/simulation_files.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "csv_fields.hpp"
#include "json_reader.hpp"
#include "jumpopt/files/csv_table.hpp"
#include "jumpopt/files/format.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/csv.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::files {

namespace {

using json = nlohmann::ordered_json;

/// A number, or null for NaN and infinities (JSON has neither).
json number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

std::string velocityUnit(const std::string& unit) { return unit + "/s"; }

/// The guided body coordinates, in the order of Sample::guide_forces.
std::vector<int> guidedAxes(const Model& model) {
  std::vector<int> axes;
  for (int a = 0; a < 3; ++a)
    if (model.body.coordinates[a].mode == CoordinateMode::Guided) axes.push_back(a);
  return axes;
}

std::vector<int> railFeet(const Model& model) {
  std::vector<int> feet;
  for (int f = 0; f < static_cast<int>(model.feet.size()); ++f)
    if (model.feet[f].rail) feet.push_back(f);
  return feet;
}

std::vector<std::string> actuatorNames(const Model& model) {
  std::vector<std::string> names;
  for (int j : model.actuatedJoints()) names.push_back(model.joints[j].name);
  return names;
}

/// One history row, in the order of historyColumns().
std::vector<double> row(const sim::Sample& s) {
  std::vector<double> values;
  values.push_back(s.time);
  values.push_back(s.phase);
  for (int i = 0; i < s.q.size(); ++i) values.push_back(s.q[i]);
  for (int i = 0; i < s.qd.size(); ++i) values.push_back(s.qd[i]);
  for (int i = 0; i < s.tau.size(); ++i) values.push_back(s.tau[i]);
  for (int i = 0; i < s.foot_forces.size(); ++i) values.push_back(s.foot_forces[i]);
  for (int i = 0; i < s.guide_forces.size(); ++i) values.push_back(s.guide_forces[i]);
  values.push_back(s.kinetic_energy);
  values.push_back(s.potential_energy);
  values.push_back(s.kinetic_energy + s.potential_energy);
  return values;
}

json stateJson(const Model& model, const sim::State& state) {
  const std::vector<std::string> names = model.coordinateNames();
  json q = json::object();
  json qd = json::object();
  for (int i = 0; i < state.q.size(); ++i) {
    q[names[i]] = number(state.q[i]);
    qd[names[i]] = number(state.qd[i]);
  }
  const FrameKinematics<double> kin = forwardKinematics(model, state.q, state.qd);
  const Vec2<double> com = comPosition(model, kin);
  const Vec2<double> com_velocity = comVelocity(model, kin);
  return {{"q", q},
          {"qd", qd},
          {"com", {{"x", number(com.x())}, {"z", number(com.y())}}},
          {"com_velocity", {{"x", number(com_velocity.x())}, {"z", number(com_velocity.y())}}}};
}

json perActuator(const Model& model, const Eigen::VectorXd& values) {
  json out = json::object();
  const std::vector<std::string> names = actuatorNames(model);
  for (int k = 0; k < values.size() && k < static_cast<int>(names.size()); ++k)
    out[names[k]] = number(values[k]);
  return out;
}

}  // namespace

std::string coordinateUnit(const Model& model, int index) {
  if (index == model.bodyIndex(BodyAxis::X) || index == model.bodyIndex(BodyAxis::Z)) return "m";
  return "rad";
}

std::vector<Column> historyColumns(const Model& model) {
  std::vector<Column> columns = {{"t", "s"}, {"phase", ""}};
  const std::vector<std::string> names = model.coordinateNames();
  for (int i = 0; i < model.dof(); ++i)
    columns.push_back({"q." + names[i], coordinateUnit(model, i)});
  for (int i = 0; i < model.dof(); ++i)
    columns.push_back({"qd." + names[i], velocityUnit(coordinateUnit(model, i))});
  for (const std::string& name : actuatorNames(model)) columns.push_back({"tau." + name, "N m"});
  for (const auto& foot : model.feet) {
    columns.push_back({foot.name + ".fx", "N"});
    columns.push_back({foot.name + ".fz", "N"});
  }
  for (int a : guidedAxes(model))
    columns.push_back({std::string("guide.body.") + kBodyAxisNames[a],
                       a == static_cast<int>(BodyAxis::Alpha) ? "N m" : "N"});
  for (int f : railFeet(model))
    columns.push_back({"guide." + model.feet[f].name + ".rail." +
                           kBodyAxisNames[static_cast<int>(model.feet[f].rail->held)],
                       "N"});
  columns.push_back({"kinetic", "J"});
  columns.push_back({"potential", "J"});
  columns.push_back({"total", "J"});
  return columns;
}

const sim::PhaseSummary* takeOffPhase(const sim::SimulationResult& result) {
  for (const sim::Event& event : result.events) {
    if (event.kind != sim::EventKind::TakeOff) continue;
    for (const sim::PhaseSummary& phase : result.phases)
      if (phase.kind == sim::PhaseKind::Stance && phase.end_time == event.time) return &phase;
    return nullptr;
  }
  return nullptr;
}

std::string simulationCsv(const Model& model, const sim::SimulationResult& result) {
  const std::vector<Column> columns = historyColumns(model);
  std::string out = csvFormatLine(kSimulationCsv);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) out += ',';
    out += columnHeader(columns[c].name, columns[c].unit);
  }
  out += '\n';
  for (const sim::Sample& sample : result.history) {
    const std::vector<double> values = row(sample);
    for (std::size_t c = 0; c < values.size(); ++c) {
      if (c) out += ',';
      if (c == 1)
        out += fmt::format("{}", sample.phase);
      else
        out += fmt::format("{}", values[c]);  // shortest round-trip form
    }
    out += '\n';
  }
  return out;
}

std::string simulationJson(const Model& model, const sim::SimulationResult& result) {
  const std::vector<Column> columns = historyColumns(model);
  json units = {{"time", "s"},
                {"length", "m"},
                {"angle", "rad"},
                {"velocity", "m/s"},
                {"angular_velocity", "rad/s"},
                {"force", "N"},
                {"torque", "N m"},
                {"energy", "J"},
                {"work", "J"},
                {"height", "m"}};
  json history_units = json::object();
  for (const Column& c : columns) history_units[c.name] = c.unit;
  units["history"] = history_units;

  json phases = json::array();
  Eigen::VectorXd motor_energy = Eigen::VectorXd::Zero(model.actuatorCount());
  Eigen::VectorXd motor_net = Eigen::VectorXd::Zero(model.actuatorCount());
  double friction_work = 0.0;
  for (const sim::PhaseSummary& phase : result.phases) {
    json feet = json::array();
    for (int f : phase.stance_feet) feet.push_back(model.feet[f].name);
    phases.push_back({{"kind", phase.kind == sim::PhaseKind::Stance ? "stance" : "flight"},
                      {"stance_feet", feet},
                      {"start_time", number(phase.start_time)},
                      {"end_time", number(phase.end_time)},
                      {"duration", number(phase.duration())},
                      {"start", stateJson(model, phase.start)},
                      {"end", stateJson(model, phase.end)},
                      {"body_apex_height", number(phase.body_apex_height)},
                      {"body_apex_time", number(phase.body_apex_time)},
                      {"com_apex_height", number(phase.com_apex_height)},
                      {"motor_energy", perActuator(model, phase.motor_energy)},
                      {"motor_net_work", perActuator(model, phase.motor_net_work)},
                      {"friction_work", number(phase.friction_work)}});
    if (phase.motor_energy.size() == motor_energy.size()) motor_energy += phase.motor_energy;
    if (phase.motor_net_work.size() == motor_net.size()) motor_net += phase.motor_net_work;
    friction_work += phase.friction_work;
  }

  json take_off = nullptr;
  double ballistic_body = std::nan("");
  double ballistic_com = std::nan("");
  if (const sim::PhaseSummary* stance = takeOffPhase(result)) {
    ballistic_body = sim::ballisticBodyApex(model, stance->end);
    ballistic_com = sim::ballisticComApex(model, stance->end);
    take_off = {{"time", number(stance->end_time)},
                {"stance_duration", number(stance->duration())},
                {"state", stateJson(model, stance->end)},
                {"ballistic_body_apex", number(ballistic_body)},
                {"ballistic_com_apex", number(ballistic_com)}};
  }

  json events = json::array();
  for (const sim::Event& e : result.events) {
    // A ground collision names a frame (the body or a link), every other event a foot.
    const bool names_frame = e.kind == sim::EventKind::GroundCollision;
    const bool valid = e.foot >= 0 && (names_frame ? e.foot < model.frameCount()
                                                   : e.foot < static_cast<int>(model.feet.size()));
    json event = {{"kind", sim::toString(e.kind)}, {"time", number(e.time)}, {"detail", e.detail}};
    event[names_frame ? "frame" : "foot"] =
        !valid ? json(nullptr)
               : json(names_frame ? model.frameName(e.foot) : model.feet[e.foot].name);
    events.push_back(event);
  }

  json history = json::object();
  std::vector<std::vector<double>> data(columns.size());
  for (auto& column : data) column.reserve(result.history.size());
  for (const sim::Sample& sample : result.history) {
    const std::vector<double> values = row(sample);
    for (std::size_t c = 0; c < columns.size() && c < values.size(); ++c)
      data[c].push_back(values[c]);
  }
  for (std::size_t c = 0; c < columns.size(); ++c) {
    json array = json::array();
    for (double v : data[c]) array.push_back(c == 1 ? json(static_cast<int>(v)) : number(v));
    history[columns[c].name] = std::move(array);
  }

  json out = {{"format", std::string(kSimulationJson.name)},
              {"version", kSimulationJson.version},
              {"robot", model.name},
              {"units", units},
              {"status", sim::toString(result.status)},
              {"message", result.message},
              {"ground", {{"slope", result.ground.slope}, {"mu", number(result.ground.mu)}}},
              {"steps", result.steps},
              {"rhs_evaluations", result.rhs_evaluations},
              {"coordinates", model.coordinateNames()},
              {"actuators", actuatorNames(model)},
              {"phases", phases},
              {"take_off", take_off},
              {"apex",
               {{"body", number(result.bodyApex())},
                {"com", number(result.comApex())},
                {"ballistic_body", number(ballistic_body)},
                {"ballistic_com", number(ballistic_com)},
                {"vertical_guide_friction", number(sim::verticalGuideFriction(model))}}},
              {"energy",
               {{"motor_energy", perActuator(model, motor_energy)},
                {"motor_net_work", perActuator(model, motor_net)},
                {"friction_work", number(friction_work)}}},
              {"events", events}};
  // Indented, except the long history arrays, which go last on one line each.
  // A message may hold bytes that are not UTF-8 (a path): written with U+FFFD.
  std::string text = out.dump(2, ' ', false, json::error_handler_t::replace);
  text.pop_back();  // the closing brace
  text += ",\n  \"history\": {";
  bool first = true;
  for (const Column& c : columns) {
    text += (first ? "\n    " : ",\n    ") +
            json(c.name).dump(-1, ' ', false, json::error_handler_t::replace) + ": " +
            history[c.name].dump();
    first = false;
  }
  text += "\n  }\n}\n";
  return text;
}

void writeSimulationCsv(const std::filesystem::path& path, const Model& model,
                        const sim::SimulationResult& result) {
  io::writeFileAtomically(path, simulationCsv(model, result));
}

void writeSimulationJson(const std::filesystem::path& path, const Model& model,
                         const sim::SimulationResult& result) {
  io::writeFileAtomically(path, simulationJson(model, result));
}

// --- reading ------------------------------------------------------------------------------------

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

namespace {

using detail::Reader;
using JsonValue = detail::json;

void readHistory(const Reader& r, const JsonValue& doc, SimulationData& sim) {
  const JsonValue& history = r.require(doc, "history", "history");
  if (!history.is_object()) r.fail("history", "expected an object of arrays");
  const JsonValue& t = r.require(history, "t", "history.t");
  sim.history = r.series(history, "history", t.is_array() ? t.size() : 0);
  for (const std::string& c : sim.coordinates)
    for (const char* prefix : {"q.", "qd."})
      if (!sim.history.count(prefix + c))
        r.fail(std::string("history.") + prefix + c, "missing (a column for every coordinate)");
  if (doc.contains("units") && doc["units"].is_object() && doc["units"].contains("history") &&
      doc["units"]["history"].is_object())
    for (const auto& [name, unit] : doc["units"]["history"].items())
      if (unit.is_string()) sim.units[name] = unit.get<std::string>();
}

std::vector<SimulationPhase> readPhases(const Reader& r, const JsonValue& phases) {
  if (!phases.is_array()) r.fail("phases", "expected an array");
  std::vector<SimulationPhase> out;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const std::string field = fmt::format("phases[{}]", i);
    SimulationPhase phase;
    phase.kind = r.string(phases[i], "kind", field + ".kind");
    phase.start_time = r.number(phases[i], "start_time", field + ".start_time");
    phase.end_time = r.number(phases[i], "end_time", field + ".end_time");
    if (phases[i].contains("stance_feet"))
      phase.stance_feet = r.names(phases[i]["stance_feet"], field + ".stance_feet");
    phase.body_apex_height = r.number(phases[i], "body_apex_height", field + ".body_apex_height");
    phase.body_apex_time = r.number(phases[i], "body_apex_time", field + ".body_apex_time");
    if (phases[i].contains("motor_energy") && phases[i]["motor_energy"].is_object()) {
      double sum = 0.0;
      for (const auto& [name, value] : phases[i]["motor_energy"].items())
        sum += value.is_number() ? value.get<double>() : SimulationPhase::kNaN;
      phase.motor_energy = sum;
    }
    out.push_back(phase);
  }
  return out;
}

/// The summaries: events, take-off, apexes, ground and energy, each optional.
void readSummaries(const Reader& r, const JsonValue& doc, SimulationData& sim) {
  if (doc.contains("events") && doc["events"].is_array())
    for (std::size_t i = 0; i < doc["events"].size(); ++i) {
      const JsonValue& e = doc["events"][i];
      sim.events.push_back({r.string(e, "kind", fmt::format("events[{}].kind", i)),
                            r.number(e, "time", fmt::format("events[{}].time", i))});
    }
  if (doc.contains("take_off") && doc["take_off"].is_object()) {
    const JsonValue& take_off = doc["take_off"];
    sim.take_off_time = r.number(take_off, "time", "take_off.time");
    sim.ballistic_body_apex =
        r.number(take_off, "ballistic_body_apex", "take_off.ballistic_body_apex");
    sim.ballistic_com_apex =
        r.number(take_off, "ballistic_com_apex", "take_off.ballistic_com_apex");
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
      doc["energy"].contains("motor_energy") && doc["energy"]["motor_energy"].is_object()) {
    const JsonValue& motor_energy = doc["energy"]["motor_energy"];
    r.checkKeys(motor_energy, "energy.motor_energy");
    for (const auto& [name, value] : motor_energy.items())
      sim.motor_energy[name] = value.is_number() ? value.get<double>() : SimulationData::kNaN;
  }
}

}  // namespace

namespace {

SimulationData readSimulationJsonUnguarded(const std::filesystem::path& file) {
  const JsonValue doc = detail::parseJsonFile(file);
  const Reader r(file);
  r.checkFormat(doc, kSimulationJson);
  SimulationData sim;
  sim.file = file;
  sim.robot = r.name(doc, "robot", "robot");
  sim.status = r.string(doc, "status", "status");
  sim.message = r.string(doc, "message", "message");
  sim.coordinates = r.names(r.require(doc, "coordinates", "coordinates"), "coordinates");
  sim.actuators = r.names(r.require(doc, "actuators", "actuators"), "actuators");
  readHistory(r, doc, sim);
  if (doc.contains("phases")) sim.phases = readPhases(r, doc["phases"]);
  readSummaries(r, doc, sim);
  return sim;
}

}  // namespace

SimulationData readSimulationJson(const std::filesystem::path& file) {
  return detail::guardedRead(file, [&] { return readSimulationJsonUnguarded(file); });
}

const std::vector<double>* SimulationHistory::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c].name == name) return &values[c];
  return nullptr;
}

SimulationHistory readSimulationCsv(const std::filesystem::path& file) {
  const std::string text = io::readTextFile(file.string(), io::kMaxResultFileBytes);
  checkCsvFormat(text, kSimulationCsv, file.string());
  const std::vector<std::string> lines = io::split(text, '\n');
  SimulationHistory history;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const int line = static_cast<int>(k) + 1;
    if (io::trim(lines[k]).empty() || lines[k][0] == '#') continue;
    const std::vector<std::string> fields = io::splitCsvLine(lines[k]);
    if (history.columns.empty()) {
      for (std::size_t c = 0; c < fields.size(); ++c)
        history.columns.push_back({detail::checkedColumnName(fields[c], file, line, c),
                                   splitColumnHeader(fields[c]).second});
      history.values.resize(fields.size());
      continue;
    }
    if (fields.size() != history.columns.size())
      throw InputError(file.string(), fmt::format("line {}", line),
                       fmt::format("expected {} fields, got {}", history.columns.size(),
                                   fields.size()));
    for (std::size_t c = 0; c < fields.size(); ++c)
      history.values[c].push_back(
          detail::csvNumber(fields[c], file, line, history.columns[c].name));
  }
  if (history.columns.empty())
    throw InputError(file.string(), "line 2", "expected a header line of column names");
  return history;
}

}  // namespace jumpopt::files
