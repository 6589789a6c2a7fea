// The jumping NLP: derivatives against finite differences for every shipped robot and
// transcription, the consistency counts of the transcriptions, the task file's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <random>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/solve/derivative_check.hpp"
#include "jumpopt/trajopt/jump_problem.hpp"
#include "single_leg_task.hpp"

namespace jumpopt {
namespace {

using trajopt::JumpProblem;
using trajopt::Scheme;
using trajopt::Transcription;

std::string example(const std::string& name) {
  return std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + name + ".yaml";
}

/// The derivative checker's error is |analytic − numeric| / max(1, |values|). Central differences
/// with a relative step of 1e-6 have a truncation error ~1e-12 |f'''| and a rounding error
/// ~1e-16 |f| / 1e-6 = 1e-10 |f|; with forces of ~100 N and accelerations of ~1000 m/s² in the
/// rows, that is ≤ 1e-7. A wrong term (a sign, a missing factor) gives ≥ 1e-3.
constexpr double kDerivativeTolerance = 1e-5;

void expectExactDerivatives(JumpProblem& problem, const std::string& what) {
  Eigen::VectorXd x(problem.numVariables());
  problem.initialPoint(x);
  EXPECT_TRUE(checkDerivatives(problem, x).passes(kDerivativeTolerance))
      << what << " at the initial guess:\n"
      << checkDerivatives(problem, x).summary();
  // Away from the guess too: the guess has zero slacks and rest at the first knot.
  std::mt19937 random(3);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (int i = 0; i < x.size(); ++i) x[i] += noise(random) * std::max(1.0, std::abs(x[i]));
  const auto report = checkDerivatives(problem, x);
  EXPECT_TRUE(report.passes(kDerivativeTolerance)) << what << " at a perturbed point:\n"
                                                   << report.summary();
}

TEST(JumpProblemDerivatives, SingleLegEveryTranscription) {
  for (auto transcription :
       {Transcription::AccelerationLevel, Transcription::Consistent, Transcription::Paper}) {
    for (int order : {3, 6}) {  // order 6 with 7 knots: one torque value per knot
      auto task = test::singleLegMaxHeightTask(7, order);
      task.transcription = transcription;
      task.objective.com_height = 0.5;  // both objectives' Hessians
      task.goal_height = 1.0;
      task.model.body.coordinates[1].friction = 3.0;  // the smoothed guide friction
      task.torque_regularization = 0.3;  // the tie-break on the coefficients or the knot torques
      JumpProblem problem(task);
      expectExactDerivatives(problem, "transcription " +
                                          std::to_string(static_cast<int>(transcription)) +
                                          ", order " + std::to_string(order));
    }
  }
}

/// The example task at N = 4, S = 2, in its own scheme or the one given.
void expectExactDerivativesOfExample(const char* name,
                                     std::optional<trajopt::Scheme> scheme = std::nullopt) {
  TaskFile file = loadTaskFile(example(name));
  file.task.knots = 4;
  file.task.order = 2;
  if (scheme) file.task.scheme = *scheme;
  JumpProblem problem(file.task);
  expectExactDerivatives(problem, name);
}

TEST(JumpProblemDerivatives, EveryShippedRobotFromItsExampleTask) {
  // The slope changes only the friction cone's linear rows: checked on the two-DOF leg (with
  // Hermite-Simpson, as its example, so the cone rows at the midpoints too), and the biped
  // (24-direction jets) on flat ground with the trapezoid (its Hermite-Simpson check is long).
  for (const char* name :
       {"two_dof_leg_gait", "two_dof_leg_vertical_flat", "two_dof_leg_vertical_slope10"})
    expectExactDerivativesOfExample(name);
  expectExactDerivativesOfExample("biped_vertical_flat", trajopt::Scheme::Trapezoidal);
}

/// Rows of the problem whose name starts with `prefix`.
int rowsNamed(const JumpProblem& problem, const std::string& prefix) {
  int count = 0;
  for (int r = 0; r < problem.numConstraints(); ++r)
    if (problem.constraintName(r).rfind(prefix, 0) == 0) ++count;
  return count;
}

TEST(JumpProblemJointClearance, RowsAreTheJointsHeightsOverTheSlopeWithExactDerivatives) {
  // The two-DOF leg on its 10° slope (hip on the body point: rows for the body and the knee) and
  // the single leg with free link lengths (the rows through the designed model).
  for (const char* name : {"two_dof_leg_vertical_slope10", "single_leg_design"}) {
    TaskFile file = loadTaskFile(example(name));
    file.task.knots = 4;
    file.task.order = 2;
    EXPECT_EQ(rowsNamed(JumpProblem(file.task), "joint_clearance["), 0) << name;
    file.task.joint_clearance = 0.02;
    JumpProblem problem(file.task);
    const Model& model = problem.task().model;
    // The body point and each joint not on it (a hip on the body point would repeat its row).
    int frames = 1;
    for (const auto& joint : model.joints)
      if (joint.parent_frame != 0 || !joint.position.isZero()) ++frames;
    ASSERT_EQ(rowsNamed(problem, "joint_clearance["), 4 * frames) << name;
    Eigen::VectorXd x(problem.numVariables()), g(problem.numConstraints());
    problem.initialPoint(x);
    problem.constraints(x, g);
    const double sb = std::sin(file.task.slope), cb = std::cos(file.task.slope);
    const auto q = problem.trajectory(x).q;
    for (int r = 0; r < problem.numConstraints(); ++r) {
      const std::string row = problem.constraintName(r);
      if (row.rfind("joint_clearance[", 0) != 0) continue;
      const int k = std::stoi(row.substr(16));
      const std::string point = row.substr(row.find("].") + 2);
      int frame = 0;
      for (std::size_t j = 0; j < model.joints.size(); ++j)
        if (model.joints[j].name == point) frame = static_cast<int>(j) + 1;
      EXPECT_TRUE(point == "body" || frame > 0) << row;
      const auto kin = forwardKinematics(model, q.col(k), DofVector<double>::Zero(model.dof()));
      // The height along the slope's normal, n · p with n = (−sin β, cos β).
      EXPECT_NEAR(g[r], -sb * kin.origin(0, frame) + cb * kin.origin(1, frame), 1e-12) << row;
    }
    expectExactDerivatives(problem, std::string(name) + ", joint clearance");
  }
}

TEST(JumpProblemDerivatives, MotorEnvelopeOfTheRobotDropsTheMirroredBrakingRows) {
  // Held gear ratios (the two-DOF leg, Hermite-Simpson: knots and midpoints) and a free one (the
  // design task's hip), whose rows are a nonlinear term of their own.
  for (const char* name : {"two_dof_leg_vertical_flat", "single_leg_design"}) {
    TaskFile file = loadTaskFile(example(name));
    file.task.knots = 4;
    file.task.order = 2;
    JumpProblem paper(file.task);
    file.task.motor_envelope = trajopt::MotorEnvelope::Robot;
    JumpProblem robot(file.task);
    const int mirrored = rowsNamed(paper, "motor_speed-");
    EXPECT_GT(mirrored, 0) << name;
    EXPECT_EQ(rowsNamed(paper, "motor_speed+"), mirrored) << name;
    EXPECT_EQ(rowsNamed(robot, "motor_speed-"), 0) << name;
    EXPECT_EQ(rowsNamed(robot, "motor_speed+"), mirrored) << name;
    EXPECT_EQ(robot.numConstraints(), paper.numConstraints() - mirrored) << name;
    expectExactDerivatives(robot, std::string(name) + ", motor envelope of the robot");
    // A motor that brakes only along the mirrored curve keeps its rows.
    for (auto& joint : file.task.model.joints)
      if (joint.motor) joint.motor->braking = MotorBraking::Mirrored;
    EXPECT_EQ(rowsNamed(JumpProblem(file.task), "motor_speed-"), mirrored) << name;
  }
}

// Hermite-Simpson with two feet (the shipped biped and quadruped examples): the midpoints' contact
// rows of several feet. The quadruped runs the biped's terms with more feet and joints (LargeJet
// as well). 30-40 s each under the sanitizers, so labelled long: the Release stage runs them.
TEST(JumpProblemDerivativesLong, BipedFromItsExampleTask) {
  expectExactDerivativesOfExample("biped_vertical_flat");
}
TEST(JumpProblemDerivativesLong, QuadrupedFromItsExampleTask) {
  expectExactDerivativesOfExample("quadruped_vertical_flat");
}

TEST(JumpProblemDerivatives, GaitWithElectricalEnergy) {
  TaskFile file = loadTaskFile(example("two_dof_leg_gait"));
  file.task.knots = 5;
  file.task.order = 3;
  file.task.energy_model = trajopt::EnergyModel::Electrical;
  for (auto& joint : file.task.model.joints) {
    joint.motor->torque_constant = 0.03;
    joint.motor->resistance = 0.5;
  }
  JumpProblem problem(file.task);
  expectExactDerivatives(problem, "gait, electrical");
}

TEST(JumpProblemDerivatives, SingleLegHermiteSimpson) {
  // The new terms: the midpoint dynamics and contact rows (nonlinear in q_m, q̇_m), the Hermite and
  // Simpson rows (bilinear in T), τ at the midpoint (polynomial, or the mean of two per-knot
  // values at order 4 = N − 1), and the path constraints at the midpoints; T free and held.
  for (int order : {3, 4}) {
    for (bool free_duration : {true, false}) {
      auto task = test::singleLegMaxHeightTask(5, order);
      task.scheme = Scheme::HermiteSimpson;
      task.duration.free = free_duration;
      task.objective.com_height = 0.5;
      task.goal_height = 1.0;
      task.model.body.coordinates[1].friction = 3.0;
      task.friction_mu = 0.8;
      JumpProblem problem(task);
      expectExactDerivatives(problem, "Hermite-Simpson, order " + std::to_string(order) +
                                          (free_duration ? ", T free" : ", T held"));
    }
  }
}

TEST(JumpProblemDerivatives, GaitHermiteSimpson) {
  TaskFile file = loadTaskFile(example("two_dof_leg_gait"));
  file.task.knots = 4;
  file.task.order = 2;
  file.task.scheme = Scheme::HermiteSimpson;
  JumpProblem problem(file.task);
  expectExactDerivatives(problem, "gait, Hermite-Simpson");
}

TEST(JumpProblemCounts, HermiteSimpsonKeepsTheDesignFreedom) {
  // Per interval Hermite–Simpson adds 3n + m variables (q_m, q̇_m, q̈_m, d_m) and as many
  // equations (n + m midpoint dynamics and contact, 2n Hermite rows); the Simpson defects replace
  // the trapezoidal ones. The free variables minus the equations must not change.
  const auto freedom = [](Scheme scheme, int order) {
    auto task = test::singleLegMaxHeightTask(15, order);
    task.scheme = scheme;
    const auto c = JumpProblem(task).counts();
    return c.variables - c.fixed_variables - c.equalities;
  };
  for (int order : {5, 14})
    EXPECT_EQ(freedom(Scheme::HermiteSimpson, order), freedom(Scheme::Trapezoidal, order));
}

TEST(JumpProblemEnergy, HermiteSimpsonIntegratesTheEnergyBySimpsonsRule) {
  // The energy objective, the reported eq. (13) and a hand-made Simpson sum agree. At the default
  // guess P⁺ = max(τ θ̇, 0) and P⁻ = max(−τ θ̇, 0) exactly, so the smooth objective is Σ w |τ θ̇|.
  auto task = test::singleLegMaxHeightTask(7, 3);
  task.scheme = trajopt::Scheme::HermiteSimpson;
  task.objective = {0.0, 0.0, 1.0};
  task.goal_height = 0.8;
  JumpProblem problem(task);
  Eigen::VectorXd x(problem.numVariables());
  problem.initialPoint(x);
  const auto t = problem.trajectory(x);
  ASSERT_TRUE(t.midpoints.has_value());
  const int hip = task.model.joints[task.model.actuatedJoints()[0]].index;
  const double dt = t.duration / (task.knots - 1);
  double simpson = 0.0;
  for (int k = 0; k + 1 < task.knots; ++k)
    simpson += dt / 6 *
               (std::abs(t.tau(0, k) * t.qd(hip, k)) +
                4 * std::abs(t.midpoints->tau(0, k) * t.midpoints->qd(hip, k)) +
                std::abs(t.tau(0, k + 1) * t.qd(hip, k + 1)));
  ASSERT_GT(simpson, 0.1);  // a real push, not an empty guess
  // Rounding only: sums of ~20 terms of ~1 J.
  EXPECT_NEAR(t.energy, simpson, 1e-12 * simpson);
  EXPECT_NEAR(problem.objective(x), simpson, 1e-12 * simpson);
}

TEST(JumpProblemCounts, HermiteSimpsonRejectsTheOtherTranscriptions) {
  for (auto transcription : {Transcription::Consistent, Transcription::Paper}) {
    auto task = test::singleLegMaxHeightTask(7, 3);
    task.transcription = transcription;
    task.scheme = Scheme::HermiteSimpson;
    try {
      JumpProblem problem(task);
      ADD_FAILURE() << "accepted transcription " << static_cast<int>(transcription);
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "scheme");
      EXPECT_NE(e.message().find("transcription: acceleration"), std::string::npos) << e.what();
    }
  }
}

// Design variables. γ enters the motor rows (a Motor term in (τ, θ̇, γ)) and the copper loss;
// the link lengths enter every geometry-dependent term as extra jet directions.
void freeGear(trajopt::JumpTask& task, double lower, double upper) {
  task.gear_ratio.clear();
  for (int j : task.model.actuatedJoints()) {
    const double g = task.model.joints[j].motor->gear_ratio;
    task.gear_ratio.push_back({g, lower * g, upper * g, true});
  }
}

TEST(JumpProblemDerivatives, SingleLegWithFreeGearRatioAndElectricalEnergy) {
  for (int order : {3, 6}) {  // polynomial torque, and one torque value per knot (its bounds)
    auto task = test::singleLegMaxHeightTask(7, order);
    freeGear(task, 0.5, 2.0);
    task.gear_ratio[0].initial = 30.0;  // away from the robot's 24: the rows' reference is 30
    task.objective.energy = 0.01;
    task.energy_model = trajopt::EnergyModel::Electrical;
    task.model.joints[0].motor->torque_constant = 0.03;
    task.model.joints[0].motor->resistance = 0.5;
    JumpProblem problem(task);
    EXPECT_EQ(problem.variableName(problem.numVariables() - 1), "gear_ratio.hip");
    expectExactDerivatives(problem, "free gamma, order " + std::to_string(order));
  }
}

TEST(JumpProblemDerivatives, SingleLegWithFreeLinkLengthsEveryTranscription) {
  for (auto transcription :
       {Transcription::AccelerationLevel, Transcription::Consistent, Transcription::Paper}) {
    auto task = test::singleLegMaxHeightTask(6, 3);
    task.transcription = transcription;
    task.objective.com_height = 0.5;
    task.goal_height = 1.0;
    task.model.body.coordinates[1].friction = 3.0;
    task.link_lengths = {{"femur", {0.22, 0.14, 0.26, true}}, {"tibia", {0.18, 0.14, 0.26, true}}};
    JumpProblem problem(task);
    expectExactDerivatives(problem, "free lengths, transcription " +
                                        std::to_string(static_cast<int>(transcription)));
  }
}

// 19 s under the sanitizers (free γ and lengths through every midpoint term): long, so the
// Release stage runs it; JumpProblemDerivatives.SingleLegHermiteSimpson and
// SingleLegWithFreeLinkLengthsEveryTranscription take the same code under the sanitizers.
TEST(JumpProblemDerivativesLong, SingleLegHermiteSimpsonWithFreeDesign) {
  // The midpoints' dynamics see the lengths, their motor rows γ (Motor terms at the midpoints).
  for (int order : {3, 4}) {  // polynomial τ; one τ per knot (the midpoint's is their mean)
    auto task = test::singleLegMaxHeightTask(5, order);
    task.scheme = trajopt::Scheme::HermiteSimpson;
    freeGear(task, 0.5, 2.0);
    task.link_lengths = {{"femur", {0.22, 0.14, 0.26, true}}, {"tibia", {0.18, 0.14, 0.26, true}}};
    JumpProblem problem(task);
    expectExactDerivatives(problem, "Hermite-Simpson, free design, order " + std::to_string(order));
  }
}

TEST(JumpProblemDerivatives, JumpCostOfTransport) {
  // Eq. (29): the energy row, the take-off's h_max row and the ratio; both schemes, T free.
  for (auto scheme : {trajopt::Scheme::Trapezoidal, trajopt::Scheme::HermiteSimpson}) {
    auto task = test::singleLegMaxHeightTask(6, 3);
    task.scheme = scheme;
    task.objective = {0.0, 0.0, 0.0, 1.0};
    task.model.body.coordinates[1].friction = 3.0;
    JumpProblem problem(task);
    expectExactDerivatives(problem,
                           std::string("jump cost of transport, scheme ") +
                               (scheme == trajopt::Scheme::Trapezoidal ? "trapezoidal"
                                                                       : "hermite_simpson"));
  }
}

TEST(JumpProblemDerivatives, GaitWithFreeLinkLengthAndGearRatios) {
  // The flight and impact terms depend on the geometry too.
  TaskFile file = loadTaskFile(example("two_dof_leg_gait"));
  file.task.knots = 4;
  file.task.order = 2;
  file.task.link_lengths = {{"tibia", {0.2, 0.14, 0.26, true}}};
  freeGear(file.task, 0.7, 1.3);
  JumpProblem problem(file.task);
  expectExactDerivatives(problem, "gait, free tibia and gammas");
}

TEST(JumpProblemDesign, HeldDesignAtTheRobotsValuesGivesTheSameNlp) {
  // Listing the robot's own γ and lengths as held values changes nothing; freeing them adds one
  // variable each, and at their initial values every row has the held problem's value.
  auto plain = test::singleLegMaxHeightTask(7, 3);
  auto held = plain;
  held.gear_ratio = {{24.0, 10.0, 40.0, false}};
  held.link_lengths = {{"femur", {0.2, 0.1, 0.3, false}}};
  auto free = plain;
  free.gear_ratio = {{24.0, 10.0, 40.0, true}};
  free.link_lengths = {{"femur", {0.2, 0.1, 0.3, true}}, {"tibia", {0.2, 0.1, 0.3, true}}};
  JumpProblem a(plain), b(held), c(free);
  ASSERT_EQ(a.numVariables(), b.numVariables());
  ASSERT_EQ(a.numVariables() + 3, c.numVariables());
  ASSERT_EQ(a.numConstraints(), c.numConstraints());
  Eigen::VectorXd xa(a.numVariables()), xb(b.numVariables()), xc(c.numVariables());
  a.initialPoint(xa);
  b.initialPoint(xb);
  c.initialPoint(xc);
  EXPECT_EQ((xa - xb).norm(), 0.0);
  EXPECT_EQ((xa - xc.head(xa.size())).norm(), 0.0);
  EXPECT_DOUBLE_EQ(xc[xa.size()], 24.0);
  Eigen::VectorXd ga(a.numConstraints()), gc(c.numConstraints());
  a.constraints(xa, ga);
  c.constraints(xc, gc);
  // The scaled geometry at s = 1 is the robot's up to the rounding of l · (1 / l).
  EXPECT_LT((ga - gc).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, ga.cwiseAbs().maxCoeff()));
  EXPECT_DOUBLE_EQ(a.objective(xa), c.objective(xc));
}

