#include "text_parsing.hpp"

#include <cctype>
#include <cmath>
#include <optional>
#include <sstream>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/number_text.hpp"

namespace jumpopt::cli {

double parseNumber(const std::string& text, const std::string& what) {
  const std::optional<double> value = io::parseFiniteNumber(text);
  if (!value) throw InputError("", what, "expected a finite number, got '" + text + "'");
  return *value;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

std::vector<double> parseList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  for (const std::string& part : split(text, ',')) values.push_back(parseNumber(trim(part), what));
  return values;
}

std::pair<std::string, double> parseAssignment(const std::string& text, const std::string& what) {
  const auto equals = text.find('=');
  const std::string name = trim(text.substr(0, equals));
  if (equals == std::string::npos || name.empty())
    throw InputError("", what, "expected NAME=VALUE, got '" + text + "'");
  return {name, parseNumber(trim(text.substr(equals + 1)), what + " " + name)};
}

}  // namespace jumpopt::cli
