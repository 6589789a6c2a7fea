// The report library: result loaders, robot drawing, motor polygon, figures (SVG well-formed,
// axis labels present), the HTML page, errors, and the CLI's report defaults.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/report/drawing.hpp"
#include "jumpopt/report/figures.hpp"
#include "jumpopt/report/gnuplot.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/report/results.hpp"
#include "report/report_test_support.hpp"

namespace jr = jumpopt::report;
using jr::testing::readFile;
using jr::testing::run;

namespace {

const std::string kSource = JUMPOPT_SOURCE_DIR;
const std::string kCli = JUMPOPT_CLI;

class ReportFolder : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = jr::testing::fullResultFolder("report_unit");
    ASSERT_FALSE(dir_.empty()) << "could not build the result folder with " << kCli;
    files_ = jr::writeReport(dir_);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  static inline std::filesystem::path dir_;
  static inline jr::ReportFiles files_;
};

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_F(ReportFolder, LoadsEveryResult) {
  const jr::ResultFolder folder = jr::loadResultFolder(dir_);
  ASSERT_TRUE(folder.simulation && folder.search && folder.solution && folder.sweep);
  EXPECT_EQ(folder.simulation->robot, "single_dof_leg");
  EXPECT_GT(folder.simulation->samples(), 100u);
  EXPECT_NEAR(folder.simulation->take_off_time, 0.0923, 1e-3);
  EXPECT_NEAR(folder.simulation->ballistic_body_apex, 2.069, 2e-3);
  EXPECT_FALSE(folder.simulation->mu);  // the simulator's ground does not record one today
  EXPECT_EQ(folder.search->metric, "body");
  EXPECT_EQ(folder.search->points.size(), 11u * 10u);
  EXPECT_TRUE(folder.search->refined.feasible);
  EXPECT_EQ(folder.solution->status, "solved");
  EXPECT_EQ(folder.solution->t.size(), 15u);
  EXPECT_EQ(folder.solution->force.count("foot.z"), 1u);
  EXPECT_NEAR(folder.solution->motors.at("hip").tau_peak, 10.08, 1e-12);
  EXPECT_EQ(folder.solution->motors.at("hip").braking,
            jumpopt::MotorBraking::CurrentLimit);       // the default
  EXPECT_FALSE(folder.solution->robot_motor_envelope);  // eq. (17)
  EXPECT_EQ(folder.sweep->parameter, "goal_height");
  ASSERT_EQ(folder.sweep->rows.size(), 9u);
  EXPECT_FALSE(folder.sweep->rows[6].solved());  // failed rows are kept, not dropped
  EXPECT_TRUE(std::isnan(folder.sweep->rows[6].energy));
}

TEST_F(ReportFolder, WritesEveryFigureAsSvgAndPng) {
  for (const char* name : {"snapshots", "joint_angles", "body_height", "torque", "ground_forces",
                           "speed_torque", "search_heatmap", "sweep"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "figures" / (std::string(name) + ".svg")))
        << name;
    const std::string png = readFile(dir_ / "figures" / (std::string(name) + ".png"));
    ASSERT_GT(png.size(), 8u) << name;
    EXPECT_EQ(png.substr(1, 3), "PNG") << name;
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(dir_ / "report.html"));
  // No temporary folder is left behind.
  for (const auto& entry : std::filesystem::directory_iterator(dir_))
    EXPECT_EQ(entry.path().filename().string().rfind(".report-tmp", 0), std::string::npos);
}