TEST(JumpProblemDesign, FreeDesignAtAPointEqualsTheHeldDesignThere) {
  // Every geometry-dependent term must see the length variables (a term left with the reference
  // geometry would still pass the derivative checks, its value being constant in them): the free
  // problem evaluated with femur = 0.25 m, tibia = 0.17 m and γ = 30 has the rows and objective of
  // the problem with that design held. The free problem's motor rows are divided by γ / γ₀.
  for (auto transcription :
       {Transcription::Consistent, Transcription::Paper, Transcription::AccelerationLevel}) {
    auto held = test::singleLegMaxHeightTask(6, 3);
    held.transcription = transcription;
    // Hermite–Simpson (acceleration level only) adds the midpoints' dynamics and motor rows.
    if (transcription == Transcription::AccelerationLevel)
      held.scheme = trajopt::Scheme::HermiteSimpson;
    held.objective.com_height = 0.5;
    held.goal_height = 1.0;
    held.objective.energy = 0.01;
    held.energy_model = trajopt::EnergyModel::Electrical;
    held.model.joints[0].motor->torque_constant = 0.03;
    held.model.joints[0].motor->resistance = 0.5;
    auto free = held;
    held.gear_ratio = {{30.0, 10.0, 40.0, false}};
    held.link_lengths = {{"femur", {0.25, 0.1, 0.3, false}}, {"tibia", {0.17, 0.1, 0.3, false}}};
    free.gear_ratio = {{24.0, 10.0, 40.0, true}};
    free.link_lengths = {{"femur", {0.2, 0.1, 0.3, true}}, {"tibia", {0.2, 0.1, 0.3, true}}};
    JumpProblem a(held), b(free);
    ASSERT_EQ(a.numVariables() + 3, b.numVariables());
    Eigen::VectorXd xa(a.numVariables()), xb(b.numVariables());
    a.initialPoint(xa);
    std::mt19937 random(5);
    std::uniform_real_distribution<double> noise(-0.05, 0.05);
    for (int i = 0; i < xa.size(); ++i) xa[i] += noise(random) * std::max(1.0, std::abs(xa[i]));
    // The design values come before the Hermite–Simpson midpoints (if any), which end x.
    int design = 0;
    while (design < b.numVariables() && b.variableName(design) != "gear_ratio.hip") ++design;
    ASSERT_LT(design + 2, b.numVariables());
    ASSERT_EQ(b.variableName(design + 2), "link_length.tibia");
    xb << xa.head(design), 30.0, 0.25, 0.17, xa.tail(xa.size() - design);
    Eigen::VectorXd ga(a.numConstraints()), gb(b.numConstraints());
    a.constraints(xa, ga);
    b.constraints(xb, gb);
    for (int r = 0; r < a.numConstraints(); ++r) {
      ASSERT_EQ(a.constraintName(r), b.constraintName(r));
      const double scale = a.constraintName(r).rfind("motor_", 0) == 0 ? 30.0 / 24.0 : 1.0;
      // Rounding of the scale factors l · (1 / l₀) and γ / γ₀: ~1e-16 relative, in rows of
      // up to ~1e3 (forces, accelerations).
      EXPECT_NEAR(gb[r] * scale, ga[r], 1e-10 * std::max(1.0, std::abs(ga[r])))
          << a.constraintName(r);
    }
    EXPECT_NEAR(a.objective(xa), b.objective(xb), 1e-12);
  }
}

