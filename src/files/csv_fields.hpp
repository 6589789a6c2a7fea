#pragma once
// Reading the fields of a result CSV (internal to the library's readers): numbers where an
// empty field or "nan" is a number that does not exist, and column names without their units.
#include <filesystem>
#include <limits>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "jumpopt/files/csv_table.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/names.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files::detail {

/// A CSV number; an empty field, "nan" or "null" is NaN, "inf" and "-inf" (fmt's infinities)
/// are infinite. InputError naming the file, the line and the column otherwise.
inline double csvNumber(const std::string& text, const std::filesystem::path& file, int line,
                        const std::string& column) {
  const std::string t = io::trim(text);
  if (t.empty() || t == "nan" || t == "NaN" || t == "-nan" || t == "null")
    return std::numeric_limits<double>::quiet_NaN();
  if (t == "inf" || t == "-inf")
    return t[0] == '-' ? -std::numeric_limits<double>::infinity()
                       : std::numeric_limits<double>::infinity();
  const std::optional<double> value = io::parseFiniteNumber(t);
  if (!value)
    throw InputError(file.string(), fmt::format("line {}, column {}", line, column),
                     "expected a number, got '" + t + "'");
  return *value;
}

/// A column name without its unit ("p [m]" → "p"), checked as a name: InputError naming the
/// file, the line and the column if it is not one (a result file may come from anyone).
inline std::string checkedColumnName(const std::string& header, const std::filesystem::path& file,
                                     int line, std::size_t column) {
  const std::string name = splitColumnHeader(header).first;
  if (const std::string problem = io::nameProblem(name, io::kMaxLabelBytes); !problem.empty())
    throw InputError(file.string(), fmt::format("line {}, column {}", line, column + 1),
                     "the column name " + problem);
  return name;
}

}  // namespace jumpopt::files::detail
