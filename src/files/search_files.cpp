#include "jumpopt/files/search_files.hpp"

#include <cmath>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "csv_fields.hpp"
#include "json_reader.hpp"
#include "jumpopt/files/format.hpp"
#include "jumpopt/files/result_folder.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/csv.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files {

namespace {

using ordered_json = nlohmann::ordered_json;
using detail::json;
using detail::Reader;

constexpr const char* kGridCsv = "search.csv";
constexpr const char* kCalibratedCsv = "search_calibrated.csv";

// --- writing ------------------------------------------------------------------------------------

ordered_json number(double value) {
  return std::isfinite(value) ? ordered_json(value) : ordered_json(nullptr);
}

ordered_json pointJson(const sim::JumpPoint& point) {
  return {{"p", number(point.p)},
          {"z1", number(point.z1)},
          {"feasible", point.feasible},
          {"reason", point.reason},
          {"h_max_com", number(point.h_max_com)},
          {"h_max_body", number(point.h_max_body)},
          {"take_off_time", number(point.take_off_time)},
          {"take_off_z", number(point.take_off_z)},
          {"take_off_zd", number(point.take_off_zd)},
          {"steps", point.steps}};
}

ordered_json rangeJson(const sim::GridRange& range) {
  return {{"start", range.start},
          {"stop", range.stop},
          {"step", range.step},
          {"count", range.count()}};
}

ordered_json gridJson(const sim::GridSearchResult& grid, double friction,
                      const std::string& csv_name) {
  return {{"friction", friction},
          {"csv", csv_name},
          {"p", rangeJson(grid.p)},
          {"z1", rangeJson(grid.z1)},
          {"points", grid.points.size()},
          {"feasible", grid.feasibleCount()},
          {"grid_seconds", grid.grid_seconds},
          {"refine_seconds", grid.refine_seconds},
          {"best", grid.best >= 0 ? pointJson(grid.points[grid.best]) : ordered_json(nullptr)},
          {"refined", pointJson(grid.refined.point)},
          {"refine_evaluations", grid.refined.evaluations},
          {"refine_final_step", grid.refined.final_step}};
}

ordered_json calibrationJson(const study::SearchCalibration& calibration,
                             sim::HeightMetric metric) {
  const sim::FrictionCalibration& c = calibration.result.calibration;
  ordered_json trace = ordered_json::array();
  for (const auto& [friction, height] : c.trace) trace.push_back({friction, number(height)});
  return {{"target", calibration.target},
          {"metric", sim::toString(metric)},
          {"friction", c.friction},
          {"converged", c.converged},
          {"iterations", c.iterations},
          {"rounds", calibration.result.rounds},
          {"optimum", pointJson(c.optimum.point)},
          {"trace", trace},
          {"grid", gridJson(calibration.result.grid, c.friction, kCalibratedCsv)}};
}

// --- reading ------------------------------------------------------------------------------------

/// A count; absent or null reads as `missing`.
int count(const Reader& r, const json& object, const std::string& key, const std::string& field,
          int missing) {
  return r.integer(object, key, field, missing);
}

SearchPoint searchPoint(const Reader& r, const json& object, const std::string& field) {
  SearchPoint point;
  if (!object.is_object()) return point;
  auto num = [&](const char* key) { return r.number(object, key, field + "." + key); };
  point.p = num("p");
  point.z1 = num("z1");
  const json& feasible = object.contains("feasible") ? object["feasible"] : json(false);
  if (!feasible.is_boolean()) r.fail(field + ".feasible", "expected true or false");
  point.feasible = feasible.get<bool>();
  point.reason = r.string(object, "reason", field + ".reason");
  point.h_com = num("h_max_com");
  point.h_body = num("h_max_body");
  point.take_off_time = num("take_off_time");
  point.take_off_z = num("take_off_z");
  point.take_off_zd = num("take_off_zd");
  point.steps = count(r, object, "steps", field + ".steps", -1);
  return point;
}

sim::GridRange gridRange(const Reader& r, const json& object, const std::string& field) {
  sim::GridRange range;
  range.start = r.number(object, "start", field + ".start");
  range.stop = r.number(object, "stop", field + ".stop");
  range.step = r.number(object, "step", field + ".step");
  return range;
}

/// One row of search.csv, by the header's column index.
SearchPoint csvPoint(const std::vector<std::string>& fields,
                     const std::map<std::string, std::size_t>& index,
                     const std::filesystem::path& file, int line) {
  if (fields.size() != index.size())
    throw InputError(file.string(), fmt::format("line {}", line),
                     fmt::format("expected {} fields, got {}", index.size(), fields.size()));
  auto num = [&](const char* name) {
    return detail::csvNumber(fields[index.at(name)], file, line, name);
  };
  SearchPoint point;
  point.p = num("p");
  point.z1 = num("z1");
  point.feasible = num("feasible") == 1.0;
  point.h_com = num("h_max_com");
  point.h_body = num("h_max_body");
  point.take_off_time = num("T");
  point.take_off_z = num("takeoff.z");
  point.take_off_zd = num("takeoff.zd");
  const double steps = num("steps");
  if (std::isfinite(steps) && !(steps >= 0 && steps == std::floor(steps) && steps <= 1e9))
    throw InputError(file.string(), fmt::format("line {}, column steps", line),
                     "expected a whole number of steps");
  point.steps = std::isfinite(steps) ? static_cast<int>(steps) : -1;
  point.reason = fields[index.at("reason")];
  return point;
}

/// The grid CSV a search.json names (`field`): a file beside it, never a path elsewhere (the
/// JSON may come from anyone; "../x" or "/etc/x" would make the report read any file).
std::vector<SearchPoint> readGridOf(const Reader& r, const std::filesystem::path& json_file,
                                    const std::string& csv_name, const std::string& field) {
  const std::filesystem::path name = csv_name.empty() ? kGridCsv : csv_name;
  if (name != name.filename() || name == "." || name == "..")
    r.fail(field, "expected the name of a CSV file in the same folder, without a path");
  return readSearchCsv(json_file.parent_path() / name);
}

SearchCalibrationData readCalibration(const Reader& r, const json& c,
                                      const std::filesystem::path& file) {
  if (!c.is_object()) r.fail("calibration", "expected an object or null");
  SearchCalibrationData out;
  out.target = r.number(c, "target", "calibration.target");
  out.friction = r.number(c, "friction", "calibration.friction");
  out.converged = r.boolean(c, "converged", "calibration.converged", false);
  out.iterations = count(r, c, "iterations", "calibration.iterations", 0);
  out.rounds = count(r, c, "rounds", "calibration.rounds", 0);
  out.optimum = searchPoint(r, r.member(c, "optimum"), "calibration.optimum");
  if (c.contains("trace")) {
    const json& trace = c["trace"];
    if (!trace.is_array()) r.fail("calibration.trace", "expected an array of [d_f, height]");
    for (std::size_t i = 0; i < trace.size(); ++i) {
      const std::vector<double> pair = r.numbers(trace[i], fmt::format("calibration.trace[{}]", i));
      if (pair.size() != 2)
        r.fail(fmt::format("calibration.trace[{}]", i), "expected [d_f, height]");
      out.trace.emplace_back(pair[0], pair[1]);
    }
  }
  const json& grid = r.require(c, "grid", "calibration.grid");
  out.check_friction = r.number(grid, "friction", "calibration.grid.friction");
  out.check_refined = searchPoint(r, r.member(grid, "refined"), "calibration.grid.refined");
  out.check_points =
      readGridOf(r, file, r.string(grid, "csv", "calibration.grid.csv"), "calibration.grid.csv");
  return out;
}

}  // namespace

