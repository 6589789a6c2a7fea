// sequence.json's reader (and sequence_knots.csv's): the file may come from anyone, so every
// field is checked for its type, every name for being a name, and the knots' phases against the
// phase list, before the report draws or tabulates any of it.
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "json_reader.hpp"
#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files {

namespace {

using detail::json;
using detail::Reader;

void readSummary(const Reader& r, const json& summary, SequenceData& s) {
  s.status = r.string(summary, "status", "summary.status");
  s.message = r.string(summary, "message", "summary.message");
  s.solver_status = r.string(summary, "solver_status", "summary.solver_status");
  s.objective_name = r.string(summary, "objective_name", "summary.objective_name");
  s.iterations = r.integer(summary, "iterations", "summary.iterations", -1);
  s.solve_time_s = r.number(summary, "solve_time_s", "summary.solve_time_s");
  s.objective = r.number(summary, "objective", "summary.objective");
  s.constraint_violation =
      r.number(summary, "constraint_violation", "summary.constraint_violation");
  s.distance_m = r.number(summary, "distance_m", "summary.distance_m");
  s.flight_time_s = r.number(summary, "flight_time_s", "summary.flight_time_s");
  s.apex_m = r.number(summary, "apex_m", "summary.apex_m");
  s.energy_J = r.number(summary, "energy_J", "summary.energy_J");
  s.best_start = r.integer(summary, "best_start", "summary.best_start", -1);
  s.converged_starts = r.integer(summary, "converged_starts", "summary.converged_starts", -1);
  const json& verification = r.require(summary, "verification", "summary.verification");
  s.verification_status = r.string(verification, "status", "summary.verification.status");
  s.verification_reason = r.string(verification, "reason", "summary.verification.reason");
  if (s.verification_status != "verified" && s.verification_status != "contradicted" &&
      s.verification_status != "not run")
    r.fail("summary.verification.status", "expected verified, contradicted or not run");
}

/// An interval [a, b] of two finite numbers in order.
std::pair<double, double> readInterval(const Reader& r, const json& object, const std::string& key,
                                       const std::string& field) {
  const std::vector<double> v = r.numbers(r.require(object, key, field), field);
  if (v.size() != 2 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !(v[0] < v[1]))
    r.fail(field, "expected [low, high], two finite numbers with low < high");
  return {v[0], v[1]};
}

/// The ground: optional (flat without it); checked as a task file's terrain is (checkTerrain).
void readGround(const Reader& r, const json& doc, SequenceData& s) {
  const json& ground = r.member(doc, "ground");
  if (ground.is_null()) return;
  if (!ground.is_object()) r.fail("ground", "expected an object");
  s.slope_rad = r.number(ground, "slope_rad", "ground.slope_rad");
  if (!(std::abs(s.slope_rad) < 1.5))
    r.fail("ground.slope_rad", "expected a slope in radians of magnitude below 1.5 (86 deg)");
  const double mu = r.number(ground, "mu", "ground.mu");
  s.mu = std::isnan(mu) ? std::numeric_limits<double>::infinity() : mu;
  if (!(s.mu > 0)) r.fail("ground.mu", "expected a friction coefficient > 0 or null");
  for (const char* list : {"steps", "keep_out"}) {
    const json& items = r.member(ground, list);
    if (!items.is_null() && !items.is_array())
      r.fail(std::string("ground.") + list, "expected an array");
  }
  const json& steps = r.member(ground, "steps");
  for (std::size_t i = 0; !steps.is_null() && i < steps.size(); ++i) {
    const std::string field = fmt::format("ground.steps[{}]", i);
    TerrainStep step;
    step.name = r.name(steps[i], "name", field + ".name");
    std::tie(step.x0, step.x1) = readInterval(r, steps[i], "x", field + ".x");
    step.height = r.number(steps[i], "height", field + ".height");
    const double step_mu = r.number(steps[i], "mu", field + ".mu");
    step.mu = std::isnan(step_mu) ? std::numeric_limits<double>::infinity() : step_mu;
    s.terrain.steps.push_back(std::move(step));
  }
  const json& boxes = r.member(ground, "keep_out");
  for (std::size_t i = 0; !boxes.is_null() && i < boxes.size(); ++i) {
    const std::string field = fmt::format("ground.keep_out[{}]", i);
    TerrainBox box;
    box.name = r.name(boxes[i], "name", field + ".name");
    std::tie(box.x0, box.x1) = readInterval(r, boxes[i], "x", field + ".x");
    std::tie(box.z0, box.z1) = readInterval(r, boxes[i], "z", field + ".z");
    s.terrain.keep_out.push_back(std::move(box));
  }
  // Order, overlap, finite heights, friction, unique names: the task file's rules, named
  // "terrain.steps[1].x" and so on (the file's own fields are ground.steps[...]).
  checkTerrain(s.terrain, s.file.string());
}

/// The phases: names, feet, times that run on from one phase to the next.
void readPhases(const Reader& r, const json& doc, SequenceData& s) {
  const json& phases = r.require(doc, "phases", "phases");
  if (!phases.is_array() || phases.size() < 2)
    r.fail("phases", "expected an array of two or more phases");
  for (std::size_t p = 0; p < phases.size(); ++p) {
    const std::string field = fmt::format("phases[{}]", p);
    const json& phase = phases[p];
    if (!phase.is_object()) r.fail(field, "expected an object");
    SequencePhaseData d;
    d.name = r.name(phase, "name", field + ".name");
    d.contacts = r.names(r.require(phase, "contacts", field + ".contacts"), field + ".contacts");
    d.start_s = r.number(phase, "start_s", field + ".start_s");
    d.duration_s = r.number(phase, "duration_s", field + ".duration_s");
    d.knots = r.integer(phase, "knots", field + ".knots", 0);
    if (!(std::isfinite(d.start_s) && d.duration_s > 0 && std::isfinite(d.duration_s)))
      r.fail(field, "expected a finite start_s and a positive finite duration_s");
    if (d.knots < 2) r.fail(field + ".knots", "expected a whole number of at least 2");
    s.phases.push_back(std::move(d));
  }
}

void readStarts(const Reader& r, const json& doc, SequenceData& s) {
  const json& starts = r.member(doc, "starts");
  if (starts.is_null()) return;
  if (!starts.is_array()) r.fail("starts", "expected an array");
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const std::string field = fmt::format("starts[{}]", i);
    if (!starts[i].is_object()) r.fail(field, "expected an object");
    SequenceStartData d;
    d.flight_speed = r.number(starts[i], "flight_speed", field + ".flight_speed");
    d.status = r.string(starts[i], "status", field + ".status");
    d.iterations = r.integer(starts[i], "iterations", field + ".iterations", -1);
    d.time_s = r.number(starts[i], "time_s", field + ".time_s");
    d.objective = r.number(starts[i], "objective", field + ".objective");
    d.constraint_violation =
        r.number(starts[i], "constraint_violation", field + ".constraint_violation");
    s.starts.push_back(std::move(d));
  }
}

