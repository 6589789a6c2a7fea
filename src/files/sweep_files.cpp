#include "jumpopt/files/sweep_files.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "json_reader.hpp"
#include "jumpopt/files/format.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/csv.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/names.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files {

namespace {

double number(const std::string& text, const std::string& field, const std::string& what) {
  return io::requireFiniteNumber(text, field, what);
}

std::string num(double v) { return std::isnan(v) ? std::string("nan") : fmt::format("{}", v); }

constexpr const char* kColumns[] = {"value",
                                    "status",
                                    "objective",
                                    "energy",
                                    "eta",
                                    "T",
                                    "iterations",
                                    "time_s",
                                    "simulated_apex",
                                    "index",
                                    "predicted_apex",
                                    "simulated_energy",
                                    "start",
                                    "message"};

}  // namespace

std::string sweepCsvText(const SweepTable& table) {
  std::string out = csvFormatLine(kSweepCsv);
  out += "# parameter: " + table.parameter + "\n";
  out += "# task: " + table.task_fingerprint + "\n";
  out += fmt::format("# points: {}\n", table.points);
  std::string header;
  for (const char* c : kColumns) header += (header.empty() ? "" : ",") + std::string(c);
  out += header + "\n";
  std::vector<SweepRow> rows = table.rows;
  std::sort(rows.begin(), rows.end(),
            [](const SweepRow& a, const SweepRow& b) { return a.index < b.index; });
  for (const SweepRow& r : rows) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", num(r.value), r.status,
                       num(r.objective), num(r.energy), num(r.eta), num(r.T), r.iterations,
                       num(r.time_s), num(r.simulated_apex), r.index, num(r.predicted_apex),
                       num(r.simulated_energy), r.start,
                       io::csvField(r.message, io::CsvQuoting::Always));
  }
  return out;
}

