// jumpopt.Robot: a robot file's model and its kinematics and dynamics, the library's own code
// (include/jumpopt/model/dynamics.hpp) evaluated in double, with NumPy arrays in and out.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::python {

namespace {

DofVector<double> coordinates(const Model& model, const py::handle& values,
                              const std::string& what) {
  return toVector(values, model.dof(), what + " (one value per coordinate, Robot.coordinates)");
}

FrameKinematics<double> kinematics(const Model& model, const py::handle& q, const py::handle& qd) {
  const DofVector<double> position = coordinates(model, q, "q");
  const DofVector<double> velocity = qd.is_none()
                                         ? DofVector<double>(DofVector<double>::Zero(model.dof()))
                                         : coordinates(model, qd, "qd");
  return forwardKinematics(model, position, velocity);
}

/// The stance feet by name (None: every foot); an unknown name is a ValueError naming it.
ConstraintSet constraintsFor(const Model& model, const py::handle& feet) {
  if (feet.is_none()) return ConstraintSet::allFeet(model);
  return ConstraintSet::forFeet(model, feet.cast<std::vector<std::string>>());
}

py::list motorList(const Model& model) {
  py::list motors;
  for (int j : model.actuatedJoints()) {
    const Joint<double>& joint = model.joints[j];
    const Motor& motor = *joint.motor;
    py::dict entry;
    entry["joint"] = joint.name;
    entry["gear_ratio"] = motor.gear_ratio;
    entry["tau_max"] = motor.tau_max;
    entry["omega_c"] = motor.omega_c;
    entry["omega_max"] = motor.omega_max;
    entry["torque_constant"] = motor.torque_constant;
    entry["resistance"] = motor.resistance;
    entry["braking"] = motorBrakingName(motor.braking);
    entry["joint_torque_limit"] = motor.jointTorqueLimit();
    entry["joint_speed_limit"] = motor.jointSpeedLimit();
    motors.append(entry);
  }
  return motors;
}

py::dict kinematicsDict(const Model& model, const FrameKinematics<double>& kin) {
  py::dict out;
  py::list frames;
  for (int f = 0; f < model.frameCount(); ++f) frames.append(model.frameName(f));
  out["frames"] = frames;
  out["origin"] = toArray(Eigen::MatrixXd(kin.origin.transpose()));
  out["origin_velocity"] = toArray(Eigen::MatrixXd(kin.origin_velocity.transpose()));
  out["angle"] = toArray(Eigen::VectorXd(kin.angle));
  out["angular_velocity"] = toArray(Eigen::VectorXd(kin.angular_velocity));
  py::dict feet;
  for (int i = 0; i < static_cast<int>(model.feet.size()); ++i)
    feet[py::str(model.feet[i].name)] =
        toArray(Eigen::VectorXd(pointPosition(kin, footPoint(model, i))));
  out["feet"] = feet;
  out["com"] = toArray(Eigen::VectorXd(comPosition(model, kin)));
  out["com_velocity"] = toArray(Eigen::VectorXd(comVelocity(model, kin)));
  return out;
}

constexpr const char* kRobotDoc =
    R"(A planar robot: a robot file's model (the body, the joints with their links, the feet, the
motors, the guides) and its kinematics and dynamics, the same C++ code the simulator and the
optimizer run. q and qd are 1-D arrays in the order of `coordinates`.)";

/// Loading and what the robot file describes.
void bindDescription(py::class_<RobotHandle>& c) {
  c.def_static(
       "load",
       [](const std::filesystem::path& path) {
         return RobotHandle{loadRobotFile(path.string()), path.string()};
       },
       py::arg("path"),
       "Loads a robot file (YAML). Raises InputError naming the file and the field.")
      .def_static(
          "from_yaml",
          [](const std::string& text, const std::string& label) {
            return RobotHandle{parseRobot(text, label), ""};
          },
          py::arg("text"), py::arg("label") = "<robot>",
          "A robot from the text of a robot file; `label` names it in errors.")
      .def_property_readonly(
          "name", [](const RobotHandle& r) { return r.model.name; }, "The robot's name.")
      .def_property_readonly(
          "path", [](const RobotHandle& r) { return r.path; },
          "The file it was loaded from ('' for a robot from text).")
      .def_property_readonly(
          "dof", [](const RobotHandle& r) { return r.model.dof(); },
          "The number of generalized coordinates n.")
      .def_property_readonly(
          "coordinates", [](const RobotHandle& r) { return r.model.coordinateNames(); },
          "The names of q's entries: the free or guided body coordinates (x, z, alpha), then the "
          "joint angles, parents first.")
      .def_property_readonly(
          "actuators",
          [](const RobotHandle& r) {
            std::vector<std::string> names;
            for (int j : r.model.actuatedJoints()) names.push_back(r.model.joints[j].name);
            return names;
          },
          "The names of the actuated joints, in the order of tau.")
      .def_property_readonly(
          "feet",
          [](const RobotHandle& r) {
            std::vector<std::string> names;
            for (const auto& foot : r.model.feet) names.push_back(foot.name);
            return names;
          },
          "The names of the feet.")
      .def_property_readonly(
          "motors", [](const RobotHandle& r) { return motorList(r.model); },
          "One dict per actuator: joint, gear_ratio, tau_max, omega_c, omega_max (motor side), "
          "torque_constant, resistance, braking, joint_torque_limit, joint_speed_limit.")
      .def_property_readonly(
          "mass", [](const RobotHandle& r) { return r.model.totalMass(); }, "The total mass [kg].")
      .def_property_readonly(
          "gravity", [](const RobotHandle& r) { return r.model.gravity; },
          "The magnitude of gravity along -z [m/s^2].");
}

