// importUrdf(): urdfdom parses, the tree is reduced to the plane (planar_tree.cpp), and the
// options supply what URDF does not say (urdf_import.hpp).

#include "jumpopt/urdf/urdf_import.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <numeric>
#include <sstream>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/names.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "planar_tree.hpp"
#include "urdf_xml.hpp"

namespace jumpopt::urdf {

using detail::EmbeddedData;
using detail::PlanarTree;

namespace {

// urdfdom reports why it failed through console_bridge only: collect its errors to name them.
class ConsoleCapture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      text_ += (text_.empty() ? "" : "; ") + text;
    }
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

::urdf::ModelInterfaceSharedPtr parseWithUrdfdom(const std::string& text,
                                                 const std::string& label) {
  // console_bridge's handler is process-wide.
  static std::mutex mutex;
  const std::lock_guard lock(mutex);
  ConsoleCapture capture;
  console_bridge::useOutputHandler(&capture);
  ::urdf::ModelInterfaceSharedPtr model = ::urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    throw InputError(label, "",
                     "urdfdom cannot read it: " +
                         (capture.text().empty() ? "no reason given" : capture.text()));
  }
  // urdfdom's links hold their children by shared_ptr, so a cycle of links is never freed.
  // checkXmlAndReadEmbedded() rejects cycles, but urdfdom's XML parser reads some malformed
  // names differently from tinyxml2 ("s&hank"), and sees a cycle where it saw none (fuzz_urdf:
  // LeakSanitizer). The returned model drops its links' children when it goes.
  ::urdf::ModelInterface* raw = model.get();
  return ::urdf::ModelInterfaceSharedPtr(raw, [owner = model](::urdf::ModelInterface* m) mutable {
    for (auto& entry : m->links_) {
      entry.second->child_links.clear();
      entry.second->child_joints.clear();
    }
    owner.reset();
  });
}

// Fills the model from the reduced tree, the options and the `<jumpopt>` element.
class ModelBuilder {
 public:
  ModelBuilder(const ::urdf::ModelInterface& urdf, const UrdfImportOptions& options,
               const EmbeddedData& embedded, ImportReport& report)
      : urdf_(urdf), options_(options), embedded_(embedded), report_(report) {}

  Model build() {
    tree_ = detail::reduceTree(urdf_, options_, report_);
    model_.name = options_.name.value_or(embedded_.name.value_or(urdf_.getName()));
    model_.gravity = options_.gravity.value_or(embedded_.gravity.value_or(9.81));
    // The embedded value is checked where it is read; the option (--gravity) here.
    if (!(std::isfinite(model_.gravity) && model_.gravity > 0.0))
      throw error("gravity", fmt::format("expected the magnitude of gravity, a finite number > 0 "
                                         "[m/s^2] (it acts along -z), got {}",
                                         model_.gravity));
    buildBody();
    for (const detail::PlanarJoint& planar : tree_.joints) buildJoint(planar);
    buildFeet();
    setLinkLengths();
    orderJointsAsInFile();
    checkNames();
    checkModelNames();
    report_.dropped.push_back(
        "every link's inertia about the in-plane axes and its visual and collision geometry "
        "(planar motion rotates about the normal only)");
    try {
      model_.finalize();
      checkMassMatrix(model_);
    } catch (const InputError& e) {
      throw e.inFile(options_.file_label);
    }
    return model_;
  }

 private:
  InputError error(const std::string& field, const std::string& why) const {
    return InputError(options_.file_label, field, why);
  }

  void buildBody() {
    const detail::PlanarMass& mass = tree_.masses[0];
    model_.body.name = tree_.frame_links[0];
    model_.body.mass = mass.mass;
    model_.body.com = mass.com;
    model_.body.inertia = mass.inertia;
    std::array<BodyCoordinate, 3> floating{};
    model_.body.coordinates = options_.base.value_or(embedded_.base.value_or(floating));
    for (int a = 0; a < 3; ++a) {
      static constexpr const char* kModes[] = {"free", "guided", "fixed"};
      const BodyCoordinate& c = model_.body.coordinates[a];
      report_.coordinates.push_back(
          fmt::format("{}: the root link '{}' {} ({}{})", kBodyAxisNames[a], model_.body.name,
                      a == 0   ? "horizontal position"
                      : a == 1 ? "height"
                               : "pitch about the plane's normal",
                      kModes[static_cast<int>(c.mode)],
                      c.mode == CoordinateMode::Free ? "" : fmt::format(" at {}", c.value)));
    }
  }

