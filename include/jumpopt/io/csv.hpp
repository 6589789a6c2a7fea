#pragma once
/// @file
/// Reading one line of a CSV file (RFC 4180 quoting), shared by the readers of result files.
#include <string>
#include <vector>

namespace jumpopt::io {

/// The fields of one CSV line: commas separate, double quotes enclose a field that may hold
/// commas, and "" inside quotes is one quote; a trailing carriage return is dropped.
std::vector<std::string> splitCsvLine(const std::string& line);

}  // namespace jumpopt::io
