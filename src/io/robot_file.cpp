#include "jumpopt/io/robot_file.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <optional>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "yaml_reader.hpp"

namespace jumpopt {

namespace {

using io::YamlMap;
using io::YamlValue;

constexpr const char* kBodyAlias = "body";

BodyCoordinate parseCoordinate(const YamlValue& value, BodyAxis axis) {
  const YamlMap map = value.map({"mode", "value", "friction"});
  BodyCoordinate coordinate;
  if (const auto mode = map.optional("mode"))
    coordinate.mode = static_cast<CoordinateMode>(mode->choice({"free", "guided", "fixed"}));
  const bool angular = axis == BodyAxis::Alpha;
  if (const auto v = map.optional("value")) {
    if (coordinate.mode == CoordinateMode::Free)
      v->fail("'value' applies only to a guided or fixed coordinate; this one is free "
              "(set mode: guided or mode: fixed, or remove 'value')");
    coordinate.value = angular ? v->angle() : v->number("m");
  }
  if (const auto f = map.optional("friction")) {
    if (coordinate.mode != CoordinateMode::Free)
      f->fail("'friction' applies only to a free coordinate (the rail it slides along); "
              "remove it or set mode: free");
    coordinate.friction = f->nonNegative(angular ? "N m" : "N");
  }
  return coordinate;
}

Body<double> parseBody(const YamlValue& value) {
  const YamlMap map = value.map({"name", "mass", "inertia", "com", "coordinates"});
  Body<double> body;
  body.name = map.nameOr("name", "body");
  body.mass = map.required("mass").nonNegative("kg");
  body.inertia = map.nonNegativeOr("inertia", 0.0, "kg m^2");
  if (const auto com = map.optional("com")) body.com = com->vec2();
  if (const auto coordinates = map.optional("coordinates")) {
    const YamlMap axes = coordinates->map({"x", "z", "alpha"});
    for (int a = 0; a < 3; ++a)
      if (const auto axis = axes.optional(kBodyAxisNames[a]))
        body.coordinates[a] = parseCoordinate(*axis, static_cast<BodyAxis>(a));
  }
  return body;
}

Motor parseMotor(const YamlValue& value) {
  const YamlMap map = value.map({"gear_ratio", "tau_max", "omega_c", "omega_max", "torque_constant",
                                 "resistance", "braking"});
  Motor motor;
  motor.gear_ratio = map.required("gear_ratio").positive();
  motor.tau_max = map.required("tau_max").positive("N m");
  const YamlValue omega_c = map.required("omega_c");
  motor.omega_c = omega_c.positive("rad/s");
  motor.omega_max = map.required("omega_max").positive("rad/s");
  if (!(motor.omega_c < motor.omega_max))
    omega_c.fail(fmt::format("expected omega_c < omega_max ({} rad/s), got {} rad/s "
                             "(the torque falls from the cut-off speed omega_c to zero at "
                             "omega_max)",
                             motor.omega_max, motor.omega_c));
  if (const auto kt = map.optional("torque_constant"))
    motor.torque_constant = kt->positive("N m/A");
  if (const auto r = map.optional("resistance")) motor.resistance = r->positive("ohm");
  if (map.has("torque_constant") != map.has("resistance"))
    value.fail(
        "give both torque_constant and resistance (the electrical model needs both), or neither");
  if (const auto braking = map.optional("braking"))
    motor.braking = braking->choice({motorBrakingName(MotorBraking::CurrentLimit),
                                     motorBrakingName(MotorBraking::Mirrored)}) == 0
                        ? MotorBraking::CurrentLimit
                        : MotorBraking::Mirrored;
  return motor;
}

/// The link, and its name's field (for duplicate-name errors).
std::pair<Link<double>, YamlValue> parseLink(const YamlValue& value) {
  const YamlMap map = value.map({"name", "mass", "length", "com", "inertia"});
  Link<double> link;
  const YamlValue name = map.required("name");
  link.name = name.name();
  link.mass = map.required("mass").nonNegative("kg");
  link.length = map.required("length").nonNegative("m");
  link.com = Vec2<double>(link.length / 2.0, 0.0);
  if (const auto com = map.optional("com")) link.com = com->vec2();
  link.inertia = map.nonNegativeOr("inertia", 0.0, "kg m^2");
  return {link, name};
}

/// A joint as read, before its parent name is resolved to a frame.
struct RawJoint {
  Joint<double> joint;
  YamlValue name;
  YamlValue link_name;
  YamlValue parent;
  std::optional<Vec2<double>> position;
};

RawJoint parseJoint(const YamlValue& value) {
  const YamlMap map = value.map({"name", "parent", "position", "limits", "motor", "link"});
  const YamlValue name = map.required("name");
  const YamlValue parent = map.required("parent");
  const YamlValue link = map.required("link");
  RawJoint raw{Joint<double>{}, name, name, parent, std::nullopt};
  raw.joint.name = name.name();
  parent.text();  // type check now; resolved once all links are known
  if (const auto position = map.optional("position")) raw.position = position->vec2();
  if (const auto limits = map.optional("limits")) {
    const auto [lower, upper] = limits->anglePair();
    if (!(lower < upper))
      limits->fail(
          fmt::format("expected lower limit < upper limit, got [{}, {}] rad", lower, upper));
    raw.joint.lower_limit = lower;
    raw.joint.upper_limit = upper;
  }
  if (const auto motor = map.optional("motor")) raw.joint.motor = parseMotor(*motor);
  auto [parsed_link, link_name] = parseLink(link);
  raw.joint.link = std::move(parsed_link);
  raw.link_name = std::move(link_name);
  return raw;
}

/// A foot as read, before its link name is resolved.
struct RawFoot {
  Foot<double> foot;
  YamlValue name;
  YamlValue link;
  std::optional<Vec2<double>> position;
};

RawFoot parseFoot(const YamlValue& value) {
  const YamlMap map = value.map({"name", "link", "position", "rail"});
  RawFoot raw{Foot<double>{}, map.required("name"), map.required("link"), std::nullopt};
  raw.foot.name = raw.name.name();
  raw.link.text();
  if (const auto position = map.optional("position")) raw.position = position->vec2();
  if (const auto rail_value = map.optional("rail")) {
    const YamlMap rail = rail_value->map({"held", "friction"});
    FootRail parsed;
    parsed.held = rail.required("held").choice({"x", "z"}) == 0 ? BodyAxis::X : BodyAxis::Z;
    parsed.friction = rail.nonNegativeOr("friction", 0.0, "N");
    raw.foot.rail = parsed;
  }
  return raw;
}

std::string frameList(const Body<double>& body, const std::vector<RawJoint>& joints) {
  std::string out = "'" + body.name + "'";
  for (const auto& j : joints) out += ", '" + j.joint.link.name + "'";
  return out;
}

/// Frame index of a body or link name: the body's name, a link name, or the alias "body".
int resolveFrame(const YamlValue& value, const Body<double>& body,
                 const std::map<std::string, int>& link_frames, const std::vector<RawJoint>& joints,
                 const char* what) {
  const std::string name = value.text();
  if (name == body.name) return 0;
  if (const auto it = link_frames.find(name); it != link_frames.end()) return it->second;
  if (name == kBodyAlias) return 0;
  value.fail(
      fmt::format("no link named '{}'; expected {} ({})", name, what, frameList(body, joints)));
}

void checkUnique(const std::vector<std::pair<std::string, const YamlValue*>>& names,
                 const char* what) {
  std::map<std::string, std::string> seen;  // name -> path of its first use
  for (const auto& [name, value] : names) {
    const auto [it, inserted] = seen.emplace(name, value->path());
    if (!inserted)
      value->fail(
          fmt::format("duplicate {} name '{}' (already used at {})", what, name, it->second));
  }
}

Model buildModel(const YamlValue& root) {
  const YamlMap map = root.map({"name", "gravity", "body", "joints", "feet"});
  Model model;
  model.name = map.required("name").name();
  if (const auto gravity = map.optional("gravity")) {
    model.gravity = gravity->number("m/s^2");
    if (!(model.gravity > 0.0))
      gravity->fail("expected the magnitude of gravity, a number > 0 [m/s^2] (it acts along -z), "
                    "got " +
                    gravity->node().Scalar());
  }
  model.body = parseBody(map.required("body"));

  std::vector<RawJoint> joints;
  std::optional<YamlValue> joints_value = map.optional("joints");
  if (joints_value) {
    const auto items = joints_value->list();
    int free_body = 0;
    for (const auto& c : model.body.coordinates) free_body += c.mode != CoordinateMode::Fixed;
    const int dof = free_body + static_cast<int>(items.size());
    if (dof > kMaxDof)
      joints_value->fail(fmt::format("the model would have {} coordinates ({} body coordinates "
                                     "and {} joints); at most {} are supported",
                                     dof, free_body, items.size(), kMaxDof));
    for (const auto& item : items) joints.push_back(parseJoint(item));
  }
  std::vector<RawFoot> feet;
  std::optional<YamlValue> feet_value = map.optional("feet");
  if (feet_value)
    for (const auto& item : feet_value->list()) feet.push_back(parseFoot(item));

  // Names: unique joints, unique frames (body and links), unique feet.
  {
    std::vector<std::pair<std::string, const YamlValue*>> joint_names, frame_names, foot_names;
    const YamlValue body_name(YAML::Node(), "body.name", root.file());
    frame_names.emplace_back(model.body.name, &body_name);
    for (const auto& j : joints) {
      joint_names.emplace_back(j.joint.name, &j.name);
      frame_names.emplace_back(j.joint.link.name, &j.link_name);
    }
    for (const auto& f : feet) foot_names.emplace_back(f.foot.name, &f.name);
    checkUnique(joint_names, "joint");
    checkUnique(frame_names, "link");
    checkUnique(foot_names, "foot");
  }

  // Parents and feet: names to frames (joint j in file order carries frame j + 1).
  std::map<std::string, int> link_frames;
  for (std::size_t j = 0; j < joints.size(); ++j)
    link_frames.emplace(joints[j].joint.link.name, static_cast<int>(j) + 1);
  auto frameLength = [&](int frame) {
    return frame == 0 ? 0.0 : joints[frame - 1].joint.link.length;
  };
  for (auto& raw : joints) {
    const int parent = resolveFrame(raw.parent, model.body, link_frames, joints,
                                    "the body or the link of another joint");
    raw.joint.parent_frame = parent;
    raw.joint.position = raw.position.value_or(Vec2<double>(frameLength(parent), 0.0));
    model.joints.push_back(raw.joint);
  }
  for (auto& raw : feet) {
    const int frame = resolveFrame(raw.link, model.body, link_frames, joints, "a link or the body");
    raw.foot.frame = frame;
    raw.foot.position = raw.position.value_or(Vec2<double>(frameLength(frame), 0.0));
    model.feet.push_back(raw.foot);
  }

  // Constraint rows: all feet in stance (two each, rails then add nothing) or all in flight
  // (one per rail), plus one per guided body coordinate.
  int guided = 0;
  for (const auto& c : model.body.coordinates) guided += c.mode == CoordinateMode::Guided;
  int rails = 0;
  for (const auto& f : model.feet) rails += f.rail.has_value();
  const int rows = guided + std::max(2 * static_cast<int>(model.feet.size()), rails);
  if (rows > kMaxConstraints)
    throw InputError(root.file(), "feet",
                     fmt::format("the feet and guides make {} constraint rows with every foot in "
                                 "stance; at most {} are supported",
                                 rows, kMaxConstraints));
  return model;
}

/// The model's field names for a joint ("joint 'knee'") as a path in the file ("joints[1]").
std::string fileField(const std::string& field, const std::vector<std::string>& joint_names) {
  const std::string prefix = "joint '";
  if (field.starts_with(prefix) && field.size() > prefix.size() && field.back() == '\'') {
    const std::string name = field.substr(prefix.size(), field.size() - prefix.size() - 1);
    for (std::size_t j = 0; j < joint_names.size(); ++j)
      if (joint_names[j] == name) return fmt::format("joints[{}]", j);
  }
  return field;
}

}  // namespace

Model parseRobot(const std::string& yaml_text, const std::string& file_label) {
  try {
    const YamlValue root = io::parseYamlDocument(yaml_text, file_label);
    Model model = buildModel(root);
    // finalize() reorders the joints; errors naming a joint by name are mapped back to its
    // place in the file.
    std::vector<std::string> file_order;
    for (const auto& joint : model.joints) file_order.push_back(joint.name);
    try {
      model.finalize();
      checkMassMatrix(model);
    } catch (const InputError& e) {
      throw InputError(file_label, fileField(e.field(), file_order), e.message());
    }
    return model;
  } catch (const InputError& e) {
    if (e.file().empty()) throw e.inFile(file_label);
    throw;
  } catch (const YAML::Exception& e) {
    // Not expected (the reader converts everything itself), but never let one escape.
    throw InputError(file_label, "", fmt::format("cannot read the YAML: {}", e.what()));
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(file_label, "", fmt::format("invalid robot description: {}", e.what()));
  }
}

Model loadRobotFile(const std::string& path) { return parseRobot(io::readTextFile(path), path); }

// --- robotFileText -------------------------------------------------------------------------------

namespace {
// The shortest text that reads back to the same double (fmt's default).
std::string number(double v) { return fmt::format("{}", v); }
std::string pair(const Vec2<double>& v) { return "[" + number(v.x()) + ", " + number(v.y()) + "]"; }
}  // namespace

std::string robotFileText(const Model& model, const std::string& comment) {
  std::string out;
  if (!comment.empty()) out += io::yamlComment(comment);
  // Names as YAML scalars: a name may hold '#', ',', ':' or quotes (io/names.hpp).
  const auto name = [](const std::string& text) { return io::yamlString(text); };
  out += "name: " + name(model.name) + "\n";
  out += "gravity: " + number(model.gravity) + "\n";
  out += "body:\n  name: " + name(model.body.name) + "\n  mass: " + number(model.body.mass) +
         "\n  inertia: " + number(model.body.inertia) + "\n  com: " + pair(model.body.com) +
         "\n  coordinates:\n";
  static constexpr const char* kModes[] = {"free", "guided", "fixed"};
  for (int a = 0; a < 3; ++a) {
    const BodyCoordinate& c = model.body.coordinates[a];
    out += fmt::format("    {}: {{mode: {}", kBodyAxisNames[a], kModes[static_cast<int>(c.mode)]);
    if (c.mode == CoordinateMode::Free)
      out += ", friction: " + number(c.friction);
    else
      out += ", value: " + number(c.value);
    out += "}\n";
  }
  if (!model.joints.empty()) out += "joints:\n";
  for (const auto& joint : model.joints) {
    out += "  - name: " + name(joint.name) +
           "\n    parent: " + name(model.frameName(joint.parent_frame)) +
           "\n    position: " + pair(joint.position) + "\n";
    if (std::abs(joint.lower_limit) < 1e8 || std::abs(joint.upper_limit) < 1e8)
      out += "    limits: [" + number(joint.lower_limit) + ", " + number(joint.upper_limit) + "]\n";
    if (joint.motor) {
      const Motor& m = *joint.motor;
      out += "    motor: {gear_ratio: " + number(m.gear_ratio) + ", tau_max: " + number(m.tau_max) +
             ", omega_c: " + number(m.omega_c) + ", omega_max: " + number(m.omega_max);
      if (m.hasElectricalModel())
        out += ", torque_constant: " + number(m.torque_constant) +
               ", resistance: " + number(m.resistance);
      if (m.braking != MotorBraking::CurrentLimit)
        out += std::string(", braking: ") + motorBrakingName(m.braking);
      out += "}\n";
    }
    const Link<double>& link = joint.link;
    out += "    link: {name: " + name(link.name) + ", mass: " + number(link.mass) +
           ", length: " + number(link.length) + ", com: " + pair(link.com) +
           ", inertia: " + number(link.inertia) + "}\n";
  }
  if (!model.feet.empty()) out += "feet:\n";
  for (const auto& foot : model.feet) {
    out += "  - name: " + name(foot.name) + "\n    link: " + name(model.frameName(foot.frame)) +
           "\n    position: " + pair(foot.position) + "\n";
    if (foot.rail)
      out += fmt::format("    rail: {{held: {}, friction: {}}}\n",
                         kBodyAxisNames[static_cast<int>(foot.rail->held)],
                         number(foot.rail->friction));
  }
  return out;
}

// --- describeRobot ------------------------------------------------------------------------------

namespace {

std::string modeText(const BodyCoordinate& c, bool angular) {
  const char* unit = angular ? "rad" : "m";
  switch (c.mode) {
    case CoordinateMode::Free:
      return c.friction > 0
                 ? fmt::format("free, rail friction {:g} {}", c.friction, angular ? "N m" : "N")
                 : std::string("free");
    case CoordinateMode::Guided:
      return fmt::format("guided at {:g} {}", c.value, unit);
    case CoordinateMode::Fixed:
      return fmt::format("fixed at {:g} {} (not in q)", c.value, unit);
  }
  return "?";
}

std::string limitText(const Joint<double>& joint) {
  constexpr double kUnlimited = 1e8;
  if (joint.lower_limit <= -kUnlimited && joint.upper_limit >= kUnlimited) return "unlimited";
  const double deg = 180.0 / std::numbers::pi;
  return fmt::format("[{:.4g}, {:.4g}] rad = [{:.1f}, {:.1f}] deg", joint.lower_limit,
                     joint.upper_limit, joint.lower_limit * deg, joint.upper_limit * deg);
}

std::string vecText(const Vec2<double>& v) { return fmt::format("({:.4g}, {:.4g})", v.x(), v.y()); }

}  // namespace

std::string describeRobot(const Model& model) {
  std::string out;
  auto line = [&out](const std::string& text) { out += text + "\n"; };

  line(fmt::format("robot: {}", model.name));
  line(fmt::format("gravity: {:g} m/s^2", model.gravity));
  double link_mass = 0.0;
  for (const auto& j : model.joints) link_mass += j.link.mass;
  line(fmt::format("total mass: {:.4g} kg (body '{}' {:.4g} kg, links {:.4g} kg)",
                   model.totalMass(), model.body.name, model.body.mass, link_mass));

  line(fmt::format("coordinates q ({}):", model.dof()));
  const auto names = model.coordinateNames();
  for (int a = 0; a < 3; ++a) {
    const auto& c = model.body.coordinates[a];
    if (c.mode == CoordinateMode::Fixed) continue;
    line(fmt::format("  q[{}] {:<10} body {:<6} {}", c.index, names[c.index], kBodyAxisNames[a],
                     modeText(c, a == 2)));
  }
  for (const auto& j : model.joints) {
    line(fmt::format("  q[{}] {:<10} joint {} -> {}, {}, limits {}", j.index, j.name,
                     model.frameName(j.parent_frame), j.link.name,
                     j.actuated() ? "actuated" : "passive", limitText(j)));
  }
  for (int a = 0; a < 3; ++a) {
    const auto& c = model.body.coordinates[a];
    if (c.mode == CoordinateMode::Fixed)
      line(fmt::format("  body {} {}", kBodyAxisNames[a], modeText(c, a == 2)));
  }

  line(fmt::format("actuators tau ({}):", model.actuatorCount()));
  for (int k = 0; k < model.actuatorCount(); ++k) {
    const auto& j = model.joints[model.actuatedJoints()[k]];
    const Motor& m = *j.motor;
    line(fmt::format("  tau[{}] {:<10} gear ratio {:g}, joint torque limit {:.4g} N m, "
                     "full torque up to {:.4g} rad/s, zero at {:.4g} rad/s (joint side)",
                     k, j.name, m.gear_ratio, m.jointTorqueLimit(), m.omega_c / m.gear_ratio,
                     m.jointSpeedLimit()));
  }
  std::string passive;
  for (const auto& j : model.joints)
    if (!j.actuated()) passive += (passive.empty() ? "" : ", ") + j.name;
  line("passive joints: " + (passive.empty() ? std::string("none") : passive));

  line(fmt::format("links ({}):", model.joints.size()));
  for (const auto& j : model.joints)
    line(fmt::format("  {:<12} mass {:.4g} kg, length {:.4g} m, com {} m, inertia {:.4g} kg m^2",
                     j.link.name, j.link.mass, j.link.length, vecText(j.link.com), j.link.inertia));

  line(fmt::format("feet ({}):", model.feet.size()));
  for (const auto& f : model.feet) {
    std::string rail = "no rail";
    if (f.rail)
      rail = fmt::format("rail holds {} (friction {:g} N)", kBodyAxisNames[int(f.rail->held)],
                         f.rail->friction);
    line(fmt::format("  {:<12} on {} at {} m, {}", f.name, model.frameName(f.frame),
                     vecText(f.position), rail));
  }

  std::string guides;
  for (int a = 0; a < 3; ++a) {
    const auto& c = model.body.coordinates[a];
    if (c.mode == CoordinateMode::Guided)
      guides += fmt::format("  body {} {}\n", kBodyAxisNames[a], modeText(c, a == 2));
    else if (c.mode == CoordinateMode::Free && c.friction > 0)
      guides += fmt::format("  body {} slides on a rail with friction {:g} {}\n", kBodyAxisNames[a],
                            c.friction, a == 2 ? "N m" : "N");
  }
  for (const auto& f : model.feet)
    if (f.rail)
      guides += fmt::format("  foot {} rail holds {}, friction {:g} N\n", f.name,
                            kBodyAxisNames[int(f.rail->held)], f.rail->friction);
  out += "guides:" + std::string(guides.empty() ? " none\n" : "\n" + guides);

  // Sanity check at the reference posture.
  DofVector<double> q = DofVector<double>::Zero(model.dof());
  for (const auto& c : model.body.coordinates)
    if (c.mode == CoordinateMode::Guided) q[c.index] = c.value;
  const DofVector<double> qd = DofVector<double>::Zero(model.dof());
  const auto kin = forwardKinematics(model, q, qd);
  const Eigen::MatrixXd mass = massMatrix(model, kin);
  line("check at q = 0 (guided coordinates at their values):");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(mass, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success || mass.size() == 0) {
    line("  mass matrix: eigenvalue computation failed");
  } else {
    const double lo = eig.eigenvalues().minCoeff();
    const double hi = eig.eigenvalues().maxCoeff();
    if (lo > 0)
      line(fmt::format("  mass matrix: positive definite, eigenvalues in [{:.4g}, {:.4g}], "
                       "condition number {:.4g}",
                       lo, hi, hi / lo));
    else
      line(fmt::format("  mass matrix: NOT positive definite (smallest eigenvalue {:.4g})", lo));
  }
  line(fmt::format("  centre of mass: {} m", vecText(comPosition(model, kin))));
  for (std::size_t f = 0; f < model.feet.size(); ++f)
    line(fmt::format("  foot '{}': {} m", model.feet[f].name,
                     vecText(pointPosition(kin, footPoint(model, static_cast<int>(f))))));
  return out;
}

}  // namespace jumpopt
