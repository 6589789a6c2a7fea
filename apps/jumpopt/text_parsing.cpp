#include "text_parsing.hpp"

#include <cctype>
#include <cmath>
#include <optional>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::cli {

double parseNumber(const std::string& text, const std::string& what) {
  const std::optional<double> value = io::parseFiniteNumber(text);
  if (!value) throw InputError("", what, "expected a finite number, got '" + text + "'");
  return *value;
}

std::vector<double> parseList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  if (text.empty()) return values;  // io::split("") is {""}: "" is an empty list, as before
  for (const std::string& part : io::split(text, ',')) values.push_back(parseNumber(io::trim(part), what));
  return values;
}

std::pair<std::string, double> parseAssignment(const std::string& text, const std::string& what) {
  const auto equals = text.find('=');
  const std::string name = io::trim(text.substr(0, equals));
  if (equals == std::string::npos || name.empty())
    throw InputError("", what, "expected NAME=VALUE, got '" + text + "'");
  return {name, parseNumber(io::trim(text.substr(equals + 1)), what + " " + name)};
}

}  // namespace jumpopt::cli
