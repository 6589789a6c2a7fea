// MJCF export of a jumpopt robot; the mapping is documented in include/jumpopt/mujoco/mjcf.hpp.
#include "jumpopt/mujoco/mjcf.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <tinyxml2.h>

#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::mujoco {

namespace {

using tinyxml2::XMLElement;

/// Shortest text that reads back to the same double.
std::string number(double value) { return fmt::format("{}", value); }

std::string numbers(std::initializer_list<double> values) {
  std::string out;
  for (double v : values) out += (out.empty() ? "" : " ") + number(v);
  return out;
}

/// A point of the plane as MJCF's 3D position (y = 0).
std::string planePoint(const Vec2<double>& p) { return numbers({p.x(), 0.0, p.y()}); }

/// Least inertia MuJoCo is given on any axis [kg m²] (it rejects zero or non-triangular ones).
constexpr double kLeastInertia = 1e-8;

class MjcfWriter {
 public:
  MjcfWriter(const Model& model, const MjcfOptions& options) : model_(model), options_(options) {}

  std::string write() {
    XMLElement* root = doc_.NewElement("mujoco");
    root->SetAttribute("model", model_.name.c_str());
    doc_.InsertEndChild(root);
    root->InsertEndChild(doc_.NewComment(
        " Written by jumpopt (jumpopt::mujoco::mjcfText); the mapping is documented in "
        "include/jumpopt/mujoco/mjcf.hpp. "));
    XMLElement* compiler = add(root, "compiler");
    compiler->SetAttribute("angle", "radian");
    compiler->SetAttribute("inertiafromgeom", "false");
    writeOption(add(root, "option"));
    XMLElement* world = add(root, "worldbody");
    writeGround(world);
    writeFrame(world, 0);
    for (int f = 0; f < static_cast<int>(model_.feet.size()); ++f)
      if (model_.feet[f].rail) writeRail(world, f);
    writeEqualities(root);
    writeActuators(root);
    tinyxml2::XMLPrinter printer;
    doc_.Print(&printer);
    return printer.CStr();
  }

 private:
  XMLElement* add(XMLElement* parent, const char* name) {
    XMLElement* e = doc_.NewElement(name);
    parent->InsertEndChild(e);
    return e;
  }

  std::string solref() const {
    return numbers({options_.contact.time_constant, options_.contact.damping_ratio});
  }
  std::string solimp() const { return impedance(options_.contact.solimp); }
  static std::string impedance(const std::array<double, 5>& s) {
    return numbers({s[0], s[1], s[2], s[3], s[4]});
  }
  double friction() const {
    return std::isfinite(options_.mu) ? options_.mu : options_.contact.unbounded_friction;
  }

  void writeOption(XMLElement* option) {
    option->SetAttribute("timestep", number(options_.contact.timestep).c_str());
    option->SetAttribute("gravity", numbers({0.0, 0.0, -model_.gravity}).c_str());
    option->SetAttribute("integrator", options_.contact.integrator.c_str());
    option->SetAttribute("cone", "elliptic");
    option->SetAttribute("noslip_iterations", options_.contact.noslip_iterations);
  }

  void writeGround(XMLElement* world) {
    // A plane through the origin rising toward +x by `slope`: its normal is (-sin β, cos β), a
    // rotation by -β about y. Lowered by the foot radius so that foot centres touch at height 0.
    const double beta = options_.slope;
    const Vec2<double> normal(-std::sin(beta), std::cos(beta));
    XMLElement* ground = add(world, "geom");
    ground->SetAttribute("name", "ground");
    ground->SetAttribute("type", "plane");
    ground->SetAttribute("size", "0 0 1");
    ground->SetAttribute("pos", planePoint(-options_.contact.foot_radius * normal).c_str());
    ground->SetAttribute("axisangle", numbers({0.0, 1.0, 0.0, -beta}).c_str());
    ground->SetAttribute("contype", 0);
    ground->SetAttribute("conaffinity", 1);
    ground->SetAttribute("condim", 3);
    ground->SetAttribute("friction", numbers({friction(), 0.0, 0.0}).c_str());
    ground->SetAttribute("solref", solref().c_str());
    ground->SetAttribute("solimp", solimp().c_str());
  }

  void writeInertial(XMLElement* body, double mass, const Vec2<double>& com, double inertia) {
    XMLElement* e = add(body, "inertial");
    e->SetAttribute("pos", planePoint(com).c_str());
    e->SetAttribute("mass", number(mass).c_str());
    const double iy = std::max(inertia, kLeastInertia);
    const double other = std::max(iy / 2, kLeastInertia);
    e->SetAttribute("diaginertia", numbers({other, iy, other}).c_str());
  }

