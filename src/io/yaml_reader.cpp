#include "yaml_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>

#include "jumpopt/io/names.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::io {

namespace {

std::string quoteValue(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string text(s.substr(0, kMax));
  if (s.size() > kMax) text += "...";
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  return "'" + text + "'";
}

std::string joinKeys(std::span<const std::string_view> keys) {
  std::string out;
  for (auto k : keys) {
    if (!out.empty()) out += ", ";
    out += k;
  }
  return out;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string withUnit(std::string_view what, std::string_view unit) {
  std::string text(what);
  if (!unit.empty()) text += fmt::format(" [{}]", unit);
  return text;
}

std::string formatMark(const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return {};
  return fmt::format("line {}, column {}", mark.line + 1, mark.column + 1);
}

/// The child of `node` that `rest` (a field path: "key", "[3]", "key.more", "[3].more") begins
/// with, `rest` then advanced past it and its '.'; nullopt if the node has no such child. A map
/// key is matched whole, the longest first (a name may hold a '.'). The nodes are copied, never
/// assigned: a YAML::Node's assignment writes through to the document.
std::optional<YAML::Node> childAlong(const YAML::Node& node, std::string_view& rest) {
  std::optional<YAML::Node> out;
  std::size_t used = 0;
  if (rest.starts_with('[') && node.IsSequence()) {
    const std::size_t close = rest.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    std::size_t index = 0;
    const char* end = rest.data() + close;
    if (std::from_chars(rest.data() + 1, end, index).ptr != end || index >= node.size())
      return std::nullopt;
    auto it = node.begin();
    for (std::size_t i = 0; i < index; ++i) ++it;
    out.emplace(static_cast<const YAML::Node&>(*it));
    used = close + 1;
  } else if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string& key = it->first.Scalar();
      const bool whole =
          rest.starts_with(key) &&
          (rest.size() == key.size() || rest[key.size()] == '.' || rest[key.size()] == '[');
      if (whole && key.size() > used) {
        out.reset();
        out.emplace(it->second);
        used = key.size();
      }
    }
  }
  if (!out) return std::nullopt;
  rest.remove_prefix(used);
  if (rest.starts_with('.')) rest.remove_prefix(1);
  return out;
}

}  // namespace

// --- YamlValue --------------------------------------------------------------------------------

void YamlValue::fail(const std::string& message) const {
  const std::string where = node_.IsDefined() ? formatMark(node_.Mark()) : std::string();
  throw InputError(*file_, path_, where.empty() ? message : message + " (" + where + ")");
}

void YamlValue::failAt(std::string_view field, const std::string& message) const {
  std::optional<YAML::Node> deepest(node_);
  std::string_view rest = field;
  while (!rest.empty()) {
    std::optional<YAML::Node> child = childAlong(*deepest, rest);
    if (!child) break;
    deepest.reset();  // not assigned: that would write into the document
    deepest.emplace(*child);
  }
  const std::string path = path_.empty() || field.empty() ? path_ + std::string(field)
                                                          : path_ + "." + std::string(field);
  YamlValue(*deepest, path, *file_).fail(message);
}

std::string YamlValue::describe() const {
  if (!node_.IsDefined() || node_.IsNull()) return "nothing (an empty value)";
  if (node_.IsMap()) return "a map";
  if (node_.IsSequence()) return fmt::format("a list of {} item(s)", node_.size());
  return quoteValue(node_.Scalar());
}

double YamlValue::number(std::string_view unit) const {
  if (node_.IsDefined() && node_.IsScalar()) {
    if (const auto value = parseFiniteNumber(node_.Scalar())) return *value;
  }
  std::string hint;
  if (node_.IsDefined() && node_.IsScalar()) {
    const std::string s = trim(node_.Scalar());
    if (s.ends_with("deg") || s.ends_with("rad")) hint = " (units are accepted only for angles)";
  }
  fail(fmt::format("expected {}, got {}{}", withUnit("a number", unit), describe(), hint));
}

double YamlValue::nonNegative(std::string_view unit) const {
  const double value = number(unit);
  if (value < 0.0)
    fail(fmt::format("expected {} >= 0, got {}", withUnit("a number", unit), node_.Scalar()));
  return value;
}

double YamlValue::positive(std::string_view unit) const {
  const double value = number(unit);
  if (!(value > 0.0))
    fail(fmt::format("expected {} > 0, got {}", withUnit("a number", unit), node_.Scalar()));
  return value;
}