TEST_F(ReportFolder, SvgsParseAndCarryTheirAxisLabels) {
  const jr::ResultFolder folder = jr::loadResultFolder(dir_);
  const jumpopt::Model model = jumpopt::loadRobotFile((dir_ / "robot.yaml").string());
  std::vector<std::string> notes;
  const std::vector<jr::Figure> figures = jr::buildFigures(folder, &model, notes);
  ASSERT_GE(figures.size(), 8u);
  for (const jr::Figure& f : figures) {
    const std::string svg = readFile(dir_ / "figures" / (f.name + ".svg"));
    std::string error, text;
    ASSERT_TRUE(jr::testing::wellFormedXml(svg, error, text)) << f.name << ": " << error;
    EXPECT_NE(svg.find("<svg"), std::string::npos) << f.name;
    ASSERT_FALSE(f.axis_labels.empty()) << f.name;
    for (const std::string& label : f.axis_labels)
      EXPECT_NE(text.find(label), std::string::npos)
          << f.name << " lacks the axis label '" << label << "'";
  }
}

TEST_F(ReportFolder, PageIsSelfContained) {
  const std::string html = readFile(files_.html);
  EXPECT_NE(html.find("<canvas id=\"anim\""), std::string::npos);
  EXPECT_NE(html.find("id=\"play\""), std::string::npos);
  EXPECT_NE(html.find("id=\"slider\""), std::string::npos);
  EXPECT_NE(html.find("data:image/svg+xml;base64,"), std::string::npos);
  // Nothing is fetched: no external scripts, styles or images.
  for (const char* bad : {"http://", "https://", "<script src", "<link", "src=\"figures/"})
    EXPECT_EQ(html.find(bad), std::string::npos) << bad;
  EXPECT_NE(html.find("h_max predicted"), std::string::npos);
  EXPECT_NE(html.find("2.0693 m"), std::string::npos);  // the NLP fixture's predicted height
  EXPECT_NE(html.find("1.7200 m"), std::string::npos);  // the simulated body apex
}

TEST(ReportDrawing, FootFollowsThePapersEq24) {
  const jumpopt::Model model = jumpopt::loadRobotFile(kSource + "/robots/single_dof_leg.yaml");
  const std::vector<double> q = {0.0, 0.1, -0.9, 2.5};  // x, z, hip, knee
  const std::vector<jr::Point2> pose = jr::robotPose(model, q);
  const jr::RobotTopology top = jr::robotTopology(model);
  ASSERT_EQ(static_cast<int>(pose.size()), top.point_count);
  const double l = 0.2;
  const jr::Point2 foot = pose[top.feet.at(0)];
  EXPECT_NEAR(foot.x, l * std::cos(q[2]) + l * std::cos(q[2] + q[3]), 1e-12);
  EXPECT_NEAR(foot.z, q[1] - l * std::sin(q[2]) - l * std::sin(q[2] + q[3]), 1e-12);
  EXPECT_EQ(top.segments.size(), 2u);  // femur and tibia; the hip sits at the body point
}

TEST(ReportMotor, PolygonIsTheEnvelopeOfEq17) {
  const jumpopt::Model model = jumpopt::loadRobotFile(kSource + "/robots/single_dof_leg.yaml");
  const jumpopt::Motor& motor = *model.joints[0].motor;
  const auto polygon = jr::motorPolygon(motor);
  ASSERT_EQ(polygon.size(), 7u);
  EXPECT_EQ(polygon.front(), polygon.back());
  for (const auto& [speed, torque] : polygon)
    EXPECT_NEAR(std::abs(torque), motor.maxJointTorqueAt(speed), 1e-9) << speed;
  EXPECT_NEAR(polygon[2].first, 1755.0 / 24, 1e-9);  // corner at omega_c / gamma
  EXPECT_NEAR(polygon[3].first, 1910.0 / 24, 1e-9);  // zero at omega_max / gamma
}

