// The max-torque grid search (paper Fig. 7) on the shipped single-DOF leg: feasibility marking,
// determinism over threads, the refinement, the effect of guide friction, its calibration.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/sim/grid_search.hpp"

namespace jumpopt::sim {
namespace {

const std::string kSourceDir = JUMPOPT_SOURCE_DIR;

const Model& singleLeg() {
  static const Model model = loadRobotFile(kSourceDir + "/robots/single_dof_leg.yaml");
  return model;
}

/// A coarse grid around the paper's optimum (p = 7.75 cm, z1 = 3 cm) that also reaches out of
/// the leg's workspace (p² + z1² > (2 l)² = 0.16 m²), so some points must be infeasible.
const GridRange kP{0.0, 0.40, 0.05};
const GridRange kZ1{0.03, 0.23, 0.05};

JumpSearchOptions options(int threads) {
  JumpSearchOptions o;
  o.threads = threads;
  o.resolution = 1e-4;
  return o;
}

TEST(GridRange, CountIncludesStop) {
  EXPECT_EQ((GridRange{0.0, 0.2, 0.0025}).count(), 81);
  EXPECT_EQ((GridRange{0.03, 0.30, 0.0025}).count(), 109);
  EXPECT_EQ((GridRange{0.1, 0.1, 1.0}).count(), 1);
  EXPECT_THROW((GridRange{0.0, 1.0, 0.0}).validate("p"), std::invalid_argument);
  EXPECT_THROW((GridRange{1.0, 0.0, 0.1}).validate("p"), std::invalid_argument);
}

TEST(GridSearch, StartPostureIsTheKneeUpBranch) {
  const Model& model = singleLeg();
  const StartPosture posture = startPosture(model, 0.0809, 0.03, options(1));
  ASSERT_TRUE(posture.ok) << posture.reason;
  // single_dof_leg.yaml: at the paper's start posture, theta_1 = -57 deg, theta_2 = 155 deg.
  const double hip = posture.state.q[model.joints[0].index] * 180 / M_PI;
  const double knee = posture.state.q[model.joints[1].index] * 180 / M_PI;
  EXPECT_NEAR(hip, -57.0, 1.0);
  EXPECT_NEAR(knee, 155.0, 1.0);
  EXPECT_EQ(posture.state.qd.norm(), 0.0);
  // Out of reach: the inverse kinematics fails and says so.
  const StartPosture far = startPosture(model, 0.5, 0.03, options(1));
  EXPECT_FALSE(far.ok);
  EXPECT_FALSE(far.reason.empty());
}

TEST(GridSearch, MarksInfeasibleAndIsDeterministic) {
  const Model& model = singleLeg();
  const GridSearchResult one = gridSearch(model, kP, kZ1, options(1));
  const GridSearchResult two = gridSearch(model, kP, kZ1, options(2));
  ASSERT_EQ(one.points.size(), static_cast<std::size_t>(kP.count() * kZ1.count()));
  ASSERT_EQ(two.points.size(), one.points.size());

  int feasible = 0;
  int infeasible = 0;
  for (std::size_t i = 0; i < one.points.size(); ++i) {
    const JumpPoint& a = one.points[i];
    const JumpPoint& b = two.points[i];
    // p-major order.
    EXPECT_DOUBLE_EQ(a.p, kP.at(static_cast<int>(i) / kZ1.count()));
    EXPECT_DOUBLE_EQ(a.z1, kZ1.at(static_cast<int>(i) % kZ1.count()));
    EXPECT_EQ(a.feasible, b.feasible);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.steps, b.steps);
    if (a.feasible) {
      ++feasible;
      EXPECT_TRUE(a.reason.empty());
      EXPECT_EQ(a.h_max_com, b.h_max_com);  // bitwise: the same computation
      EXPECT_EQ(a.h_max_body, b.h_max_body);
      EXPECT_GT(a.take_off_time, 0.0);
      EXPECT_GT(a.take_off_zd, 0.0);
      EXPECT_GT(a.h_max_com, a.z1);
    } else {
      ++infeasible;
      EXPECT_FALSE(a.reason.empty()) << "p = " << a.p << ", z1 = " << a.z1;
      if (a.p * a.p + a.z1 * a.z1 > 0.4 * 0.4) {
        EXPECT_NE(a.reason.find("inverse kinematics"), std::string::npos) << a.reason;
      }
    }
  }
  EXPECT_GT(feasible, 0);
  EXPECT_GT(infeasible, 0);
  EXPECT_EQ(one.best, two.best);
  EXPECT_EQ(one.refined.point.p, two.refined.point.p);
  EXPECT_EQ(one.refined.point.z1, two.refined.point.z1);
  EXPECT_EQ(one.refined.point.h_max_com, two.refined.point.h_max_com);

