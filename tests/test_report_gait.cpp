// The report of a gait and of tasks other than the maximum-height jump (issue 21's report part):
// the summary table by task kind, the gait's cycles measured from its simulation, the time
// plots' phase bands with a detail of the first cycles, the ground profile, and the animation's
// camera. The gait folder is the 50-cycle closed-loop run `jumpopt solve` writes for
// examples/tasks/two_dof_leg_gait.yaml.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/report/figures.hpp"
#include "jumpopt/report/report.hpp"
#include "jumpopt/report/results.hpp"
#include "jumpopt/report/summary.hpp"
#include "jumpopt/report/terrain.hpp"
#include "jumpopt/report/timeline.hpp"
#include "report/report_test_support.hpp"

namespace jr = jumpopt::report;
using jr::testing::readFile;
using jr::testing::run;

namespace {

const std::string kSource = JUMPOPT_SOURCE_DIR;
const std::string kCli = JUMPOPT_CLI;

class GaitReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = jr::testing::scratch("report_gait");
    const std::string log = (dir_ / "solve.log").string();
    ok_ = run(kCli + " solve " + kSource + "/examples/tasks/two_dof_leg_gait.yaml --no-report -o " +
              dir_.string() + " > " + log + " 2>&1") == 0;
    if (ok_) files_ = jr::writeReport(dir_);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }
  void SetUp() override {
    ASSERT_TRUE(ok_) << readFile(dir_ / "solve.log");
    folder_ = jr::loadResultFolder(dir_);
    model_ = jumpopt::loadRobotFile((dir_ / "robot.yaml").string());
    ASSERT_TRUE(folder_.solution && folder_.simulation);
  }
  static inline std::filesystem::path dir_;
  static inline bool ok_ = false;
  static inline jr::ReportFiles files_;
  jr::ResultFolder folder_;
  jumpopt::Model model_;
};

const jr::Figure* findFigure(const std::vector<jr::Figure>& figures, const std::string& name) {
  for (const jr::Figure& f : figures)
    if (f.name == name) return &f;
  return nullptr;
}

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string printed(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

bool hasColumn(const jr::SummaryTable& t, const std::string& name) {
  return std::find(t.columns.begin(), t.columns.end(), name) != t.columns.end();
}

}  // namespace

TEST_F(GaitReport, SummarySaysWhatTheGaitOptimized) {
  const std::vector<jr::SummaryTable> tables = jr::summaryTables(folder_, &model_);
  ASSERT_EQ(tables.size(), 1u);
  const jr::SummaryTable& t = tables.front();
  EXPECT_EQ(jr::taskKind(*folder_.solution), jr::TaskKind::Gait);
  EXPECT_NE(t.caption.find("gait"), std::string::npos) << t.caption;
  EXPECT_NE(t.caption.find("cost of transport, eq. (38)"), std::string::npos) << t.caption;
  for (const char* column :
       {"η (eq. 38)", "step length", "speed", "flight time", "landing error", "iterations"})
    EXPECT_TRUE(hasColumn(t, column)) << column;
  // Not the maximum-height jump's rows.
  for (const char* column : {"h_max predicted", "p", "z[1]"}) EXPECT_FALSE(hasColumn(t, column));
  ASSERT_EQ(t.rows.size(), 2u);  // the NLP's cycle and the 50-cycle simulation
  for (const auto& row : t.rows) EXPECT_EQ(row.size(), t.columns.size());
  const jr::SolutionData& s = *folder_.solution;
  EXPECT_EQ(t.rows[0][3].text(), printed("%.4f", s.gait_cost_of_transport));
  EXPECT_EQ(t.rows[0][4].text(), printed("%.2f cm", 100 * s.gait_step_length));
  EXPECT_EQ(t.rows[0][6].text(), printed("%.1f ms", 1e3 * s.gait_flight_time));
  EXPECT_NE(t.rows[1][0].text().find("50 cycles"), std::string::npos) << t.rows[1][0].text();
  // The page carries the table, not the old one.
  const std::string html = readFile(files_.html);
  EXPECT_NE(html.find("landing error"), std::string::npos);
  EXPECT_EQ(html.find("<th>z[1]</th>"), std::string::npos);
}

