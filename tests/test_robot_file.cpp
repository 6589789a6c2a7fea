// Robot files: the shipped robots, every kind of input error, robustness, and the CLI.

#include <gtest/gtest.h>

#include <unistd.h>
#include "jumpopt/io/number_text.hpp"

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"

namespace jumpopt {
namespace {

const std::string kSourceDir = JUMPOPT_SOURCE_DIR;
const std::string kCli = JUMPOPT_CLI;

std::string robotPath(const std::string& name) { return kSourceDir + "/robots/" + name + ".yaml"; }

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A small valid robot: a level body on x and z, an actuated hip, a passive knee, one foot.
const std::string kLeg = R"(name: leg
body:
  mass: 1.0
  coordinates:
    alpha: {mode: fixed}
joints:
  - name: hip
    parent: body
    limits: [-1.5, 3.0]
    motor: {gear_ratio: 24, tau_max: 0.42, omega_c: 1755, omega_max: 1910}
    link: {name: femur, mass: 0.1, length: 0.2, inertia: 0.001}
  - name: knee
    parent: femur
    link: {name: tibia, mass: 0.1, length: 0.2, inertia: 0.001}
feet:
  - {name: foot, link: tibia}
)";

/// kLeg with `from` (which must occur) replaced by `to`.
std::string edited(const std::string& from, const std::string& to, std::string text = kLeg) {
  const auto at = text.find(from);
  if (at == std::string::npos) {
    ADD_FAILURE() << "test setup: '" << from << "' not in the text";
    return text;
  }
  return text.replace(at, from.size(), to);
}

/// Parses `text` and expects an InputError at `field` whose message contains every `expected`.
void expectError(const std::string& text, const std::string& field,
                 const std::vector<std::string>& expected) {
  try {
    parseRobot(text, "robot.yaml");
    ADD_FAILURE() << "no error; expected one at '" << field << "'";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "robot.yaml") << what;
    EXPECT_EQ(e.field(), field) << what;
    EXPECT_EQ(what.rfind(field.empty() ? "robot.yaml: " : "robot.yaml: " + field + ": ", 0), 0u)
        << what;
    for (const auto& piece : expected)
      EXPECT_NE(what.find(piece), std::string::npos) << "'" << piece << "' not in: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
  }
}

// --- the shipped robots ------------------------------------------------------------------------

TEST(RobotFiles, WrittenTextReadsBackToTheSameModel) {
  // robotFileText() writes what `jumpopt solve` saves as the optimized robot: every shipped
  // robot must survive the round trip field by field (exact doubles).
  for (const char* name : {"single_dof_leg", "two_dof_leg", "biped", "quadruped"}) {
    if (!std::filesystem::exists(robotPath(name))) continue;
    Model model = loadRobotFile(robotPath(name));
    model.joints[0].motor->torque_constant = 0.03;  // the optional electrical constants too
    model.joints[0].motor->resistance = 0.5;
    model.joints[0].motor->braking = MotorBraking::Mirrored;  // the default's opposite
    const Model back =
        parseRobot(robotFileText(model, "round trip\nof " + std::string(name)), name);
    ASSERT_EQ(back.joints.size(), model.joints.size()) << name;
    ASSERT_EQ(back.feet.size(), model.feet.size()) << name;
    EXPECT_EQ(back.name, model.name);
    EXPECT_EQ(back.gravity, model.gravity);
    EXPECT_EQ(back.body.mass, model.body.mass);
    EXPECT_EQ(back.body.inertia, model.body.inertia);
    EXPECT_EQ(back.body.com, model.body.com);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(back.body.coordinates[a].mode, model.body.coordinates[a].mode) << name << a;
      EXPECT_EQ(back.body.coordinates[a].value, model.body.coordinates[a].value) << name << a;
      EXPECT_EQ(back.body.coordinates[a].friction, model.body.coordinates[a].friction) << name << a;
      EXPECT_EQ(back.body.coordinates[a].index, model.body.coordinates[a].index) << name << a;
    }
    for (std::size_t j = 0; j < model.joints.size(); ++j) {
      const auto& x = model.joints[j];
      const auto& y = back.joints[j];
      EXPECT_EQ(y.name, x.name);
      EXPECT_EQ(y.parent_frame, x.parent_frame);
      EXPECT_EQ(y.position, x.position);
      EXPECT_EQ(y.lower_limit, x.lower_limit);
      EXPECT_EQ(y.upper_limit, x.upper_limit);
      EXPECT_EQ(y.index, x.index);
      ASSERT_EQ(y.motor.has_value(), x.motor.has_value());
      if (x.motor) {
        EXPECT_EQ(y.motor->gear_ratio, x.motor->gear_ratio);
        EXPECT_EQ(y.motor->tau_max, x.motor->tau_max);
        EXPECT_EQ(y.motor->omega_c, x.motor->omega_c);
        EXPECT_EQ(y.motor->omega_max, x.motor->omega_max);
        EXPECT_EQ(y.motor->torque_constant, x.motor->torque_constant);
        EXPECT_EQ(y.motor->resistance, x.motor->resistance);
        EXPECT_EQ(y.motor->braking, x.motor->braking);
      }
      EXPECT_EQ(y.link.name, x.link.name);
      EXPECT_EQ(y.link.mass, x.link.mass);
      EXPECT_EQ(y.link.length, x.link.length);
      EXPECT_EQ(y.link.com, x.link.com);
      EXPECT_EQ(y.link.inertia, x.link.inertia);
    }
    for (std::size_t f = 0; f < model.feet.size(); ++f) {
      EXPECT_EQ(back.feet[f].name, model.feet[f].name);
      EXPECT_EQ(back.feet[f].frame, model.feet[f].frame);
      EXPECT_EQ(back.feet[f].position, model.feet[f].position);
      ASSERT_EQ(back.feet[f].rail.has_value(), model.feet[f].rail.has_value());
      if (model.feet[f].rail) {
        EXPECT_EQ(back.feet[f].rail->held, model.feet[f].rail->held);
        EXPECT_EQ(back.feet[f].rail->friction, model.feet[f].rail->friction);
      }
    }
  }
}