TEST(ReportMotor, BrakingPolygonIsTheSimulatedEnvelope) {
  // Every vertex lies on the edge of Motor::jointTorqueRangeAt: the torque the simulator allows
  // in the direction of the vertex's torque (up to the current limit when braking).
  const jumpopt::Model model = jumpopt::loadRobotFile(kSource + "/robots/single_dof_leg.yaml");
  const jumpopt::Motor& motor = *model.joints[0].motor;
  ASSERT_EQ(motor.braking, jumpopt::MotorBraking::CurrentLimit);
  const auto polygon = jr::currentLimitBrakingPolygon(motor);
  ASSERT_EQ(polygon.size(), 7u);
  EXPECT_EQ(polygon.front(), polygon.back());
  for (const auto& [speed, torque] : polygon) {
    const jumpopt::TorqueRange range = motor.jointTorqueRangeAt(speed);
    EXPECT_TRUE(std::abs(torque - range.lower) < 1e-9 || std::abs(torque - range.upper) < 1e-9)
        << speed << " " << torque;
  }
  // Braking at the peak torque at the no-load speeds.
  EXPECT_EQ(polygon[1], std::make_pair(-1910.0 / 24, 10.08));
  EXPECT_EQ(polygon[4], std::make_pair(1910.0 / 24, -10.08));
}

TEST(ReportErrors, NamesTheFileAndWhatWasExpected) {
  const auto dir = jr::testing::scratch("report_errors");
  EXPECT_NE(errorOf([&] { jr::writeReport(dir); }).find("no results to report"), std::string::npos);
  EXPECT_NE(errorOf([&] { jr::writeReport(dir / "missing"); }).find("not a directory"),
            std::string::npos);
  jumpopt::io::writeFileAtomically(dir / "simulation.json",
                                   "{\"format\": \"jumpopt-search\", \"version\": 1}");
  std::string e = errorOf([&] { jumpopt::files::readSimulationJson(dir / "simulation.json"); });
  EXPECT_NE(e.find("simulation.json: format: expected \"jumpopt-simulation\""), std::string::npos)
      << e;
  jumpopt::io::writeFileAtomically(dir / "simulation.json", "{not json");
  e = errorOf([&] { jumpopt::files::readSimulationJson(dir / "simulation.json"); });
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
  jumpopt::io::writeFileAtomically(
      dir / "solution.json",
      R"({"format": "jumpopt-solution", "version": 1, "summary": {}, "coordinates": ["x", "z"],
          "actuators": [], "knots": {"t": [0, 1], "q": {"x": [0, 1]}}})");
  e = errorOf([&] { jumpopt::files::readSolutionJson(dir / "solution.json"); });
  EXPECT_NE(e.find("knots.q.z: missing"), std::string::npos) << e;
  jumpopt::io::writeFileAtomically(
      dir / "solution.json",
      R"({"format": "jumpopt-solution", "version": 1, "summary": {}, "coordinates": ["x"],
          "actuators": [], "knots": {"t": [0, 1], "q": {"x": [0, 1]}},
          "motors": {"hip": {"tau_peak": 10, "omega_c": 70, "omega_max": 80, "braking": "regenerative"}}})");
  e = errorOf([&] { jumpopt::files::readSolutionJson(dir / "solution.json"); });
  EXPECT_NE(e.find("motors.hip.braking: expected current_limit or mirrored, got 'regenerative'"),
            std::string::npos)
      << e;
  // sweep.csv has one reader, the sweep's own (files::readSweepCsv, tested in test_sweep.cpp);
  // the report reads through it.
  jumpopt::io::writeFileAtomically(dir / "sweep.csv", "value,status\n1,solved\n");
  e = errorOf([&] { jumpopt::files::readSweepCsv(dir / "sweep.csv"); });
  EXPECT_NE(e.find("sweep.csv: line 1: expected a jumpopt-sweep file"), std::string::npos) << e;
  std::filesystem::remove_all(dir);
}