  // The refinement is at least as high as the best grid point and stays within the bounds.
  ASSERT_GE(one.best, 0);
  const JumpPoint& best = one.points[one.best];
  const JumpPoint& refined = one.refined.point;
  ASSERT_TRUE(refined.feasible);
  EXPECT_GE(refined.h_max_com, best.h_max_com);
  EXPECT_GE(refined.p, kP.start);
  EXPECT_LE(refined.p, kP.stop);
  EXPECT_GE(refined.z1, kZ1.start);
  EXPECT_LE(refined.z1, kZ1.stop);
  EXPECT_LE(one.refined.final_step, 1e-4);
  // The highest start is the lowest body (the paper's optimum lies on z1's lower bound).
  EXPECT_NEAR(refined.z1, kZ1.start, 1e-9);
}

TEST(GridSearch, ReportsProgress) {
  const Model& model = singleLeg();
  std::vector<std::size_t> reports;
  std::size_t total = 0;
  const std::vector<std::pair<double, double>> points = {{0.05, 0.03}, {0.07, 0.03}, {0.5, 0.03}};
  const std::vector<JumpPoint> result =
      evaluateJumps(model, points, options(2), [&](std::size_t done, std::size_t all) {
        reports.push_back(done);
        total = all;
      });
  ASSERT_EQ(result.size(), points.size());
  EXPECT_TRUE(result[0].feasible);
  EXPECT_FALSE(result[2].feasible);  // out of reach, marked, in place
  ASSERT_FALSE(reports.empty());
  EXPECT_EQ(total, points.size());
  EXPECT_EQ(reports.back(), points.size());
  EXPECT_TRUE(std::is_sorted(reports.begin(), reports.end()));
  // Nothing to do: one report of 0 / 0.
  reports.clear();
  EXPECT_TRUE(evaluateJumps(model, {}, options(2), [&](std::size_t done, std::size_t) {
                reports.push_back(done);
              }).empty());
  EXPECT_EQ(reports, std::vector<std::size_t>{0});
}

TEST(GridSearch, FrictionLowersTheJump) {
  const Model& model = singleLeg();
  JumpSearchOptions o = options(2);
  double previous = INFINITY;
  for (const double friction : {0.0, 1.0, 3.0}) {
    const Model rubbing = withBodyRailFriction(model, friction);
    EXPECT_EQ(verticalGuideFriction(rubbing), friction);
    for (const HeightMetric metric : {HeightMetric::CentreOfMass, HeightMetric::Body}) {
      o.metric = metric;
      const JumpPoint point = evaluateJump(rubbing, 0.0775, 0.03, o);
      ASSERT_TRUE(point.feasible) << point.reason;
      if (metric == HeightMetric::CentreOfMass) {
        EXPECT_LT(point.h_max_com, previous);
        previous = point.h_max_com;
      }
    }
  }
  const GridSearchResult smooth = gridSearch(model, kP, kZ1, o);
  const GridSearchResult rough = gridSearch(withBodyRailFriction(model, 2.0), kP, kZ1, o);
  EXPECT_LT(rough.refined.point.height(o.metric), smooth.refined.point.height(o.metric));
}

TEST(GridSearch, CalibrationHitsTheTarget) {
  const Model& model = singleLeg();
  JumpSearchOptions o = options(2);
  o.metric = HeightMetric::Body;
  const GridRange p{0.05, 0.10, 0.025};
  const GridRange z1{0.03, 0.08, 0.025};
  const GridSearchResult frictionless = gridSearch(model, p, z1, o);
  ASSERT_TRUE(frictionless.refined.point.feasible);
  const double target = frictionless.refined.point.h_max_body - 0.1;
  const HeightCalibration result = calibrateToHeight(model, p, z1, target, o, &frictionless);
  const FrictionCalibration& c = result.calibration;
  EXPECT_TRUE(c.converged);
  EXPECT_GT(c.friction, 0.0);
  EXPECT_NEAR(c.optimum.point.h_max_body, target, 1e-3);
  // The whole grid at the calibrated friction finds nothing higher.
  EXPECT_LE(result.grid.refined.point.h_max_body, target + 1e-3);
  // Above the frictionless optimum: impossible, and said so.
  EXPECT_THROW(calibrateGuideFriction(model, frictionless.refined.point.h_max_body + 0.1,
                                      frictionless.refined.point, 0.025,
                                      {p.start, p.stop, z1.start, z1.stop}, o),
               std::invalid_argument);
}

}  // namespace
}  // namespace jumpopt::sim
