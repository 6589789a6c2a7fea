// exportUrdf(): a jumpopt model as URDF in the x–z plane, written with tinyxml2 (urdf_export.hpp).

#include "jumpopt/urdf/urdf_export.hpp"

#include <fmt/format.h>
#include <tinyxml2.h>

namespace jumpopt::urdf {

namespace {

using tinyxml2::XMLElement;

// The shortest text that reads back to the same double.
std::string number(double v) { return fmt::format("{}", v); }
// A planar point (x, z) of the x–z plane as a URDF "x y z".
std::string inPlane(const Vec2<double>& p) { return number(p.x()) + " 0 " + number(p.y()); }

// Sizes of the visual geometry [m]: thin enough not to hide the links in a viewer.
constexpr double kLinkRadius = 0.01;
constexpr double kFootRadius = 0.015;
constexpr double kBodyBox = 0.06;

class UrdfWriter {
 public:
  explicit UrdfWriter(const Model& model) : model_(model) {}

  std::string write() {
    XMLElement* robot = doc_.NewElement("robot");
    robot->SetAttribute("name", model_.name.c_str());
    doc_.InsertEndChild(doc_.NewDeclaration());
    doc_.InsertEndChild(robot);
    robot->InsertEndChild(doc_.NewComment(
        " Written by jumpopt model export: a planar robot in the x-z plane, pitch about +y. The "
        "<jumpopt> element holds what URDF cannot say (jumpopt model import reads it). "));
    writeLink(*robot, model_.body.name, model_.body.mass, model_.body.com, model_.body.inertia, 0);
    addBodyBox(*robot->LastChildElement("link"));
    for (int j = 0; j < static_cast<int>(model_.joints.size()); ++j) {
      const Joint<double>& joint = model_.joints[j];
      writeLink(*robot, joint.link.name, joint.link.mass, joint.link.com, joint.link.inertia,
                j + 1);
      writeJoint(*robot, joint);
    }
    writeEmbedded(*robot);
    tinyxml2::XMLPrinter printer;
    doc_.Print(&printer);
    return printer.CStr();
  }

 private:
  XMLElement* child(XMLElement& parent, const char* name) {
    return parent.InsertNewChildElement(name);
  }
  void origin(XMLElement& parent, const std::string& xyz, const char* rpy = "0 0 0") {
    XMLElement* o = child(parent, "origin");
    o->SetAttribute("xyz", xyz.c_str());
    o->SetAttribute("rpy", rpy);
  }

  void writeLink(XMLElement& robot, const std::string& name, double mass, const Vec2<double>& com,
                 double inertia, int frame) {
    XMLElement* link = child(robot, "link");
    link->SetAttribute("name", name.c_str());
    XMLElement* inertial = child(*link, "inertial");
    origin(*inertial, inPlane(com));
    child(*inertial, "mass")->SetAttribute("value", number(mass).c_str());
    // iyy is the planar inertia; the plane does not determine ixx and izz: equal to iyy, a
    // valid tensor (the triangle inequality holds).
    XMLElement* tensor = child(*inertial, "inertia");
    for (const char* key : {"ixx", "iyy", "izz"})
      tensor->SetAttribute(key, number(inertia).c_str());
    for (const char* key : {"ixy", "ixz", "iyz"}) tensor->SetAttribute(key, "0");
    if (frame > 0) addLinkCylinder(*link, model_.joints[frame - 1].link.length);
    for (const Foot<double>& foot : model_.feet) {
      if (foot.frame == frame) addFootSphere(*link, foot);
    }
  }

  void addBodyBox(XMLElement& link) {
    XMLElement* visual = child(link, "visual");
    origin(*visual, inPlane(model_.body.com));
    child(*child(*visual, "geometry"), "box")
        ->SetAttribute("size", fmt::format("{0} {0} {0}", kBodyBox).c_str());
  }

  void addLinkCylinder(XMLElement& link, double length) {
    if (!(length > 0.0)) return;
    XMLElement* visual = child(link, "visual");
    // A cylinder's axis is its z: pitched by 90 deg it lies along the link's x.
    origin(*visual, number(length / 2) + " 0 0", "0 1.5707963267948966 0");
    XMLElement* cylinder = child(*child(*visual, "geometry"), "cylinder");
    cylinder->SetAttribute("radius", number(kLinkRadius).c_str());
    cylinder->SetAttribute("length", number(length).c_str());
  }

