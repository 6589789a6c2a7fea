// Every shipped robot exported to URDF and imported again: the same dynamics at random states.

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/urdf/urdf_export.hpp"
#include "jumpopt/urdf/urdf_import.hpp"

namespace jumpopt {
namespace {

std::vector<std::string> shippedRobots() {
  std::vector<std::string> paths;
  // robots/*.yaml and robots/urdf/*.yaml (the leg imported from URDF, whose links hang down).
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(std::string(JUMPOPT_SOURCE_DIR) + "/robots")) {
    if (entry.path().extension() == ".yaml") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// ‖a − b‖ within `tolerance` of ‖a‖ (an absolute floor of the tolerance itself for zero blocks).
template <class A, class B>
void expectRelativelyEqual(const A& a, const B& b, double tolerance, const std::string& what) {
  EXPECT_LE((a - b).norm(), tolerance * std::max(1.0, a.norm())) << what;
}

TEST(UrdfRoundTrip, ShippedRobotsKeepTheirDynamicsAt100RandomStates) {
  const std::vector<std::string> robots = shippedRobots();
  ASSERT_GE(robots.size(), 5u);
  for (const std::string& path : robots) {
    SCOPED_TRACE(path);
    const Model original = loadRobotFile(path);
    const std::string urdf_text = urdf::exportUrdf(original);
    urdf::UrdfImportOptions options;
    options.file_label = path + ".urdf";
    const Model imported = urdf::importUrdf(urdf_text, options);
    // The robot file of the imported model is the original's: every number read back exactly.
    EXPECT_EQ(robotFileText(imported), robotFileText(original));
    ASSERT_EQ(imported.dof(), original.dof());
    std::mt19937 random(7);
    std::uniform_real_distribution<double> angle(-3.0, 3.0), speed(-10.0, 10.0);
    const ConstraintSet contacts = ConstraintSet::allFeet(original);
    for (int state = 0; state < 100; ++state) {
      DofVector<double> q(original.dof()), qd(original.dof());
      for (int i = 0; i < original.dof(); ++i) {
        q[i] = angle(random);
        qd[i] = speed(random);
      }
      const auto kin_a = forwardKinematics(original, q, qd);
      const auto kin_b = forwardKinematics(imported, q, qd);
      // 1e-12 relative, the acceptance's: a round trip that rounded any parameter (a quaternion,
      // a product of a mass and a position) would show there.
      expectRelativelyEqual(massMatrix(original, kin_a), massMatrix(imported, kin_b), 1e-12, "M");
      expectRelativelyEqual(nonlinearEffects(original, kin_a), nonlinearEffects(imported, kin_b),
                            1e-12, "C");
      expectRelativelyEqual(constraintJacobian(original, kin_a, contacts),
                            constraintJacobian(imported, kin_b, contacts), 1e-12, "J");
    }
  }
}

TEST(UrdfRoundTrip, TheExportIsAUrdfOtherToolsRead) {
  const Model leg = loadRobotFile(std::string(JUMPOPT_SOURCE_DIR) + "/robots/single_dof_leg.yaml");
  const std::string text = urdf::exportUrdf(leg);
  // Joints about +y with URDF limits: γ τ_max = 24 x 0.42 and ω_max / γ = 1910 / 24.
  EXPECT_NE(text.find(R"(<joint name="hip" type="revolute">)"), std::string::npos) << text;
  EXPECT_NE(text.find(R"(<axis xyz="0 1 0"/>)"), std::string::npos);
  EXPECT_NE(text.find(R"(effort="10.08")"), std::string::npos);
  EXPECT_NE(text.find(R"(velocity="79.58333333333333")"), std::string::npos);
  // The passive knee: effort 0; the foot a sphere; the body's guide and the foot's rail kept.
  EXPECT_NE(text.find(R"(effort="0" velocity="0")"), std::string::npos);
  EXPECT_NE(text.find(R"(<sphere radius=)"), std::string::npos);
  EXPECT_NE(text.find(R"(<coordinate axis="x" mode="guided")"), std::string::npos);
  EXPECT_NE(text.find(R"(<rail held="x")"), std::string::npos);
  // Without the <jumpopt> element (as another tool's URDF would be) the geometry and the
  // inertias still come back, with the options' defaults for the rest.
  const std::size_t begin = text.find("<jumpopt ");  // the element, not the comment
  const std::size_t end = text.find("</jumpopt>") + std::string("</jumpopt>").size();
  const std::string plain = text.substr(0, begin) + text.substr(end);
  urdf::UrdfImportOptions options;
  options.feet = {urdf::FootSpec{"foot", "tibia", std::nullopt, std::nullopt}};
  // Floating, but without pitch: the body has no inertia, so alpha and the hip would turn the
  // same masses (a singular mass matrix, which the import rejects naming the hip).
  std::array<BodyCoordinate, 3> base{};
  base[2].mode = CoordinateMode::Fixed;
  options.base = base;
  urdf::ImportReport report;
  const Model imported = urdf::importUrdf(plain, options, &report);
  EXPECT_EQ(imported.dof(), 4);  // x, z, hip, knee
  EXPECT_EQ(imported.joints[1].link.mass, leg.joints[1].link.mass);
  EXPECT_EQ(imported.feet[0].position, leg.feet[0].position);  // the collision sphere's centre
  EXPECT_NEAR(imported.joints[0].motor->jointTorqueLimit(), 10.08, 1e-12);
  EXPECT_FALSE(imported.joints[1].motor.has_value());
  EXPECT_NE(report.text().find("joint 'knee' is passive"), std::string::npos) << report.text();
}

}  // namespace
}  // namespace jumpopt
