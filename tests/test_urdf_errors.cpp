// URDF import errors: each unsupported construct names its joint or link and says why; malformed
// XML names the line.

#include <string>

#include <gtest/gtest.h>

#include "jumpopt/urdf/urdf_import.hpp"

namespace jumpopt {
namespace {

// A base, a link `arm` on joint `j` (whose XML is given) and a link `tip` on a pitch joint.
std::string urdfWithJoint(const std::string& joint_xml, const std::string& extra = "") {
  return R"(<robot name="r">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
)" + joint_xml +
         R"(
  <joint name="pitch" type="continuous"><parent link="arm"/><child link="tip"/><axis xyz="0 1 0"/></joint>
)" + extra +
         "</robot>\n";
}

std::string joint(const std::string& type, const std::string& inside = "") {
  return "<joint name=\"j\" type=\"" + type + "\"><parent link=\"base\"/><child link=\"arm\"/>" +
         inside + "</joint>";
}

// The error's text, or a failure if there is none.
std::string errorOf(const std::string& text, urdf::UrdfImportOptions options = {}) {
  options.file_label = "robot.urdf";
  try {
    urdf::importUrdf(text, options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

TEST(UrdfErrors, MalformedXmlNamesTheLine) {
  // A mismatched end tag: tinyxml2 names the line of the element left open.
  const std::string text = "<robot name=\"r\">\n  <link name=\"a\">\n  </lnk>\n</robot>\n";
  EXPECT_HAS(errorOf(text), "robot.urdf: line 2: malformed XML");
  // A broken attribute names its own line.
  const std::string attribute =
      "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=a/>\n</robot>\n";
  EXPECT_HAS(errorOf(attribute), "robot.urdf: line 3: malformed XML");
  EXPECT_HAS(errorOf("<?xml version=\"1.0\"?>\n<notarobot/>\n"), "the root element is not <robot>");
}

TEST(UrdfErrors, AJointOutOfThePlaneIsNamedAndCanBeLocked) {
  const std::string text = urdfWithJoint(
      joint("revolute",
            R"(<axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>)"));
  const std::string e = errorOf(text);
  EXPECT_HAS(e, "robot.urdf: joint 'j': its axis (1, 0, 0)");
  EXPECT_HAS(e, "out of the sagittal plane (lock it with --lock j=ANGLE)");
  urdf::UrdfImportOptions lock;
  lock.locked = {{"j", 0.0}};
  EXPECT_EQ(urdf::importUrdf(text, lock).dof(), 4);  // x, z, alpha, pitch
  // Locked at 0.3 rad, the roll turns the pitch joint below it out of the plane.
  lock.locked = {{"j", 0.3}};
  EXPECT_HAS(errorOf(text, lock), "joint 'pitch': its axis (0, 1, 0) is (0, 0.955336, 0.29552)");
  // The same axis is in the plane of y–z.
  urdf::UrdfImportOptions yz;
  yz.plane = urdf::SagittalPlane::YZ;
  EXPECT_HAS(errorOf(text, yz), "joint 'pitch': its axis (0, 1, 0)");
}

TEST(UrdfErrors, PrismaticFloatingAndPlanarJointsInsideTheTree) {
  const std::string prismatic = urdfWithJoint(
      joint("prismatic",
            R"(<axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/>)"));
  EXPECT_HAS(errorOf(prismatic), "joint 'j': is prismatic: jumpopt's joints are revolute; lock it");
  urdf::UrdfImportOptions lock;
  lock.locked = {{"j", 0.1}};
  EXPECT_EQ(urdf::importUrdf(prismatic, lock).dof(), 4);
  const std::string floating = urdfWithJoint(joint("floating"));
  EXPECT_HAS(errorOf(floating), "joint 'j': is a floating joint inside the tree");
  EXPECT_HAS(errorOf(floating, lock), "joint 'j': is a floating joint: it has more than one "
                                      "coordinate, so it cannot be locked");
  EXPECT_HAS(errorOf(urdfWithJoint(joint("planar", R"(<axis xyz="0 1 0"/>)"))),
             "joint 'j': is a planar joint inside the tree");
}

TEST(UrdfErrors, MimicJointsAndClosedLoops) {
  const std::string mimic = urdfWithJoint(
      joint("continuous", R"(<axis xyz="0 1 0"/><mimic joint="pitch" multiplier="2"/>)"));
  EXPECT_HAS(errorOf(mimic), "joint 'j': mimics joint 'pitch': a coupled joint");
  const std::string loop = urdfWithJoint(
      joint("continuous", R"(<axis xyz="0 1 0"/>)"),
      R"(<joint name="back" type="fixed"><parent link="base"/><child link="tip"/></joint>)");
  EXPECT_HAS(errorOf(loop), "robot.urdf: link 'tip': is the child of two joints, 'pitch' and "
                            "'back' (line 7): a closed kinematic loop");
  // A cycle with one parent per link, away from the root: urdfdom accepts it, and its links,
  // holding each other, leaked (found by fuzz_urdf).
  const std::string cycle = urdfWithJoint(
      R"(<joint name="j" type="continuous"><parent link="tip"/><child link="arm"/><axis xyz="0 1 0"/></joint>)");
  EXPECT_HAS(errorOf(cycle), "robot.urdf: link 'arm': is its own ancestor through joint 'j': a "
                             "closed kinematic loop");
}

TEST(UrdfErrors, AJointOrLinkNameWithAControlCharacterIsAnError) {
  // fuzz_urdf: a joint named "knee\r": tinyxml2 reads "knee\n", urdfdom "knee\r", and the
  // importer's lookup of the file's joint order threw std::out_of_range.
  const std::string joint_name = urdfWithJoint(
      R"(<joint name="j&#13;" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/></joint>)");
  EXPECT_HAS(errorOf(joint_name),
             "robot.urdf: line 5: the joint's name contains a control character");
  const std::string raw_cr = urdfWithJoint(
      "<joint name=\"j\r\r\" type=\"continuous\"><parent link=\"base\"/><child link=\"arm\"/>"
      "<axis xyz=\"0 1 0\"/></joint>");
  EXPECT_HAS(errorOf(raw_cr), "the joint's name contains a control character");
}

TEST(UrdfErrors, ALinkNameWithAnEntityIsAnError) {
  // fuzz_urdf (findings 8 and 10): tinyxml2 reads the child link "s&hank" as it is, urdfdom's XML
  // parser as "shank", so urdfdom linked the links into a cycle the loop check had not seen, and
  // leaked it. A joint's parent or child link with '&' is refused before urdfdom reads the file.
  const std::string child = urdfWithJoint(
      R"(<joint name="j" type="continuous"><parent link="base"/><child link="a&rm"/><axis xyz="0 1 0"/></joint>)");
  EXPECT_HAS(errorOf(child), "robot.urdf: line 5: the joint's child link contains '&'");
  const std::string parent = urdfWithJoint(
      R"(<joint name="j" type="continuous"><parent link="b&amp;ase"/><child link="arm"/><axis xyz="0 1 0"/></joint>)");
  EXPECT_HAS(errorOf(parent), "the joint's parent link contains '&'");
  const std::string link =
      urdfWithJoint(joint("continuous", R"(<axis xyz="0 1 0"/>)"), R"(<link name="t&amp;ip2"/>)");
  EXPECT_HAS(errorOf(link), "the link's name contains '&'");
}

TEST(UrdfErrors, WhatUrdfdomRejectsIsQuoted) {
  const std::string missing_link = R"(<robot name="r"><link name="base"/>
    <joint name="j" type="fixed"><parent link="base"/><child link="nowhere"/></joint></robot>)";
  const std::string e = errorOf(missing_link);
  EXPECT_HAS(e, "robot.urdf: urdfdom cannot read it: ");
  EXPECT_HAS(e, "nowhere");
}

TEST(UrdfErrors, LimitsMassAndInertia) {
  EXPECT_HAS(errorOf(urdfWithJoint(joint(
                 "revolute",
                 R"(<axis xyz="0 1 0"/><limit lower="1" upper="1" effort="1" velocity="1"/>)"))),
             "joint 'j': its limits [1, 1] are empty");
  const std::string bad_inertia = R"(<robot name="r">
  <link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="-1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>)";
  EXPECT_HAS(errorOf(bad_inertia), "link 'base': its inertia about the plane's normal is negative");
}

TEST(UrdfErrors, TheJumpoptElementNamesItsLineAndAttribute) {
  const std::string text =
      urdfWithJoint(joint("continuous", R"(<axis xyz="0 1 0"/>)"),
                    "<jumpopt>\n<coordinate axis=\"beta\" mode=\"free\"/>\n</jumpopt>\n");
  EXPECT_HAS(errorOf(text),
             "robot.urdf: <jumpopt>/<coordinate> (line 8).axis: expected x | z | alpha");
  const std::string motor =
      urdfWithJoint(joint("continuous", R"(<axis xyz="0 1 0"/>)"),
                    "<jumpopt><motor joint=\"j\" gear_ratio=\"x\"/></jumpopt>");
  EXPECT_HAS(errorOf(motor), "(line 7).gear_ratio: expected a finite number, got 'x'");
  // A second element for the same joint, link or axis would replace the first without a word.
  const std::string m =
      R"(<motor joint="j" gear_ratio="24" tau_max="0.4" omega_c="1700" omega_max="1900"/>)";
  EXPECT_HAS(errorOf(urdfWithJoint(joint("continuous", R"(<axis xyz="0 1 0"/>)"),
                                   "<jumpopt>\n" + m + "\n" + m + "\n</jumpopt>\n")),
             "(line 9).joint: a second <motor> for 'j' (the first is on line 8)");
  EXPECT_HAS(errorOf(urdfWithJoint(joint("continuous", R"(<axis xyz="0 1 0"/>)"),
                                   "<jumpopt><link name=\"arm\" length=\"0.2\"/>"
                                   "<link name=\"arm\" length=\"0.3\"/></jumpopt>")),
             ".name: a second <link> for 'arm'");
  EXPECT_HAS(errorOf(urdfWithJoint(joint("continuous", R"(<axis xyz="0 1 0"/>)"),
                                   "<jumpopt><coordinate axis=\"x\" mode=\"free\"/>"
                                   "<coordinate axis=\"x\" mode=\"fixed\"/></jumpopt>")),
             ".axis: a second <coordinate> for 'x'");
}

TEST(UrdfErrors, OptionsNamingWhatTheUrdfDoesNotHave) {
  const std::string text = urdfWithJoint(joint("continuous", R"(<axis xyz="0 1 0"/>)"));
  urdf::UrdfImportOptions o;
  o.locked = {{"elbow", 0.0}};
  EXPECT_HAS(errorOf(text, o), "robot.urdf: lock elbow: the URDF has no joint 'elbow'");
  o = {};
  o.passive = {"elbow"};
  EXPECT_HAS(errorOf(text, o), "passive elbow: the URDF has no joint 'elbow'");
  o = {};
  o.feet = {urdf::FootSpec{"toe", "claw", std::nullopt, std::nullopt}};
  EXPECT_HAS(errorOf(text, o), "foot 'toe': the URDF has no link 'claw'");
  o.feet = {urdf::FootSpec{"toe", "tip", std::nullopt, std::nullopt}};
  EXPECT_HAS(errorOf(text, o), "foot 'toe': link 'tip' has no collision sphere: give the foot's "
                               "point on it (--foot toe=tip@X,Y,Z)");
  const std::string motor =
      urdfWithJoint(joint("continuous", R"(<axis xyz="0 1 0"/><limit effort="2" velocity="3"/>)"));
  o = {};
  o.motors["j"] = urdf::MotorSpec{2.0, 7.0};  // no-load speed 3 x 2 = 6 rad/s
  EXPECT_HAS(errorOf(motor, o), "joint 'j' corner speed: must be in (0, 6) rad/s");
}

}  // namespace
}  // namespace jumpopt
