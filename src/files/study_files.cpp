#include "jumpopt/files/study_files.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "json_reader.hpp"
#include "jumpopt/files/csv_table.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/names.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files {

namespace {

std::string num(double v) { return std::isnan(v) ? std::string("nan") : fmt::format("{}", v); }

/// The numeric columns after the parameters, in the file's order, and how a row holds each.
struct NumberColumn {
  const char* name;
  double (*get)(const StudyRow&);
  void (*set)(StudyRow&, double);
};

#define JUMPOPT_STUDY_COLUMN(NAME, FIELD)                                 \
  NumberColumn {                                                          \
    NAME, [](const StudyRow& r) { return static_cast<double>(r.FIELD); }, \
        [](StudyRow& r, double v) { r.FIELD = v; }                        \
  }
#define JUMPOPT_STUDY_COUNT(NAME, FIELD)                                                  \
  NumberColumn {                                                                          \
    NAME, [](const StudyRow& r) { return static_cast<double>(r.FIELD); },                 \
        [](StudyRow& r, double v) { r.FIELD = std::isnan(v) ? -1 : static_cast<int>(v); } \
  }

const NumberColumn kNumberColumns[] = {
    JUMPOPT_STUDY_COLUMN("objective", point.objective),
    JUMPOPT_STUDY_COLUMN("energy", point.energy),
    JUMPOPT_STUDY_COLUMN("eta", point.eta),
    JUMPOPT_STUDY_COLUMN("T", point.T),
    JUMPOPT_STUDY_COLUMN("predicted_apex", point.predicted_apex),
    JUMPOPT_STUDY_COLUMN("simulated_apex", point.simulated_apex),
    JUMPOPT_STUDY_COLUMN("simulated_energy", point.simulated_energy),
    JUMPOPT_STUDY_COUNT("iterations", point.iterations),
    JUMPOPT_STUDY_COLUMN("time_s", point.time_s),
    JUMPOPT_STUDY_COUNT("starts", spread.starts),
    JUMPOPT_STUDY_COUNT("starts_converged", spread.converged),
    JUMPOPT_STUDY_COLUMN("objective_min", spread.objective_min),
    JUMPOPT_STUDY_COLUMN("objective_max", spread.objective_max),
    JUMPOPT_STUDY_COLUMN("apex_min", spread.apex_min),
    JUMPOPT_STUDY_COLUMN("apex_max", spread.apex_max),
};
#undef JUMPOPT_STUDY_COLUMN
#undef JUMPOPT_STUDY_COUNT

const char* const kTextColumns[] = {"status", "verification", "start", "message"};

/// A whole number in [lowest, max int] read from a CSV number, else InputError at the place.
int wholeNumber(double v, int lowest, const std::string& file, const std::string& where) {
  if (!(v == std::floor(v) && v >= lowest && v <= 1e9))
    throw InputError(file, where, fmt::format("expected a whole number >= {}", lowest));
  return static_cast<int>(v);
}

std::string commentValue(const CsvTable& csv, const std::string& key) {
  for (const std::string& c : csv.comments)
    if (c.rfind(key + ":", 0) == 0) return io::trim(c.substr(key.size() + 1));
  return "";
}

}  // namespace

std::string studyCsvText(const StudyTable& table) {
  std::string out = csvFormatLine(kStudyCsv);
  out += "# kind: " + table.kind + "\n";
  out += "# task: " + table.task_fingerprint + "\n";
  out += fmt::format("# points: {}\n", table.points);
  out += "# pareto: " + table.pareto + "\n";
  out += "index";
  for (const std::string& p : table.parameters) out += "," + columnHeader(p, "");
  out += ",status,verification";
  for (const NumberColumn& c : kNumberColumns) out += std::string(",") + c.name;
  out += ",pareto,start,message\n";
  std::vector<const StudyRow*> rows;
  for (const StudyRow& r : table.rows) rows.push_back(&r);
  std::sort(rows.begin(), rows.end(),
            [](const StudyRow* a, const StudyRow* b) { return a->point.index < b->point.index; });
  for (const StudyRow* r : rows) {
    out += fmt::format("{}", r->point.index);
    for (double v : r->values) out += "," + num(v);
    out += "," + io::csvField(r->point.status) + "," + io::csvField(r->verification);
    for (const NumberColumn& c : kNumberColumns) out += "," + num(c.get(*r));
    out += fmt::format(",{},{},{}\n", r->pareto ? 1 : 0, io::csvField(r->point.start),
                       io::csvField(r->point.message, io::CsvQuoting::Always));
  }
  return out;
}