std::string searchCsv(const sim::GridSearchResult& grid) {
  std::string out = csvFormatLine(kSearchCsv) +
                    "p [m],z1 [m],feasible,h_max_com [m],h_max_body [m],T [s],takeoff.z [m],"
                    "takeoff.zd [m/s],steps,reason\n";
  auto num = [](double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); };
  for (const sim::JumpPoint& point : grid.points) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", point.p, point.z1, point.feasible ? 1 : 0,
                       num(point.h_max_com), num(point.h_max_body), num(point.take_off_time),
                       num(point.take_off_z), num(point.take_off_zd), point.steps,
                       io::csvField(point.reason));
  }
  return out;
}

std::vector<SearchPoint> readSearchCsv(const std::filesystem::path& file) {
  const std::string text = io::readTextFile(file.string(), io::kMaxResultFileBytes);
  checkCsvFormat(text, kSearchCsv, file.string());
  const std::vector<std::string> lines = io::split(text, '\n');
  std::map<std::string, std::size_t> index;
  std::vector<SearchPoint> points;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const int line = static_cast<int>(k) + 1;
    if (io::trim(lines[k]).empty() || lines[k][0] == '#') continue;
    const std::vector<std::string> fields = io::splitCsvLine(lines[k]);
    if (!index.empty()) {
      points.push_back(csvPoint(fields, index, file, line));
      continue;
    }
    for (std::size_t c = 0; c < fields.size(); ++c)
      // A name twice would leave the header wider than `index`, and rows of index's width
      // would be read past their end.
      if (!index.emplace(detail::checkedColumnName(fields[c], file, line, c), c).second)
        throw InputError(file.string(), fmt::format("line {}", line),
                         "expected a header of distinct column names, got '" + fields[c] +
                             "' twice");
    for (const char* name : {"p", "z1", "feasible", "h_max_com", "h_max_body", "T", "takeoff.z",
                             "takeoff.zd", "steps", "reason"})
      if (!index.count(name))
        throw InputError(file.string(), fmt::format("line {}", line),
                         std::string("expected a column '") + name + "'");
  }
  if (points.empty()) throw InputError(file.string(), "", "no grid points");
  return points;
}