TEST(RobotFiles, KLegIsValid) {
  const Model model = parseRobot(kLeg, "robot.yaml");
  EXPECT_EQ(model.dof(), 4);
  EXPECT_EQ(model.actuatorCount(), 1);
}

TEST(RobotFiles, SingleDofLegIsThePapersLeg) {
  const Model model = loadRobotFile(robotPath("single_dof_leg"));
  EXPECT_EQ(model.name, "single_dof_leg");
  EXPECT_EQ(model.coordinateNames(), (std::vector<std::string>{"x", "z", "hip", "knee"}));
  EXPECT_DOUBLE_EQ(model.gravity, 9.81);
  // Table I.
  EXPECT_DOUBLE_EQ(model.body.mass, 0.88);
  ASSERT_EQ(model.joints.size(), 2u);
  for (const auto& joint : model.joints) {
    EXPECT_DOUBLE_EQ(joint.link.mass, 0.085);
    EXPECT_DOUBLE_EQ(joint.link.length, 0.2);
    EXPECT_DOUBLE_EQ(joint.link.inertia, 4.3e-4);
    EXPECT_DOUBLE_EQ(joint.link.com.x(), 0.1);
  }
  const auto& hip = model.joints[0];
  const auto& knee = model.joints[1];
  EXPECT_EQ(hip.name, "hip");
  EXPECT_EQ(hip.link.name, "femur");
  EXPECT_EQ(knee.parent_frame, 1);
  ASSERT_TRUE(hip.motor.has_value());
  EXPECT_DOUBLE_EQ(hip.motor->gear_ratio, 24);
  EXPECT_DOUBLE_EQ(hip.motor->tau_max, 0.42);
  EXPECT_DOUBLE_EQ(hip.motor->omega_c, 1755);
  EXPECT_DOUBLE_EQ(hip.motor->omega_max, 1910);
  EXPECT_NEAR(hip.motor->jointTorqueLimit(), 10.08, 1e-12);
  EXPECT_FALSE(knee.actuated());
  EXPECT_EQ(model.actuatedJoints(), std::vector<int>{0});
  // The guides: x held at x_o = 0, z free, no alpha.
  EXPECT_EQ(model.body.coordinates[0].mode, CoordinateMode::Guided);
  EXPECT_DOUBLE_EQ(model.body.coordinates[0].value, 0.0);
  EXPECT_EQ(model.body.coordinates[1].mode, CoordinateMode::Free);
  EXPECT_EQ(model.body.coordinates[2].mode, CoordinateMode::Fixed);
  ASSERT_EQ(model.feet.size(), 1u);
  EXPECT_EQ(model.feet[0].frame, 2);
  ASSERT_TRUE(model.feet[0].rail.has_value());
  EXPECT_EQ(model.feet[0].rail->held, BodyAxis::X);
  // Limits given in degrees.
  EXPECT_DOUBLE_EQ(hip.lower_limit, -std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(knee.upper_limit, std::numbers::pi);
}

TEST(RobotFiles, SingleDofLegFootFollowsEquation24) {
  const Model model = loadRobotFile(robotPath("single_dof_leg"));
  const double l = 0.2;
  for (const auto& [x, z, t1, t2] :
       {std::array<double, 4>{0.0, 0.03, -0.997, 2.712}, std::array<double, 4>{0.1, 0.3, 1.2, 0.4},
        std::array<double, 4>{-0.2, 0.5, 0.3, 2.0}}) {
    DofVector<double> q(4);
    q << x, z, t1, t2;
    const auto kin = forwardKinematics(model, q, DofVector<double>(DofVector<double>::Zero(4)));
    const Vec2<double> foot = pointPosition(kin, footPoint(model, 0));
    EXPECT_NEAR(foot.x(), x + l * std::cos(t1) + l * std::cos(t1 + t2), 1e-12);
    EXPECT_NEAR(foot.y(), z - l * std::sin(t1) - l * std::sin(t1 + t2), 1e-12);
  }
}

TEST(RobotFiles, TwoDofLeg) {
  const Model model = loadRobotFile(robotPath("two_dof_leg"));
  EXPECT_EQ(model.coordinateNames(), (std::vector<std::string>{"x", "z", "hip", "knee"}));
  EXPECT_EQ(model.actuatorCount(), 2);
  for (const auto& c : {model.body.coordinates[0], model.body.coordinates[1]})
    EXPECT_EQ(c.mode, CoordinateMode::Free);
  EXPECT_EQ(model.body.coordinates[2].mode, CoordinateMode::Fixed);
  ASSERT_EQ(model.feet.size(), 1u);
  EXPECT_FALSE(model.feet[0].rail.has_value());
  EXPECT_NEAR(model.totalMass(), 0.88 + 2 * 0.085, 1e-12);
}

TEST(RobotFiles, BipedAndQuadruped) {
  const Model biped = loadRobotFile(robotPath("biped"));
  EXPECT_EQ(biped.dof(), 7);
  EXPECT_EQ(biped.actuatorCount(), 4);
  EXPECT_EQ(biped.feet.size(), 2u);
  EXPECT_EQ(biped.coordinateNames()[2], "alpha");
  EXPECT_GT(biped.body.inertia, 0.0);

  const Model quadruped = loadRobotFile(robotPath("quadruped"));
  EXPECT_EQ(quadruped.dof(), 11);
  EXPECT_EQ(quadruped.actuatorCount(), 8);
  EXPECT_EQ(quadruped.feet.size(), 4u);
  EXPECT_EQ(quadruped.coordinateNames()[2], "alpha");
  EXPECT_DOUBLE_EQ(quadruped.joints[0].position.x(), 0.2);
  EXPECT_DOUBLE_EQ(quadruped.joints[quadruped.findFrame("rear_a_femur") - 1].position.x(), -0.2);
}

// With hips and knees at 60 deg (inside the limits) and the body level, every foot hangs
// 2 l sin 60 deg = 0.346 m below its hip.
TEST(RobotFiles, TypicalPostureHasFeetBelowTheBody) {
  for (const std::string name : {"single_dof_leg", "two_dof_leg", "biped", "quadruped"}) {
    SCOPED_TRACE(name);
    const Model model = loadRobotFile(robotPath(name));
    DofVector<double> q = DofVector<double>::Zero(model.dof());
    q[model.bodyIndex(BodyAxis::Z)] = 0.5;
    for (const auto& joint : model.joints) {
      const double angle = std::numbers::pi / 3;
      EXPECT_LE(joint.lower_limit, angle);
      EXPECT_GE(joint.upper_limit, angle);
      q[joint.index] = angle;
    }
    const auto kin =
        forwardKinematics(model, q, DofVector<double>(DofVector<double>::Zero(model.dof())));
    for (int f = 0; f < static_cast<int>(model.feet.size()); ++f)
      EXPECT_NEAR(pointPosition(kin, footPoint(model, f)).y(),
                  0.5 - 0.4 * std::sin(std::numbers::pi / 3), 1e-12);
    EXPECT_GT(comPosition(model, kin).y(), 0.2);
  }
}

TEST(RobotFiles, DescribeMentionsTheEssentials) {
  const std::string text = describeRobot(loadRobotFile(robotPath("single_dof_leg")));
  for (const std::string piece :
       {"single_dof_leg", "q[0] x", "q[3] knee", "guided at 0", "10.08 N m", "73.12 rad/s",
        "79.58 rad/s", "passive joints: knee", "rail holds x", "positive definite",
        "condition number", "total mass: 1.05 kg"})
    EXPECT_NE(text.find(piece), std::string::npos) << piece << " not in:\n" << text;
}

// --- defaults and units ------------------------------------------------------------------------

TEST(RobotFileFormat, Defaults) {
  const Model model = parseRobot(kLeg, "robot.yaml");
  EXPECT_DOUBLE_EQ(model.gravity, 9.81);
  EXPECT_EQ(model.body.name, "body");
  EXPECT_DOUBLE_EQ(model.joints[1].position.x(), 0.2);  // at the parent link's end
  EXPECT_DOUBLE_EQ(model.joints[0].position.x(), 0.0);  // at the body origin
  EXPECT_DOUBLE_EQ(model.joints[1].link.com.x(), 0.1);  // mid-length
  EXPECT_DOUBLE_EQ(model.feet[0].position.x(), 0.2);    // at the link's end
  EXPECT_GT(model.joints[1].upper_limit, 1e8);          // unlimited
  EXPECT_FALSE(model.feet[0].rail.has_value());
}

TEST(RobotFileFormat, JointsInAnyOrder) {
  const std::string swapped = R"(name: leg
body: {mass: 1.0, coordinates: {alpha: {mode: fixed}}}
joints:
  - {name: knee, parent: femur, link: {name: tibia, mass: 0.1, length: 0.3}}
  - {name: hip, parent: body, link: {name: femur, mass: 0.1, length: 0.2}}
feet:
  - {name: foot, link: tibia}
)";
  const Model model = parseRobot(swapped, "robot.yaml");
  ASSERT_EQ(model.joints.size(), 2u);
  EXPECT_EQ(model.joints[0].name, "hip");
  EXPECT_EQ(model.joints[1].name, "knee");
  EXPECT_DOUBLE_EQ(model.joints[1].position.x(), 0.2);  // the femur's length
  EXPECT_EQ(model.feet[0].frame, 2);
  EXPECT_DOUBLE_EQ(model.feet[0].position.x(), 0.3);
}

