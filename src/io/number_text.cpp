#include "jumpopt/io/number_text.hpp"

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/text.hpp"

#include <charconv>
#include <cmath>
#include <system_error>
#include <vector>

namespace jumpopt::io {

std::optional<double> parseFiniteNumber(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return std::nullopt;
  text = text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
  // std::from_chars takes no leading '+' (and, unlike std::stod, no hexadecimal without being
  // asked for it).
  if (text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

double requireFiniteNumber(std::string_view text, const std::string& source,
                           const std::string& what) {
  const std::optional<double> value = parseFiniteNumber(text);
  if (!value)
    throw InputError(source, "",
                     "expected a finite decimal number for " + what + ", got '" + trim(text) + "'");
  return *value;
}

RangeText parseRangeText(std::string_view text, const std::string& file, const std::string& field) {
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() != 3)
    throw InputError(file, field, "expected START:STOP:STEP, got '" + std::string(text) + "'");
  RangeText range;
  double* values[] = {&range.start, &range.stop, &range.step};
  const char* names[] = {"START", "STOP", "STEP"};
  for (int i = 0; i < 3; ++i) {
    const std::optional<double> value = parseFiniteNumber(parts[i]);
    if (!value)
      throw InputError(file, field,
                       std::string("expected a finite decimal number for ") + names[i] + ", got '" +
                           trim(parts[i]) + "'");
    *values[i] = *value;
  }
  return range;
}

std::pair<std::string, double> parseAssignment(std::string_view text, const std::string& what) {
  const auto equals = text.find('=');
  const std::string name = trim(text.substr(0, equals));
  if (equals == std::string_view::npos || name.empty())
    throw InputError("", what, "expected NAME=VALUE, got '" + std::string(text) + "'");
  const std::string value = trim(text.substr(equals + 1));
  const std::optional<double> number = parseFiniteNumber(value);
  if (!number)
    throw InputError("", what + " " + name, "expected a finite number, got '" + value + "'");
  return {name, *number};
}

}  // namespace jumpopt::io