/// The knots: one time and one phase each, in order and as many per phase as the phase says.
void readKnots(const Reader& r, const json& doc, SequenceData& s) {
  const json& knots = r.require(doc, "knots", "knots");
  s.t = r.numbers(r.require(knots, "t", "knots.t"), "knots.t");
  const std::size_t n = s.t.size();
  const std::vector<double> phase =
      r.numbers(r.require(knots, "phase", "knots.phase"), "knots.phase");
  if (phase.size() != n) r.fail("knots.phase", fmt::format("expected {} values (one per knot)", n));
  std::vector<int> counts(s.phases.size(), 0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::string field = fmt::format("knots.phase[{}]", k);
    const double p = phase[k];
    if (!(p >= 0 && p < static_cast<double>(s.phases.size()) && p == std::floor(p)))
      r.fail(field, fmt::format("expected a phase index 0..{}", s.phases.size() - 1));
    if (k > 0 && p < s.phase.back()) r.fail(field, "expected the phases in order");
    if (!std::isfinite(s.t[k]) || (k > 0 && s.t[k] < s.t[k - 1]))
      r.fail(fmt::format("knots.t[{}]", k), "expected finite times in order");
    s.phase.push_back(static_cast<int>(p));
    ++counts[s.phase.back()];
  }
  for (std::size_t p = 0; p < counts.size(); ++p)
    if (counts[p] != s.phases[p].knots)
      r.fail(fmt::format("phases[{}].knots", p),
             fmt::format("says {} knots, knots.phase has {}", s.phases[p].knots, counts[p]));
  s.q = r.series(r.member(knots, "q"), "knots.q", n);
  s.qd = r.series(r.member(knots, "qd"), "knots.qd", n);
  s.tau = r.series(r.member(knots, "tau"), "knots.tau", n);
  for (const std::string& c : s.coordinates) {
    if (!s.q.count(c)) r.fail("knots.q." + c, "missing (one array per coordinate)");
    if (!s.qd.count(c)) r.fail("knots.qd." + c, "missing (one array per coordinate)");
  }
  for (const std::string& a : s.actuators)
    if (!s.tau.count(a)) r.fail("knots.tau." + a, "missing (one array per actuator)");
}