TEST(RobotFileFormat, AnglesInDegrees) {
  const std::string text =
      edited("limits: [-1.5, 3.0]", "limits: [\"-90 deg\", 180deg]",
             edited("alpha: {mode: fixed}", "alpha: {mode: fixed, value: '10 deg'}"));
  const Model model = parseRobot(text, "robot.yaml");
  EXPECT_DOUBLE_EQ(model.joints[0].lower_limit, -std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(model.joints[0].upper_limit, std::numbers::pi);
  EXPECT_DOUBLE_EQ(model.body.coordinates[2].value, 10 * std::numbers::pi / 180);
  const Model rad = parseRobot(edited("limits: [-1.5, 3.0]", "limits: [-1.5 rad, 3 rad]"), "r");
  EXPECT_DOUBLE_EQ(rad.joints[0].upper_limit, 3.0);
}

TEST(RobotFileFormat, UnitsOnlyForAngles) {
  expectError(edited("length: 0.2, inertia", "length: 20 deg, inertia"), "joints[0].link.length",
              {"expected a number [m], got '20 deg'", "only for angles"});
  expectError(edited("limits: [-1.5, 3.0]", "limits: [-1.5, 3 degrees]"), "joints[0].limits[1]",
              {"expected an angle", "'3 degrees'"});
}

// --- one test per error kind -------------------------------------------------------------------

TEST(RobotFileErrors, MissingField) {
  expectError(edited("{name: tibia, mass: 0.1, ", "{name: tibia, "), "joints[1].link.mass",
              {"missing required field 'mass'", "line 14"});
  expectError(edited("name: leg\n", ""), "name", {"missing required field 'name'"});
}

TEST(RobotFileErrors, NamesWithControlCharactersOrBadUtf8) {
  // Names reach figures, pages, CSV headers and terminals: they are checked where they are read.
  expectError(edited("- name: hip\n", "- name: \"hip\\nset output\"\n"), "joints[0].name",
              {"the name contains a control character (U+000A) at byte 3"});
  expectError(edited("- name: hip\n", "- name: \"hip\\e[31m\"\n"), "joints[0].name",
              {"control character (U+001B)"});
  expectError(edited("{name: femur,", "{name: \"fe\\u2028mur\","), "joints[0].link.name",
              {"control character (U+2028)"});
  expectError(edited("{name: foot,", "{name: \"\xff\xfe\","), "feet[0].name",
              {"is not valid UTF-8 (byte 0)"});
  expectError(edited("name: leg\n", "name: " + std::string(65, 'a') + "\n"), "name",
              {"is 65 bytes long (at most 64)"});
  // Quotes, spaces and non-ASCII letters are names like any other: the writers escape them.
  const Model model =
      parseRobot(edited("- name: hip\n", "- name: \"hüft' \\\"gelenk\\\"\"\n"), "robot.yaml");
  EXPECT_EQ(model.joints[0].name, "hüft' \"gelenk\"");
}

TEST(RobotFileErrors, UnknownField) {
  expectError(edited("{name: femur, mass:", "{name: femur, mas:"), "joints[0].link.mas",
              {"unknown field 'mas'", "did you mean 'mass'",
               "allowed fields: name, mass, length, com, inertia", "line 11"});
  expectError(edited("    parent: body\n", "    parent: body\n    gear: 3\n"), "joints[0].gear",
              {"unknown field 'gear'",
               "allowed fields: name, parent, position, limits, motor, link"});
}

TEST(RobotFileErrors, WrongType) {
  expectError(edited("mass: 0.1, length: 0.2, inertia: 0.001}\n  - name: knee",
                     "mass: abc, length: 0.2, inertia: 0.001}\n  - name: knee"),
              "joints[0].link.mass", {"expected a number [kg], got 'abc'"});
  expectError("name: x\nbody: {mass: 1}\njoints: 5\n", "joints", {"expected a list, got '5'"});
  expectError(edited("feet:\n  - {name: foot, link: tibia}\n", "feet: {name: foot}\n"), "feet",
              {"expected a list, got a map"});
  expectError(edited("limits: [-1.5, 3.0]", "limits: [-1.5, 3.0, 4.0]"), "joints[0].limits",
              {"expected a list of two angles", "got a list of 3 item(s)"});
  expectError(edited("mass: 1.0", "mass:"), "body.mass", {"expected a number [kg], got nothing"});
  expectError(edited("mass: 1.0", "mass: .nan"), "body.mass", {"got '.nan'"});
  expectError(edited("mass: 1.0", "mass: 1e999"), "body.mass", {"got '1e999'"});
}

TEST(RobotFileErrors, BadCoordinateMode) {
  expectError(edited("{mode: fixed}", "{mode: locked}"), "body.coordinates.alpha.mode",
              {"expected one of free, guided, fixed, got 'locked'"});
  expectError(edited("{mode: fixed}", "{mode: fixed, friction: 1}"),
              "body.coordinates.alpha.friction", {"only to a free coordinate"});
  expectError(edited("{mode: fixed}", "{mode: free, value: 1}"), "body.coordinates.alpha.value",
              {"only to a guided or fixed coordinate"});
  expectError(edited("    alpha: {mode: fixed}", "    alpha: {mode: fixed}\n    y: {mode: free}"),
              "body.coordinates.y", {"unknown field 'y'", "allowed fields: x, z, alpha"});
}

TEST(RobotFileErrors, NegativeMass) {
  expectError(edited("mass: 1.0", "mass: -1.0"), "body.mass",
              {"expected a number [kg] >= 0, got -1.0"});
  expectError(edited("name: tibia, mass: 0.1", "name: tibia, mass: -0.1"), "joints[1].link.mass",
              {">= 0, got -0.1"});
}

TEST(RobotFileErrors, NegativeLength) {
  expectError(edited("name: tibia, mass: 0.1, length: 0.2", "name: tibia, mass: 0.1, length: -0.2"),
              "joints[1].link.length", {"expected a number [m] >= 0, got -0.2"});
}

TEST(RobotFileErrors, NegativeInertia) {
  expectError(edited("length: 0.2, inertia: 0.001}\n  - name: knee",
                     "length: 0.2, inertia: -0.001}\n  - name: knee"),
              "joints[0].link.inertia", {"expected a number [kg m^2] >= 0"});
}

TEST(RobotFileErrors, BadMotor) {
  expectError(edited("omega_c: 1755", "omega_c: 2000"), "joints[0].motor.omega_c",
              {"expected omega_c < omega_max (1910 rad/s), got 2000 rad/s"});
  expectError(edited("omega_c: 1755", "omega_c: 1910"), "joints[0].motor.omega_c",
              {"expected omega_c < omega_max"});
  expectError(edited("gear_ratio: 24", "gear_ratio: 0"), "joints[0].motor.gear_ratio",
              {"expected a number > 0, got 0"});
  expectError(edited("tau_max: 0.42", "tau_max: -0.42"), "joints[0].motor.tau_max",
              {"expected a number [N m] > 0"});
  expectError(edited("tau_max: 0.42, ", ""), "joints[0].motor.tau_max",
              {"missing required field 'tau_max'"});
  expectError(edited("tau_max: 0.42, ", "tau_max: 0.42, braking: regenerative, "),
              "joints[0].motor.braking",
              {"expected one of", "current_limit", "mirrored", "regenerative"});
}

TEST(RobotFileErrors, BadLimits) {
  expectError(edited("limits: [-1.5, 3.0]", "limits: [3.0, -1.5]"), "joints[0].limits",
              {"expected lower limit < upper limit"});
  expectError(edited("limits: [-1.5, 3.0]", "limits: [90 deg, 90 deg]"), "joints[0].limits",
              {"expected lower limit < upper limit"});
}

TEST(RobotFileErrors, UnknownParent) {
  expectError(edited("parent: femur", "parent: femr"), "joints[1].parent",
              {"no link named 'femr'", "'body', 'femur', 'tibia'"});
}

TEST(RobotFileErrors, ParentCycle) {
  const std::string text = R"(name: loop
body: {mass: 1.0}
joints:
  - {name: a, parent: link_b, link: {name: link_a, mass: 0.1, length: 0.2}}
  - {name: b, parent: link_a, link: {name: link_b, mass: 0.1, length: 0.2}}
)";
  expectError(text, "joints[0].parent", {"cycle"});
  expectError(edited("parent: femur", "parent: tibia"), "joints[1].parent",
              {"cannot carry its own parent"});
}