  /// The body's joints: slides along the world's x and z, then the pitch hinge, each only when
  /// its coordinate is Free. A fixed pitch turns the body's frame, so the slides' axes are given
  /// in that frame such that they point along the world's axes.
  void writeBodyJoints(XMLElement* body) {
    const auto& coords = model_.body.coordinates;
    const double a = coords[2].mode == CoordinateMode::Free ? 0.0 : coords[2].value;
    const Vec2<double> x_axis(std::cos(a), std::sin(a)), z_axis(-std::sin(a), std::cos(a));
    for (int axis = 0; axis < 3; ++axis) {
      if (coords[axis].mode != CoordinateMode::Free) continue;
      XMLElement* joint = add(body, "joint");
      joint->SetAttribute("name", kBodyAxisNames[axis]);
      joint->SetAttribute("type", axis == 2 ? "hinge" : "slide");
      joint->SetAttribute("axis",
                          axis == 2 ? "0 1 0" : planePoint(axis == 0 ? x_axis : z_axis).c_str());
      joint->SetAttribute("limited", "false");
      if (coords[axis].friction > 0) frictionLoss(joint, coords[axis].friction);
    }
  }

  /// A rail's Coulomb friction, as stiff as the contacts (MuJoCo's default dry friction is a
  /// soft constraint with a 20 ms time constant, which would let a rail creep when it should stick).
  void frictionLoss(XMLElement* joint, double force) {
    joint->SetAttribute("frictionloss", number(force).c_str());
    joint->SetAttribute("solreffriction", solref().c_str());
    joint->SetAttribute("solimpfriction", solimp().c_str());
  }

  void writeFrame(XMLElement* parent, int frame) {
    XMLElement* body = add(parent, "body");
    body->SetAttribute("name", model_.frameName(frame).c_str());
    if (frame == 0) {
      const auto& coords = model_.body.coordinates;
      auto held = [&](int axis) {
        return coords[axis].mode == CoordinateMode::Free ? 0.0 : coords[axis].value;
      };
      body->SetAttribute("pos", numbers({held(0), 0.0, held(1)}).c_str());
      body->SetAttribute("axisangle", numbers({0.0, 1.0, 0.0, held(2)}).c_str());
      writeBodyJoints(body);
      writeInertial(body, model_.body.mass, model_.body.com, model_.body.inertia);
      XMLElement* box = add(body, "geom");
      box->SetAttribute("type", "box");
      box->SetAttribute("size", "0.04 0.02 0.02");
      visualOnly(box);
    } else {
      const Joint<double>& joint = model_.joints[frame - 1];
      body->SetAttribute("pos", planePoint(joint.position).c_str());
      XMLElement* hinge = add(body, "joint");
      hinge->SetAttribute("name", joint.name.c_str());
      hinge->SetAttribute("type", "hinge");
      hinge->SetAttribute("axis", "0 1 0");
      hinge->SetAttribute("limited", "false");
      if (joint.lower_limit > -1e8 && joint.upper_limit < 1e8)
        hinge->SetAttribute("range", numbers({joint.lower_limit, joint.upper_limit}).c_str());
      writeInertial(body, joint.link.mass, joint.link.com, joint.link.inertia);
      XMLElement* capsule = add(body, "geom");
      capsule->SetAttribute("type", "capsule");
      capsule->SetAttribute("fromto", numbers({0, 0, 0, joint.link.length, 0, 0}).c_str());
      capsule->SetAttribute("size", "0.008");
      visualOnly(capsule);
    }
    for (int f = 0; f < static_cast<int>(model_.feet.size()); ++f)
      if (model_.feet[f].frame == frame) writeFoot(body, f);
    for (int child = 1; child < model_.frameCount(); ++child)
      if (model_.parentFrame(child) == frame) writeFrame(body, child);
  }

  void visualOnly(XMLElement* geom) {
    geom->SetAttribute("contype", 0);
    geom->SetAttribute("conaffinity", 0);
    geom->SetAttribute("group", 1);
  }

  void writeFoot(XMLElement* body, int foot) {
    XMLElement* sphere = add(body, "geom");
    sphere->SetAttribute("name", model_.feet[foot].name.c_str());
    sphere->SetAttribute("type", "sphere");
    sphere->SetAttribute("pos", planePoint(model_.feet[foot].position).c_str());
    sphere->SetAttribute("size", number(options_.contact.foot_radius).c_str());
    sphere->SetAttribute("contype", 1);
    sphere->SetAttribute("conaffinity", 0);
    sphere->SetAttribute("condim", 3);
    sphere->SetAttribute("friction", numbers({friction(), 0.0, 0.0}).c_str());
    sphere->SetAttribute("solref", solref().c_str());
    sphere->SetAttribute("solimp", solimp().c_str());
  }

