#pragma once
/// @file
/// Every result file jumpopt writes names its format and version, and every reader checks them:
/// a JSON file by its "format" and "version" keys, a CSV file by its first line
/// "# format: NAME, version V". A file of another format or version is an InputError that says
/// what was expected.
#include <string>
#include <string_view>

namespace jumpopt::files {

struct Format {
  std::string_view name;
  int version = 1;
};

inline constexpr Format kSimulationJson{"jumpopt-simulation", 1};
inline constexpr Format kSimulationCsv{"jumpopt-simulation-history", 1};
inline constexpr Format kSolutionJson{"jumpopt-solution", 1};
inline constexpr Format kKnotsCsv{"jumpopt-knots", 1};
inline constexpr Format kMidpointsCsv{"jumpopt-midpoints", 1};
inline constexpr Format kTorqueCsv{"jumpopt-torque-polynomial", 1};
/// Optional in a samples file (people write them by hand): see files/torque_samples.hpp.
inline constexpr Format kTorqueSamplesCsv{"jumpopt-torque-samples", 1};
inline constexpr Format kSearchJson{"jumpopt-search", 1};
inline constexpr Format kSearchCsv{"jumpopt-search-grid", 1};
inline constexpr Format kSweepCsv{"jumpopt-sweep", 1};
inline constexpr Format kSweepSummaryJson{"jumpopt-sweep-summary", 1};

/// "# format: NAME, version V\n": the first line of a CSV file of that format.
std::string csvFormatLine(Format format);

/// Checks that `text` starts with csvFormatLine(format). Throws InputError(file, "line 1", ...)
/// naming the expected format and what the line holds instead.
void checkCsvFormat(std::string_view text, Format format, const std::string& file);

}  // namespace jumpopt::files