StudyTable parseStudyCsv(const std::string& text, const std::string& file_label) {
  const CsvTable csv =
      parseCsvTable(text, kStudyCsv, file_label,
                    std::vector<std::string>(std::begin(kTextColumns), std::end(kTextColumns)));
  StudyTable table;
  table.kind = commentValue(csv, "kind");
  table.task_fingerprint = commentValue(csv, "task");
  table.pareto = commentValue(csv, "pareto");
  if (table.kind != "grid" && table.kind != "sample" && table.kind != "list")
    throw InputError(file_label, "kind", "expected '# kind: grid', 'sample' or 'list'");
  const std::string points = commentValue(csv, "points");
  const auto count = io::parseFiniteNumber(points);
  if (!count) throw InputError(file_label, "points", "expected '# points: COUNT'");
  table.points = wholeNumber(*count, 0, file_label, "points");
  // The parameters are the columns between index and status.
  const auto status = std::find(csv.names.begin(), csv.names.end(), "status");
  if (csv.names.empty() || csv.names.front() != "index" || status == csv.names.end())
    throw InputError(file_label, "header", "expected index, the parameters, then status");
  table.parameters.assign(csv.names.begin() + 1, status);
  if (table.parameters.empty())
    throw InputError(file_label, "header", "expected a parameter column after index");
  for (const char* name : kTextColumns)
    if (!csv.text.count(name))
      throw InputError(file_label, "header", std::string("expected a column '") + name + "'");
  for (std::size_t i = 0; i < csv.rows; ++i) {
    const std::string where = fmt::format("row {}", i + 1);
    StudyRow r;
    r.point.index =
        wholeNumber(csv.column("index", file_label)[i], 0, file_label, where + ", column index");
    for (const std::string& p : table.parameters) {
      const double v = csv.column(p, file_label)[i];
      if (!std::isfinite(v))
        throw InputError(file_label, where + ", column " + p, "expected a finite value");
      r.values.push_back(v);
    }
    for (const NumberColumn& c : kNumberColumns) {
      const double v = csv.column(c.name, file_label)[i];
      if (std::string(c.name) == "iterations" || std::string(c.name).rfind("starts", 0) == 0)
        if (!std::isnan(v)) wholeNumber(v, -1, file_label, where + ", column " + c.name);
      c.set(r, v);
    }
    r.pareto = csv.column("pareto", file_label)[i] == 1.0;
    r.point.status = csv.text.at("status")[i];
    if (r.point.status.empty())
      throw InputError(file_label, where + ", column status", "expected a status");
    r.verification = csv.text.at("verification")[i];
    r.point.start = csv.text.at("start")[i];
    r.point.message = csv.text.at("message")[i];
    table.rows.push_back(std::move(r));
  }
  std::sort(table.rows.begin(), table.rows.end(),
            [](const StudyRow& a, const StudyRow& b) { return a.point.index < b.point.index; });
  for (std::size_t i = 1; i < table.rows.size(); ++i)
    if (table.rows[i].point.index == table.rows[i - 1].point.index)
      throw InputError(file_label, "index",
                       fmt::format("point {} appears twice", table.rows[i].point.index));
  return table;
}

StudyTable readStudyCsv(const std::filesystem::path& file) {
  return parseStudyCsv(io::readTextFile(file.string(), io::kMaxResultFileBytes), file.string());
}

double studyColumn(const StudyTable& table, const StudyRow& row, const std::string& name) {
  for (std::size_t p = 0; p < table.parameters.size(); ++p)
    if (table.parameters[p] == name) return row.values.at(p);
  for (const NumberColumn& c : kNumberColumns)
    if (name == c.name) return c.get(row);
  return kSweepNaN;
}

std::string ParetoSpec::text() const {
  if (empty()) return "";
  return fmt::format("{}:{},{}:{}", first, first_max ? "max" : "min", second,
                     second_max ? "max" : "min");
}

ParetoSpec parseParetoSpec(const std::string& text, const StudyTable& table) {
  ParetoSpec spec;
  if (io::trim(text).empty()) return spec;
  std::string columns;
  for (const std::string& p : table.parameters) columns += p + ", ";
  for (const NumberColumn& c : kNumberColumns) columns += std::string(c.name) + ", ";
  const std::vector<std::string> parts = io::split(text, ',');
  if (parts.size() != 2) throw InputError("--pareto", text, "expected COL1:max|min,COL2:max|min");
  std::string names[2];
  bool max[2];
  for (int i = 0; i < 2; ++i) {
    const std::vector<std::string> words = io::split(io::trim(parts[i]), ':');
    if (words.size() != 2 || (words[1] != "max" && words[1] != "min"))
      throw InputError("--pareto", parts[i], "expected COLUMN:max or COLUMN:min");
    names[i] = io::trim(words[0]);
    max[i] = words[1] == "max";
    const bool known = std::count(table.parameters.begin(), table.parameters.end(), names[i]) > 0 ||
                       std::any_of(std::begin(kNumberColumns), std::end(kNumberColumns),
                                   [&](const NumberColumn& c) { return names[i] == c.name; });
    if (!known)
      throw InputError("--pareto", names[i],
                       "is not a column of study.csv; expected one of " +
                           columns.substr(0, columns.size() - 2));
  }
  if (names[0] == names[1]) throw InputError("--pareto", text, "expected two different columns");
  spec.first = names[0];
  spec.second = names[1];
  spec.first_max = max[0];
  spec.second_max = max[1];
  return spec;
}

