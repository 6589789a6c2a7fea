// The points and files of a design study (study/design_points.hpp, files/study_files.hpp),
// without a solve: the serpentine grid, the seeded samples, the points CSV and its errors,
// study.csv read back, the Pareto front, the merge of shard tables and the progress text.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "../test_support.hpp"
#include "jumpopt/files/study_files.hpp"
#include "jumpopt/study/design_points.hpp"
#include "jumpopt/study/design_study.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using files::StudyRow;
using files::StudyTable;
using test::errorOf;

/// The grid index of each coordinate of a point.
std::vector<std::size_t> digits(const study::StudyPoints& s, const std::vector<double>& point) {
  std::vector<std::size_t> d;
  for (std::size_t i = 0; i < point.size(); ++i)
    d.push_back(std::find(s.axes[i].begin(), s.axes[i].end(), point[i]) - s.axes[i].begin());
  return d;
}

TEST(DesignStudyGrid, SerpentineStepsToAGridNeighbourEveryTime) {
  for (const auto& varies : std::vector<std::vector<std::string>>{
           {"gear_ratio=10:60:5", "link_length.tibia=0.15:0.30:0.05"},
           {"gear_ratio=1,2,3", "body_mass=1,2", "mu=0.5,0.6,0.7,0.8"}}) {
    const study::StudyPoints s = study::gridStudy(varies);
    std::size_t expected = 1;
    for (const auto& axis : s.axes) expected *= axis.size();
    ASSERT_EQ(s.size(), expected);
    std::set<std::vector<double>> distinct(s.values.begin(), s.values.end());
    EXPECT_EQ(distinct.size(), expected) << "every grid point once";
    // One coordinate changes, by one grid step: a warm start from the point before is from a
    // neighbour.
    for (std::size_t k = 1; k < s.size(); ++k) {
      const auto a = digits(s, s.values[k - 1]), b = digits(s, s.values[k]);
      int changed = 0, step = 0;
      for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i] != b[i]) {
          ++changed;
          step = std::abs(static_cast<int>(a[i]) - static_cast<int>(b[i]));
        }
      EXPECT_EQ(changed, 1) << "step " << k;
      EXPECT_EQ(step, 1) << "step " << k;
    }
  }
  const study::StudyPoints s = study::gridStudy({"gear_ratio=1,2", "mu=0.1,0.2,0.3"});
  EXPECT_EQ(s.values, (std::vector<std::vector<double>>{
                          {1, 0.1}, {1, 0.2}, {1, 0.3}, {2, 0.3}, {2, 0.2}, {2, 0.1}}));
}

TEST(DesignStudyGrid, BadAxesNameTheOption) {
  EXPECT_NE(errorOf([] { study::gridStudy({}); }).find("--vary"), std::string::npos);
  EXPECT_NE(errorOf([] {
              study::gridStudy({"mu=0.1,0.2", "mu=0.3"});
            }).find("twice"),
            std::string::npos);
  EXPECT_NE(errorOf([] { study::gridStudy({"mu=1:0:1"}); }).find("--vary"), std::string::npos);
}

TEST(DesignStudySample, LatinHypercubeHasOnePointInEveryStratum) {
  const int n = 50;
  const study::StudyPoints s =
      study::sampleStudy(n, {{"gear_ratio", 10, 60}, {"link_length.tibia", 0.15, 0.3}}, 7,
                         study::SampleMethod::LatinHypercube);
  ASSERT_EQ(s.size(), static_cast<std::size_t>(n));
  for (std::size_t d = 0; d < 2; ++d) {
    const double lo = d == 0 ? 10 : 0.15, hi = d == 0 ? 60 : 0.3;
    std::set<int> strata;
    for (const auto& p : s.values) {
      ASSERT_GE(p[d], lo);
      ASSERT_LT(p[d], hi);
      strata.insert(static_cast<int>(std::floor((p[d] - lo) / (hi - lo) * n)));
    }
    EXPECT_EQ(strata.size(), static_cast<std::size_t>(n)) << "side " << d;
  }
}