TEST(JumpProblemDesign, FreeLinkLengthInAGaitEqualsTheHeldOne) {
  // The same for the gait's flight and impact terms.
  TaskFile file = loadTaskFile(example("two_dof_leg_gait"));
  file.task.knots = 4;
  file.task.order = 2;
  auto held = file.task;
  auto free = file.task;
  held.link_lengths = {{"tibia", {0.23, 0.14, 0.26, false}}};
  free.link_lengths = {{"tibia", {0.2, 0.14, 0.26, true}}};
  JumpProblem a(held), b(free);
  ASSERT_EQ(a.numVariables() + 1, b.numVariables());
  Eigen::VectorXd xa(a.numVariables()), xb(b.numVariables());
  a.initialPoint(xa);
  xb << xa, 0.23;
  Eigen::VectorXd ga(a.numConstraints()), gb(b.numConstraints());
  a.constraints(xa, ga);
  b.constraints(xb, gb);
  for (int r = 0; r < a.numConstraints(); ++r)
    EXPECT_NEAR(gb[r], ga[r], 1e-10 * std::max(1.0, std::abs(ga[r]))) << a.constraintName(r);
  EXPECT_NEAR(a.objective(xa), b.objective(xb), 1e-12);
}

TEST(JumpProblemDesign, LinkScalingMovesTheGeometryAndKeepsTheMass) {
  auto task = test::singleLegMaxHeightTask(7, 3);
  task.link_lengths = {{"femur", {0.2, 0.1, 0.3, false}}};
  const Model scaled = trajopt::applyDesign(task.model, task, {}, {0.3});
  const auto& femur = scaled.joints[0].link;
  EXPECT_DOUBLE_EQ(femur.length, 0.3);
  EXPECT_DOUBLE_EQ(femur.com.x(), 0.15);
  EXPECT_DOUBLE_EQ(femur.mass, 0.085);
  EXPECT_NEAR(femur.inertia, 4.3e-4 * 2.25, 1e-18);
  EXPECT_DOUBLE_EQ(scaled.joints[1].position.x(), 0.3);  // the knee at the femur's end
  EXPECT_DOUBLE_EQ(scaled.joints[1].link.length, 0.2);   // the tibia untouched
  EXPECT_DOUBLE_EQ(scaled.feet[0].position.x(), 0.2);
  task.link_lengths = {{"body", {0.2, 0.1, 0.3, false}}};
  EXPECT_THROW(trajopt::applyDesign(task.model, task, {}, {0.3}), InputError);
}