void markPareto(StudyTable& table, const ParetoSpec& spec) {
  table.pareto = spec.text();
  for (StudyRow& r : table.rows) r.pareto = false;
  if (spec.empty()) return;
  // Both objectives as "larger is better".
  struct Candidate {
    StudyRow* row;
    double a, b;
  };
  std::vector<Candidate> candidates;
  for (StudyRow& r : table.rows) {
    const double a = studyColumn(table, r, spec.first), b = studyColumn(table, r, spec.second);
    if (r.point.solved() && std::isfinite(a) && std::isfinite(b))
      candidates.push_back({&r, spec.first_max ? a : -a, spec.second_max ? b : -b});
  }
  for (const Candidate& c : candidates) {
    const bool dominated =
        std::any_of(candidates.begin(), candidates.end(), [&](const Candidate& o) {
          return o.a >= c.a && o.b >= c.b && (o.a > c.a || o.b > c.b);
        });
    c.row->pareto = !dominated;
  }
}

StudyTable mergeStudyTables(const std::vector<StudyTable>& tables,
                            const std::vector<std::string>& labels) {
  if (tables.empty()) throw InputError("study merge", "", "nothing to merge");
  StudyTable out = tables[0];
  out.rows.clear();
  std::map<int, std::pair<StudyRow, std::string>> rows;
  for (std::size_t t = 0; t < tables.size(); ++t) {
    const std::string label = t < labels.size() ? labels[t] : fmt::format("table {}", t + 1);
    const StudyTable& in = tables[t];
    if (in.kind != out.kind || in.parameters != out.parameters)
      throw InputError(label, "header",
                       "a study of other parameters or another kind than the first");
    if (in.task_fingerprint != out.task_fingerprint)
      throw InputError(label, "task",
                       fmt::format("a different study ({} against {}): not shards of one study",
                                   in.task_fingerprint, out.task_fingerprint));
    if (in.points != out.points)
      throw InputError(label, "points",
                       fmt::format("{} points, but the first has {}", in.points, out.points));
    for (const StudyRow& r : in.rows) {
      const auto [it, fresh] = rows.emplace(r.point.index, std::make_pair(r, label));
      if (fresh) continue;
      const StudyRow& seen = it->second.first;
      if (seen.values != r.values || seen.point.status != r.point.status)
        throw InputError(label, fmt::format("point {}", r.point.index),
                         fmt::format("conflicts with {} ({} against {})", it->second.second,
                                     r.point.status, seen.point.status));
    }
  }
  for (auto& [index, entry] : rows) out.rows.push_back(entry.first);
  return out;
}

int bestStudyRow(const StudyTable& table) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(table.rows.size()); ++i) {
    const StudyRow& r = table.rows[i];
    if (r.point.solved() && std::isfinite(r.point.objective) &&
        (best < 0 || r.point.objective < table.rows[best].point.objective))
      best = i;
  }
  return best;
}

namespace {

using detail::json;

json nullable(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json pointJson(const StudyTable& table, int i) {
  if (i < 0) return nullptr;
  const StudyRow& r = table.rows[i];
  json values = json::object();
  for (std::size_t p = 0; p < table.parameters.size(); ++p)
    values[table.parameters[p]] = r.values[p];
  return {{"index", r.point.index},
          {"parameters", values},
          {"objective", nullable(r.point.objective)},
          {"eta", nullable(r.point.eta)},
          {"energy", nullable(r.point.energy)},
          {"predicted_apex", nullable(r.point.predicted_apex)},
          {"simulated_apex", nullable(r.point.simulated_apex)},
          {"verification", r.verification}};
}

}  // namespace

std::string studySummaryJsonText(const StudyTable& table, const std::filesystem::path& csv) {
  json j;
  j["format"] = kStudySummaryJson.name;
  j["version"] = kStudySummaryJson.version;
  j["kind"] = table.kind;
  j["parameters"] = table.parameters;
  j["task"] = table.task_fingerprint;
  j["points"] = table.points;
  int solved = 0, highest = -1, least_eta = -1;
  json failed = json::array(), front = json::array();
  for (int i = 0; i < static_cast<int>(table.rows.size()); ++i) {
    const StudyRow& r = table.rows[i];
    if (r.pareto) front.push_back(r.point.index);
    if (!r.point.solved()) {
      failed.push_back(
          {{"index", r.point.index}, {"status", r.point.status}, {"message", r.point.message}});
      continue;
    }
    ++solved;
    if (std::isfinite(r.point.simulated_apex) &&
        (highest < 0 || r.point.simulated_apex > table.rows[highest].point.simulated_apex))
      highest = i;
    if (std::isfinite(r.point.eta) &&
        (least_eta < 0 || r.point.eta < table.rows[least_eta].point.eta))
      least_eta = i;
  }
  j["finished"] = table.rows.size();
  j["solved"] = solved;
  j["missing"] = std::max(0, table.points - static_cast<int>(table.rows.size()));
  j["failed"] = failed;
  j["best"] = pointJson(table, bestStudyRow(table));
  j["highest_simulated_apex"] = pointJson(table, highest);
  j["least_eta"] = pointJson(table, least_eta);
  j["pareto"] = {{"columns", table.pareto}, {"front", front}};
  j["csv"] = csv.string();
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

}  // namespace jumpopt::files