TEST_F(GaitReport, SimulatedCyclesMatchThePlannedGait) {
  const jr::SolutionData& s = *folder_.solution;
  const jr::GaitCycleMeasures m =
      jr::measureGaitCycles(*folder_.simulation, model_, s.gait_step_length);
  ASSERT_EQ(m.cycles, 50);
  ASSERT_EQ(m.steps.size(), 50u);
  // The closed loop tracks the planned joint angles and repeats the cycle: the CLI's one-cycle
  // check measured a step error of 0.75 mm, so 2 mm bounds every landing of the run, and the
  // mean step, speed and flight time are the plan's within a percent.
  EXPECT_LT(m.landing_error, 2e-3);
  EXPECT_NEAR(std::abs(m.mean_step), s.gait_step_length, 0.01 * s.gait_step_length);
  const double planned_speed = s.gait_step_length / (s.T + s.gait_flight_time);
  EXPECT_NEAR(std::abs(m.speed), planned_speed, 0.01 * planned_speed);
  EXPECT_GT(m.speed * s.gait_desired_velocity, 0.0) << "moves along v_d";
  EXPECT_NEAR(m.mean_flight_time, s.gait_flight_time, 0.01 * s.gait_flight_time);
  // Eq. (38) of the simulated first cycle: the stance's motor energy (the simulation's
  // ∫|τθ̇|dt, 0.4964 J against 0.4708 J on the knots) over m g |step|: a few percent above the
  // plan (the CLI prints 0.2431 against 0.2350), not tens.
  EXPECT_GT(m.cost_of_transport, s.gait_cost_of_transport);
  EXPECT_LT(m.cost_of_transport, 1.1 * s.gait_cost_of_transport);
}

TEST_F(GaitReport, TimePlotsShadeThePhasesAndShowTheFirstCyclesApart) {
  std::vector<std::string> notes;
  const std::vector<jr::Figure> figures = jr::buildFigures(folder_, &model_, notes);
  const std::vector<jr::PhaseInterval> phases = jr::phaseIntervals(folder_);
  // 50 cycles (the empty stance the run ends with, at the 50th landing, is no interval).
  ASSERT_EQ(jr::countKind(phases, "stance"), 50);
  ASSERT_EQ(phases.size(), 100u);
  for (const char* name : {"joint_angles", "body_height", "torque", "ground_forces"}) {
    const jr::Figure* f = findFigure(figures, name);
    ASSERT_NE(f, nullptr) << name;
    // Bands, not a dashed labelled line per event.
    EXPECT_NE(f->script.find("rect from first"), std::string::npos) << name;
    EXPECT_EQ(f->script.find("'touch-down'"), std::string::npos) << name;
    EXPECT_EQ(f->script.find("'take-off'"), std::string::npos) << name;
  }
  const jr::Figure& joints = *findFigure(figures, "joint_angles");
  EXPECT_NE(joints.script.find("multiplot layout 2,1"), std::string::npos);
  EXPECT_NE(joints.script.find("'the first 3 cycles'"), std::string::npos);
  EXPECT_NE(joints.script.find("'the whole run: 50 stance phases'"), std::string::npos);
  // The detail panel's bands: 3 cycles of two phases and the start of the fourth stance; the
  // whole run's: every phase.
  // (Each panel sets its bands, then plots: the detail ends with the first plot command.)
  const std::size_t split = joints.script.find('\n', joints.script.find("\nplot "));
  const std::string detail = joints.script.substr(0, split);
  EXPECT_EQ(occurrences(detail, "rect from first"), 7);
  EXPECT_EQ(occurrences(joints.script, "rect from first"), 7 + static_cast<int>(phases.size()));
  // Labels only where they fit: on the detail's bands, not on the whole run's.
  const std::string whole = joints.script.substr(split);
  EXPECT_GT(occurrences(detail, "\nset label"), 0);
  EXPECT_EQ(occurrences(whole, "\nset label"), 0);
  // The body height: height and velocity of the first cycles, then the whole run's height.
  EXPECT_NE(findFigure(figures, "body_height")->script.find("multiplot layout 3,1"),
            std::string::npos);
}