double YamlValue::angle() const {
  if (node_.IsDefined() && node_.IsScalar()) {
    const std::string trimmed = trim(node_.Scalar());
    std::string_view s = trimmed;
    double scale = 1.0;
    if (s.ends_with("deg")) {
      scale = std::numbers::pi / 180.0;
      s.remove_suffix(3);
    } else if (s.ends_with("rad")) {
      s.remove_suffix(3);
    }
    if (const auto value = parseFiniteNumber(s)) return *value * scale;
  }
  fail(fmt::format("expected an angle (a number [rad], or a string like '90 deg' or '1.57 rad'), "
                   "got {}",
                   describe()));
}

std::string YamlValue::text() const {
  if (node_.IsDefined() && node_.IsScalar() && !trim(node_.Scalar()).empty()) return node_.Scalar();
  fail("expected a name (text), got " + describe());
}

std::string YamlValue::name() const {
  std::string value = text();
  if (const std::string problem = nameProblem(value); !problem.empty()) fail("the name " + problem);
  return value;
}

int YamlValue::choice(std::initializer_list<std::string_view> choices) const {
  return choice(std::span<const std::string_view>(choices.begin(), choices.size()));
}

int YamlValue::choice(std::span<const std::string_view> choices) const {
  if (node_.IsDefined() && node_.IsScalar()) {
    int index = 0;
    for (auto c : choices) {
      if (node_.Scalar() == c) return index;
      ++index;
    }
  }
  fail(fmt::format("expected one of {}, got {}", joinKeys(choices), describe()));
}

Eigen::Vector2d YamlValue::vec2(std::string_view unit) const {
  if (!node_.IsDefined() || !node_.IsSequence() || node_.size() != 2)
    fail(fmt::format("expected a list of two numbers [x, z]{}, got {}",
                     unit.empty() ? "" : fmt::format(" [{}]", unit), describe()));
  const auto items = list();
  return Eigen::Vector2d(items[0].number(unit), items[1].number(unit));
}

std::pair<double, double> YamlValue::anglePair() const {
  if (!node_.IsDefined() || !node_.IsSequence() || node_.size() != 2)
    fail("expected a list of two angles [lower, upper], got " + describe());
  const auto items = list();
  return {items[0].angle(), items[1].angle()};
}

std::pair<double, double> YamlValue::numberPair(std::string_view unit) const {
  if (!node_.IsDefined() || !node_.IsSequence() || node_.size() != 2)
    fail(fmt::format("expected a list of two numbers [lower, upper]{}, got {}",
                     unit.empty() ? "" : fmt::format(" [{}]", unit), describe()));
  const auto items = list();
  return {items[0].number(unit), items[1].number(unit)};
}

std::vector<YamlValue> YamlValue::list() const {
  if (!node_.IsDefined() || !node_.IsSequence()) fail("expected a list, got " + describe());
  std::vector<YamlValue> items;
  items.reserve(node_.size());
  std::size_t i = 0;
  for (auto it = node_.begin(); it != node_.end(); ++it, ++i)
    items.emplace_back(*it, fmt::format("{}[{}]", path_, i), *file_);
  return items;
}

YamlMap YamlValue::map(std::initializer_list<std::string_view> allowed) const {
  if (!node_.IsDefined() || !node_.IsMap())
    fail(fmt::format("expected a map with the fields {}, got {}", joinKeys(allowed), describe()));
  std::vector<std::pair<std::string, YAML::Node>> entries;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key = it->first;
    const std::string key_name = key.IsScalar() ? key.Scalar() : std::string("?");
    const YamlValue key_value(key, path_.empty() ? key_name : path_ + "." + key_name, *file_);
    if (!key.IsScalar())
      fail("expected field names as keys, got a key that is " + key_value.describe());
    const std::string& name = key.Scalar();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string suggestion;
      std::size_t best = 3;
      for (auto a : allowed) {
        const std::size_t d = editDistance(name, a);
        if (d < best) {
          best = d;
          suggestion = fmt::format(" (did you mean '{}'?)", a);
        }
      }
      key_value.fail(fmt::format("unknown field '{}'{}; allowed fields: {}", name, suggestion,
                                 joinKeys(allowed)));
    }
    for (const auto& entry : entries)
      if (entry.first == name) key_value.fail(fmt::format("duplicate field '{}'", name));
    entries.emplace_back(name, it->second);
  }
  return YamlMap(*this, std::move(entries));
}

