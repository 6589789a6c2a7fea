#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "json_reader.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files {

namespace {

using detail::json;
using detail::Reader;

void readTorquePolynomial(const Reader& r, const json& doc, SolutionData& s) {
  if (!doc.contains("tau_polynomial") || doc["tau_polynomial"].is_null()) return;
  const json& coefficients =
      r.require(doc["tau_polynomial"], "coefficients", "tau_polynomial.coefficients");
  if (!coefficients.is_object())
    r.fail("tau_polynomial.coefficients", "expected an object of arrays");
  r.checkKeys(coefficients, "tau_polynomial.coefficients");
  std::size_t terms = 0;
  for (const auto& [name, row] : coefficients.items()) {
    const std::string field = "tau_polynomial.coefficients." + name;
    s.tau_coefficients[name] = r.numbers(row, field);
    if (terms == 0) terms = s.tau_coefficients[name].size();
    if (s.tau_coefficients[name].size() != terms || terms == 0)
      r.fail(field, "expected as many coefficients as the other actuators' (at least one)");
  }
}

void readDesign(const Reader& r, const json& doc, SolutionData& s) {
  if (!doc.contains("design") || !doc["design"].is_object()) return;
  const auto values = [&](const char* key, std::map<std::string, SolutionData::DesignValue>& out) {
    const std::string field = std::string("design.") + key;
    const auto it = doc["design"].find(key);
    if (it == doc["design"].end() || it->is_null()) return;
    if (!it->is_object()) r.fail(field, "expected an object");
    r.checkKeys(*it, field);
    for (const auto& [name, entry] : it->items()) {
      SolutionData::DesignValue v;
      v.value = r.number(entry, "value", field + "." + name + ".value");
      if (!std::isfinite(v.value))
        r.fail(field + "." + name + ".value", "expected a finite number");
      const auto free = entry.find("free");
      if (free != entry.end() && !free->is_boolean())
        r.fail(field + "." + name + ".free", "expected true or false");
      v.free = free != entry.end() && free->get<bool>();
      out[name] = v;
    }
  };
  values("gear_ratio", s.gear_ratio);
  values("link_lengths", s.link_lengths);
}

void readSummaryExtras(const Reader& r, const json& doc, const json& summary, SolutionData& s) {
  s.task = r.name(doc, "task", "task");
  s.solver_status = r.string(summary, "solver_status", "summary.solver_status");
  s.height_metric = r.string(summary, "height_metric", "summary.height_metric");
  s.constraint_violation =
      r.number(summary, "constraint_violation", "summary.constraint_violation");
  s.h_max_simulated_flight =
      r.number(summary, "h_max_simulated_flight", "summary.h_max_simulated_flight");
  s.simulated_stance_s = r.number(summary, "simulated_stance_s", "summary.simulated_stance_s");
  s.max_constraint_drift_m =
      r.number(summary, "max_constraint_drift_m", "summary.max_constraint_drift_m");
  s.electrical_energy = r.number(summary, "electrical_energy_J", "summary.electrical_energy_J");
  s.simulated_energy = r.number(summary, "simulated_energy_J", "summary.simulated_energy_J");
  const double best_start = r.number(summary, "best_start", "summary.best_start");
  s.best_start = std::isfinite(best_start) ? static_cast<int>(best_start) : -1;
}

}  // namespace