TEST(DesignStudySample, SeededAndReproducible) {
  const std::vector<study::BoxSide> box = {{"gear_ratio", 10, 60}, {"mu", 0.3, 1.0}};
  for (auto method : {study::SampleMethod::LatinHypercube, study::SampleMethod::Sobol}) {
    const auto a = study::sampleStudy(16, box, 3, method);
    const auto b = study::sampleStudy(16, box, 3, method);
    const auto c = study::sampleStudy(16, box, 4, method);
    EXPECT_EQ(a.values, b.values) << "the same seed, the same points";
    EXPECT_NE(a.values, c.values) << "another seed, other points";
  }
  // Sobol's first 2^k points (before the rotation) put one point in each of the 2^k strata of
  // each side; the rotation by a constant modulo 1 keeps that.
  const auto s = study::sampleStudy(16, {{"mu", 0, 1}}, 9, study::SampleMethod::Sobol);
  std::set<int> strata;
  for (const auto& p : s.values) strata.insert(static_cast<int>(std::floor(p[0] * 16)));
  EXPECT_EQ(strata.size(), 16u);
  EXPECT_NE(errorOf([&] {
              study::sampleStudy(0, box, 1, study::SampleMethod::Sobol);
            }).find("--sample"),
            std::string::npos);
  EXPECT_NE(errorOf([] { study::parseBoxSide("mu=1:0"); }).find("--box"), std::string::npos);
  EXPECT_NE(errorOf([] { study::parseSampleMethod("grid"); }).find("--method"), std::string::npos);
}

TEST(DesignStudySample, ChainGoesToTheNearestUnvisitedPoint) {
  study::StudyPoints s;
  s.names = {"a", "b"};
  s.values = {{0, 0}, {10, 1}, {1, 0}, {9, 1}, {2, 0}};
  study::chainOrder(s);
  EXPECT_EQ(s.values, (std::vector<std::vector<double>>{{0, 0}, {1, 0}, {2, 0}, {9, 1}, {10, 1}}));
}

TEST(DesignStudyPointsFile, ReadsColumnsAndNamesTheBadCell) {
  const fs::path dir = test::freshDir("design_points_file");
  const fs::path good = dir / "points.csv";
  std::ofstream(good) << "gear_ratio,link_length.tibia\n20,0.2\n24,0.22\n";
  const study::StudyPoints s = study::readStudyPoints(good.string());
  EXPECT_EQ(s.names, (std::vector<std::string>{"gear_ratio", "link_length.tibia"}));
  EXPECT_EQ(s.values, (std::vector<std::vector<double>>{{20, 0.2}, {24, 0.22}}));
  const fs::path bad = dir / "bad.csv";
  std::ofstream(bad) << "gear_ratio,link_length.tibia\n20,0.2\n24,abc\n";
  const std::string error = errorOf([&] { study::readStudyPoints(bad.string()); });
  EXPECT_NE(error.find(bad.string()), std::string::npos) << error;
  EXPECT_NE(error.find("line 3"), std::string::npos) << error;
  EXPECT_NE(error.find("link_length.tibia"), std::string::npos) << error;
  const fs::path ragged = dir / "ragged.csv";
  std::ofstream(ragged) << "gear_ratio,mu\n20\n";
  EXPECT_NE(errorOf([&] { study::readStudyPoints(ragged.string()); }).find("expected 2 fields"),
            std::string::npos);
}

StudyRow row(int index, std::vector<double> values, const std::string& status, double apex,
             double energy) {
  StudyRow r;
  r.point.index = index;
  r.values = std::move(values);
  r.point.status = status;
  r.point.simulated_apex = apex;
  r.point.energy = energy;
  r.point.objective = -apex;
  r.verification = status == "solved" ? "verified" : "not run";
  return r;
}

StudyTable table() {
  StudyTable t;
  t.kind = "grid";
  t.parameters = {"gear_ratio", "link_length.tibia"};
  t.task_fingerprint = "abc";
  t.points = 5;
  t.rows = {row(0, {20, 0.2}, "solved", 1.0, 10), row(1, {20, 0.22}, "solved", 1.2, 9),
            row(2, {24, 0.22}, "solved", 1.5, 14), row(3, {24, 0.2}, "solved", 1.1, 12),
            row(4, {28, 0.2}, "Infeasible", 2.0, 1)};
  t.rows[4].point.message = "no, \"quoted\"";
  return t;
}