TEST_F(GaitReport, TheAnimationFollowsTheRobotOverItsGround) {
  const std::string html = readFile(files_.html);
  const std::size_t at = html.find("id=\"animation-data\">");
  ASSERT_NE(at, std::string::npos);
  const std::string data = html.substr(at, html.find("</script>", at) - at);
  // The gait travels about 50 x 19 cm, some 30 robot sizes: the camera follows.
  EXPECT_NE(data.find("\"follow\":true"), std::string::npos);
  EXPECT_NE(data.find("\"ground\":[["), std::string::npos);
  EXPECT_NE(data.find("\"keep_out\":[]"), std::string::npos);
}

TEST_F(GaitReport, SlopedGroundIsDrawnUnderThePaths) {
  jr::ResultFolder sloped = folder_;
  const double slope = 10.0 * std::numbers::pi / 180.0;
  sloped.simulation->ground_slope = slope;
  std::vector<std::string> notes;
  const std::vector<jr::Figure> figures = jr::buildFigures(sloped, &model_, notes);
  const jr::Figure* paths = findFigure(figures, "gait_paths");
  ASSERT_NE(paths, nullptr);
  // One polygon: the plane's piece over the figure's x range, from (a, a tan s) to (b, b tan s).
  std::smatch m;
  const std::string& s = paths->script;
  ASSERT_TRUE(std::regex_search(s, m,
                                std::regex("set object 1 polygon from ([-0-9.e]+),([-0-9.e]+) to "
                                           "([-0-9.e]+),([-0-9.e]+) to")))
      << s;
  const double a = std::stod(m[1]), za = std::stod(m[2]), b = std::stod(m[3]), zb = std::stod(m[4]);
  EXPECT_LT(a, -9.0);                                        // the run goes about 9.7 m toward -x
  EXPECT_NEAR(za, a * std::tan(slope), 1e-5 * std::abs(a));  // num()'s 7 digits
  EXPECT_NEAR(zb, b * std::tan(slope), 1e-5 * std::abs(a));
  EXPECT_EQ(s.find("set object 2 "), std::string::npos);
}

TEST_F(GaitReport, StepsAndKeepOutBoxesAreDrawnFromAGivenProfile) {
  // What a multi-phase task will pass: a step up and a box to clear over the gait's path.
  jr::GroundProfile ground;
  ground.segments = {{-12.0, 0.0, -5.0, 0.0}, {-5.0, 0.05, 2.0, 0.05}};
  ground.keep_out = {{-3.0, 0.4, -2.5, 0.6, "<box>"}};
  std::vector<std::string> notes;
  const std::vector<jr::Figure> figures = jr::buildFigures(folder_, &model_, notes, &ground);
  const jr::Figure* paths = findFigure(figures, "gait_paths");
  ASSERT_NE(paths, nullptr);
  EXPECT_EQ(occurrences(paths->script, " polygon from "), 2);  // the two pieces
  EXPECT_NE(paths->script.find("rect from -3,0.4 to -2.5,0.6 fc rgb '#CC3311' fs pattern"),
            std::string::npos)
      << paths->script;
  // The range reaches up to the box's top.
  EXPECT_NE(paths->script.find("set yrange"), std::string::npos);
  // The animation carries both, the box's label as JSON text inside the page's data script.
  const std::filesystem::path copy = jr::testing::scratch("report_gait_ground");
  for (const char* name : {"solution.json", "simulation.json", "robot.yaml"})
    std::filesystem::copy_file(dir_ / name, copy / name);
  jr::ReportOptions options;
  options.png = false;
  options.ground = ground;
  const std::string html = readFile(jr::writeReport(copy, options).html);
  EXPECT_NE(html.find("\"ground\":[[-12.0,0.0,-5.0,0.0],[-5.0,0.05,2.0,0.05]]"), std::string::npos);
  EXPECT_NE(html.find("\"keep_out\":[[-3.0,0.4,-2.5,0.6,\"\\u003cbox\\u003e\"]]"),
            std::string::npos);
  std::filesystem::remove_all(copy);
}

