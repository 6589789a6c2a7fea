#include "jumpopt/files/mat_files.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "jumpopt/input_error.hpp"
#include "mat_variables.hpp"

namespace jumpopt::files {

namespace {

namespace fs = std::filesystem;
using mat::Variable;
using Fields = std::vector<std::pair<std::string, Variable>>;
using Series = std::map<std::string, std::vector<double>>;

/// "MATLAB 5.0 MAT-file" first: MATLAB reads a version 5 file's header text as that.
std::string header(Format format) {
  return fmt::format("MATLAB 5.0 MAT-file, written by jumpopt: {}, version {}", format.name,
                     format.version);
}

void writeFormat(mat::File& file, Format format) {
  file.write("format", mat::text(format.name));
  file.write("version", mat::scalar(format.version));
}

/// The names of a series: `names` (the file's list) if it has any, else the series' own.
template <typename Map>
std::vector<std::string> namesOf(const std::vector<std::string>& names, const Map& series) {
  if (!names.empty()) return names;
  std::vector<std::string> own;
  for (const auto& [name, values] : series) own.push_back(name);
  return own;
}

/// samples×names, a column per name (NaN for a name the series lacks).
Variable seriesMatrix(const std::vector<std::string>& names, const Series& series,
                      std::size_t samples) {
  std::vector<double> values;
  values.reserve(samples * names.size());
  for (const std::string& name : names) {
    const auto it = series.find(name);
    for (std::size_t k = 0; k < samples; ++k)
      values.push_back(it != series.end() ? it->second[k] : kNoValue);
  }
  return mat::matrix(samples, names.size(), values);
}

double countOrNaN(int count) { return count >= 0 ? count : kNoValue; }

/// solution.json's summary (and gait.flight_time_s, motor_envelope) as one struct.
Variable summaryStruct(const SolutionData& s) {
  Fields f;
  f.emplace_back("status", mat::text(s.status));
  f.emplace_back("message", mat::text(s.message));
  f.emplace_back("solver_status", mat::text(s.solver_status));
  f.emplace_back("objective_name", mat::text(s.objective_name));
  f.emplace_back("height_metric", mat::text(s.height_metric));
  f.emplace_back("motor_envelope", mat::text(s.robot_motor_envelope ? "robot" : "paper"));
  const std::pair<const char*, double> numbers[] = {
      {"iterations", countOrNaN(s.iterations)},
      {"solve_time_s", s.solve_time_s},
      {"objective", s.objective},
      {"constraint_violation", s.constraint_violation},
      {"h_max_predicted", s.h_max_predicted},
      {"h_max_simulated", s.h_max_simulated},
      {"h_max_simulated_flight", s.h_max_simulated_flight},
      {"p", s.p},
      {"z1", s.z1},
      {"T", s.T},
      {"simulated_stance_s", s.simulated_stance_s},
      {"max_constraint_drift_m", s.max_constraint_drift_m},
      {"best_start", countOrNaN(s.best_start)},
      {"energy_J", s.energy},
      {"electrical_energy_J", s.electrical_energy},
      {"simulated_energy_J", s.simulated_energy},
      {"flight_time_s", s.gait_flight_time},
  };
  for (const auto& [name, value] : numbers) f.emplace_back(name, mat::scalar(value));
  return mat::structOf(std::move(f));
}

/// One design family (gear_ratio or link_lengths) as three fields: values, names, free.
void addDesign(Fields& f, const std::string& key,
               const std::map<std::string, SolutionData::DesignValue>& values) {
  std::vector<std::string> names;
  std::vector<double> numbers;
  std::vector<bool> free;
  for (const auto& [name, v] : values) {
    names.push_back(name);
    numbers.push_back(v.value);
    free.push_back(v.free);
  }
  f.emplace_back(key, mat::row(numbers));
  f.emplace_back(key + "_names", mat::cellOfText(names));
  f.emplace_back(key + "_free", mat::logicalRow(free));
}

/// The motors' joint-side limits, one column per motor in the actuators' order.
Variable motorsStruct(const SolutionData& s) {
  std::vector<std::string> names, braking;
  std::vector<double> tau_peak, omega_c, omega_max;
  for (const std::string& name : namesOf(s.actuators, s.motors)) {
    const auto it = s.motors.find(name);
    if (it == s.motors.end()) continue;
    const SolutionData::MotorLimits& m = it->second;
    names.push_back(name);
    braking.push_back(motorBrakingName(m.braking));
    tau_peak.push_back(m.tau_peak);
    omega_c.push_back(m.omega_c);
    omega_max.push_back(m.omega_max);
  }
  Fields f;
  f.emplace_back("names", mat::cellOfText(names));
  f.emplace_back("tau_peak", mat::row(tau_peak));
  f.emplace_back("omega_c", mat::row(omega_c));
  f.emplace_back("omega_max", mat::row(omega_max));
  f.emplace_back("braking", mat::cellOfText(braking));
  return mat::structOf(std::move(f));
}

/// actuators×terms, c_0 first; 0×0 when the solution has no torque polynomial.
Variable tauCoefficients(const SolutionData& s) {
  if (s.tau_coefficients.empty()) return mat::matrix(0, 0, {});
  const std::vector<std::string> names = namesOf(s.actuators, s.tau_coefficients);
  const std::size_t terms = s.tau_coefficients.begin()->second.size();
  std::vector<double> values(names.size() * terms, kNoValue);
  for (std::size_t a = 0; a < names.size(); ++a) {
    const auto it = s.tau_coefficients.find(names[a]);
    if (it == s.tau_coefficients.end()) continue;
    for (std::size_t i = 0; i < terms; ++i) values[i * names.size() + a] = it->second[i];
  }
  return mat::matrix(names.size(), terms, values);
}

}  // namespace

void writeSolutionMat(const fs::path& path, const SolutionData& s) {
  mat::File file(path, header(kSolutionMat));
  writeFormat(file, kSolutionMat);
  file.write("robot", mat::text(s.robot));
  file.write("task", mat::text(s.task));
  const std::size_t n = s.t.size();
  file.write("t", mat::matrix(n, 1, s.t));
  const std::vector<std::string> coordinates = namesOf(s.coordinates, s.q);
  const std::vector<std::string> actuators = namesOf(s.actuators, s.tau);
  const std::vector<std::string> rows = namesOf(s.constraint_rows, s.force);
  file.write("q", seriesMatrix(coordinates, s.q, n));
  file.write("qd", seriesMatrix(coordinates, s.qd, n));
  file.write("qdd", seriesMatrix(coordinates, s.qdd, n));
  file.write("tau", seriesMatrix(actuators, s.tau, n));
  file.write("forces", seriesMatrix(rows, s.force, n));
  file.write("coordinates", mat::cellOfText(coordinates));
  file.write("actuators", mat::cellOfText(actuators));
  file.write("constraint_rows", mat::cellOfText(rows));
  file.write("feet_x", mat::row(s.feet_x));
  file.write("tau_coefficients", tauCoefficients(s));
  file.write("summary", summaryStruct(s));
  Fields design;
  addDesign(design, "gear_ratio", s.gear_ratio);
  addDesign(design, "link_lengths", s.link_lengths);
  file.write("design", mat::structOf(std::move(design)));
  file.write("motors", motorsStruct(s));
  file.commit();
}

namespace {

using NumberOf = double (*)(const SweepRow&);
using TextOf = const std::string& (*)(const SweepRow&);

/// sweep.csv's columns in its order (sweep_files.cpp, kColumns): each a number or a text.
struct SweepColumn {
  const char* name;
  NumberOf number = nullptr;
  TextOf text = nullptr;
};

const SweepColumn kSweepColumns[] = {
    {"value", [](const SweepRow& r) { return r.value; }},
    {"status", nullptr, [](const SweepRow& r) -> const std::string& { return r.status; }},
    {"objective", [](const SweepRow& r) { return r.objective; }},
    {"energy", [](const SweepRow& r) { return r.energy; }},
    {"eta", [](const SweepRow& r) { return r.eta; }},
    {"T", [](const SweepRow& r) { return r.T; }},
    {"iterations", [](const SweepRow& r) { return static_cast<double>(r.iterations); }},
    {"time_s", [](const SweepRow& r) { return r.time_s; }},
    {"simulated_apex", [](const SweepRow& r) { return r.simulated_apex; }},
    {"index", [](const SweepRow& r) { return static_cast<double>(r.index); }},
    {"predicted_apex", [](const SweepRow& r) { return r.predicted_apex; }},
    {"simulated_energy", [](const SweepRow& r) { return r.simulated_energy; }},
    {"start", nullptr, [](const SweepRow& r) -> const std::string& { return r.start; }},
    {"message", nullptr, [](const SweepRow& r) -> const std::string& { return r.message; }},
};

}  // namespace

void writeSweepMat(const fs::path& path, const SweepTable& table) {
  // sweep.csv's row order (by index), so that row k of every column is the same point.
  std::vector<SweepRow> rows = table.rows;
  std::sort(rows.begin(), rows.end(),
            [](const SweepRow& a, const SweepRow& b) { return a.index < b.index; });
  Fields columns;
  std::vector<std::string> names;
  for (const SweepColumn& column : kSweepColumns) {
    names.push_back(column.name);
    if (column.number) {
      std::vector<double> values;
      for (const SweepRow& r : rows) values.push_back(column.number(r));
      columns.emplace_back(column.name, mat::matrix(values.size(), 1, values));
    } else {
      std::vector<std::string> values;
      for (const SweepRow& r : rows) values.push_back(column.text(r));
      columns.emplace_back(column.name, mat::cellOfText(values, true));
    }
  }
  mat::File file(path, header(kSweepMat));
  writeFormat(file, kSweepMat);
  file.write("parameter", mat::text(table.parameter));
  file.write("task_fingerprint", mat::text(table.task_fingerprint));
  file.write("points", mat::scalar(table.points));
  file.write("columns", mat::cellOfText(names));
  file.write("sweep", mat::structOf(std::move(columns)));
  file.commit();
}

std::vector<fs::path> exportMatFiles(const fs::path& dir) {
  if (!fs::is_directory(dir))
    throw InputError(dir.string(), "", "expected a result folder (of jumpopt solve or sweep)");
  const fs::path solution = dir / "solution.json";
  const fs::path sweep = dir / "sweep.csv";
  if (!fs::exists(solution) && !fs::exists(sweep))
    throw InputError(dir.string(), "",
                     "no solution.json or sweep.csv here: expected a folder written by jumpopt "
                     "solve or jumpopt sweep");
  std::vector<fs::path> written;
  if (fs::exists(solution)) {
    writeSolutionMat(dir / "solution.mat", readSolutionJson(solution));
    written.push_back(dir / "solution.mat");
  }
  if (fs::exists(sweep)) {
    writeSweepMat(dir / "sweep.mat", readSweepCsv(sweep));
    written.push_back(dir / "sweep.mat");
  }
  return written;
}

}  // namespace jumpopt::files
