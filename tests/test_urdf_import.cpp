// URDF import: the planar model of a hand-written URDF against a mass matrix derived by hand, and
// every unsupported construct's error message.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/urdf/urdf_import.hpp"

namespace jumpopt {
namespace {

using urdf::UrdfImportOptions;

const std::string kDataDir = std::string(JUMPOPT_SOURCE_DIR) + "/tests/data/urdf/";

UrdfImportOptions fixedBaseOptions() {
  UrdfImportOptions options;
  std::array<BodyCoordinate, 3> base{};
  for (BodyCoordinate& c : base) c.mode = CoordinateMode::Fixed;
  options.base = base;
  options.locked = {{"sensor_roll", 0.5}};
  options.feet = {urdf::FootSpec{"foot", "tool", std::nullopt, std::nullopt}};
  return options;
}

// The planar parameters of tests/data/urdf/offset_chain.urdf, reduced by hand from its comments'
// geometry (not through the importer). The plane is x–z with normal n = +y. The hip frame is
// C1 = Rx(pi), which maps (x, y, z) to (x, -y, -z); the knee frame is C2 = C1 Ry(0.25), which maps
// an in-plane (x, z) to (x c + z s, x s - z c) with c, s of 0.25, and the knee's axis C1 Ry(0.25)
// (0, 1, 0) = (0, -1, 0) is -n, so the planar knee angle is minus the URDF's.
struct HandModel {
  double m1, I1, m2, I2;
  Vec2<double> a1, a2, p1, d;
};

HandModel handReduction() {
  HandModel h;
  // Upper link: inertial yawed by psi = 0.4. n in the inertial frame: Rz(psi)ᵀ C1ᵀ n =
  // (-sin psi, -cos psi, 0), so I = ixx sin² + iyy cos² + 2 ixy sin cos.
  const double sp = std::sin(0.4), cp = std::cos(0.4);
  const double I_upper = 0.01 * sp * sp + 0.02 * cp * cp + 2 * 0.001 * sp * cp;
  const Vec2<double> c_upper(0.1, -0.03);  // C1 (0.1, 0, 0.03)
  // Sensor on the roll joint locked at 0.5: C1 Rx(0.5) (0, 0.05, 0.02) + (0.2, 0, 0) has in-plane
  // part (0.2, -(0.05 sin + 0.02 cos)); n in its frame is (0, -cos, sin), I = iyy cos² + izz sin².
  const double sl = std::sin(0.5), cl = std::cos(0.5);
  const double I_sensor = 0.002 * cl * cl + 0.004 * sl * sl;
  const Vec2<double> c_sensor(0.2, -(0.05 * sl + 0.02 * cl));
  h.m1 = 1.2 + 0.3;
  h.a1 = (1.2 * c_upper + 0.3 * c_sensor) / h.m1;
  h.I1 = I_upper + 1.2 * (c_upper - h.a1).squaredNorm() + I_sensor +
         0.3 * (c_sensor - h.a1).squaredNorm();
  // Lower link: inertial rolled by r = 0.3; n in its frame is (0, -cos r, sin r):
  // I = iyy cos² + izz sin² - 2 iyz cos sin. Its CoM C2 (0.15, 0, 0.01).
  const double c = std::cos(0.25), s = std::sin(0.25);
  const double sr = std::sin(0.3), cr = std::cos(0.3);
  const double I_lower = 0.005 * cr * cr + 0.006 * sr * sr - 2 * 0.0007 * cr * sr;
  const Vec2<double> c_lower(0.15 * c + 0.01 * s, 0.15 * s - 0.01 * c);
  // Tool on the fixed joint at (0.25, 0, 0) of the lower link, isotropic 1e-4.
  const Vec2<double> c_tool(0.25 * c, 0.25 * s);
  h.m2 = 0.8 + 0.2;
  h.a2 = (0.8 * c_lower + 0.2 * c_tool) / h.m2;
  h.I2 =
      I_lower + 0.8 * (c_lower - h.a2).squaredNorm() + 1e-4 + 0.2 * (c_tool - h.a2).squaredNorm();
  h.p1 = Vec2<double>(0.05, -0.1);  // the hip origin's in-plane part (its y = 0.02 drops)
  h.d = Vec2<double>(0.3, -0.02);   // C1 (0.3, 0.01, 0.02)
  return h;
}

// M of a two-link chain on a fixed base: with R the planar rotation (types.hpp, rotate()),
// M11 = I1 + m1|a1|² + I2 + m2|d + R(θ2) a2|², M12 = I2 + m2(|a2|² + d·R(θ2) a2),
// M22 = I2 + m2|a2|².
Eigen::Matrix2d handMassMatrix(const HandModel& h, double theta2) {
  const double c = std::cos(theta2), s = std::sin(theta2);
  const Vec2<double> r_a2(c * h.a2.x() + s * h.a2.y(), -s * h.a2.x() + c * h.a2.y());
  Eigen::Matrix2d m;
  m(0, 0) = h.I1 + h.m1 * h.a1.squaredNorm() + h.I2 + h.m2 * (h.d + r_a2).squaredNorm();
  m(0, 1) = m(1, 0) = h.I2 + h.m2 * (h.a2.squaredNorm() + h.d.dot(r_a2));
  m(1, 1) = h.I2 + h.m2 * h.a2.squaredNorm();
  return m;
}

TEST(UrdfImport, HandWrittenChainGivesTheMassMatrixDerivedByHand) {
  urdf::ImportReport report;
  const Model model =
      urdf::loadUrdfFile(kDataDir + "offset_chain.urdf", fixedBaseOptions(), &report);
  ASSERT_EQ(model.dof(), 2);
  ASSERT_EQ(model.joints.size(), 2u);
  const HandModel h = handReduction();
  // The reduction itself, parameter by parameter (1e-15: a few roundings of numbers below 1).
  EXPECT_NEAR(model.joints[0].link.mass, h.m1, 1e-15);
  EXPECT_NEAR(model.joints[0].link.inertia, h.I1, 1e-15);
  EXPECT_NEAR((model.joints[0].link.com - h.a1).norm(), 0.0, 1e-15);
  EXPECT_NEAR((model.joints[1].link.com - h.a2).norm(), 0.0, 1e-15);
  EXPECT_NEAR(model.joints[1].link.inertia, h.I2, 1e-15);
  EXPECT_NEAR((model.joints[0].position - h.p1).norm(), 0.0, 1e-15);
  EXPECT_NEAR((model.joints[1].position - h.d).norm(), 0.0, 1e-15);
  // The knee's axis is -n: its limits [-0.5, 1.5] flip to [-1.5, 0.5].
  EXPECT_DOUBLE_EQ(model.joints[1].lower_limit, -1.5);
  EXPECT_DOUBLE_EQ(model.joints[1].upper_limit, 0.5);
  const Vec2<double> foot(0.27 * std::cos(0.25),
                          0.27 * std::sin(0.25));  // the sphere, C2 (0.27, 0, 0)
  EXPECT_NEAR((model.feet[0].position - foot).norm(), 0.0, 1e-15);
  // M at several postures: entries are O(0.1-1) kg m²; 1e-14 allows the roundings of two
  // different summation orders and is far below any wrong term (the smallest, I2, is 4e-3).
  for (const double theta2 : {0.0, 0.7, -1.3, 2.9}) {
    DofVector<double> q(2), qd(2);
    q << 0.4, theta2;
    qd.setZero();
    const DofMatrix<double> m = massMatrix(model, forwardKinematics(model, q, qd));
    const Eigen::Matrix2d expected = handMassMatrix(h, theta2);
    EXPECT_LT((m - expected).norm(), 1e-14 * expected.norm()) << "theta2 = " << theta2;
  }
  // The report names the merges, the lock and the out-of-plane offsets it dropped.
  const std::string text = report.text();
  EXPECT_NE(text.find("link 'sensor' into 'upper' (locked joint 'sensor_roll')"), std::string::npos)
      << text;
  EXPECT_NE(text.find("link 'tool' into 'lower' (fixed joint 'tool_mount')"), std::string::npos);
  EXPECT_NE(text.find("link 'camera' into 'base'"), std::string::npos);
  EXPECT_NE(text.find("joint 'sensor_roll' (revolute) at 0.5 rad"), std::string::npos);
  EXPECT_NE(text.find("joint 'hip': 0.02 m out of the plane"), std::string::npos) << text;
  EXPECT_NE(text.find("angle = −(URDF angle)"), std::string::npos);
}

// In the y–z plane the pitch axis is −x (so that a positive angle turns +y toward −z, as +y's
// rotation turns +x in the x–z plane): a joint about +x has the angle −θ_URDF, a point (x, y, z)
// has the planar coordinates (y, z), and the planar inertia is ixx.
TEST(UrdfImport, TheYzPlanePitchesAboutMinusX) {
  const std::string text = R"(<robot name="side">
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0.5 0.1 -0.2"/><axis xyz="1 0 0"/><limit lower="-1" upper="2" effort="3" velocity="4"/></joint>
  <link name="arm"><inertial><origin xyz="0.7 0.3 0.1"/><mass value="1"/><inertia ixx="0.04" iyy="0.05" izz="0.06" ixy="0.01" ixz="0.02" iyz="0.03"/></inertial></link>
</robot>)";
  UrdfImportOptions options;
  options.plane = urdf::SagittalPlane::YZ;
  const Model model = urdf::importUrdf(text, options);
  ASSERT_EQ(model.joints.size(), 1u);
  const Joint<double>& swing = model.joints[0];
  EXPECT_EQ(swing.position, Vec2<double>(0.1, -0.2));
  EXPECT_EQ(swing.link.com, Vec2<double>(0.3, 0.1));
  EXPECT_EQ(swing.link.inertia, 0.04);
  EXPECT_EQ(model.body.inertia, 0.1);
  EXPECT_EQ(swing.lower_limit, -2.0);  // the axis is +x = −normal: limits mirrored
  EXPECT_EQ(swing.upper_limit, 1.0);
}

TEST(UrdfImport, MotorsComeFromLimitsAndOptions) {
  UrdfImportOptions options = fixedBaseOptions();
  options.motors["hip"] = urdf::MotorSpec{4.0, 30.0};
  options.passive = {"knee"};
  const Model model = urdf::loadUrdfFile(kDataDir + "offset_chain.urdf", options);
  ASSERT_TRUE(model.joints[0].motor.has_value());
  const Motor& hip = *model.joints[0].motor;
  EXPECT_DOUBLE_EQ(hip.jointTorqueLimit(), 5.0);  // <limit effort="5">
  EXPECT_DOUBLE_EQ(hip.jointSpeedLimit(), 10.0);  // <limit velocity="10">
  EXPECT_DOUBLE_EQ(hip.gear_ratio, 4.0);
  EXPECT_DOUBLE_EQ(hip.omega_c, 30.0);
  EXPECT_FALSE(model.joints[1].motor.has_value());
}

TEST(UrdfImport, FootSpecsReadNameLinkAndPoint) {
  const urdf::FootSpec plain = urdf::parseFootSpec("foot=shank");
  EXPECT_EQ(plain.name, "foot");
  EXPECT_EQ(plain.link, "shank");
  EXPECT_FALSE(plain.point.has_value());
  const urdf::FootSpec point = urdf::parseFootSpec("toe=shank@0.1,0,-0.2");
  ASSERT_TRUE(point.point.has_value());
  EXPECT_EQ(*point.point, Eigen::Vector3d(0.1, 0, -0.2));
  for (const char* bad :
       {"shank", "=shank", "foot=", "foot=shank@1,2", "foot=shank@1,2,x", "foot=shank@1,2,3,4"}) {
    EXPECT_THROW(urdf::parseFootSpec(bad), InputError) << bad;
  }
}

}  // namespace
}  // namespace jumpopt