TEST(ReportTerrain, ProfilesOfPlanesAndSteps) {
  const jr::GroundProfile plane = jr::planeGround(0.1, -1.0, 2.0);
  ASSERT_EQ(plane.segments.size(), 1u);
  EXPECT_NEAR(plane.heightAt(1.5), 1.5 * std::tan(0.1), 1e-15);
  EXPECT_NEAR(plane.heightAt(3.0), 2.0 * std::tan(0.1), 1e-15);  // beyond the end: its height
  // A step up onto a platform, and a gap before it.
  jr::GroundProfile steps;
  steps.segments = {{-1.0, 0.0, 0.5, 0.0}, {0.6, 0.3, 1.0, 0.3}};
  EXPECT_EQ(steps.heightAt(0.2), 0.0);
  EXPECT_EQ(steps.heightAt(0.8), 0.3);
  EXPECT_EQ(steps.heightAt(0.55), 0.0);  // in the gap: the lower side
  EXPECT_EQ(steps.heightAt(5.0), 0.3);
  EXPECT_EQ(steps.heightRange(0.0, 0.8), std::make_pair(0.0, 0.3));
  EXPECT_EQ(steps.heightRange(-0.5, 0.4), std::make_pair(0.0, 0.0));
  EXPECT_EQ(jr::GroundProfile{}.heightAt(1.0), 0.0);
}

TEST(ReportTimeline, PhaseIntervalsAndTheFirstCycles) {
  jr::ResultFolder folder;
  folder.simulation.emplace();
  auto phase = [](const char* kind, double a, double b) {
    jr::SimulationPhase p;
    p.kind = kind, p.start_time = a, p.end_time = b;
    return p;
  };
  folder.simulation->phases = {phase("stance", 0.0, 0.1), phase("flight", 0.1, 0.3),
                               phase("stance", 0.3, 0.4), phase("flight", 0.4, 0.6),
                               phase("stance", 0.6, 0.6)};  // the empty phase a run ends with
  const std::vector<jr::PhaseInterval> phases = jr::phaseIntervals(folder);
  ASSERT_EQ(phases.size(), 4u);
  EXPECT_EQ(phases[3].kind, "flight");
  EXPECT_EQ(phases[3].label, "flight");
  EXPECT_EQ(jr::countKind(phases, "stance"), 2);
  // One cycle: to a tenth of a cycle (0.3 s) past the second stance's start.
  const auto [a, b] = jr::firstCyclesWindow(phases, 1);
  EXPECT_EQ(a, 0.0);
  EXPECT_NEAR(b, 0.33, 1e-12);
  // More cycles than the run has: the whole run.
  EXPECT_EQ(jr::firstCyclesWindow(phases, 3), std::make_pair(0.0, 0.6));
  // Without a simulation: one stance over the knots.
  jr::ResultFolder solved;
  solved.solution.emplace();
  solved.solution->t = {0.0, 0.05, 0.09};
  const std::vector<jr::PhaseInterval> knots = jr::phaseIntervals(solved);
  ASSERT_EQ(knots.size(), 1u);
  EXPECT_EQ(knots[0].kind, "stance");
  EXPECT_EQ(knots[0].end, 0.09);
}