namespace {

SolutionData readSolutionJsonUnguarded(const std::filesystem::path& file) {
  const json doc = detail::parseJsonFile(file);
  const Reader r(file);
  r.checkFormat(doc, kSolutionJson);
  SolutionData s;
  s.file = file;
  s.robot = r.name(doc, "robot", "robot");
  const json& summary = r.require(doc, "summary", "summary");
  s.status = r.string(summary, "status", "summary.status");
  s.message = r.string(summary, "message", "summary.message");
  s.objective_name = r.string(summary, "objective_name", "summary.objective_name");
  if (summary.contains("verification")) {
    const json& verification = summary["verification"];
    if (!verification.is_object())
      r.fail("summary.verification", "expected an object with status and reason");
    s.verification_status = r.string(verification, "status", "summary.verification.status");
    s.verification_reason = r.string(verification, "reason", "summary.verification.reason");
    if (s.verification_status != "verified" && s.verification_status != "contradicted" &&
        s.verification_status != "not run")
      r.fail("summary.verification.status", "expected verified, contradicted or not run");
  }
  s.iterations = r.integer(summary, "iterations", "summary.iterations", -1);
  s.solve_time_s = r.number(summary, "solve_time_s", "summary.solve_time_s");
  s.objective = r.number(summary, "objective", "summary.objective");
  s.h_max_predicted = r.number(summary, "h_max_predicted", "summary.h_max_predicted");
  s.h_max_simulated = r.number(summary, "h_max_simulated", "summary.h_max_simulated");
  s.p = r.number(summary, "p", "summary.p");
  s.z1 = r.number(summary, "z1", "summary.z1");
  s.T = r.number(summary, "T", "summary.T");
  s.energy = r.number(summary, "energy_J", "summary.energy_J");
  readSummaryExtras(r, doc, summary, s);
  if (doc.contains("gait") && doc["gait"].is_object()) {
    const json& gait = doc["gait"];
    s.gait_flight_time = r.number(gait, "flight_time_s", "gait.flight_time_s");
    s.gait_step_length = r.number(gait, "step_length_m", "gait.step_length_m");
    s.gait_desired_velocity = r.number(gait, "desired_velocity", "gait.desired_velocity");
    s.gait_cost_of_transport = r.number(gait, "cost_of_transport", "gait.cost_of_transport");
    s.gait_foot_clearance = r.number(gait, "foot_clearance_m", "gait.foot_clearance_m");
    s.gait_touchdown_vertical_velocity =
        r.number(gait, "touchdown_vertical_velocity", "gait.touchdown_vertical_velocity");
  }
  s.coordinates = r.names(r.require(doc, "coordinates", "coordinates"), "coordinates");
  s.actuators = r.names(r.require(doc, "actuators", "actuators"), "actuators");
  if (doc.contains("constraint_rows"))
    s.constraint_rows =
        r.names(doc["constraint_rows"], "constraint_rows", io::kMaxLabelBytes);  // "foot.x"
  const json& knots = r.require(doc, "knots", "knots");
  s.t = r.numbers(r.require(knots, "t", "knots.t"), "knots.t");
  const std::size_t n = s.t.size();
  s.q = r.series(knots.value("q", json()), "knots.q", n);
  s.qd = r.series(knots.value("qd", json()), "knots.qd", n);
  s.qdd = r.series(knots.value("qdd", json()), "knots.qdd", n);
  s.tau = r.series(knots.value("tau", json()), "knots.tau", n);
  s.force = r.series(knots.value("force", json()), "knots.force", n);
  for (const std::string& c : s.coordinates)
    if (!s.q.count(c)) r.fail("knots.q." + c, "missing (one array per coordinate)");
  if (doc.contains("feet_x")) s.feet_x = r.numbers(doc["feet_x"], "feet_x");
  readTorquePolynomial(r, doc, s);
  readDesign(r, doc, s);
  if (doc.contains("motors") && doc["motors"].is_object()) {
    r.checkKeys(doc["motors"], "motors");  // the keys are the actuators' names
    for (const auto& [name, motor] : doc["motors"].items()) {
      const std::string field = "motors." + name;
      SolutionData::MotorLimits limits{r.number(motor, "tau_peak", field + ".tau_peak"),
                                       r.number(motor, "omega_c", field + ".omega_c"),
                                       r.number(motor, "omega_max", field + ".omega_max")};
      if (!(limits.tau_peak > 0 && limits.omega_c >= 0 && limits.omega_max > limits.omega_c))
        r.fail(field, "expected tau_peak > 0 and 0 <= omega_c < omega_max");
      // Absent in files written before the motors' braking was modelled: the default.
      if (const std::string braking = r.string(motor, "braking", field + ".braking");
          !braking.empty()) {
        if (braking == motorBrakingName(MotorBraking::Mirrored))
          limits.braking = MotorBraking::Mirrored;
        else if (braking != motorBrakingName(MotorBraking::CurrentLimit))
          r.fail(field + ".braking", "expected current_limit or mirrored, got '" + braking + "'");
      }
      s.motors[name] = limits;
    }
  }
  if (const std::string envelope = r.string(doc, "motor_envelope", "motor_envelope");
      !envelope.empty()) {
    if (envelope != "paper" && envelope != "robot")
      r.fail("motor_envelope", "expected paper or robot, got '" + envelope + "'");
    s.robot_motor_envelope = envelope == "robot";
  }
  return s;
}

}  // namespace

SolutionData readSolutionJson(const std::filesystem::path& file) {
  return detail::guardedRead(file, [&] { return readSolutionJsonUnguarded(file); });
}

CsvTable readKnotsCsv(const std::filesystem::path& file) {
  return parseCsvTable(io::readTextFile(file.string(), io::kMaxResultFileBytes), kKnotsCsv,
                       file.string());
}

CsvTable readMidpointsCsv(const std::filesystem::path& file) {
  return parseCsvTable(io::readTextFile(file.string(), io::kMaxResultFileBytes), kMidpointsCsv,
                       file.string());
}

TorquePolynomialData readTorqueCsv(const std::filesystem::path& file) {
  const CsvTable table = parseCsvTable(io::readTextFile(file.string(), io::kMaxResultFileBytes),
                                       kTorqueCsv, file.string(), {"actuator"});
  TorquePolynomialData out;
  // The comment "tau(t) = sum_i c_i (t / T)^i, T = <T> s" holds the duration.
  for (const std::string& comment : table.comments) {
    const auto at = comment.find("T = ");
    if (at == std::string::npos || comment.size() < at + 6 ||
        comment.substr(comment.size() - 2) != " s")
      continue;
    const std::optional<double> T =
        io::parseFiniteNumber(comment.substr(at + 4, comment.size() - at - 6));
    if (T && *T > 0) out.T = *T;
  }
  if (!std::isfinite(out.T))
    throw InputError(file.string(), "line 2",
                     "expected '# tau(t) = sum_i c_i (t / T)^i, T = <T> s'");
  if (table.names.empty() || table.names[0] != "actuator")
    throw InputError(file.string(), "header", "expected actuator,c0 [N m],c1 [N m],...");
  out.actuators =
      table.text.count("actuator") ? table.text.at("actuator") : std::vector<std::string>();
  for (std::size_t i = 1; i < table.names.size(); ++i)
    if (table.names[i] != "c" + std::to_string(i - 1))
      throw InputError(file.string(), "header",
                       fmt::format("expected the column c{}, got '{}'", i - 1, table.names[i]));
  for (std::size_t a = 0; a < out.actuators.size(); ++a) {
    std::vector<double> row;
    for (std::size_t i = 1; i < table.names.size(); ++i)
      row.push_back(table.numbers.at(table.names[i])[a]);
    out.coefficients.push_back(std::move(row));
  }
  return out;
}

}  // namespace jumpopt::files