SweepTable parseSweepCsv(const std::string& text, const std::string& file_label) {
  checkCsvFormat(text, kSweepCsv, file_label);
  SweepTable table;
  const auto value_of = [&](const std::string& f, const std::string& where) {
    try {
      const double n = number(f, file_label, "the point count");
      if (n >= 0 && n == std::floor(n) && n <= 1e7) return n;
    } catch (const InputError&) {
    }
    throw InputError(file_label, where,
                     "expected '# points: COUNT' with a whole COUNT, got '" + f + "'");
  };
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::map<std::string, std::size_t> column;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string t = io::trim(line);
    if (t.empty()) continue;
    const std::string where = fmt::format("line {}", line_number);
    if (t[0] == '#') {
      const auto colon = t.find(':');
      if (colon == std::string::npos) continue;
      const std::string key = io::trim(t.substr(1, colon - 1));
      if (key == "parameter") table.parameter = io::trim(t.substr(colon + 1));
      if (key == "task") table.task_fingerprint = io::trim(t.substr(colon + 1));
      if (key == "points") {
        const double n = value_of(io::trim(t.substr(colon + 1)), where);
        table.points = static_cast<int>(n);
      }
      continue;
    }
    const auto fields = io::splitCsvLine(t);
    if (column.empty()) {
      for (std::size_t c = 0; c < fields.size(); ++c)
        // A name twice would leave the header wider than `column`, and rows of column's width
        // would be read past their end.
        if (!column.emplace(io::trim(fields[c]), c).second)
          throw InputError(file_label, where,
                           "expected a header of distinct column names, got '" + fields[c] +
                               "' twice");
      for (const char* c : kColumns)
        if (!column.count(c))
          throw InputError(file_label, where,
                           std::string("expected a header with the column '") + c + "'");
      continue;
    }
    if (fields.size() != column.size())
      throw InputError(file_label, where,
                       fmt::format("expected {} fields, got {}", column.size(), fields.size()));
    const auto field = [&](const char* name) { return io::trim(fields[column.at(name)]); };
    const auto value = [&](const char* name) {
      const std::string f = field(name);
      if (f == "nan" || f == "NaN" || f.empty()) return kSweepNaN;
      try {
        return number(f, file_label, name);
      } catch (const InputError&) {
        throw InputError(file_label, where + ", column " + name,
                         "expected a number, got '" + f + "'");
      }
    };
    SweepRow r;
    r.value = value("value");
    if (!std::isfinite(r.value))
      throw InputError(file_label, where + ", column value", "expected a finite value");
    r.status = field("status");
    if (r.status.empty())
      throw InputError(file_label, where + ", column status", "expected a status");
    r.objective = value("objective");
    r.energy = value("energy");
    r.eta = value("eta");
    r.T = value("T");
    // Counts as int: a cast of a double outside int's range (or of NaN) is undefined behaviour.
    const auto count = [&](const char* name) {
      const double v = value(name);
      if (std::isnan(v)) return -1;
      // -1: the writer's "unknown" (the iterations of an invalid point).
      if (!(v == std::floor(v) && std::abs(v) <= std::numeric_limits<int>::max()))
        throw InputError(file_label, where + ", column " + name, "expected a whole number");
      return static_cast<int>(v);
    };
    r.iterations = count("iterations");
    r.time_s = value("time_s");
    r.simulated_apex = value("simulated_apex");
    r.index = count("index");
    if (r.index < 0)
      throw InputError(file_label, where + ", column index", "expected a point index >= 0");
    r.predicted_apex = value("predicted_apex");
    r.simulated_energy = value("simulated_energy");
    r.start = field("start");
    r.message = fields[column.at("message")];
    table.rows.push_back(r);
  }
  if (column.empty()) throw InputError(file_label, "", "expected a header line (not a sweep.csv?)");
  if (table.parameter.empty())
    throw InputError(file_label, "", "expected a first line '# parameter: NAME'");
  if (const std::string problem = io::nameProblem(table.parameter, io::kMaxLabelBytes);
      !problem.empty())
    throw InputError(file_label, "parameter", "the parameter's name " + problem);
  std::sort(table.rows.begin(), table.rows.end(),
            [](const SweepRow& a, const SweepRow& b) { return a.index < b.index; });
  for (std::size_t i = 1; i < table.rows.size(); ++i)
    if (table.rows[i].index == table.rows[i - 1].index)
      throw InputError(file_label, "index",
                       fmt::format("point {} appears twice", table.rows[i].index));
  return table;
}

SweepTable readSweepCsv(const std::filesystem::path& file) {
  return parseSweepCsv(io::readTextFile(file.string(), io::kMaxResultFileBytes), file.string());
}

SweepMinimum findMinimumEta(const std::vector<SweepRow>& rows_in) {
  std::vector<SweepRow> rows = rows_in;
  std::sort(rows.begin(), rows.end(),
            [](const SweepRow& a, const SweepRow& b) { return a.value < b.value; });
  SweepMinimum m;
  int best = -1;
  for (int i = 0; i < static_cast<int>(rows.size()); ++i)
    if (rows[i].solved() && std::isfinite(rows[i].eta) &&
        (best < 0 || rows[i].eta < rows[best].eta))
      best = i;
  if (best < 0) {
    m.note = "no solved point with a finite eta";
    return m;
  }
  m.found = true;
  m.index = rows[best].index;
  m.value = rows[best].value;
  m.eta = rows[best].eta;
  m.refined_value = m.value;
  m.refined_eta = m.eta;
  const auto usable = [&](int i) {
    return i >= 0 && i < static_cast<int>(rows.size()) && rows[i].solved() &&
           std::isfinite(rows[i].eta);
  };
  if (!usable(best - 1) || !usable(best + 1)) {
    m.note = (best == 0 || best + 1 == static_cast<int>(rows.size()))
                 ? "the minimum is at an end of the range"
                 : "a neighbour of the minimum was not solved";
    return m;
  }
  const double x0 = rows[best - 1].value, x1 = rows[best].value, x2 = rows[best + 1].value;
  const double y0 = rows[best - 1].eta, y1 = rows[best].eta, y2 = rows[best + 1].eta;
  // Vertex of the parabola through three points (Newton's divided differences).
  const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1);
  const double a = (d12 - d01) / (x2 - x0);
  if (!(a > 0)) {
    m.note = "the three points around the minimum are not convex";
    return m;
  }
  const double b = d01 - a * (x0 + x1);
  const double xv = std::clamp(-b / (2 * a), std::min(x0, x2), std::max(x0, x2));
  m.refined = true;
  m.refined_value = xv;
  m.refined_eta = y0 + d01 * (xv - x0) + a * (xv - x0) * (xv - x1);
  m.note = "parabola through the grid minimum and its two neighbours";
  return m;
}

