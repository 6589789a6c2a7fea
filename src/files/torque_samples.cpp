#include "jumpopt/files/torque_samples.hpp"

#include <fstream>
#include <optional>

#include <fmt/format.h>

#include "jumpopt/files/format.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files {

namespace {

/// The header's checks: its width, and that it is names (a file without a header would
/// otherwise lose its first sample).
void checkHeader(const std::vector<std::string>& fields, int columns, const std::string& file,
                 const std::string& where) {
  if (static_cast<int>(fields.size()) != columns)
    throw InputError(file, where,
                     fmt::format("expected a header with {} columns (t [s], then one torque "
                                 "[N m] per actuator), got {}",
                                 columns, fields.size()));
  if (io::parseFiniteNumber(fields[0]))
    throw InputError(file, where, "expected a header line of column names, got numbers");
}

std::vector<double> rowValues(const std::vector<std::string>& fields, const std::string& file,
                              const std::string& where) {
  std::vector<double> values;
  for (const std::string& field : fields) {
    const std::string text = io::trim(field);
    const std::optional<double> value = io::parseFiniteNumber(text);
    if (!value) throw InputError(file, where, "expected a finite number, got '" + text + "'");
    values.push_back(*value);
  }
  return values;
}

}  // namespace

TorqueSamples readTorqueSamplesCsv(const std::filesystem::path& file, int actuators) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw InputError(name, "", "cannot open the torque file");
  const int columns = 1 + actuators;
  TorqueSamples samples;
  std::vector<std::vector<double>> rows;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    const std::string text = io::trim(line);
    // A format line is optional, but if there is one it must be this format's.
    if (line_number == 1 && text.rfind("# format:", 0) == 0)
      checkCsvFormat(text, kTorqueSamplesCsv, name);
    if (text.empty() || text[0] == '#') continue;
    const std::vector<std::string> fields = io::split(text, ',');
    const std::string where = "line " + std::to_string(line_number);
    if (samples.columns.empty()) {
      checkHeader(fields, columns, name, where);
      for (const std::string& field : fields) samples.columns.push_back(io::trim(field));
      continue;
    }
    if (static_cast<int>(fields.size()) != columns)
      throw InputError(name, where,
                       fmt::format("expected {} values, got {}", columns, fields.size()));
    std::vector<double> values = rowValues(fields, name, where);
    if (!samples.times.empty() && !(values[0] > samples.times.back()))
      throw InputError(name, where, "the times must increase strictly");
    samples.times.push_back(values[0]);
    rows.emplace_back(values.begin() + 1, values.end());
  }
  if (samples.times.empty()) throw InputError(name, "", "no torque samples");
  samples.torque.resize(static_cast<Eigen::Index>(rows.size()), actuators);
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int k = 0; k < actuators; ++k)
      samples.torque(static_cast<Eigen::Index>(r), k) = rows[r][k];
  return samples;
}

std::string torqueSamplesCsv(const TorqueSamples& samples) {
  std::string out = csvFormatLine(kTorqueSamplesCsv);
  for (std::size_t c = 0; c < samples.columns.size(); ++c)
    out += (c ? "," : "") + samples.columns[c];
  out += '\n';
  for (std::size_t r = 0; r < samples.times.size(); ++r) {
    out += fmt::format("{}", samples.times[r]);
    for (Eigen::Index k = 0; k < samples.torque.cols(); ++k)
      out += fmt::format(",{}", samples.torque(static_cast<Eigen::Index>(r), k));
    out += '\n';
  }
  return out;
}

}  // namespace jumpopt::files