/// The kinematics and dynamics at a state, and the robot as text.
void bindDynamics(py::class_<RobotHandle>& c) {
  c.def(
       "mass_matrix",
       [](const RobotHandle& r, const py::handle& q) {
         const auto kin = kinematics(r.model, q, py::none());
         return toArray(Eigen::MatrixXd(massMatrix(r.model, kin)));
       },
       py::arg("q"), "M(q), n x n, symmetric positive definite.")
      .def(
          "nonlinear_effects",
          [](const RobotHandle& r, const py::handle& q, const py::handle& qd) {
            const auto kin = kinematics(r.model, q, qd);
            return toArray(Eigen::VectorXd(nonlinearEffects(r.model, kin)));
          },
          py::arg("q"), py::arg("qd"),
          "C(q, qd): the Coriolis, centrifugal and gravity forces of M qdd + C = B tau + J^T d.")
      .def(
          "contact_jacobian",
          [](const RobotHandle& r, const py::handle& q, const py::handle& feet) {
            const auto kin = kinematics(r.model, q, py::none());
            const ConstraintSet rows = constraintsFor(r.model, feet);
            return toArray(Eigen::MatrixXd(constraintJacobian(r.model, kin, rows)));
          },
          py::arg("q"), py::arg("feet") = py::none(),
          "J(q) = dh/dq of the stance constraint rows (see constraint_rows): two rows (x, z) per "
          "stance foot, then one per guided body coordinate and foot rail. `feet`: the stance "
          "feet's names, None for every foot.")
      .def(
          "constraint_rows",
          [](const RobotHandle& r, const py::handle& feet) {
            std::vector<std::string> labels;
            const ConstraintSet rows = constraintsFor(r.model, feet);
            for (const ConstraintRow& row : rows.rows()) labels.push_back(row.label(r.model));
            return labels;
          },
          py::arg("feet") = py::none(),
          "The labels of contact_jacobian's rows (\"foot.x\", \"body.x\", ...).")
      .def(
          "actuation_matrix",
          [](const RobotHandle& r) { return toArray(actuationMatrix(r.model)); },
          "B, n x actuators: the actuated joints' torques as generalized forces.")
      .def(
          "forward_kinematics",
          [](const RobotHandle& r, const py::handle& q, const py::handle& qd) {
            return kinematicsDict(r.model, kinematics(r.model, q, qd));
          },
          py::arg("q"), py::arg("qd") = py::none(),
          "Every frame's pose and velocity at (q, qd) (qd None: at rest), as a dict: frames "
          "(names, the body first), origin and origin_velocity (frames x 2: x, z), angle and "
          "angular_velocity (pitch), feet (name: [x, z]), com and com_velocity.")
      .def(
          "describe", [](const RobotHandle& r) { return describeRobot(r.model); },
          "The summary `jumpopt model describe` prints.")
      .def(
          "to_yaml", [](const RobotHandle& r) { return robotFileText(r.model); },
          "The robot as the text of a robot file.")
      .def("__repr__", [](const RobotHandle& r) {
        return "<jumpopt.Robot '" + r.model.name + "', " + std::to_string(r.model.dof()) +
               " coordinates>";
      });
}

}  // namespace

void bindModel(py::module_& m) {
  py::class_<RobotHandle> robot(m, "Robot", kRobotDoc);
  bindDescription(robot);
  bindDynamics(robot);
}

}  // namespace jumpopt::python