TEST(JumpProblemCounts, PaperTranscriptionIsOverDeterminedOthersAreNot) {
  // NOTES.md counts the paper's single-leg NLP (N = 15, S = 5): more equations than unknowns.
  const auto count = [](Transcription t) {
    auto task = test::singleLegMaxHeightTask(15, 5);
    task.transcription = t;
    return JumpProblem(task).counts();
  };
  const auto paper = count(Transcription::Paper);
  EXPECT_GT(paper.equalities, paper.variables - paper.fixed_variables);
  for (auto t : {Transcription::AccelerationLevel, Transcription::Consistent}) {
    const auto c = count(t);
    // Free variables minus equalities: the design freedom (τ's 6 coefficients, p, T, z[1] and
    // the DOF's state at the start less the static start) must be positive.
    EXPECT_GT(c.variables - c.fixed_variables - c.equalities, 0) << static_cast<int>(t);
  }
}

TEST(TaskFile, ExampleLoads) {
  const TaskFile file = loadTaskFile(example("single_leg_max_height"));
  EXPECT_EQ(file.task.knots, 15);
  EXPECT_EQ(file.task.order, 5);
  ASSERT_EQ(file.task.foot_x.size(), 1u);
  EXPECT_TRUE(file.task.foot_x[0].free);
  EXPECT_DOUBLE_EQ(file.task.foot_x[0].initial, 0.0775);
  EXPECT_DOUBLE_EQ(file.task.duration.upper, 0.2);
}