  void buildJoint(const detail::PlanarJoint& planar) {
    const ::urdf::Joint& urdf = *planar.urdf;
    Joint<double> joint;
    joint.name = urdf.name;
    joint.parent_frame = planar.parent_frame;
    joint.position = planar.position;
    const int frame = static_cast<int>(model_.joints.size()) + 1;
    joint.link.name = tree_.frame_links[frame];
    joint.link.mass = tree_.masses[frame].mass;
    joint.link.com = tree_.masses[frame].com;
    joint.link.inertia = tree_.masses[frame].inertia;
    if (urdf.type == ::urdf::Joint::REVOLUTE && urdf.limits) {
      if (!(urdf.limits->lower < urdf.limits->upper)) {
        throw error("joint '" + urdf.name + "'",
                    fmt::format("its limits [{}, {}] are empty: lower must be below upper (a "
                                "joint without limits is 'continuous')",
                                urdf.limits->lower, urdf.limits->upper));
      }
      joint.lower_limit = planar.sign > 0 ? urdf.limits->lower : -urdf.limits->upper;
      joint.upper_limit = planar.sign > 0 ? urdf.limits->upper : -urdf.limits->lower;
    }
    joint.motor = motorOf(urdf);
    report_.coordinates.push_back(
        fmt::format("{}: {} joint '{}' moving link '{}'{}{}", urdf.name,
                    urdf.type == ::urdf::Joint::REVOLUTE ? "revolute" : "continuous", urdf.name,
                    joint.link.name,
                    planar.sign > 0 ? "" : ", angle = −(URDF angle): its axis is −normal",
                    joint.motor ? "" : ", passive"));
    if (urdf.dynamics && (urdf.dynamics->damping != 0.0 || urdf.dynamics->friction != 0.0)) {
      report_.dropped.push_back(
          fmt::format("joint '{}': damping and friction (jumpopt's joints have none)", urdf.name));
    }
    model_.joints.push_back(std::move(joint));
  }

  std::optional<Motor> motorOf(const ::urdf::Joint& joint) {
    if (options_.passive.count(joint.name)) return std::nullopt;
    auto spec = options_.motors.find(joint.name);
    if (spec == options_.motors.end()) spec = options_.motors.find("");
    const auto embedded = embedded_.motors.find(joint.name);
    if (spec == options_.motors.end() && embedded != embedded_.motors.end()) {
      return embedded->second;
    }
    const bool limited = joint.limits && joint.limits->effort > 0.0 && joint.limits->velocity > 0.0;
    if (!limited) {
      report_.assumptions.push_back(
          fmt::format("joint '{}' is passive: its <limit> gives no positive effort and velocity",
                      joint.name));
      return std::nullopt;
    }
    const MotorSpec given = spec == options_.motors.end() ? MotorSpec{} : spec->second;
    Motor motor;
    motor.gear_ratio = given.gear_ratio.value_or(1.0);
    motor.tau_max = joint.limits->effort / motor.gear_ratio;
    motor.omega_max = joint.limits->velocity * motor.gear_ratio;
    motor.omega_c = given.corner_speed.value_or(kDefaultCornerFraction * motor.omega_max);
    if (!given.gear_ratio) {
      report_.assumptions.push_back(
          fmt::format("joint '{}': gear ratio 1 (not given)", joint.name));
    }
    if (!given.corner_speed) {
      report_.assumptions.push_back(
          fmt::format("joint '{}': corner speed {} x the no-load speed (not given)", joint.name,
                      kDefaultCornerFraction));
    }
    if (!(motor.gear_ratio > 0.0)) {
      throw error("joint '" + joint.name + "' gear ratio", "must be > 0");
    }
    if (!(motor.omega_c > 0.0 && motor.omega_c < motor.omega_max)) {
      throw error("joint '" + joint.name + "' corner speed",
                  fmt::format("must be in (0, {}) rad/s, the motor's no-load speed (<limit "
                              "velocity> x gear ratio), got {}",
                              motor.omega_max, motor.omega_c));
    }
    return motor;
  }

  void buildFeet() {
    const std::vector<FootSpec>& feet = options_.feet.empty() ? embedded_.feet : options_.feet;
    const detail::PlaneBasis basis = detail::PlaneBasis::of(*options_.plane);
    for (std::size_t i = 0; i < feet.size(); ++i) {
      const FootSpec& spec = feet[i];
      const auto placed = tree_.links.find(spec.link);
      if (placed == tree_.links.end()) {
        throw error(fmt::format("foot '{}'", spec.name),
                    "the URDF has no link '" + spec.link + "'");
      }
      const Eigen::Vector3d point = spec.point ? *spec.point : sphereCentre(spec);
      Foot<double> foot;
      foot.name = spec.name;
      foot.frame = placed->second.frame;
      foot.position = basis.project(placed->second.origin + placed->second.rotation * point);
      foot.rail = spec.rail;
      model_.feet.push_back(foot);
    }
  }