std::vector<std::pair<std::string, YamlValue>> YamlValue::namedEntries(
    std::string_view what) const {
  if (!node_.IsDefined() || !node_.IsMap())
    fail(fmt::format("expected {}, got {}", what, describe()));
  std::vector<std::pair<std::string, YamlValue>> entries;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const YAML::Node key = it->first;
    const std::string key_name = key.IsScalar() ? key.Scalar() : std::string("?");
    const YamlValue key_value(key, path_.empty() ? key_name : path_ + "." + key_name, *file_);
    if (!key.IsScalar()) fail("expected names as keys, got a key that is " + key_value.describe());
    // yaml-cpp keeps both entries of a repeated key; the map would silently take the last one.
    for (const auto& [name, first] : entries)
      if (name == key_name) {
        const std::string where = formatMark(first.node().Mark());
        key_value.fail(fmt::format("duplicate key '{}'{}", key_name,
                                   where.empty() ? "" : " (first given at " + where + ")"));
      }
    entries.emplace_back(key_name, YamlValue(it->second, key_value.path(), *file_));
  }
  return entries;
}

// --- YamlMap ----------------------------------------------------------------------------------

const YAML::Node* YamlMap::find(std::string_view key) const {
  for (const auto& entry : entries_)
    if (entry.first == key) return &entry.second;
  return nullptr;
}

std::string YamlMap::childPath(std::string_view key) const {
  return self_.path().empty() ? std::string(key) : self_.path() + "." + std::string(key);
}

YamlValue YamlMap::required(std::string_view key) const {
  if (const YAML::Node* node = find(key)) return YamlValue(*node, childPath(key), self_.file());
  // Report at the missing field's path, located at the map that should hold it.
  const std::string where = formatMark(self_.node().Mark());
  const std::string message = fmt::format("missing required field '{}'", key);
  throw InputError(self_.file(), childPath(key),
                   where.empty() ? message : fmt::format("{} (in the map at {})", message, where));
}

std::optional<YamlValue> YamlMap::optional(std::string_view key) const {
  if (const YAML::Node* node = find(key)) return YamlValue(*node, childPath(key), self_.file());
  return std::nullopt;
}

double YamlMap::numberOr(std::string_view key, double fallback, std::string_view unit) const {
  const auto value = optional(key);
  return value ? value->number(unit) : fallback;
}

double YamlMap::nonNegativeOr(std::string_view key, double fallback, std::string_view unit) const {
  const auto value = optional(key);
  return value ? value->nonNegative(unit) : fallback;
}

std::string YamlMap::textOr(std::string_view key, const std::string& fallback) const {
  const auto value = optional(key);
  return value ? value->text() : fallback;
}

std::string YamlMap::nameOr(std::string_view key, const std::string& fallback) const {
  const auto value = optional(key);
  return value ? value->name() : fallback;
}

// --- documents and files ----------------------------------------------------------------------

namespace {

/// Records where each document starts; the content itself is read by YAML::Load.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

YamlValue parseYamlDocument(const std::string& text, const std::string& file) {
  // YAML::LoadAll never returns on a stray ',' at the top level (yaml-cpp 0.7 produces an empty
  // document without consuming the token, forever), and YAML::Load silently ignores everything
  // after the first document. So: Load the first document, then walk at most two documents with
  // the event parser to find content that Load ignored.
  YAML::Node document;
  try {
    document = YAML::Load(text);
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentStarts documents;
    for (int i = 0; i < 2 && parser.HandleNextDocument(documents); ++i) {
    }
    if (documents.starts.size() > 1) {
      const YAML::Mark& mark = documents.starts[1];
      // yaml-cpp's mark may lie past the end of the text (fuzz_task_file: a file with NUL
      // bytes, finding 9), where std::string::compare throws std::out_of_range.
      const bool explicit_start = mark.pos >= 0 &&
                                  static_cast<std::size_t>(mark.pos) <= text.size() &&
                                  text.compare(static_cast<std::size_t>(mark.pos), 3, "---") == 0;
      throw InputError(file, "",
                       explicit_start
                           ? fmt::format("expected one YAML document, found a second one at {}",
                                         formatMark(mark))
                           : fmt::format("YAML syntax error at {}: unexpected content after the "
                                         "end of the document",
                                         formatMark(mark)));
    }
  } catch (const YAML::ParserException& e) {
    const std::string where = formatMark(e.mark);
    throw InputError(file, "",
                     fmt::format("YAML syntax error{}: {}", where.empty() ? "" : " at " + where,
                                 e.msg));
  } catch (const YAML::Exception& e) {
    throw InputError(file, "", fmt::format("cannot parse the YAML: {}", e.what()));
  }
  return YamlValue(document, "", file);
}

}  // namespace jumpopt::io