  void addFootSphere(XMLElement& link, const Foot<double>& foot) {
    for (const char* kind : {"visual", "collision"}) {
      XMLElement* shape = child(link, kind);
      shape->SetAttribute("name", foot.name.c_str());
      origin(*shape, inPlane(foot.position));
      child(*child(*shape, "geometry"), "sphere")
          ->SetAttribute("radius", number(kFootRadius).c_str());
    }
  }

  void writeJoint(XMLElement& robot, const Joint<double>& joint) {
    const Joint<double> unlimited;
    const bool limited =
        joint.lower_limit > unlimited.lower_limit || joint.upper_limit < unlimited.upper_limit;
    XMLElement* element = child(robot, "joint");
    element->SetAttribute("name", joint.name.c_str());
    element->SetAttribute("type", limited ? "revolute" : "continuous");
    origin(*element, inPlane(joint.position));
    child(*element, "parent")->SetAttribute("link", model_.frameName(joint.parent_frame).c_str());
    child(*element, "child")->SetAttribute("link", joint.link.name.c_str());
    child(*element, "axis")->SetAttribute("xyz", "0 1 0");
    XMLElement* limit = child(*element, "limit");
    if (limited) {
      limit->SetAttribute("lower", number(joint.lower_limit).c_str());
      limit->SetAttribute("upper", number(joint.upper_limit).c_str());
    }
    // Passive joints: effort 0 (jumpopt model import then makes them passive).
    limit->SetAttribute("effort",
                        number(joint.motor ? joint.motor->jointTorqueLimit() : 0).c_str());
    limit->SetAttribute("velocity",
                        number(joint.motor ? joint.motor->jointSpeedLimit() : 0).c_str());
  }

  void writeEmbedded(XMLElement& robot) {
    XMLElement* jumpopt = child(robot, "jumpopt");
    jumpopt->SetAttribute("plane", "xz");
    jumpopt->SetAttribute("name", model_.name.c_str());
    jumpopt->SetAttribute("gravity", number(model_.gravity).c_str());
    static constexpr const char* kModes[] = {"free", "guided", "fixed"};
    for (int a = 0; a < 3; ++a) {
      const BodyCoordinate& c = model_.body.coordinates[a];
      XMLElement* e = child(*jumpopt, "coordinate");
      e->SetAttribute("axis", kBodyAxisNames[a]);
      e->SetAttribute("mode", kModes[static_cast<int>(c.mode)]);
      e->SetAttribute("value", number(c.value).c_str());
      e->SetAttribute("friction", number(c.friction).c_str());
    }
    for (const Joint<double>& joint : model_.joints) {
      if (joint.motor) writeMotor(*jumpopt, joint.name, *joint.motor);
      XMLElement* link = child(*jumpopt, "link");
      link->SetAttribute("name", joint.link.name.c_str());
      link->SetAttribute("length", number(joint.link.length).c_str());
    }
    for (const Foot<double>& foot : model_.feet) {
      XMLElement* e = child(*jumpopt, "foot");
      e->SetAttribute("name", foot.name.c_str());
      e->SetAttribute("link", model_.frameName(foot.frame).c_str());
      e->SetAttribute("xyz", inPlane(foot.position).c_str());
      if (foot.rail) {
        XMLElement* rail = child(*e, "rail");
        rail->SetAttribute("held", foot.rail->held == BodyAxis::X ? "x" : "z");
        rail->SetAttribute("friction", number(foot.rail->friction).c_str());
      }
    }
  }

  void writeMotor(XMLElement& parent, const std::string& joint, const Motor& motor) {
    XMLElement* e = child(parent, "motor");
    e->SetAttribute("joint", joint.c_str());
    e->SetAttribute("gear_ratio", number(motor.gear_ratio).c_str());
    e->SetAttribute("tau_max", number(motor.tau_max).c_str());
    e->SetAttribute("omega_c", number(motor.omega_c).c_str());
    e->SetAttribute("omega_max", number(motor.omega_max).c_str());
    if (motor.hasElectricalModel()) {
      e->SetAttribute("torque_constant", number(motor.torque_constant).c_str());
      e->SetAttribute("resistance", number(motor.resistance).c_str());
    }
    e->SetAttribute("braking", motorBrakingName(motor.braking));
  }

  const Model& model_;
  tinyxml2::XMLDocument doc_;
};

}  // namespace

std::string exportUrdf(const Model& model) { return UrdfWriter(model).write(); }

}  // namespace jumpopt::urdf