TEST(TaskFile, DesignExampleLoadsAndSetsTheModelToTheInitialDesign) {
  const TaskFile file = loadTaskFile(example("single_leg_design"));
  ASSERT_EQ(file.task.gear_ratio.size(), 1u);
  EXPECT_TRUE(file.task.gear_ratio[0].free);
  EXPECT_DOUBLE_EQ(file.task.gear_ratio[0].upper, 31.2);
  ASSERT_EQ(file.task.link_lengths.size(), 2u);
  EXPECT_EQ(file.task.link_lengths[1].link, "tibia");
  // The shared form: every actuated joint gets the spec; the model starts at the initial values.
  const TaskFile shared = parseTaskFile(
      "robot: two_dof_leg.yaml\ngear_ratio: {initial: 30, free: true, bounds: [10, 50]}\n"
      "link_lengths: {tibia: 0.25}\n",
      "task.yaml", std::string(JUMPOPT_SOURCE_DIR) + "/robots");
  ASSERT_EQ(shared.task.gear_ratio.size(), 2u);
  for (const auto& g : shared.task.gear_ratio)
    EXPECT_TRUE(g.free && g.initial == 30.0 && g.lower == 10.0);
  for (int j : shared.task.model.actuatedJoints())
    EXPECT_DOUBLE_EQ(shared.task.model.joints[j].motor->gear_ratio, 30.0);
  EXPECT_DOUBLE_EQ(shared.task.model.joints[shared.task.model.findFrame("tibia") - 1].link.length,
                   0.25);
  EXPECT_FALSE(shared.task.link_lengths[0].length.free);
}