TEST(RobotFileErrors, DuplicateJointName) {
  expectError(edited("- name: knee", "- name: hip"), "joints[1].name",
              {"duplicate joint name 'hip'", "joints[0].name"});
}

TEST(RobotFileErrors, DuplicateLinkName) {
  expectError(edited("{name: tibia,", "{name: femur,"), "joints[1].link.name",
              {"duplicate link name 'femur'", "joints[0].link.name"});
  expectError(edited("{name: tibia,", "{name: body,"), "joints[1].link.name",
              {"duplicate link name 'body'", "body.name"});
}

TEST(RobotFileErrors, DuplicateFootName) {
  expectError(kLeg + "  - {name: foot, link: femur}\n", "feet[1].name",
              {"duplicate foot name 'foot'", "feet[0].name"});
}

TEST(RobotFileErrors, FootOnUnknownLink) {
  expectError(edited("link: tibia}", "link: shin}"), "feet[0].link",
              {"no link named 'shin'", "expected a link or the body"});
}

TEST(RobotFileErrors, FootRail) {
  expectError(edited("link: tibia}", "link: tibia, rail: {held: y}}"), "feet[0].rail.held",
              {"expected one of x, z, got 'y'"});
  expectError(edited("link: tibia}", "link: tibia, rail: {held: x, friction: -1}}"),
              "feet[0].rail.friction", {">= 0"});
}

