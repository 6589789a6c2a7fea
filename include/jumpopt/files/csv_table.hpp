#pragma once
/// @file
/// The reader every numeric CSV result file shares (knots.csv, midpoints.csv, torque.csv): the
/// format line, comment lines, one header of names with units in brackets, then rows of numbers
/// ("nan" for a missing value). Text fields are not numbers: a column listed in `text_columns`
/// is kept as text.
#include <map>
#include <string>
#include <vector>

#include "jumpopt/files/format.hpp"

namespace jumpopt::files {

struct CsvTable {
  std::vector<std::string> names;     ///< bare column names, e.g. "q.hip"
  std::vector<std::string> units;     ///< "rad", or "" without a unit
  std::vector<std::string> comments;  ///< the '#' lines after the format line, without '# '
  std::map<std::string, std::vector<double>> numbers;    ///< by bare name
  std::map<std::string, std::vector<std::string>> text;  ///< the text columns, by bare name
  std::size_t rows = 0;
  /// The column `name`; InputError naming `file` if there is none.
  const std::vector<double>& column(const std::string& name, const std::string& file) const;
};

/// Throws InputError naming `file`, the line and the column.
CsvTable parseCsvTable(const std::string& text, Format format, const std::string& file,
                       const std::vector<std::string>& text_columns = {});

/// "name [unit]" → {"name", "unit"}; "name" → {"name", ""}. The unit is the last bracket, so a
/// name may hold " [" itself: "q.hip [x] []" → {"q.hip [x]", ""}.
std::pair<std::string, std::string> splitColumnHeader(const std::string& header);

/// The header field of a column, the inverse of splitColumnHeader() after io::splitCsvLine():
/// "name [unit]", or "name" without a unit, as one CSV field (io::csvField()). A name that would
/// read as having a unit ("hip [x]") gets an empty one ("hip [x] []"); an ordinary name is
/// written as before.
std::string columnHeader(const std::string& name, const std::string& unit);

}  // namespace jumpopt::files
