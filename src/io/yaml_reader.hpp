#pragma once
// Private helper of the file loaders: typed, validated access to a YAML document that reports
// every problem as an InputError naming the file, the field path and (when known) the line.
//
// The reader never uses yaml-cpp's key lookup or conversions (which can throw their own
// exceptions or silently create nodes); it iterates maps itself, so duplicate and unknown keys are
// caught and every value is converted by code here.

#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "jumpopt/input_error.hpp"

namespace jumpopt::io {

class YamlMap;

/// A node of the document together with its field path ("joints[1].link.mass").
class YamlValue {
 public:
  YamlValue(YAML::Node node, std::string path, const std::string& file)
      : node_(std::move(node)), path_(std::move(path)), file_(&file) {}

  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  const YAML::Node& node() const { return node_; }

  /// A finite number. `unit` (e.g. "kg") only decorates the error message.
  double number(std::string_view unit = {}) const;
  /// A finite number >= 0.
  double nonNegative(std::string_view unit = {}) const;
  /// A finite number > 0.
  double positive(std::string_view unit = {}) const;
  /// An angle in radians: a number, or a string "<number> deg" / "<number> rad".
  double angle() const;
  /// A scalar, as text (non-empty).
  std::string text() const;
  /// A name: text that io::nameProblem() accepts (names reach figures, pages and terminals).
  std::string name() const;
  /// One of `choices`; returns its index.
  int choice(std::initializer_list<std::string_view> choices) const;
  int choice(std::span<const std::string_view> choices) const;
  /// A list of exactly two numbers [a, b].
  Eigen::Vector2d vec2(std::string_view unit = "m") const;
  /// A list of exactly two angles [lower, upper].
  std::pair<double, double> anglePair() const;
  /// [lower, upper] as two numbers in `unit` (bounds; the order is the caller's to check).
  std::pair<double, double> numberPair(std::string_view unit) const;
  /// The elements of a list.
  std::vector<YamlValue> list() const;
  /// A map whose keys must all be in `allowed` (and not repeated).
  YamlMap map(std::initializer_list<std::string_view> allowed) const;
  /// A map whose keys the file chooses (names of feet, joints, links, coordinates): its entries
  /// in file order, each value with its path. Every key a scalar, none repeated; `what`
  /// describes the map in the error for a value that is not one ("a map from foot names to
  /// positions").
  std::vector<std::pair<std::string, YamlValue>> namedEntries(std::string_view what) const;

  /// Throws InputError for this field, adding the line and column when known.
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws InputError for `field`, a path below this node as the library's checks name a
  /// task's fields ("phases[2].touch_down_posture.knee"), at the line and column of the deepest
  /// node of that path the document holds (a field left at its default has none of its own).
  [[noreturn]] void failAt(std::string_view field, const std::string& message) const;
  /// A short description of what the node holds, for "expected X, got Y" messages.
  std::string describe() const;

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* file_;
};

/// A checked map: each allowed key at most once, no other key.
class YamlMap {
 public:
  YamlMap(YamlValue self, std::vector<std::pair<std::string, YAML::Node>> entries)
      : self_(std::move(self)), entries_(std::move(entries)) {}

  const YamlValue& self() const { return self_; }
  bool has(std::string_view key) const { return find(key) != nullptr; }
  /// The value of a required key; throws "missing required field" if absent.
  YamlValue required(std::string_view key) const;
  std::optional<YamlValue> optional(std::string_view key) const;

  double numberOr(std::string_view key, double fallback, std::string_view unit = {}) const;
  double nonNegativeOr(std::string_view key, double fallback, std::string_view unit = {}) const;
  std::string textOr(std::string_view key, const std::string& fallback) const;
  std::string nameOr(std::string_view key, const std::string& fallback) const;

 private:
  const YAML::Node* find(std::string_view key) const;
  std::string childPath(std::string_view key) const;

  YamlValue self_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

/// Parses a whole document. Syntax errors become InputError(file, "", "YAML syntax error at line
/// L, column C: ..."). An empty document is reported as such.
YamlValue parseYamlDocument(const std::string& text, const std::string& file);

}  // namespace jumpopt::io