TEST(RobotFileErrors, TooManyDofs) {
  std::ostringstream text;
  text << "name: snake\nbody: {mass: 1.0}\njoints:\n";
  for (int j = 0; j < 14; ++j) {
    text << "  - {name: j" << j << ", parent: ";
    if (j == 0)
      text << "body";
    else
      text << "l" << j - 1;
    text << ", link: {name: l" << j << ", mass: 0.1, length: 0.1}}\n";
  }
  expectError(text.str(), "joints", {"17 coordinates", "at most 16"});
}

TEST(RobotFileErrors, SingularMassMatrix) {
  // A link with neither mass nor inertia at the end of the chain: its joint moves nothing.
  expectError(edited("{name: tibia, mass: 0.1, length: 0.2, inertia: 0.001}",
                     "{name: tibia, mass: 0, length: 0.2, inertia: 0}"),
              "joints[1]", {"mass matrix is singular"});
  // The same with the joints listed children first: the path still names the file's entry.
  const std::string swapped = R"(name: leg
body: {mass: 1.0, coordinates: {alpha: {mode: fixed}}}
joints:
  - {name: knee, parent: femur, link: {name: tibia, mass: 0, length: 0.2}}
  - {name: hip, parent: body, link: {name: femur, mass: 0.1, length: 0.2, inertia: 0.01}}
)";
  expectError(swapped, "joints[0]", {"mass matrix is singular"});
}

