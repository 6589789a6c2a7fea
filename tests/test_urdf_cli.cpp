// jumpopt model import / export / describe on URDF: the flags reach the library's options, and
// their errors name the flag.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "jumpopt/io/robot_file.hpp"
#include "test_support.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::CliResult;
using test::freshDir;
using test::readFile;
using test::runCli;

const std::string kSource = JUMPOPT_SOURCE_DIR;
const std::string kCli = JUMPOPT_CLI;
const std::string kLegUrdf = kSource + "/robots/urdf/two_dof_leg.urdf";
// docs/urdf.md's import of the shipped leg.
const std::string kLegFlags = " --fix alpha --foot foot=foot --gear-ratio 24 --corner-speed 1755";

TEST(UrdfCli, ImportWritesTheShippedRobotFile) {
  const fs::path dir = freshDir("urdf_import");
  const fs::path robot = dir / "leg.yaml";
  const CliResult r =
      runCli("model import '" + kLegUrdf + "'" + kLegFlags + " -o '" + robot.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(robotFileText(loadRobotFile(robot.string())),
            robotFileText(loadRobotFile(kSource + "/robots/urdf/two_dof_leg.yaml")));
  // The file's comment is the import report.
  EXPECT_NE(readFile(robot).find("#   link 'foot' into 'shank' (fixed joint 'ankle')"),
            std::string::npos);
}

TEST(UrdfCli, DescribeAUrdfPrintsTheModelAndTheReport) {
  const fs::path dir = freshDir("urdf_describe");
  const CliResult r = runCli("model describe '" + kLegUrdf + "'" + kLegFlags, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("coordinates q (4):"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("merged:\n  link 'foot' into 'shank'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("joint 'hip': 0.04 m out of the plane"), std::string::npos) << r.out;
}

TEST(UrdfCli, ExportThenImportGivesTheRobotBackWithItsGuidesAndRails) {
  const fs::path dir = freshDir("urdf_export");
  const std::string leg = kSource + "/robots/single_dof_leg.yaml";
  const fs::path urdf = dir / "leg.urdf";
  const fs::path back = dir / "leg.yaml";
  ASSERT_EQ(runCli("model export '" + leg + "' --urdf -o '" + urdf.string() + "'", dir).exit_code,
            0);
  ASSERT_EQ(
      runCli("model import '" + urdf.string() + "' -o '" + back.string() + "'", dir).exit_code, 0);
  EXPECT_EQ(robotFileText(loadRobotFile(back.string())), robotFileText(loadRobotFile(leg)));
  // Without a format, export is a usage error.
  EXPECT_EQ(runCli("model export '" + leg + "'", dir).exit_code, 2);
}

TEST(UrdfCli, FlagsBuildTheBaseFeetAndRails) {
  const fs::path dir = freshDir("urdf_flags");
  const fs::path robot = dir / "leg.yaml";
  const CliResult r = runCli("model import '" + kLegUrdf +
                                 "' --base guided --friction z=0.5 --foot foot=shank@0,0,-0.2 "
                                 "--rail foot=x:0.1 --passive knee --gear-ratio 24 "
                                 "--corner-speed hip=1700 -o '" +
                                 robot.string() + "'",
                             dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Model model = loadRobotFile(robot.string());
  EXPECT_EQ(model.body.coordinates[0].mode, CoordinateMode::Guided);
  EXPECT_EQ(model.body.coordinates[2].mode, CoordinateMode::Fixed);
  EXPECT_EQ(model.body.coordinates[1].friction, 0.5);
  ASSERT_TRUE(model.feet[0].rail.has_value());
  EXPECT_EQ(model.feet[0].rail->friction, 0.1);
  EXPECT_EQ(model.joints[0].motor->omega_c, 1700.0);
  EXPECT_EQ(model.joints[0].motor->gear_ratio, 24.0);
  EXPECT_FALSE(model.joints[1].motor.has_value());
}

TEST(UrdfCli, BadFlagsAreErrorsThatNameThem) {
  const fs::path dir = freshDir("urdf_bad_flags");
  const auto error = [&](const std::string& flags) {
    const CliResult r = runCli("model import '" + kLegUrdf + "' " + flags, dir);
    EXPECT_EQ(r.exit_code, 1) << flags;
    return r.err;
  };
  EXPECT_NE(error("--base sideways").find("--base: 'sideways': expected floating or guided"),
            std::string::npos);
  EXPECT_NE(error("--plane xy").find("--plane: 'xy': expected xz or yz"), std::string::npos);
  EXPECT_NE(error("--fix beta").find("--fix: 'beta': expected x, z or alpha"), std::string::npos);
  EXPECT_NE(error("--foot foot").find("--foot: 'foot': no NAME="), std::string::npos);
  EXPECT_NE(error("--foot foot=foot --rail toe=x").find("--rail: 'toe=x'"), std::string::npos);
  EXPECT_NE(error("--lock hip=abc").find("--lock"), std::string::npos);
  const std::string missing = runCli("model import '" + dir.string() + "/none.urdf'", dir).err;
  EXPECT_NE(missing.find("none.urdf: cannot open the file"), std::string::npos) << missing;
}

}  // namespace
}  // namespace jumpopt