std::string errorOf(const std::string& yaml) {
  try {
    parseTaskFile(yaml, "task.yaml", std::string(JUMPOPT_SOURCE_DIR) + "/robots");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TaskFile, ErrorsNameTheFileTheFieldAndWhatWasExpected) {
  const std::string robot = "robot: single_dof_leg.yaml\n";
  EXPECT_NE(errorOf("knots: 15\n").find("robot"), std::string::npos);
  EXPECT_NE(errorOf("robot: nowhere.yaml\n").find("could not be loaded"), std::string::npos);
  const std::string unknown = errorOf(robot + "knotz: 15\n");
  EXPECT_NE(unknown.find("task.yaml"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("knotz"), std::string::npos) << unknown;
  EXPECT_NE(errorOf(robot + "knots: 1\n").find("knots"), std::string::npos);
  EXPECT_NE(errorOf(robot + "knots: 2.5\n").find("whole number"), std::string::npos);
  EXPECT_NE(errorOf(robot + "transcription: magic\n").find("transcription"), std::string::npos);
  const std::string scheme = errorOf(robot + "scheme: simpson\n");
  EXPECT_NE(scheme.find("task.yaml"), std::string::npos) << scheme;
  EXPECT_NE(scheme.find("scheme"), std::string::npos) << scheme;
  EXPECT_NE(scheme.find("hermite_simpson"), std::string::npos) << scheme;  // the choices are listed
  const std::string paper_hs = errorOf(robot + "transcription: paper\nscheme: hermite_simpson\n");
  EXPECT_NE(paper_hs.find("task.yaml: scheme"), std::string::npos) << paper_hs;
  EXPECT_NE(paper_hs.find("transcription: acceleration"), std::string::npos) << paper_hs;
  EXPECT_NE(errorOf(robot + "stance_feet: [hand]\n").find("no foot named 'hand'"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "seed_posture: {elbow: 1}\n").find("no coordinate named 'elbow'"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "duration: {initial: 0.5, free: true, bounds: [0.03, 0.2]}\n")
                .find("outside"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "duration: {bounds: [0.3, 0.2]}\n").find("lower <= upper"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "ground: {slope: 95 deg}\n").find("slope"), std::string::npos);
  const std::string margin = errorOf(robot + "ground: {mu: 0.8, friction_margin: 1}\n");
  EXPECT_NE(margin.find("friction_margin"), std::string::npos) << margin;
  EXPECT_NE(margin.find("[0, 1)"), std::string::npos) << margin;
  EXPECT_NE(errorOf(robot + "ground: {mu: 0.8, friction_margin: -0.1}\n").find("friction_margin"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "objective: {body_height: 0}\n").find("nothing to optimize"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "solver: {hessian: magic}\n").find("hessian"), std::string::npos);
  EXPECT_NE(errorOf(robot + "torque_regularization: -1e-6\n").find("torque_regularization"),
            std::string::npos);
  const std::string envelope = errorOf(robot + "motor_envelope: four_quadrant\n");
  EXPECT_NE(envelope.find("task.yaml: motor_envelope"), std::string::npos) << envelope;
  EXPECT_NE(envelope.find("paper, robot"), std::string::npos) << envelope;
  const std::string barrier = errorOf(robot + "solver: {primal_warm_start_mu_init: 0}\n");
  EXPECT_NE(barrier.find("primal_warm_start_mu_init"), std::string::npos) << barrier;
  EXPECT_NE(barrier.find("expected a number > 0"), std::string::npos) << barrier;
  EXPECT_NE(errorOf(robot + "gear_ratio: {knee: 20}\n").find("no actuated joint named 'knee'"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "gear_ratio: {initial: 24, free: true}\n").find("needs bounds"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "gear_ratio: -3\n").find("positive"), std::string::npos);
  EXPECT_NE(errorOf(robot + "gear_ratio: [1, 2]\n").find("gear_ratio"), std::string::npos);
  EXPECT_NE(errorOf(robot + "link_lengths: {shin: 0.2}\n").find("no link named 'shin'"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "link_lengths: {body: 0.2}\n").find("no link named 'body'"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "link_lengths: {femur: {initial: 0.2, free: true, bounds: [0, 0.3]}}\n")
                .find("lower > 0"),
            std::string::npos);
  EXPECT_NE(errorOf(robot + "initial_body_pitch: 0.1\n").find("not a free coordinate"),
            std::string::npos);
  const std::string bounds =
      errorOf(robot + "duration: {initial: 0.1, free: true, bounds: [0.2]}\n");
  EXPECT_NE(bounds.find("duration.bounds: expected a list of two numbers [lower, upper] [s]"),
            std::string::npos)
      << bounds;
  EXPECT_NE(errorOf(robot + "duration: 0\n").find("duration: the stance duration must be positive"),
            std::string::npos);
  const std::string legs = "robot: two_dof_leg.yaml\ngait: {desired_velocity: -1, ";
  const std::string reversed = errorOf(legs + "touchdown_posture: {hip: [30 deg, -60 deg]}}\n");
  EXPECT_NE(reversed.find("task.yaml: gait.touchdown_posture.hip"), std::string::npos) << reversed;
  EXPECT_NE(reversed.find("lower <= upper"), std::string::npos) << reversed;
  const std::string clearance = errorOf(legs + "min_foot_clearance: -0.01}\n");
  EXPECT_NE(clearance.find("min_foot_clearance"), std::string::npos) << clearance;
}

TEST(TaskFile, APlainNumberHoldsADesignValueInsideItsDefaultRange) {
  // task_file.hpp: "each value is a number (held there) or {initial, free, bounds}".
  const std::string robots = std::string(JUMPOPT_SOURCE_DIR) + "/robots";
  const TaskFile held =
      parseTaskFile("robot: single_dof_leg.yaml\nduration: 0.09\n", "task.yaml", robots);
  EXPECT_EQ(held.task.duration.initial, 0.09);
  EXPECT_FALSE(held.task.duration.free);
  EXPECT_LE(held.task.duration.lower, 0.09);
  EXPECT_GE(held.task.duration.upper, 0.09);
  // Beyond the default range the range is widened to hold it.
  const TaskFile slow =
      parseTaskFile("robot: single_dof_leg.yaml\nduration: 0.8\n", "task.yaml", robots);
  EXPECT_EQ(slow.task.duration.upper, 0.8);
  EXPECT_GT(slow.task.duration.lower, 0.0);
}

TEST(TaskFile, SolverBarriersOfColdAndWarmStarts) {
  const std::string robots = std::string(JUMPOPT_SOURCE_DIR) + "/robots";
  const TaskFile plain = parseTaskFile("robot: two_dof_leg.yaml\n", "task.yaml", robots);
  EXPECT_EQ(plain.ipopt.mu_init, 0.1);
  EXPECT_EQ(plain.ipopt.primal_warm_start_mu_init, 1e-4);
  const TaskFile set = parseTaskFile(
      "robot: two_dof_leg.yaml\nsolver: {mu_init: 1e-3, primal_warm_start_mu_init: 1e-6}\n",
      "task.yaml", robots);
  EXPECT_EQ(set.ipopt.mu_init, 1e-3);
  EXPECT_EQ(set.ipopt.primal_warm_start_mu_init, 1e-6);
}

TEST(TaskFile, FrictionMarginNarrowsThePlansConeOnly) {
  // The plan's cone is mu (1 - margin) (default 0.05); the simulation keeps mu.
  const std::string robots = std::string(JUMPOPT_SOURCE_DIR) + "/robots";
  const TaskFile plain =
      parseTaskFile("robot: two_dof_leg.yaml\nground: {mu: 0.8}\n", "task.yaml", robots);
  EXPECT_EQ(plain.task.friction_margin, 0.05);
  const TaskFile wide =
      parseTaskFile("robot: two_dof_leg.yaml\nground: {mu: 0.8, friction_margin: 0.25}\n",
                    "task.yaml", robots);
  EXPECT_EQ(wide.task.friction_mu, 0.8);
  EXPECT_EQ(wide.task.friction_margin, 0.25);
}

// The NLP's cone rows are t − μ(1 − margin) n ≤ 0 and −t − μ(1 − margin) n ≤ 0, t and n the
// tangential and normal force on the slope: at one x, widening the margin from 0 to m raises
// both rows by μ m n, n the value of the knot's normal-force row. Exact up to rounding.
TEST(JumpProblem, FrictionMarginNarrowsTheConeRowsByMuTimesMarginTimesTheNormalForce) {
  TaskFile file = loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) +
                               "/examples/tasks/two_dof_leg_vertical_slope10.yaml");
  file.task.friction_margin = 0.0;
  JumpProblem exact(file.task);
  file.task.friction_margin = 0.25;
  JumpProblem narrowed(file.task);
  ASSERT_EQ(exact.numConstraints(), narrowed.numConstraints());
  Eigen::VectorXd x(exact.numVariables());
  exact.initialPoint(x);
  Eigen::VectorXd g0(exact.numConstraints()), g1(narrowed.numConstraints());
  exact.constraints(x, g0);
  narrowed.constraints(x, g1);
  const double mu = file.task.friction_mu;
  ASSERT_GT(mu, 0.0);
  std::map<std::string, double> normal;
  for (int r = 0; r < exact.numConstraints(); ++r) {
    const std::string name = exact.constraintName(r);
    if (name.rfind("normal_force", 0) == 0)
      normal[name.substr(std::string("normal_force").size())] = g0[r];
  }
  int cone_rows = 0;
  for (int r = 0; r < exact.numConstraints(); ++r) {
    const std::string name = exact.constraintName(r);
    if (name.rfind("friction+", 0) != 0 && name.rfind("friction-", 0) != 0) {
      EXPECT_EQ(g1[r], g0[r]) << name;  // nothing else changes
      continue;
    }
    const auto n = normal.find(name.substr(std::string("friction+").size()));
    ASSERT_NE(n, normal.end()) << name;
    EXPECT_NEAR(g1[r] - g0[r], mu * 0.25 * n->second, 1e-12 * (1.0 + std::abs(n->second))) << name;
    ++cone_rows;
  }
  EXPECT_EQ(cone_rows, 2 * static_cast<int>(normal.size()));
  EXPECT_GT(cone_rows, 0);
}

TEST(TaskFile, BodyPitchAtTheStartIsHeldAtTheSeedPostureUnlessFreed) {
  const std::string biped = "robot: biped.yaml\nseed_posture: {alpha: 0.1}\n";
  const TaskFile held =
      parseTaskFile(biped, "task.yaml", std::string(JUMPOPT_SOURCE_DIR) + "/robots");
  EXPECT_FALSE(held.task.initial_body_pitch.free);
  EXPECT_DOUBLE_EQ(held.task.initial_body_pitch.initial, 0.1);
  const TaskFile freed = parseTaskFile(
      biped + "initial_body_pitch: {initial: 2 deg, free: true, bounds: [-10 deg, 10 deg]}\n",
      "task.yaml", std::string(JUMPOPT_SOURCE_DIR) + "/robots");
  EXPECT_TRUE(freed.task.initial_body_pitch.free);
  EXPECT_NEAR(freed.task.initial_body_pitch.initial, 2 * M_PI / 180, 1e-12);
  EXPECT_NEAR(freed.task.initial_body_pitch.upper, 10 * M_PI / 180, 1e-12);
}

}  // namespace
}  // namespace jumpopt