TEST(RobotFileErrors, NoDegreeOfFreedom) {
  expectError("name: brick\nbody:\n  mass: 1\n  coordinates: {x: {mode: fixed}, z: {mode: fixed}, "
              "alpha: {mode: fixed}}\n",
              "", {"no degree of freedom"});
}

TEST(RobotFileErrors, YamlSyntaxError) {
  expectError(edited("  mass: 1.0\n", "  mass: [1.0\n"), "",
              {"YAML syntax error at line", "column"});
  expectError("name: a\n name: b\n  - x\n", "", {"YAML syntax error"});
  expectError(edited("  mass: 1.0\n", "  mass: 1.0\n  mass: 2.0\n"), "body.mass",
              {"duplicate field 'mass'", "line 4"});
  expectError("", "", {"expected a map", "got nothing"});
  expectError("name: a\n---\nname: b\n", "", {"expected one YAML document", "line 2"});
  // A stray ',' (yaml-cpp's LoadAll would loop forever; Load would ignore the rest).
  expectError(",\nname: a\n", "", {"YAML syntax error at line 1, column 1"});
  expectError("- a\n,\n", "", {"YAML syntax error at line 2, column 1", "after the end"});
  expectError("- 1\n- 2\n", "", {"expected a map", "got a list of 2 item(s)"});
}