SweepSummary summarizeSweep(const SweepTable& table, const std::filesystem::path& csv) {
  SweepSummary out;
  out.parameter = table.parameter;
  out.task_fingerprint = table.task_fingerprint;
  out.points = table.points;
  out.finished = static_cast<int>(table.rows.size());
  out.csv = csv.string();
  std::vector<const SweepRow*> by_value;
  double worst_energy_mismatch = 0.0;
  for (const SweepRow& r : table.rows) {
    if (!r.solved()) {
      out.failed.push_back({r.index, r.value, r.status, r.message});
      continue;
    }
    ++out.solved;
    by_value.push_back(&r);
    if (std::isfinite(r.energy) && std::isfinite(r.simulated_energy) && r.energy != 0)
      worst_energy_mismatch =
          std::max(worst_energy_mismatch,
                   std::abs(r.simulated_energy - r.energy) / std::abs(r.energy));
  }
  std::sort(by_value.begin(), by_value.end(),
            [](const SweepRow* a, const SweepRow* b) { return a->value < b->value; });
  bool have_energy = !by_value.empty();
  bool monotone = true;
  for (std::size_t i = 0; i < by_value.size(); ++i) {
    if (!std::isfinite(by_value[i]->energy)) have_energy = false;
    if (i > 0 && by_value[i]->energy < by_value[i - 1]->energy) monotone = false;
  }
  out.missing = std::max(0, table.points - out.finished);
  if (have_energy) {
    out.energy_increasing_in_value = monotone;
    out.energy_vs_simulation_max_relative_difference = worst_energy_mismatch;
  }
  const SweepMinimum m = findMinimumEta(table.rows);
  out.has_min_eta = m.found;
  out.min_eta_note = m.note;
  if (m.found) {
    out.min_eta_index = m.index;
    out.min_eta_value = m.value;
    out.min_eta = m.eta;
    out.min_eta_refined = m.refined;
    out.min_eta_refined_value = m.refined_value;
    out.min_eta_refined_eta = m.refined_eta;
  }
  return out;
}

