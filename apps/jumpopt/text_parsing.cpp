#include "text_parsing.hpp"

#include <cctype>
#include <cmath>
#include <sstream>

#include "jumpopt/input_error.hpp"

namespace jumpopt::cli {

double parseNumber(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  while (used < text.size() && std::isspace(static_cast<unsigned char>(text[used]))) ++used;
  // std::stod also reads hexadecimal ("0x1" is 1), which task and robot files (YAML) reject.
  const bool hexadecimal = text.find_first_of("xX") != std::string::npos;
  if (used == 0 || used != text.size() || !std::isfinite(value) || hexadecimal)
    throw InputError("", what, "expected a finite number, got '" + text + "'");
  return value;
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