TEST(RobotFileErrors, UnreadableFile) {
  const std::string missing = kSourceDir + "/robots/no_such_robot.yaml";
  try {
    loadRobotFile(missing);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_NE(std::string(e.what()).find("cannot open the file"), std::string::npos) << e.what();
  }
  try {
    loadRobotFile(kSourceDir + "/robots");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("it is a directory"), std::string::npos) << e.what();
  }
}

TEST(RobotFileErrors, LoadRobotFileNamesTheFile) {
  const std::string path = ::testing::TempDir() + "/jumpopt_bad_robot.yaml";
  std::ofstream(path) << edited("mass: 1.0", "mass: heavy");
  try {
    loadRobotFile(path);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": body.mass: expected a number [kg], got 'heavy' "
                                            "(line 3, column 9)");
  }
  std::filesystem::remove(path);
}

// --- robustness --------------------------------------------------------------------------------

/// Parsing must end in a Model or an InputError: no other exception, crash or hang.
void expectModelOrInputError(const std::string& text) {
  try {
    parseRobot(text, "fuzz.yaml");
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what() << "\ninput:\n" << text;
  }
}

TEST(RobotFileRobustness, EveryTruncationOfARobotFile) {
  const std::string text = readFile(robotPath("single_dof_leg"));
  ASSERT_FALSE(text.empty());
  for (std::size_t n = 0; n <= text.size(); ++n) expectModelOrInputError(text.substr(0, n));
}

TEST(RobotFileRobustness, RandomMutations) {
  const std::string text = readFile(robotPath("biped"));
  const std::string alphabet = "-:[]{},#&*!|>'\"%@` \n\t0123456789.eE+abcxyz\x01\xff";
  std::mt19937 random(12345);
  for (int trial = 0; trial < 3000; ++trial) {
    std::string mutated = text;
    const int edits = 1 + static_cast<int>(random() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = random() % mutated.size();
      switch (random() % 3) {
        case 0:
          mutated[at] = alphabet[random() % alphabet.size()];
          break;
        case 1:
          mutated.erase(at, 1 + random() % 8);
          break;
        default:
          mutated.insert(at, 1, alphabet[random() % alphabet.size()]);
      }
    }
    expectModelOrInputError(mutated);
  }
}

