// ImportReport::text() and the command line's foot specification (urdf_import.hpp).

#include <string_view>

#include <fmt/format.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/urdf/urdf_import.hpp"

namespace jumpopt::urdf {

std::string ImportReport::text() const {
  std::string out;
  const auto section = [&out](const char* title, const std::vector<std::string>& items) {
    out += fmt::format("{}:{}\n", title, items.empty() ? " none" : "");
    for (const std::string& item : items) out += "  " + item + "\n";
  };
  section("coordinates from the URDF", coordinates);
  section("merged", merged);
  section("locked", locked);
  section("dropped", dropped);
  section("assumed", assumptions);
  return out;
}

FootSpec parseFootSpec(const std::string& text, const std::string& what) {
  const auto bad = [&](const std::string& why) {
    return InputError("", what,
                      fmt::format("'{}': {} (expected NAME=LINK or NAME=LINK@X,Y,Z)", text, why));
  };
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) throw bad("no NAME=");
  FootSpec foot;
  foot.name = text.substr(0, equals);
  const std::size_t at = text.find('@', equals);
  foot.link =
      text.substr(equals + 1, at == std::string::npos ? std::string::npos : at - equals - 1);
  if (foot.link.empty()) throw bad("no link");
  if (at == std::string::npos) return foot;
  Eigen::Vector3d point;
  std::size_t start = at + 1;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', start);
    if ((i < 2) != (comma != std::string::npos)) throw bad("the point needs three numbers");
    const std::optional<double> value =
        io::parseFiniteNumber(std::string_view(text).substr(start, comma - start));
    if (!value) throw bad("the point needs three numbers");
    point[i] = *value;
    start = comma + 1;
  }
  foot.point = point;
  return foot;
}

}  // namespace jumpopt::urdf
