#pragma once
// Reading a result file's JSON (internal to the library's readers): the document parsed with
// the file's name in every error, and a Reader whose accessors name the field and what was
// expected, so that a reader of a file that may come from someone else never throws a raw
// nlohmann type_error.
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jumpopt/files/format.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/names.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files::detail {

using json = nlohmann::json;
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The file's JSON document; InputError naming the file for unreadable text or invalid JSON.
inline json parseJsonFile(const std::filesystem::path& file) {
  try {
    return json::parse(io::readTextFile(file.string(), io::kMaxResultFileBytes));
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double's range ("1e400").
    throw InputError(file.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

/// `read()`'s result; a nlohmann exception that escapes it (a reader's unguarded access to a
/// value of the wrong type) becomes an InputError naming the file, never a raw type_error.
template <class Read>
auto guardedRead(const std::filesystem::path& file, Read read) -> decltype(read()) {
  try {
    return read();
  } catch (const json::exception& e) {
    throw InputError(file.string(), "",
                     std::string("a value of an unexpected type or shape: ") + e.what());
  }
}

/// Reads fields of one JSON document, naming the file and the field in every error.
class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& expected) const {
    throw InputError(file_.string(), field, expected);
  }
  const json& require(const json& object, const std::string& key, const std::string& field) const {
    if (!object.is_object()) fail(parentOf(field), "expected an object");
    auto it = object.find(key);
    if (it == object.end()) fail(field, "missing (expected " + std::string(expectedFor(key)) + ")");
    return *it;
  }
  /// A number; null (NaN written by the library) and an absent key read as NaN, so does a key
  /// of an absent (null) object; a parent that is not an object is an error.
  double number(const json& object, const std::string& key, const std::string& field) const {
    if (!isObjectOrNull(object, field)) return kNaN;
    auto it = object.find(key);
    if (it == object.end() || it->is_null()) return kNaN;
    if (!it->is_number()) fail(field, "expected a number or null");
    return it->get<double>();
  }
  /// A whole number an int holds; null and an absent key read as `missing`. (A cast of any other
  /// double to int is undefined behaviour, and a count of 2.5 is no count.)
  int integer(const json& object, const std::string& key, const std::string& field,
              int missing) const {
    const double value = number(object, key, field);
    if (std::isnan(value)) return missing;
    if (!(value == std::floor(value) && std::abs(value) <= std::numeric_limits<int>::max()))
      fail(field, "expected a whole number");
    return static_cast<int>(value);
  }
  /// true or false; null and an absent key read as `missing`.
  bool boolean(const json& object, const std::string& key, const std::string& field,
               bool missing) const {
    if (!object.is_object()) return missing;
    auto it = object.find(key);
    if (it == object.end() || it->is_null()) return missing;
    if (!it->is_boolean()) fail(field, "expected true or false");
    return it->get<bool>();
  }
  /// The value of `key`, or null when `object` is not an object or has no such key: nlohmann's
  /// value(key, default) throws a raw type_error for a non-object.
  const json& member(const json& object, const std::string& key) const {
    static const json null;
    if (!object.is_object()) return null;
    auto it = object.find(key);
    return it == object.end() ? null : *it;
  }
  std::string string(const json& object, const std::string& key, const std::string& field) const {
    if (!isObjectOrNull(object, field)) return {};
    auto it = object.find(key);
    if (it == object.end() || it->is_null()) return {};
    if (!it->is_string()) fail(field, "expected a string");
    return it->get<std::string>();
  }
  /// InputError naming `field` unless `name` is a name (io::nameProblem) of at most
  /// `max_bytes` bytes: names in a result file reach figures, pages and terminals as names from
  /// a robot file do, and the file may come from anyone.
  void checkName(const std::string& name, const std::string& field,
                 std::size_t max_bytes = io::kMaxNameBytes) const {
    if (const std::string problem = io::nameProblem(name, max_bytes); !problem.empty())
      fail(field, "the name " + problem);
  }
  /// A name (checkName), or "" when the key is absent or null.
  std::string name(const json& object, const std::string& key, const std::string& field,
                   std::size_t max_bytes = io::kMaxNameBytes) const {
    std::string value = string(object, key, field);
    if (!value.empty()) checkName(value, field, max_bytes);
    return value;
  }
  /// An array of names (checkName), the field of each named by its index.
  std::vector<std::string> names(const json& value, const std::string& field,
                                 std::size_t max_bytes = io::kMaxNameBytes) const {
    std::vector<std::string> out = strings(value, field);
    for (std::size_t i = 0; i < out.size(); ++i)
      checkName(out[i], fmt::format("{}[{}]", field, i), max_bytes);
    return out;
  }
  /// Checks that every key of the object `value` is a name (checkName); the field of a bad key
  /// is named by its position, not by the key itself.
  void checkKeys(const json& value, const std::string& field,
                 std::size_t max_bytes = io::kMaxNameBytes) const {
    if (!value.is_object()) return;
    std::size_t i = 0;
    for (const auto& item : value.items())
      checkName(item.key(), fmt::format("{} (key {})", field, ++i), max_bytes);
  }
  std::vector<std::string> strings(const json& value, const std::string& field) const {
    if (!value.is_array()) fail(field, "expected an array of strings");
    std::vector<std::string> out;
    for (const json& item : value) {
      if (!item.is_string()) fail(field, "expected an array of strings");
      out.push_back(item.get<std::string>());
    }
    return out;
  }
  std::vector<double> numbers(const json& value, const std::string& field) const {
    if (!value.is_array()) fail(field, "expected an array of numbers");
    std::vector<double> out;
    out.reserve(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) {
      const json& item = value[i];
      if (item.is_null())
        out.push_back(kNaN);
      else if (item.is_number())
        out.push_back(item.get<double>());
      else
        fail(fmt::format("{}[{}]", field, i), "expected a number or null");
    }
    return out;
  }
  /// An object of named arrays of numbers, each of length `size`.
  std::map<std::string, std::vector<double>> series(const json& value, const std::string& field,
                                                    std::size_t size) const {
    std::map<std::string, std::vector<double>> out;
    if (value.is_null()) return out;
    if (!value.is_object()) fail(field, "expected an object of arrays of numbers");
    checkKeys(value, field, io::kMaxLabelBytes);  // labels: "q.hip", "foot.rail.x"
    for (const auto& [name, array] : value.items()) {
      std::vector<double> values = numbers(array, field + "." + name);
      if (values.size() != size)
        fail(field + "." + name,
             fmt::format("expected {} values (one per sample), got {}", size, values.size()));
      out[name] = std::move(values);
    }
    return out;
  }
  void checkFormat(const json& doc, Format format) const {
    if (!doc.is_object()) fail("", "expected a JSON object");
    const std::string got = string(doc, "format", "format");
    if (got != format.name)
      fail("format", fmt::format("expected \"{}\", got \"{}\"", format.name, got));
    const double version = number(doc, "version", "version");
    if (version != format.version)
      fail("version", fmt::format("expected version {}", format.version));
  }

 private:
  /// True for an object; false for null (an absent parent); fails for any other value.
  bool isObjectOrNull(const json& object, const std::string& field) const {
    if (object.is_object()) return true;
    if (!object.is_null()) fail(parentOf(field), "expected an object");
    return false;
  }
  static std::string parentOf(const std::string& field) {
    const auto dot = field.rfind('.');
    return dot == std::string::npos ? std::string() : field.substr(0, dot);
  }
  static const char* expectedFor(const std::string& key) {
    if (key == "history" || key == "knots" || key == "summary") return "an object";
    if (key == "coordinates" || key == "actuators") return "an array of names";
    return "a value";
  }
  std::filesystem::path file_;
};

}  // namespace jumpopt::files::detail
