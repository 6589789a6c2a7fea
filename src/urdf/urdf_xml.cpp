// tinyxml2 checks of a URDF and its `<jumpopt>` element (urdf_xml.hpp).

#include "urdf_xml.hpp"

#include <fmt/format.h>
#include <tinyxml2.h>

#include <cstring>
#include <sstream>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/names.hpp"
#include "jumpopt/io/number_text.hpp"

namespace jumpopt::urdf::detail {

std::optional<SagittalPlane> planeFromName(const std::string& name) {
  if (name == "xz") return SagittalPlane::XZ;
  if (name == "yz") return SagittalPlane::YZ;
  return std::nullopt;
}

const char* planeName(SagittalPlane plane) { return plane == SagittalPlane::XZ ? "xz" : "yz"; }

namespace {

using tinyxml2::XMLElement;

// Reads the `<jumpopt>` element's attributes, each error naming the element, its line and the
// attribute.
class EmbeddedReader {
 public:
  explicit EmbeddedReader(const std::string& file_label) : file_(file_label) {}

  InputError error(const XMLElement& e, const std::string& attribute, const std::string& what) {
    return InputError(file_,
                      fmt::format("<jumpopt>/<{}> (line {}).{}", e.Name(), e.GetLineNum(),
                                  attribute),
                      what);
  }
  std::string text(const XMLElement& e, const char* attribute) {
    const char* value = e.Attribute(attribute);
    if (value == nullptr) throw error(e, attribute, "missing");
    return value;
  }
  double number(const XMLElement& e, const char* attribute, std::optional<double> fallback = {}) {
    const char* value = e.Attribute(attribute);
    if (value == nullptr) {
      if (fallback) return *fallback;
      throw error(e, attribute, "missing (a number)");
    }
    const std::optional<double> v = io::parseFiniteNumber(value);
    if (!v) throw error(e, attribute, fmt::format("expected a finite number, got '{}'", value));
    return *v;
  }
  Eigen::Vector3d vector3(const XMLElement& e, const char* attribute) {
    std::istringstream in(text(e, attribute));
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      std::string word;
      in >> word;
      const std::optional<double> c = io::parseFiniteNumber(word);
      if (!c) throw error(e, attribute, "expected three numbers 'x y z'");
      v[i] = *c;
    }
    return v;
  }

  BodyCoordinate coordinate(const XMLElement& e) {
    BodyCoordinate c;
    const std::string mode = text(e, "mode");
    if (mode == "free") {
      c.mode = CoordinateMode::Free;
    } else if (mode == "guided") {
      c.mode = CoordinateMode::Guided;
    } else if (mode == "fixed") {
      c.mode = CoordinateMode::Fixed;
    } else {
      throw error(e, "mode", "expected free | guided | fixed, got '" + mode + "'");
    }
    c.value = number(e, "value", 0.0);
    c.friction = number(e, "friction", 0.0);
    return c;
  }

  Motor motor(const XMLElement& e) {
    Motor m;
    m.gear_ratio = number(e, "gear_ratio");
    m.tau_max = number(e, "tau_max");
    m.omega_c = number(e, "omega_c");
    m.omega_max = number(e, "omega_max");
    m.torque_constant = number(e, "torque_constant", 0.0);
    m.resistance = number(e, "resistance", 0.0);
    const std::string braking = e.Attribute("braking") ? e.Attribute("braking") : "current_limit";
    if (braking == "mirrored") {
      m.braking = MotorBraking::Mirrored;
    } else if (braking != "current_limit") {
      throw error(e, "braking", "expected current_limit | mirrored, got '" + braking + "'");
    }
    return m;
  }

  FootSpec foot(const XMLElement& e) {
    FootSpec f{text(e, "name"), text(e, "link"), vector3(e, "xyz"), std::nullopt};
    if (const XMLElement* rail = e.FirstChildElement("rail")) {
      const std::string held = text(*rail, "held");
      if (held != "x" && held != "z") throw error(*rail, "held", "expected x | z");
      f.rail = FootRail{held == "x" ? BodyAxis::X : BodyAxis::Z, number(*rail, "friction", 0.0)};
    }
    return f;
  }

  EmbeddedData read(const XMLElement& root) {
    EmbeddedData data;
    if (const char* plane = root.Attribute("plane")) {
      data.plane = planeFromName(plane);
      if (!data.plane) throw error(root, "plane", "expected xz | yz");
    }
    if (const char* name = root.Attribute("name")) data.name = name;
    if (root.Attribute("gravity")) {
      data.gravity = number(root, "gravity");
      if (!(*data.gravity > 0.0))
        throw error(root, "gravity",
                    fmt::format("expected the magnitude of gravity, a number > 0 [m/s^2] (it acts "
                                "along -z), got {}",
                                *data.gravity));
    }
    // A second element for the same axis, joint or link would silently replace the first.
    std::map<std::string, int> first_line;
    const auto once = [&](const XMLElement& e, const char* attribute, const std::string& key) {
      const auto [it, inserted] =
          first_line.emplace(std::string(e.Name()) + ":" + key, e.GetLineNum());
      if (!inserted)
        throw error(e, attribute,
                    fmt::format("a second <{}> for '{}' (the first is on line {})", e.Name(), key,
                                it->second));
    };
    for (const XMLElement* e = root.FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "coordinate") {
        const std::string axis = text(*e, "axis");
        const int index = axis == "x" ? 0 : axis == "z" ? 1 : axis == "alpha" ? 2 : -1;
        if (index < 0) throw error(*e, "axis", "expected x | z | alpha");
        once(*e, "axis", axis);
        if (!data.base) data.base.emplace();
        (*data.base)[index] = coordinate(*e);
      } else if (tag == "motor") {
        const std::string joint = text(*e, "joint");
        once(*e, "joint", joint);
        data.motors[joint] = motor(*e);
      } else if (tag == "link") {
        const std::string link = text(*e, "name");
        once(*e, "name", link);
        data.link_lengths[link] = number(*e, "length");
      } else if (tag == "foot") {
        data.feet.push_back(foot(*e));
      } else {
        throw error(*e, "", "unknown element (expected coordinate, motor, link or foot)");
      }
    }
    return data;
  }

