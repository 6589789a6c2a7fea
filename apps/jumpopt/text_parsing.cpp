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
  for (const std::string& part : io::split(text, ','))
    values.push_back(parseNumber(io::trim(part), what));
  return values;
}

}  // namespace jumpopt::cli