TEST(RobotFileRobustness, HostileYaml) {
  expectModelOrInputError(std::string(100000, '['));
  expectModelOrInputError(std::string(5000, '{') + std::string(5000, '}'));
  expectModelOrInputError("a: &x [*x]\n");
  expectModelOrInputError("name: &n leg\nbody: {mass: 1, name: *n}\n");
  const char with_nul[] = "name: \0leg\nbody: {mass: 1}\n";
  expectModelOrInputError(std::string(with_nul, sizeof with_nul - 1));
  expectModelOrInputError("? [a, b]\n: 1\n");
  expectModelOrInputError("name: x\nbody: {mass: 1}\njoints:\n  - *undefined\n");
  expectModelOrInputError("name: !!binary AAAA\nbody: {mass: !!int 1}\n");
  // Many joints (past the DOF limit) are rejected before any expensive work.
  std::ostringstream many;
  many << "name: many\nbody: {mass: 1.0}\njoints:\n";
  for (int j = 0; j < 5000; ++j)
    many << "  - {name: j" << j << ", parent: body, link: {name: l" << j
         << ", mass: 0.1, length: 0.1}}\n";
  expectError(many.str(), "joints", {"at most 16"});
}

// --- the CLI -----------------------------------------------------------------------------------

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

CliResult runCli(const std::string& arguments) {
  // CTest runs the tests of this file as parallel processes: each needs its own output files.
  const std::string stem = ::testing::TempDir() + "/jumpopt_cli_" + std::to_string(::getpid()) +
                           "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string out = stem + ".out";
  const std::string err = stem + ".err";
  const std::string command = "'" + kCli + "' " + arguments + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = readFile(out);
  result.err = readFile(err);
  return result;
}

TEST(NumberText, ReadsWholeFiniteDecimalsOnly) {
  EXPECT_EQ(io::parseFiniteNumber(" 0.3 "), 0.3);
  EXPECT_EQ(io::parseFiniteNumber("+2"), 2.0);
  EXPECT_EQ(io::parseFiniteNumber("-1e-3"), -1e-3);
  for (const char* bad : {"", " ", "0x1", "1.5 m", "inf", "nan", "1e400", "++1", "+"})
    EXPECT_FALSE(io::parseFiniteNumber(bad).has_value()) << "'" << bad << "'";
}

TEST(NumberText, OneParserReadsStartStopStepForSweepsAndSearches) {
  const io::RangeText r = io::parseRangeText(" 0.30 : 1.05 :0.025", "--vary", "goal_height");
  EXPECT_EQ(r.start, 0.30);
  EXPECT_EQ(r.stop, 1.05);
  EXPECT_EQ(r.step, 0.025);
  try {
    io::parseRangeText("0:1", "--vary", "goal_height");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--vary: goal_height: expected START:STOP:STEP, got '0:1'");
  }
  try {
    io::parseRangeText("0:0x1:1", "", "--p");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--p: expected a finite decimal number for STOP, got '0x1'");
  }
}

TEST(Cli, CheckGoodFile) {
  for (const std::string name : {"single_dof_leg", "two_dof_leg", "biped", "quadruped"}) {
    const CliResult r = runCli("model check '" + robotPath(name) + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
  }
  const CliResult r = runCli("model check '" + robotPath("single_dof_leg") + "'");
  EXPECT_EQ(r.out, robotPath("single_dof_leg") + ": ok (4 coordinates, 1 actuators, 1 feet)\n");
}

TEST(Cli, CheckBadFile) {
  const std::string path = ::testing::TempDir() + "/jumpopt_cli_bad.yaml";
  std::ofstream(path) << edited("omega_c: 1755", "omega_c: 3000");
  const CliResult r = runCli("model check '" + path + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find(path + ": joints[0].motor.omega_c: expected omega_c < omega_max"),
            std::string::npos)
      << r.err;
  std::filesystem::remove(path);

  const CliResult missing = runCli("model check /no/such/robot.yaml");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("/no/such/robot.yaml: cannot open the file"), std::string::npos)
      << missing.err;
}

TEST(Cli, Describe) {
  const CliResult r = runCli("model describe '" + robotPath("quadruped") + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const std::string piece : {"robot: quadruped", "coordinates q (11)", "q[2] alpha",
                                  "actuators tau (8)", "rear_b_foot", "positive definite"})
    EXPECT_NE(r.out.find(piece), std::string::npos) << piece << " not in:\n" << r.out;
}

TEST(Cli, UsageErrors) {
  EXPECT_EQ(runCli("").exit_code, 2);
  EXPECT_EQ(runCli("model check").exit_code, 2);
  EXPECT_EQ(runCli("model frobnicate x.yaml").exit_code, 2);
  EXPECT_EQ(runCli("--help").exit_code, 0);
}

}  // namespace
}  // namespace jumpopt
