#pragma once
/// @file
/// Numbers written as text, read one way everywhere: robot and task files (YAML), command-line
/// options, sweep ranges.
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace jumpopt::io {

/// The whole text (surrounding blanks ignored) as a finite decimal number, e.g. "0.3", "+2",
/// "1e-3"; nullopt for anything else: trailing text, "inf", "nan", hexadecimal ("0x1", which
/// std::stod would read as 1) or a number beyond double's range.
std::optional<double> parseFiniteNumber(std::string_view text);

/// parseFiniteNumber(text), or InputError(source, "", "expected a finite decimal number for
/// WHAT, got 'TEXT'") — `source` is the file or the option the text came from.
double requireFiniteNumber(std::string_view text, const std::string& source,
                           const std::string& what);

/// START:STOP:STEP as written: three finite numbers (what a sweep and a grid search then make of
/// them is theirs: trajopt::sweepGrid, sim::GridRange).
struct RangeText {
  double start = 0.0, stop = 0.0, step = 0.0;
};

/// "START:STOP:STEP" (blanks around the numbers allowed). InputError(file, field, ...) for
/// another count of parts ("expected START:STOP:STEP, got '...'") or a part that is not a finite
/// decimal number ("expected a finite decimal number for STEP, got '...'").
RangeText parseRangeText(std::string_view text, const std::string& file, const std::string& field);

/// "NAME=VALUE" with a finite number VALUE (blanks around either allowed). InputError with
/// field `what` for a missing '=' or name, field "WHAT NAME" for a bad number.
std::pair<std::string, double> parseAssignment(std::string_view text, const std::string& what);

}  // namespace jumpopt::io