TEST(ReportSummary, TheTaskKindDecidesTheColumns) {
  jr::SolutionData s;
  s.objective = 0.5;
  s.objective_name = "-(body apex), eq. (11)";
  EXPECT_EQ(jr::taskKind(s), jr::TaskKind::MaxHeight);
  s.objective_name =
      "mechanical energy [J], eq. (13) + 0.001 x (sum of squared torque coefficients)";
  EXPECT_EQ(jr::taskKind(s), jr::TaskKind::MinEnergy);
  s.objective_name = "cost of transport, eq. (29)";
  EXPECT_EQ(jr::taskKind(s), jr::TaskKind::CostOfTransport);
  s.objective_name = "-(CoM apex), eq. (10) + 0.1 x (mechanical energy [J], eq. (13))";
  EXPECT_EQ(jr::taskKind(s), jr::TaskKind::MaxHeight);  // the leading term
  s.objective_name = "0 (feasibility only)";
  EXPECT_EQ(jr::taskKind(s), jr::TaskKind::Feasibility);
  s.objective_name = "";
  EXPECT_EQ(jr::taskKind(s), jr::TaskKind::MaxHeight);  // files that name none
  s.gear_ratio["hip"] = {24.0, true};
  EXPECT_EQ(jr::taskKind(s), jr::TaskKind::Design);
  s.gait_flight_time = 0.15;
  EXPECT_EQ(jr::taskKind(s), jr::TaskKind::Gait);

  const auto columnsOf = [](const jr::SolutionData& solution) {
    jr::ResultFolder folder;
    folder.solution = solution;
    return jr::summaryTables(folder, nullptr).at(0);
  };
  jr::SolutionData energy;
  energy.objective_name = "mechanical energy [J], eq. (13)";
  energy.energy = 1.25;
  const jr::SummaryTable e = columnsOf(energy);
  EXPECT_TRUE(hasColumn(e, "energy"));
  EXPECT_FALSE(hasColumn(e, "p"));
  EXPECT_EQ(e.rows.at(0).at(3).text(), "1.2500 J");
  EXPECT_NE(e.caption.find("least energy, optimizing mechanical energy [J], eq. (13)"),
            std::string::npos)
      << e.caption;
  jr::SolutionData cot;
  cot.objective_name = "cost of transport, eq. (29)";
  EXPECT_TRUE(hasColumn(columnsOf(cot), "η (eq. 29)"));
  jr::SolutionData design;
  design.gear_ratio["knee"] = {30.0, true};
  design.link_lengths["femur"] = {0.2, false};
  const jr::SummaryTable d = columnsOf(design);
  ASSERT_TRUE(hasColumn(d, "gear ratio γ"));
  EXPECT_EQ(d.rows.at(0).at(3).text(), "knee: 30.000 (optimized)");
  EXPECT_EQ(d.rows.at(0).at(4).text(), "femur: 20.00 cm (fixed)");
  jr::SolutionData height;
  const jr::SummaryTable h = columnsOf(height);
  EXPECT_TRUE(hasColumn(h, "p") && hasColumn(h, "z[1]") && hasColumn(h, "h_max predicted"));
  EXPECT_NE(h.caption.find("-(body apex), eq. (11)"), std::string::npos);  // the default name
}

TEST(ReportSummary, CellsAreEscaped) {
  jr::SummaryTable t;
  t.caption = "Task '<b>x</b>'";
  t.columns = {"result", "status"};
  t.rows = {{"<script>alert(1)</script>", jr::SummaryCell{"a & b", "line two"}},
            {"from a file", "status\nwith a newline"}};
  const std::string html = jr::summaryTablesHtml({t});
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);
  EXPECT_NE(html.find("a &amp; b<br>line two"), std::string::npos);
  // A file's newline is text, shown like every control character (io::htmlText), not a break.
  EXPECT_NE(html.find("status\\x0Awith a newline"), std::string::npos) << html;
}
