// The step's smooth clearance profile at its risers (issue 21): not below the step's top anywhere
// over [x0, x1] but for a stated dip (docs/method.md, "Terrain, keep-out boxes and landing
// targets"). With main's fixed shift δ = 4 w the profile stood σ(4) ≈ 0.985 of the top at the
// riser, 5 mm low for the quadruped's 0.33 m box, and the plan's front foot passed the corner
// that low and hit the riser in the simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/trajopt/sequence_problem.hpp"
#include "sequence_test_support.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kTask =
    std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/quadruped_onto_box.yaml";

/// The NLP variable that moves knot k's coordinate `dof` in the plan (the layout is private:
/// found by perturbing each variable once).
int variableOf(const SequenceProblem& problem, const Eigen::VectorXd& x, int k, int dof) {
  const double before = problem.plan(x).q(k, dof);
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd moved = x;
    moved[i] += 1e-3;
    if (std::abs(problem.plan(moved).q(k, dof) - before - 1e-3) < 1e-12) return i;
  }
  return -1;
}

double frontFootX(const Model& model, const SequencePlan& plan, int k) {
  const auto kin = forwardKinematics(model, DofVector<double>(plan.q.row(k).transpose()),
                                     DofVector<double>::Zero(model.dof()));
  return pointPosition(kin, footPoint(model, 0)).x();
}

/// The profile top · b̃(x) the front a foot's row asks for at a flight knot with the body moved
/// (in x) so that the foot stands at `foot_x`: the row is z_foot − top · b̃(x_foot). One problem
/// for all the tests (building it analyses the NLP's sparsity, seconds).
class SequenceStepProfile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = new TaskFile(loadTaskFile(kTask));
    problem_ = new SequenceProblem(file_->task);
    guess_ = problem_->guess();
    const SequencePlan plan = problem_->plan(guess_);
    knot_ = 0;
    while (plan.phase[knot_] != 2) ++knot_;  // the flight's first knot
    ++knot_;                                 // one inside it: its front feet are in the air
    body_x_ = variableOf(*problem_, guess_, knot_, file_->task.model.bodyIndex(BodyAxis::X));
  }
  static void TearDownTestSuite() {
    delete problem_;
    delete file_;
  }

  double profileAt(double foot_x) const {
    const Model& model = file_->task.model;
    EXPECT_GE(body_x_, 0);
    if (body_x_ < 0) return NAN;
    Eigen::VectorXd x = guess_;
    x[body_x_] += foot_x - frontFootX(model, problem_->plan(x), knot_);
    const SequencePlan plan = problem_->plan(x);
    EXPECT_NEAR(frontFootX(model, plan, knot_), foot_x, 1e-12);
    const auto rows = test::rowsByName(*problem_, x);
    const std::string name = "obstacle[" + std::to_string(knot_) + "].front_a_foot.box";
    EXPECT_EQ(rows.count(name), 1u) << name;
    const auto kin = forwardKinematics(model, DofVector<double>(plan.q.row(knot_).transpose()),
                                       DofVector<double>::Zero(model.dof()));
    return pointPosition(kin, footPoint(model, 0)).y() - rows.at(name);
  }

  static inline TaskFile* file_ = nullptr;
  static inline SequenceProblem* problem_ = nullptr;
  static inline Eigen::VectorXd guess_;
  static inline int knot_ = 0, body_x_ = -1;
};

// The box is 0.33 m high over x ∈ [0.45, 1.05]. The profile may dip kRiserDip = 1 mm below the
// top at a riser (the sigmoid's algebraic tail never reaches it); 1e-9 m is the rounding of the
// row's value. With δ = 4 w it dipped 4.9 mm: this fails by 3.9 mm.
TEST_F(SequenceStepProfile, ReachesTheTopWithinAMillimetreAtBothRisers) {
  for (const double riser : {0.45, 1.05}) EXPECT_GE(profileAt(riser), 0.33 - 1e-3 - 1e-9) << riser;
}

// Over the box the profile never asks more than the top (a foot landing on it meets its row), and
// between the risers it is the top within the dip.
TEST_F(SequenceStepProfile, NeverAsksMoreThanTheTop) {
  for (const double foot_x : {0.45, 0.5, 0.75, 1.0, 1.05}) {
    const double profile = profileAt(foot_x);
    EXPECT_LE(profile, 0.33 + 1e-12) << foot_x;
    EXPECT_GE(profile, 0.33 - 1e-3 - 1e-9) << foot_x;
  }
}

// Far from the box (20 cm before its riser) the row is slack on the ground: the tail floor holds
// with the wider shift too (top · b̃ < 0 there).
TEST_F(SequenceStepProfile, AsksNothingTwentyCentimetresBeforeTheRiser) {
  EXPECT_LT(profileAt(0.25), 0.0);
}

}  // namespace
}  // namespace jumpopt::trajopt