TEST(DesignStudyFiles, ParetoFrontKeepsTheUndominatedSolvedRows) {
  StudyTable t = table();
  files::markPareto(t, files::parseParetoSpec("simulated_apex:max,energy:min", t));
  // Row 0 (1.0 m, 10 J) is beaten by row 1 (1.2 m, 9 J); row 3 (1.1, 12) by row 1 too; row 4
  // would beat all, but it was not solved.
  std::vector<bool> front;
  for (const StudyRow& r : t.rows) front.push_back(r.pareto);
  EXPECT_EQ(front, (std::vector<bool>{false, true, true, false, false}));
  EXPECT_EQ(t.pareto, "simulated_apex:max,energy:min");
  EXPECT_NE(errorOf([&] { files::parseParetoSpec("height:max,energy:min", t); }).find("--pareto"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { files::parseParetoSpec("energy:up,eta:min", t); }).find("max or"),
            std::string::npos);
  EXPECT_EQ(files::bestStudyRow(t), 2) << "least objective among the solved rows";
}

TEST(DesignStudyFiles, StudyCsvReadsBackWhatItWrote) {
  StudyTable t = table();
  t.rows[2].spread = {3, 2, -1.5, -1.4, 1.4, 1.5};
  files::markPareto(t, files::parseParetoSpec("simulated_apex:max,energy:min", t));
  const StudyTable back = files::parseStudyCsv(files::studyCsvText(t), "study.csv");
  EXPECT_EQ(files::studyCsvText(back), files::studyCsvText(t));
  EXPECT_EQ(back.parameters, t.parameters);
  EXPECT_EQ(back.rows[4].point.message, "no, \"quoted\"");
  EXPECT_EQ(back.rows[2].spread.starts, 3);
  EXPECT_EQ(back.rows[2].spread.apex_max, 1.5);
  EXPECT_TRUE(back.rows[2].pareto);
  std::string broken = files::studyCsvText(t);
  broken.replace(broken.find("24,0.22"), 7, "24,wide");
  const std::string error = errorOf([&] { files::parseStudyCsv(broken, "study.csv"); });
  EXPECT_NE(error.find("link_length.tibia"), std::string::npos) << error;
  EXPECT_NE(error.find("study.csv"), std::string::npos) << error;
}

TEST(DesignStudyFiles, MergeJoinsShardsAndRejectsConflicts) {
  StudyTable a = table(), b = table();
  a.rows = {a.rows[0], a.rows[2], a.rows[4]};
  b.rows = {b.rows[1], b.rows[3]};
  const StudyTable merged = files::mergeStudyTables({a, b}, {"a", "b"});
  ASSERT_EQ(merged.rows.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(merged.rows[i].point.index, i);
  StudyTable other = b;
  other.task_fingerprint = "def";
  EXPECT_NE(errorOf([&] {
              files::mergeStudyTables({a, other}, {"a", "b"});
            }).find("b"),
            std::string::npos);
  StudyTable clash = table();
  clash.rows = {clash.rows[0]};
  clash.rows[0].point.status = "Infeasible";
  EXPECT_NE(errorOf([&] {
              files::mergeStudyTables({a, clash}, {"a", "c"});
            }).find("point 0"),
            std::string::npos);
}

TEST(DesignStudyProgress, OneLinePerPointInALogAndARedrawnLineOnATerminal) {
  const StudyTable t = table();
  const study::StudyProgress p{t.rows[1], 2, 8, 10.0};
  const std::string log = study::progressText(t, p, false);
  EXPECT_EQ(log.rfind("[2/8] gear_ratio = 20, link_length.tibia = 0.22: solved", 0), 0u) << log;
  EXPECT_EQ(log.back(), '\n');
  const std::string tty = study::progressText(t, p, true);
  EXPECT_EQ(tty.front(), '\r');
  EXPECT_EQ(tty.find('\n'), std::string::npos) << "redrawn in place";
  // 2 points in 10 s, 6 left: 30 s at that pace.
  EXPECT_NE(tty.find("2/8 done, 30 s left"), std::string::npos) << tty;
}

}  // namespace
}  // namespace jumpopt