SequenceData readSequenceJsonUnguarded(const std::filesystem::path& file) {
  const json doc = detail::parseJsonFile(file);
  const Reader r(file);
  r.checkFormat(doc, kSequenceJson);
  SequenceData s;
  s.file = file;
  s.robot = r.name(doc, "robot", "robot");
  s.task = r.name(doc, "task", "task");
  readSummary(r, r.require(doc, "summary", "summary"), s);
  const json& transcription = r.member(doc, "transcription");
  s.variables = r.integer(transcription, "variables", "transcription.variables", -1);
  s.constraints = r.integer(transcription, "constraints", "transcription.constraints", -1);
  s.coordinates = r.names(r.require(doc, "coordinates", "coordinates"), "coordinates");
  s.actuators = r.names(r.require(doc, "actuators", "actuators"), "actuators");
  readGround(r, doc, s);
  readPhases(r, doc, s);
  readStarts(r, doc, s);
  readKnots(r, doc, s);
  return s;
}

}  // namespace

SequenceData readSequenceJson(const std::filesystem::path& file) {
  return detail::guardedRead(file, [&] { return readSequenceJsonUnguarded(file); });
}

namespace {

/// The force columns: in N, a normal beside each tangential (and the other way round), finite
/// or NaN (a singular stance); a foot's name is the reader's rule for every column name.
void checkForceColumns(const CsvTable& table, const std::string& file) {
  const std::string normal = kNormalForceColumn, tangential = kTangentialForceColumn;
  for (std::size_t c = 0; c < table.names.size(); ++c) {
    const std::string& name = table.names[c];
    const bool is_normal = name.rfind(normal, 0) == 0;
    if (!is_normal && name.rfind(tangential, 0) != 0) continue;
    const std::string where = "header, column " + name;
    const std::string foot = name.substr((is_normal ? normal : tangential).size());
    if (foot.empty()) throw InputError(file, where, "expected a foot's name after the prefix");
    if (table.units[c] != "N")
      throw InputError(file, where, "expected a force in N, got [" + table.units[c] + "]");
    const std::string pair = (is_normal ? tangential : normal) + foot;
    if (!table.numbers.count(pair))
      throw InputError(file, where, "expected its pair, a column '" + pair + "'");
    const std::vector<double>& values = table.numbers.at(name);
    for (std::size_t k = 0; k < values.size(); ++k)
      if (std::isinf(values[k]))
        throw InputError(file, fmt::format("knot {}, column {}", k, name),
                         "expected a finite force in N, or nan where the stance is singular");
  }
}

}  // namespace

CsvTable readSequenceKnotsCsv(const std::filesystem::path& file) {
  CsvTable table = parseCsvTable(io::readTextFile(file.string(), io::kMaxResultFileBytes),
                                 kSequenceKnotsCsv, file.string());
  checkForceColumns(table, file.string());
  return table;
}

}  // namespace jumpopt::files