namespace {

using detail::json;

json nullable(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::string sweepSummaryJsonText(const SweepSummary& s) {
  json j;
  j["format"] = kSweepSummaryJson.name;
  j["version"] = kSweepSummaryJson.version;
  j["parameter"] = s.parameter;
  j["task"] = s.task_fingerprint;
  j["points"] = s.points;
  json failed = json::array();
  for (const auto& f : s.failed)
    failed.push_back({{"index", f.index},
                      {"value", nullable(f.value)},
                      {"status", f.status},
                      {"message", f.message}});
  j["finished"] = s.finished;
  j["solved"] = s.solved;
  j["missing"] = s.missing;
  j["failed"] = failed;
  j["energy_increasing_in_value"] =
      s.energy_increasing_in_value ? json(*s.energy_increasing_in_value) : json(nullptr);
  j["energy_vs_simulation_max_relative_difference"] =
      s.energy_vs_simulation_max_relative_difference
          ? json(*s.energy_vs_simulation_max_relative_difference)
          : json(nullptr);
  if (s.has_min_eta) {
    j["min_eta"] = {{"grid",
                     {{"index", s.min_eta_index}, {"value", s.min_eta_value}, {"eta", s.min_eta}}},
                    {"refined",
                     {{"value", nullable(s.min_eta_refined_value)},
                      {"eta", nullable(s.min_eta_refined_eta)},
                      {"refined", s.min_eta_refined}}},
                    {"method", s.min_eta_note}};
  } else {
    j["min_eta"] = nullptr;
    j["min_eta_note"] = s.min_eta_note;
  }
  j["csv"] = s.csv;
  // Paths and messages may hold bytes that are not UTF-8: written with U+FFFD.
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

namespace {

SweepSummary readSweepSummaryUnguarded(const std::filesystem::path& file) {
  const json doc = detail::parseJsonFile(file);
  const detail::Reader r(file);
  r.checkFormat(doc, kSweepSummaryJson);
  SweepSummary s;
  const auto whole = [&](const json& object, const char* key, const std::string& field) {
    const double v = r.number(object, key, field);
    if (!(std::isfinite(v) && v >= 0 && v == std::floor(v) && v < 1e9))
      r.fail(field, "expected a count");
    return static_cast<int>(v);
  };
  s.parameter = r.name(doc, "parameter", "parameter", io::kMaxLabelBytes);
  s.task_fingerprint = r.string(doc, "task", "task");
  s.points = whole(doc, "points", "points");
  s.finished = whole(doc, "finished", "finished");
  s.solved = whole(doc, "solved", "solved");
  s.missing = whole(doc, "missing", "missing");
  const json& failed = r.require(doc, "failed", "failed");
  if (!failed.is_array()) r.fail("failed", "expected an array");
  for (std::size_t i = 0; i < failed.size(); ++i) {
    const std::string field = fmt::format("failed[{}]", i);
    s.failed.push_back({whole(failed[i], "index", field + ".index"),
                        r.number(failed[i], "value", field + ".value"),
                        r.string(failed[i], "status", field + ".status"),
                        r.string(failed[i], "message", field + ".message")});
  }
  if (const auto it = doc.find("energy_increasing_in_value"); it != doc.end() && !it->is_null()) {
    if (!it->is_boolean()) r.fail("energy_increasing_in_value", "expected true, false or null");
    s.energy_increasing_in_value = it->get<bool>();
  }
  const double mismatch = r.number(doc, "energy_vs_simulation_max_relative_difference",
                                   "energy_vs_simulation_max_relative_difference");
  if (std::isfinite(mismatch)) s.energy_vs_simulation_max_relative_difference = mismatch;
  const auto min_eta = doc.find("min_eta");
  s.has_min_eta = min_eta != doc.end() && min_eta->is_object();
  if (s.has_min_eta) {
    const json& grid = r.require(*min_eta, "grid", "min_eta.grid");
    s.min_eta_index = whole(grid, "index", "min_eta.grid.index");
    s.min_eta_value = r.number(grid, "value", "min_eta.grid.value");
    s.min_eta = r.number(grid, "eta", "min_eta.grid.eta");
    const json& refined = r.require(*min_eta, "refined", "min_eta.refined");
    s.min_eta_refined_value = r.number(refined, "value", "min_eta.refined.value");
    s.min_eta_refined_eta = r.number(refined, "eta", "min_eta.refined.eta");
    s.min_eta_refined = r.boolean(refined, "refined", "min_eta.refined.refined", false);
    s.min_eta_note = r.string(*min_eta, "method", "min_eta.method");
  } else {
    s.min_eta_note = r.string(doc, "min_eta_note", "min_eta_note");
  }
  s.csv = r.string(doc, "csv", "csv");
  return s;
}

}  // namespace

SweepSummary readSweepSummary(const std::filesystem::path& file) {
  return detail::guardedRead(file, [&] { return readSweepSummaryUnguarded(file); });
}

}  // namespace jumpopt::files