TEST(ReportErrors, ASolutionWithoutJointCoordinatesIsReportedWithoutItsJointFigure) {
  // Its joint-angle figure had no curve, and gnuplot failed on the empty plot command.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "jumpopt_report_no_joints";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string text = readFile(kSource + "/tests/report/solution/solution.json");
  const std::string names = "\"coordinates\": [";
  const std::size_t at = text.find(names);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find(']', at) + 1 - at, "\"coordinates\": [\"x\"]");
  jumpopt::io::writeFileAtomically(dir / "solution.json", text);
  jr::ReportOptions options;
  options.png = false;
  const jr::ReportFiles files = jr::writeReport(dir, options);
  bool noted = false;
  for (const std::string& note : files.notes)
    noted = noted || note.find("joint_angles") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_TRUE(std::filesystem::exists(dir / "report.html"));
  std::filesystem::remove_all(dir);
}

TEST(ReportErrors, MissingGnuplotSaysWhatToInstall) {
  const std::string e = errorOf([] { jr::findGnuplot("/nonexistent/gnuplot"); });
  EXPECT_NE(e.find("gnuplot-nox"), std::string::npos) << e;
  EXPECT_NE(e.find("--no-report"), std::string::npos) << e;
  // Through the CLI: exit 1, the message, and no partial report.
  const auto dir = jr::testing::scratch("report_nognuplot");
  const std::string out = dir.string();
  ASSERT_EQ(run(kCli + " simulate " + kSource +
                "/robots/single_dof_leg.yaml --until takeoff --no-report -o " + out +
                " > /dev/null"),
            0);
  const int status = run("JUMPOPT_GNUPLOT=/nonexistent/gnuplot " + kCli + " report " + out + " > " +
                         out + "/out.txt 2> " + out + "/err.txt");
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(readFile(dir / "err.txt").find("apt-get install gnuplot-nox"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "report.html"));
  std::filesystem::remove_all(dir);
}

TEST(ReportCli, ARelativeOutputFolderGetsItsFigures) {
  // gnuplot runs in the report's temporary folder; an output folder given relative to the
  // working directory (scripts/run.sh's out/) must not be resolved a second time from there.
  const auto dir = jr::testing::scratch("report_relative");
  const std::string log = (dir / "log").string();
  ASSERT_EQ(run("cd " + dir.string() + " && " + kCli + " simulate " + kSource +
                "/robots/single_dof_leg.yaml --until apex -o out/jump > " + log + " 2>&1"),
            0)
      << readFile(log);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "jump" / "report.html"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "jump" / "figures" / "snapshots.svg"));
  std::filesystem::remove_all(dir);
}

TEST(ReportCli, SimulateWritesRobotFileAndReportByDefault) {
  const auto dir = jr::testing::scratch("report_cli");
  const std::string robot = kSource + "/robots/single_dof_leg.yaml";
  const std::string a = (dir / "a").string(), b = (dir / "b").string();
  ASSERT_EQ(run(kCli + " simulate " + robot + " --until apex -o " + a + " > " + a + ".log 2>&1"), 0)
      << readFile(a + ".log");
  EXPECT_TRUE(std::filesystem::exists(dir / "a" / "robot.yaml"));
  EXPECT_TRUE(std::filesystem::exists(dir / "a" / "report.html"));
  EXPECT_NE(readFile(a + ".log").find("report: " + a + "/report.html"), std::string::npos);
  ASSERT_EQ(run(kCli + " simulate " + robot + " --until apex --no-report -o " + b + " > /dev/null"),
            0);
  EXPECT_TRUE(std::filesystem::exists(dir / "b" / "robot.yaml"));
  EXPECT_FALSE(std::filesystem::exists(dir / "b" / "report.html"));
  // The copied robot file is enough for a later `jumpopt report`.
  ASSERT_EQ(run(kCli + " report " + b + " > /dev/null"), 0);
  EXPECT_NE(readFile(dir / "b" / "report.html").find("<canvas id=\"anim\""), std::string::npos);
  // A wrong folder: exit 1 and a message naming it.
  const int status =
      run(kCli + " report " + (dir / "nowhere").string() + " > /dev/null 2> " + a + ".err");
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(readFile(a + ".err").find("nowhere: not a directory"), std::string::npos);
  std::filesystem::remove_all(dir);
}