  /// The foot's world position in the XML's own configuration (all MuJoCo joints at zero).
  Vec2<double> footAtZero(int foot) const {
    DofVector<double> q = DofVector<double>::Zero(model_.dof());
    for (int axis = 0; axis < 3; ++axis)
      if (model_.body.coordinates[axis].index >= 0 &&
          model_.body.coordinates[axis].mode == CoordinateMode::Guided)
        q[model_.body.coordinates[axis].index] = model_.body.coordinates[axis].value;
    const auto kin = forwardKinematics(model_, q, DofVector<double>::Zero(model_.dof()));
    return pointPosition(kin, footPoint(model_, foot));
  }

  Vec2<double> footAtPosture(int foot) const {
    if (options_.posture.size() == 0) return footAtZero(foot);
    const auto kin =
        forwardKinematics(model_, options_.posture, DofVector<double>::Zero(model_.dof()));
    return pointPosition(kin, footPoint(model_, foot));
  }

  void writeRail(XMLElement* world, int foot) {
    const FootRail& rail = *model_.feet[foot].rail;
    const std::string name = railBodyName(model_, foot);
    XMLElement* body = add(world, "body");
    body->SetAttribute("name", name.c_str());
    body->SetAttribute("pos", planePoint(footAtZero(foot)).c_str());
    const int held = static_cast<int>(rail.held);
    for (int axis : {held, 1 - held}) {
      XMLElement* slide = add(body, "joint");
      slide->SetAttribute("name", (name + "_" + kBodyAxisNames[axis]).c_str());
      slide->SetAttribute("type", "slide");
      slide->SetAttribute("axis", axis == 0 ? "1 0 0" : "0 0 1");
      slide->SetAttribute("limited", "false");
      if (axis != held && rail.friction > 0) frictionLoss(slide, rail.friction);
    }
    writeInertial(body, options_.contact.rail_mass, Vec2<double>::Zero(), kLeastInertia);
  }

  void writeEqualities(XMLElement* root) {
    XMLElement* equality = nullptr;
    for (int f = 0; f < static_cast<int>(model_.feet.size()); ++f) {
      if (!model_.feet[f].rail) continue;
      if (!equality) equality = add(root, "equality");
      const int held = static_cast<int>(model_.feet[f].rail->held);
      const std::string name = railBodyName(model_, f);
      // The connect's anchor in the carriage is taken where the foot is in the XML's zero
      // configuration, the carriage's origin; the held slide then sets the rail's position.
      XMLElement* connect = add(equality, "connect");
      connect->SetAttribute("body1", model_.frameName(model_.feet[f].frame).c_str());
      connect->SetAttribute("body2", name.c_str());
      connect->SetAttribute("anchor", planePoint(model_.feet[f].position).c_str());
      connect->SetAttribute("solref", solref().c_str());
      connect->SetAttribute("solimp", impedance(options_.contact.rail_solimp).c_str());
      const double offset = footAtPosture(f)[held] - footAtZero(f)[held];
      XMLElement* hold = add(equality, "joint");
      hold->SetAttribute("joint1", (name + "_" + kBodyAxisNames[held]).c_str());
      hold->SetAttribute("polycoef", numbers({offset, 0, 0, 0, 0}).c_str());
      hold->SetAttribute("solref", solref().c_str());
      hold->SetAttribute("solimp", impedance(options_.contact.rail_solimp).c_str());
    }
  }

  void writeActuators(XMLElement* root) {
    if (model_.actuatorCount() == 0) return;
    XMLElement* actuators = add(root, "actuator");
    for (int j : model_.actuatedJoints()) {
      const Joint<double>& joint = model_.joints[j];
      const Motor& motor = *joint.motor;
      XMLElement* e = add(actuators, "motor");
      e->SetAttribute("name", joint.name.c_str());
      e->SetAttribute("joint", joint.name.c_str());
      e->SetAttribute("gear", numbers({motor.gear_ratio}).c_str());
      e->SetAttribute("ctrllimited", "true");
      e->SetAttribute("ctrlrange", numbers({-motor.tau_max, motor.tau_max}).c_str());
      e->SetAttribute("forcelimited", "true");
      e->SetAttribute("forcerange", numbers({-motor.tau_max, motor.tau_max}).c_str());
    }
  }

  const Model& model_;
  const MjcfOptions& options_;
  tinyxml2::XMLDocument doc_;
};

}  // namespace

std::string railBodyName(const Model& model, int foot) { return model.feet[foot].name + "_rail"; }

std::string mjcfText(const Model& model, const MjcfOptions& options) {
  if (model.dof() == 0) throw std::invalid_argument("mjcfText: the model is not finalized");
  if (options.posture.size() != 0 && options.posture.size() != model.dof())
    throw std::invalid_argument("mjcfText: the posture needs one value per coordinate");
  return MjcfWriter(model, options).write();
}

}  // namespace jumpopt::mujoco