 private:
  std::string file_;
};

// A link that is the child of two joints closes a loop (or gives it two parents): urdfdom keeps
// one of them silently. Joints whose links form a cycle with one parent each (a's parent b, b's
// parent a) are a loop too: urdfdom accepts a cycle away from the root and its links, which hold
// their children, then never free each other.
void checkSingleParents(const XMLElement& robot, const std::string& file_label) {
  std::map<std::string, std::string> parent_joint;
  std::map<std::string, std::string> parent_link;
  for (const XMLElement* j = robot.FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const XMLElement* child = j->FirstChildElement("child");
    const char* link = child ? child->Attribute("link") : nullptr;
    const char* joint = j->Attribute("name");
    if (link == nullptr || joint == nullptr) continue;  // urdfdom names these
    const auto [it, inserted] = parent_joint.emplace(link, joint);
    if (!inserted) {
      throw InputError(file_label, fmt::format("link '{}'", link),
                       fmt::format("is the child of two joints, '{}' and '{}' (line {}): a closed "
                                   "kinematic loop, which a tree model cannot express",
                                   it->second, joint, j->GetLineNum()));
    }
    const XMLElement* parent = j->FirstChildElement("parent");
    if (const char* name = parent ? parent->Attribute("link") : nullptr) parent_link[link] = name;
  }
  // With one parent each, a chain longer than the number of links with a parent is a cycle, and
  // after that many steps up the walk is on the cycle.
  for (const auto& entry : parent_link) {
    std::string link = entry.first;
    for (std::size_t steps = 0; parent_link.count(link); ++steps) {
      if (steps == parent_link.size()) {
        throw InputError(file_label, fmt::format("link '{}'", link),
                         fmt::format("is its own ancestor through joint '{}': a closed kinematic "
                                     "loop, which a tree model cannot express",
                                     parent_joint.at(link)));
      }
      link = parent_link.at(link);
    }
  }
}

// Joint and link names become the model's names (io/names.hpp), and urdfdom reads them with
// another XML parser, which does not always read an attribute as tinyxml2 does:
//   - tinyxml2 turns a carriage return into a newline, urdfdom's parser keeps it, so the file's
//     joint order had no entry for a joint urdfdom named (fuzz_urdf, finding 7);
//   - an entity: tinyxml2 keeps "s&hank" as it is, urdfdom's parser reads "shank". Then urdfdom
//     sees a graph the checks above have not seen, a cycle of links whose shared_ptrs it never
//     frees when it gives up (findings 8 and 10). So no name, nor a joint's parent or child link,
//     may contain '&', written or as "&amp;".
std::string linkNameProblem(const char* name) {
  if (std::string problem = io::nameProblem(name); !problem.empty()) return problem;
  if (std::strchr(name, '&') != nullptr)
    return "contains '&' (an XML entity, which jumpopt's two XML parsers read differently)";
  return {};
}

void checkNameAttribute(const XMLElement& e, const char* attribute, const std::string& what,
                        const std::string& file_label) {
  const char* name = e.Attribute(attribute);
  if (name == nullptr) return;  // urdfdom names these, or says what is missing
  if (const std::string problem = linkNameProblem(name); !problem.empty())
    throw InputError(file_label, fmt::format("line {}", e.GetLineNum()),
                     fmt::format("the {} {}", what, problem));
}

void checkElementNames(const XMLElement& robot, const std::string& file_label) {
  for (const char* kind : {"joint", "link"}) {
    for (const XMLElement* e = robot.FirstChildElement(kind); e; e = e->NextSiblingElement(kind))
      checkNameAttribute(*e, "name", fmt::format("{}'s name", kind), file_label);
  }
  for (const XMLElement* j = robot.FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    for (const char* end : {"parent", "child"}) {
      if (const XMLElement* e = j->FirstChildElement(end))
        checkNameAttribute(*e, "link", fmt::format("joint's {} link", end), file_label);
    }
  }
}

}  // namespace

EmbeddedData checkXmlAndReadEmbedded(const std::string& text, const std::string& file_label) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(file_label, fmt::format("line {}", doc.ErrorLineNum()),
                     fmt::format("malformed XML: {}", doc.ErrorStr()));
  }
  const XMLElement* robot = doc.RootElement();
  if (robot == nullptr || std::string(robot->Name()) != "robot") {
    throw InputError(file_label, "", "not a URDF: the root element is not <robot>");
  }
  // The names first: the loop check reads them as tinyxml2 does, urdfdom may not.
  checkElementNames(*robot, file_label);
  checkSingleParents(*robot, file_label);
  const XMLElement* embedded = robot->FirstChildElement("jumpopt");
  EmbeddedData data = embedded ? EmbeddedReader(file_label).read(*embedded) : EmbeddedData{};
  for (const XMLElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    if (j->Attribute("name"))
      data.joint_order.emplace(j->Attribute("name"), data.joint_order.size());
  }
  return data;
}

}  // namespace jumpopt::urdf::detail
