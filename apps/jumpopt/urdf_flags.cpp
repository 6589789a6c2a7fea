#include "urdf_flags.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"
#include "text_parsing.hpp"

namespace jumpopt::cli {

void addImportFlags(CLI::App& command, ImportFlags& f) {
  command.add_option("--plane", f.plane, "Sagittal plane: xz (pitch about y, default) | yz");
  command.add_option("--base", f.base,
                     "floating: x, z, pitch free (default); guided: x on a guide at 0, pitch "
                     "fixed at 0 (a vertical rail, as robots/single_dof_leg.yaml)");
  command.add_option("--guide", f.guide, "AXIS[=VALUE]: hold body x, z or alpha by a guide");
  command.add_option("--fix", f.fix, "AXIS[=VALUE]: body x, z or alpha not a coordinate");
  command.add_option("--friction", f.friction, "AXIS=F: Coulomb friction of the body's guide");
  command.add_option("--foot", f.feet,
                     "NAME=LINK[@X,Y,Z]: a point foot on a link (default point: the centre of "
                     "its collision sphere)");
  command.add_option("--rail", f.rails, "FOOT=x|z[:F]: a guide rail holding the foot's x or z");
  command.add_option("--lock", f.lock, "JOINT=VALUE: merge a joint as fixed at an angle [rad]");
  command.add_option("--passive", f.passive, "JOINT: import a joint without its motor");
  command.add_option("--gear-ratio", f.gear, "[JOINT=]G: gear ratio (default 1)");
  command.add_option("--corner-speed", f.corner,
                     "[JOINT=]W: motor speed where the torque starts to fall [rad/s] (default 0.9 "
                     "x no-load speed)");
  command.add_option("--gravity", f.gravity, "[m/s^2] (default 9.81)");
  command.add_option("--name", f.name, "Robot name (default the URDF's)");
}

namespace {

int axisIndex(const std::string& axis, const std::string& what) {
  for (int a = 0; a < 3; ++a) {
    if (axis == kBodyAxisNames[a]) return a;
  }
  throw InputError("", what, "'" + axis + "': expected x, z or alpha");
}

// AXIS or AXIS=VALUE.
std::pair<int, double> axisValue(const std::string& text, const std::string& what) {
  const std::size_t equals = text.find('=');
  if (equals == std::string::npos) return {axisIndex(io::trim(text), what), 0.0};
  return {axisIndex(io::trim(text.substr(0, equals)), what),
          parseNumber(text.substr(equals + 1), what)};
}

void setMotorFlags(const ImportFlags& f, urdf::UrdfImportOptions& o) {
  const auto each = [&](const std::vector<std::string>& items, const char* what, auto set) {
    for (const std::string& item : items) {
      const bool named = item.find('=') != std::string::npos;
      const auto [joint, value] = named ? io::parseAssignment(item, what)
                                        : std::pair{std::string(), parseNumber(item, what)};
      set(o.motors[joint], value);
    }
  };
  each(f.gear, "--gear-ratio", [](urdf::MotorSpec& m, double v) { m.gear_ratio = v; });
  each(f.corner, "--corner-speed", [](urdf::MotorSpec& m, double v) { m.corner_speed = v; });
  // A joint's own spec takes the defaults it does not set.
  if (const auto all = o.motors.find(""); all != o.motors.end()) {
    for (auto& [joint, spec] : o.motors) {
      if (!spec.gear_ratio) spec.gear_ratio = all->second.gear_ratio;
      if (!spec.corner_speed) spec.corner_speed = all->second.corner_speed;
    }
  }
}

void setBaseFlags(const ImportFlags& f, urdf::UrdfImportOptions& o) {
  if (f.base != "floating" && f.base != "guided") {
    throw InputError("", "--base", "'" + f.base + "': expected floating or guided");
  }
  const bool given =
      f.base == "guided" || !f.guide.empty() || !f.fix.empty() || !f.friction.empty();
  if (!given) return;  // the URDF's <jumpopt> element, else floating
  std::array<BodyCoordinate, 3> base{};
  if (f.base == "guided") {
    base[0].mode = CoordinateMode::Guided;
    base[2].mode = CoordinateMode::Fixed;
  }
  for (const std::string& g : f.guide) {
    const auto [axis, value] = axisValue(g, "--guide");
    base[axis] = {CoordinateMode::Guided, value};
  }
  for (const std::string& g : f.fix) {
    const auto [axis, value] = axisValue(g, "--fix");
    base[axis] = {CoordinateMode::Fixed, value};
  }
  for (const std::string& g : f.friction) {
    const auto [axis, value] = axisValue(g, "--friction");
    base[axis].friction = value;
  }
  o.base = base;
}

void setFootFlags(const ImportFlags& f, urdf::UrdfImportOptions& o) {
  for (const std::string& foot : f.feet) o.feet.push_back(urdf::parseFootSpec(foot));
  for (const std::string& rail : f.rails) {
    const std::size_t equals = rail.find('=');
    const std::string foot = rail.substr(0, equals);
    auto spec = std::find_if(o.feet.begin(), o.feet.end(), [&](auto& s) { return s.name == foot; });
    if (equals == std::string::npos || spec == o.feet.end()) {
      throw InputError("", "--rail", "'" + rail + "': expected FOOT=x|z[:F] for a --foot FOOT");
    }
    const std::vector<std::string> parts = io::split(rail.substr(equals + 1), ':');
    if (parts[0] != "x" && parts[0] != "z") throw InputError("", "--rail", "held axis: x or z");
    spec->rail = FootRail{parts[0] == "x" ? BodyAxis::X : BodyAxis::Z,
                          parts.size() > 1 ? parseNumber(parts[1], "--rail") : 0.0};
  }
}

}  // namespace

urdf::UrdfImportOptions toOptions(const ImportFlags& f) {
  urdf::UrdfImportOptions o;
  if (f.plane != "xz" && f.plane != "yz") {
    throw InputError("", "--plane", "'" + f.plane + "': expected xz or yz");
  }
  o.plane = f.plane == "xz" ? urdf::SagittalPlane::XZ : urdf::SagittalPlane::YZ;
  setBaseFlags(f, o);
  setFootFlags(f, o);
  setMotorFlags(f, o);
  for (const std::string& lock : f.lock) o.locked.insert(io::parseAssignment(lock, "--lock"));
  o.passive.insert(f.passive.begin(), f.passive.end());
  if (!f.gravity.empty()) {
    o.gravity = parseNumber(f.gravity, "--gravity");
    if (!(*o.gravity > 0.0))
      throw InputError("", "--gravity", "expected the magnitude of gravity, a number > 0 [m/s^2]");
  }
  if (!f.name.empty()) o.name = f.name;
  return o;
}

}  // namespace jumpopt::cli