std::string searchJson(const study::SearchSetup& setup, const study::SearchResult& result) {
  const sim::GridSearchResult& grid = result.grid;
  ordered_json out = {{"format", std::string(kSearchJson.name)},
                      {"version", kSearchJson.version},
                      {"robot", result.model.name},
                      {"robot_file", setup.robot_file},
                      {"metric", sim::toString(result.options.metric)},
                      {"units",
                       {{"p", "m"},
                        {"z1", "m"},
                        {"h_max", "m"},
                        {"take_off_time", "s"},
                        {"take_off_z", "m"},
                        {"take_off_zd", "m/s"},
                        {"friction", "N"},
                        {"seconds", "s"}}},
                      {"relative_tolerance", setup.rtol},
                      {"resolution", setup.resolution},
                      {"threads", result.threads},
                      {"joint_seed", result.options.joint_seed},
                      {"friction_placement", "all of d_f on the body's vertical rail"},
                      {"search", gridJson(grid, setup.friction, kGridCsv)}};
  if (result.calibration)
    out["calibration"] = calibrationJson(*result.calibration, result.options.metric);
  // The robot file's path may hold bytes that are not UTF-8 (Linux paths are bytes): written
  // with U+FFFD, since the path is for the reader's information and the search's work is done.
  return out.dump(2, ' ', false, ordered_json::error_handler_t::replace) + "\n";
}

namespace {

SearchData readSearchJsonUnguarded(const std::filesystem::path& file) {
  const json doc = detail::parseJsonFile(file);
  const Reader r(file);
  r.checkFormat(doc, kSearchJson);
  SearchData out;
  out.file = file;
  out.robot = r.name(doc, "robot", "robot");
  out.robot_file = r.string(doc, "robot_file", "robot_file");
  out.metric = r.string(doc, "metric", "metric");
  if (out.metric != "com" && out.metric != "body") r.fail("metric", "expected \"com\" or \"body\"");
  out.relative_tolerance = r.number(doc, "relative_tolerance", "relative_tolerance");
  out.resolution = r.number(doc, "resolution", "resolution");
  out.threads = count(r, doc, "threads", "threads", 0);
  if (doc.contains("joint_seed")) out.joint_seed = r.numbers(doc["joint_seed"], "joint_seed");
  const json& search = r.require(doc, "search", "search");
  if (!search.is_object()) r.fail("search", "expected an object");
  out.friction = r.number(search, "friction", "search.friction");
  out.p = gridRange(r, r.member(search, "p"), "search.p");
  out.z1 = gridRange(r, r.member(search, "z1"), "search.z1");
  out.grid_seconds = r.number(search, "grid_seconds", "search.grid_seconds");
  out.refine_seconds = r.number(search, "refine_seconds", "search.refine_seconds");
  out.feasible = count(r, search, "feasible", "search.feasible", 0);
  out.best = searchPoint(r, r.member(search, "best"), "search.best");
  out.refined = searchPoint(r, r.member(search, "refined"), "search.refined");
  out.refine_evaluations = count(r, search, "refine_evaluations", "search.refine_evaluations", 0);
  out.refine_final_step = r.number(search, "refine_final_step", "search.refine_final_step");
  out.points = readGridOf(r, file, r.string(search, "csv", "search.csv"), "search.csv");
  if (doc.contains("calibration") && !doc["calibration"].is_null())
    out.calibration = readCalibration(r, doc["calibration"], file);
  return out;
}

}  // namespace

SearchData readSearchJson(const std::filesystem::path& file) {
  return detail::guardedRead(file, [&] { return readSearchJsonUnguarded(file); });
}

void writeSearchFolder(const std::filesystem::path& dir, const study::SearchSetup& setup,
                       const study::SearchResult& result) {
  const io::FolderLock claim = io::FolderLock::claim(dir);
  io::writeFileAtomically(dir / kGridCsv, searchCsv(result.grid));
  if (result.calibration)
    io::writeFileAtomically(dir / kCalibratedCsv, searchCsv(result.calibration->result.grid));
  io::writeFileAtomically(dir / "search.json", searchJson(setup, result));
  // The folder is self-contained: `jumpopt report DIR` draws the robot from it.
  if (!setup.robot_file.empty()) copyRobotFile(setup.robot_file, dir);
}

}  // namespace jumpopt::files
