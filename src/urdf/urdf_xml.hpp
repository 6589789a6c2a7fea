#pragma once
// The URDF's XML, read with tinyxml2 before urdfdom sees it: well-formedness (urdfdom only says
// "failed" on the console, tinyxml2 names the line), the tree checks urdfdom does not make (a
// link with two parents), and the `<jumpopt>` element that exportUrdf() writes.

#include <map>
#include <optional>
#include <string>

#include "jumpopt/urdf/urdf_import.hpp"

namespace jumpopt::urdf::detail {

/// What a `<jumpopt>` element says (all optional).
struct EmbeddedData {
  std::optional<SagittalPlane> plane;
  std::optional<std::string> name;
  std::optional<double> gravity;
  std::optional<std::array<BodyCoordinate, 3>> base;
  std::map<std::string, Motor> motors;         ///< by joint name
  std::map<std::string, double> link_lengths;  ///< by link name
  std::vector<FootSpec> feet;
  /// Not of the element: each joint's position among the file's joints (the model keeps the
  /// file's order of joints, so an exported robot comes back with its coordinates in order).
  std::map<std::string, int> joint_order;
};

/// Checks the text is well-formed XML whose root is `<robot>` and that no link is the child of
/// two joints; returns the `<jumpopt>` element's data. Throws InputError (field "line N" for
/// malformed XML, the link for a second parent, the attribute for a bad `<jumpopt>` value).
EmbeddedData checkXmlAndReadEmbedded(const std::string& text, const std::string& file_label);

/// "xz" | "yz", nullopt for anything else.
std::optional<SagittalPlane> planeFromName(const std::string& name);
const char* planeName(SagittalPlane plane);

}  // namespace jumpopt::urdf::detail