  Eigen::Vector3d sphereCentre(const FootSpec& spec) const {
    const ::urdf::LinkConstSharedPtr link = urdf_.getLink(spec.link);
    for (const auto& collision : link->collision_array) {
      if (collision && collision->geometry &&
          collision->geometry->type == ::urdf::Geometry::SPHERE) {
        const ::urdf::Vector3& p = collision->origin.position;
        return {p.x, p.y, p.z};
      }
    }
    throw error(fmt::format("foot '{}'", spec.name),
                fmt::format("link '{}' has no collision sphere: give the foot's point on it "
                            "(--foot {}={}@X,Y,Z)",
                            spec.link, spec.name, spec.link));
  }

  // A link's length is the robot file's reach along the link (drawings, default foot points,
  // link-length design): the `<jumpopt>` element's, else the farthest child joint or foot.
  void setLinkLengths() {
    bool derived = false;
    for (std::size_t j = 0; j < model_.joints.size(); ++j) {
      Link<double>& link = model_.joints[j].link;
      const auto given = embedded_.link_lengths.find(link.name);
      if (given != embedded_.link_lengths.end()) {
        link.length = given->second;
        continue;
      }
      const int frame = static_cast<int>(j) + 1;
      for (const Joint<double>& child : model_.joints) {
        if (child.parent_frame == frame) link.length = std::max(link.length, child.position.norm());
      }
      for (const Foot<double>& foot : model_.feet) {
        if (foot.frame == frame) link.length = std::max(link.length, foot.position.norm());
      }
      derived = true;
    }
    if (derived) {
      report_.assumptions.push_back(
          "link lengths: the distance to the farthest child joint or foot");
    }
  }

  // The tree was walked depth first; the file's order is the user's (and an export's).
  void orderJointsAsInFile() {
    const int n = static_cast<int>(model_.joints.size());
    std::vector<int> order(n);  // order[new] = old
    std::iota(order.begin(), order.end(), 0);
    // A joint the file's order lacks (the two XML readers disagreeing on a name) goes last.
    const auto position = [&](int j) {
      const auto it = embedded_.joint_order.find(model_.joints[j].name);
      return it == embedded_.joint_order.end() ? static_cast<int>(embedded_.joint_order.size())
                                               : it->second;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return position(a) < position(b); });
    std::vector<int> new_frame(n + 1, 0);
    for (int k = 0; k < n; ++k) new_frame[order[k] + 1] = k + 1;
    std::vector<Joint<double>> sorted;
    for (int k = 0; k < n; ++k) {
      sorted.push_back(model_.joints[order[k]]);
      sorted.back().parent_frame = new_frame[sorted.back().parent_frame];
    }
    model_.joints = std::move(sorted);
    for (Foot<double>& foot : model_.feet) foot.frame = new_frame[foot.frame];
  }

  void checkNames() const {
    for (const std::string& name : options_.passive) {
      if (!urdf_.getJoint(name))
        throw error("passive " + name, "the URDF has no joint '" + name + "'");
    }
    for (const auto& [name, spec] : options_.motors) {
      if (!name.empty() && !urdf_.getJoint(name)) {
        throw error("motor " + name, "the URDF has no joint '" + name + "'");
      }
    }
  }

  // The robot's names reach figures, pages and terminals: the rule of a robot file's names
  // (io::nameProblem), whether they come from the URDF, its <jumpopt> element or the options.
  void checkModelNames() const {
    const auto check = [&](const std::string& name, const std::string& field) {
      if (const std::string problem = io::nameProblem(name); !problem.empty())
        throw error(field, "the name " + problem);
    };
    check(model_.name, "robot name");
    check(model_.body.name, "link name (the root link)");
    for (std::size_t j = 0; j < model_.joints.size(); ++j) {
      check(model_.joints[j].name, fmt::format("joint name (joint {} of the planar tree)", j + 1));
      check(model_.joints[j].link.name, fmt::format("link name (the child of joint {})", j + 1));
    }
    for (std::size_t f = 0; f < model_.feet.size(); ++f)
      check(model_.feet[f].name, fmt::format("foot {} name", f + 1));
  }

  static constexpr double kDefaultCornerFraction = 0.9;

  const ::urdf::ModelInterface& urdf_;
  const UrdfImportOptions& options_;
  const EmbeddedData& embedded_;
  ImportReport& report_;
  PlanarTree tree_;
  Model model_;
};

}  // namespace

Model importUrdf(const std::string& urdf_text, const UrdfImportOptions& options,
                 ImportReport* report) {
  const EmbeddedData embedded = detail::checkXmlAndReadEmbedded(urdf_text, options.file_label);
  UrdfImportOptions effective = options;
  effective.plane = options.plane.value_or(embedded.plane.value_or(SagittalPlane::XZ));
  const ::urdf::ModelInterfaceSharedPtr urdf = parseWithUrdfdom(urdf_text, options.file_label);
  ImportReport local;
  return ModelBuilder(*urdf, effective, embedded, report ? *report : local).build();
}

Model loadUrdfFile(const std::string& path, UrdfImportOptions options, ImportReport* report) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  options.file_label = path;
  return importUrdf(text.str(), options, report);
}

}  // namespace jumpopt::urdf
