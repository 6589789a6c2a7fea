#include "jumpopt/files/csv_table.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "csv_fields.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/csv.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/names.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files {

std::pair<std::string, std::string> splitColumnHeader(const std::string& header) {
  const std::string h = io::trim(header);
  const auto bracket = h.rfind(" [");
  if (bracket == std::string::npos || h.back() != ']') return {h, ""};
  return {io::trim(h.substr(0, bracket)), h.substr(bracket + 2, h.size() - bracket - 3)};
}

std::string columnHeader(const std::string& name, const std::string& unit) {
  const bool looks_like_unit =
      !name.empty() && name.back() == ']' && name.find(" [") != std::string::npos;
  if (unit.empty() && !looks_like_unit) return io::csvField(name);
  return io::csvField(name + " [" + unit + "]");
}

const std::vector<double>& CsvTable::column(const std::string& name,
                                            const std::string& file) const {
  const auto it = numbers.find(name);
  if (it == numbers.end()) throw InputError(file, "header", "expected a column '" + name + "'");
  return it->second;
}

CsvTable parseCsvTable(const std::string& text, Format format, const std::string& file,
                       const std::vector<std::string>& text_columns) {
  checkCsvFormat(text, format, file);
  CsvTable table;
  const std::vector<std::string> lines = io::split(text, '\n');
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string line = io::trim(lines[i]);
    const std::string where = fmt::format("line {}", i + 1);
    if (line.empty()) continue;
    if (line[0] == '#') {
      table.comments.push_back(io::trim(line.substr(1)));
      continue;
    }
    const std::vector<std::string> fields = io::splitCsvLine(line);
    if (table.names.empty()) {
      for (const std::string& f : fields) {
        const auto [name, unit] = splitColumnHeader(f);
        if (const std::string problem = io::nameProblem(name, io::kMaxLabelBytes); !problem.empty())
          throw InputError(file, fmt::format("{}, column {}", where, table.names.size() + 1),
                           "the column name " + problem);
        if (std::count(table.names.begin(), table.names.end(), name))
          throw InputError(file, where,
                           "expected a header of distinct column names, got '" + f + "'");
        table.names.push_back(name);
        table.units.push_back(unit);
      }
      continue;
    }
    if (fields.size() != table.names.size())
      throw InputError(file, where,
                       fmt::format("expected {} fields, got {}", table.names.size(),
                                   fields.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string& name = table.names[c];
      if (std::count(text_columns.begin(), text_columns.end(), name)) {
        table.text[name].push_back(fields[c]);
        continue;
      }
      table.numbers[name].push_back(
          detail::csvNumber(fields[c], file, static_cast<int>(i + 1), name));
    }
    ++table.rows;
  }
  if (table.names.empty()) throw InputError(file, "", "expected a header line");
  return table;
}

}  // namespace jumpopt::files
