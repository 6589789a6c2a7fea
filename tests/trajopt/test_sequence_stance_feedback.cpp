// The tracking's stance feedback without squeeze (issue 21, backflip): on the biped's two feet
// (7 coordinates, 4 contact rows, 4 joint motors: a 3-DOF closed chain) the projected feedback
// moves the robot as the raw one does and changes no internal force; on one foot it is the raw
// feedback. The feedback kept within the friction cone, on the two-DOF leg standing on its foot.
// And the quintic joint reference through the knots' accelerations.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/sim/controllers.hpp"
#include "jumpopt/sim/simulator.hpp"
// Internal (src/trajopt/sequence/sequence_stance_feedback.hpp).
#include "../../src/trajopt/sequence/sequence_stance_feedback.hpp"

// Every allocation of this test binary counted, so that a test can tell a controller's call
// allocates nothing (controllers run at every stage of every integration step). GCC takes the
// replaced operator delete's free() for a mismatch with new wherever it inlines both.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace {
std::atomic<long> allocations{0};
}  // namespace
void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace jumpopt::trajopt {
namespace {

const std::string kSource = JUMPOPT_SOURCE_DIR;

/// The backflip's seed posture, perturbed: coordinates x, z, alpha, then the joints.
DofVector<double> crouch(const Model& model) {
  DofVector<double> q = DofVector<double>::Zero(model.dof());
  q[model.bodyIndex(BodyAxis::Z)] = 0.2;
  q[model.bodyIndex(BodyAxis::Alpha)] = 0.15;
  const double joints[] = {-1.0, 2.7, 1.0, 1.5};
  for (int k = 0; k < model.actuatorCount(); ++k)
    q[model.joints[model.actuatedJoints()[k]].index] = joints[k] + 0.05 * (k + 1);
  return q;
}

/// The contact forces' internal direction: forces that put no net force or moment on the body
/// (Jᵀ d zero in the body's rows), the one direction 4 rows leave after 3 body coordinates.
Eigen::VectorXd internalForceDirection(const Model& model, const ConstraintMatrix<double>& jac) {
  Eigen::MatrixXd body_rows(3, jac.rows());
  const BodyAxis axes[] = {BodyAxis::X, BodyAxis::Z, BodyAxis::Alpha};
  for (int a = 0; a < 3; ++a) body_rows.row(a) = jac.col(model.bodyIndex(axes[a])).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(body_rows, Eigen::ComputeFullV);
  return svd.matrixV().col(jac.rows() - 1);
}

TEST(SequenceStanceFeedback, TwoFeetFeedbackMovesAsTheRawOneAndSqueezesNothing) {
  const Model model = loadRobotFile(kSource + "/robots/biped.yaml");
  ASSERT_EQ(model.dof(), 7);
  const ConstraintSet both(model, {0, 1});
  const DofVector<double> q = crouch(model);
  DofVector<double> qd = DofVector<double>::Zero(model.dof());
  qd[model.bodyIndex(BodyAxis::Z)] = 0.4;
  ActuatorVector<double> feedforward(4), feedback(4);
  feedforward << 6.3, -3.0, 0.1, -1.0;  // the flip's push torques near lift-off [N m]
  feedback << 0.05, 0.8, -0.02, 0.9;    // its knees' PD against a lagging reference [N m]
  const ActuatorVector<double> projected = detail::withoutInternalForce(model, both, q, feedback);
  const auto ff = forwardDynamics(model, q, qd, feedforward, both);
  const auto raw = forwardDynamics(model, q, qd, feedforward + feedback, both);
  const auto proj = forwardDynamics(model, q, qd, feedforward + projected, both);
  ASSERT_TRUE(ff.ok && raw.ok && proj.ok);
  // The same accelerations: the removed torque lies in null(N B). Accelerations here are
  // ~10-100 rad/s^2; 1e-9 is round-off through two Cholesky factors of M and J M^-1 J^T.
  EXPECT_LT((proj.qdd - raw.qdd).norm(), 1e-9 * raw.qdd.norm());
  const auto kin = forwardKinematics(model, q, qd);
  const Eigen::VectorXd e = internalForceDirection(model, constraintJacobian(model, kin, both));
  const Eigen::VectorXd raw_change = raw.force - ff.force, proj_change = proj.force - ff.force;
  // The raw feedback squeezes the feet (so that the check below can fail: several newtons along
  // the internal direction), the projected one not at all (round-off of forces ~10 N: 1e-9 N).
  EXPECT_GT(std::abs(e.dot(raw_change)), 1.0) << raw_change.transpose();
  EXPECT_LT(std::abs(e.dot(proj_change)), 1e-9) << proj_change.transpose();
}

TEST(SequenceStanceFeedback, OneFootFeedbackIsUnchanged) {
  // One foot: 2 rows, 5 DOF left for 4 motors; every torque moves the robot.
  const Model model = loadRobotFile(kSource + "/robots/biped.yaml");
  const ConstraintSet left(model, {0});
  ActuatorVector<double> feedback(4);
  feedback << 0.05, 0.8, -0.02, 0.9;
  const ActuatorVector<double> projected =
      detail::withoutInternalForce(model, left, crouch(model), feedback);
  EXPECT_EQ(projected, feedback);
}

/// The two-DOF leg (x, z, hip, knee) standing on its foot at rest, bent at hip 1.0 and knee
/// 1.2 rad, and the torque that holds it there (q̈ = 0 on the stance: B τ + Jᵀ d = g, solved
/// for τ and d): its foot's force is the weight, straight up.
struct StandingLeg {
  Model model = loadRobotFile(kSource + "/robots/two_dof_leg.yaml");
  ConstraintSet foot{model, {0}};
  sim::State state;
  ActuatorVector<double> holding;
  sim::Ground ground;
  StandingLeg() {
    state.q = DofVector<double>::Zero(model.dof());
    state.q << 0.0, 0.33, 1.0, 1.2;
    state.qd = DofVector<double>::Zero(model.dof());
    const auto kin = forwardKinematics(model, state.q, state.qd);
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a.leftCols(2) = actuationMatrix(model);
    a.rightCols(2) = constraintJacobian(model, kin, foot).transpose();
    const Eigen::Vector4d x = a.partialPivLu().solve(Eigen::Vector4d(gravityForces(model, kin)));
    holding = x.head(2);
    ground.mu = 0.3;
  }
  /// The foot's force for a torque request, as the simulator applies it (clamped to the motors)
  /// or unclamped, from the forward dynamics alone: (tangential, normal) on flat ground are
  /// (x, z).
  Eigen::Vector2d force(const ActuatorVector<double>& request, bool clamped = true) const {
    const auto acc =
        forwardDynamics(model, state.q, state.qd,
                        clamped ? sim::clampToMotors(model, request, state.qd) : request, foot);
    EXPECT_TRUE(acc.ok);
    return {acc.force[0], acc.force[1]};
  }
  double coneMargin(const ActuatorVector<double>& request) const {
    const Eigen::Vector2d f = force(request);
    return ground.mu * f.y() - std::abs(f.x());
  }
  double weight() const { return model.totalMass() * model.gravity; }
};

TEST(SequenceFeedbackWithinCone, ALargeFeedbackStopsAtTheConesEdge) {
  const StandingLeg leg;
  // The holding torque's force is the weight, straight up: well inside the cone.
  const Eigen::Vector2d held = leg.force(leg.holding);
  EXPECT_NEAR(held.x(), 0.0, 1e-9);
  EXPECT_NEAR(held.y(), leg.weight(), 1e-9);
  // A hip feedback of 4 N m (within the motors' 10 N m) pushes the foot sideways out of the
  // cone: the test fails unless there is something to bound.
  ActuatorVector<double> feedback(2);
  feedback << 4.0, 0.0;
  ASSERT_LT(leg.coneMargin(leg.holding + feedback), -1.0);
  const detail::ScaledFeedback out =
      detail::feedbackWithinCone(leg.model, leg.foot, leg.ground, leg.state, leg.holding, feedback);
  EXPECT_GT(out.scale, 0.0);
  EXPECT_LT(out.scale, 1.0);
  EXPECT_TRUE(out.torque.isApprox(leg.holding + out.scale * feedback, 1e-14));
  // On the cone's edge, inside by the stated margin (1e-4 of the weight, 1 mN): a smaller s
  // than the largest would leave more, a larger one would leave the cone.
  const double margin = leg.coneMargin(out.torque);
  EXPECT_GE(margin, 0.0);
  EXPECT_NEAR(margin, 1e-4 * leg.weight(), 1e-9 * leg.weight());
  EXPECT_GT(leg.force(out.torque).y(), 0.0);
}

TEST(SequenceFeedbackWithinCone, AllocatesNothing) {
  StandingLeg leg;
  leg.ground.mu = 0.2;
  ActuatorVector<double> feedback(2);
  feedback << 9.0, -30.0;  // through the motor clamp's breakpoints to the cone's edge
  const long before = allocations.load();
  const detail::ScaledFeedback out =
      detail::feedbackWithinCone(leg.model, leg.foot, leg.ground, leg.state, leg.holding, feedback);
  EXPECT_EQ(allocations.load() - before, 0);
  EXPECT_LT(out.scale, 1.0);
  // The counter counts: a vector's buffer is one allocation.
  const long counted = allocations.load();
  std::vector<double> one(4);
  EXPECT_EQ(allocations.load() - counted, 1);
}

TEST(SequenceFeedbackWithinCone, ASmallFeedbackPassesUnchanged) {
  const StandingLeg leg;
  ActuatorVector<double> feedback(2);
  feedback << 0.05, -0.03;
  ASSERT_GT(leg.coneMargin(leg.holding + feedback), 0.1);
  const detail::ScaledFeedback out =
      detail::feedbackWithinCone(leg.model, leg.foot, leg.ground, leg.state, leg.holding, feedback);
  EXPECT_EQ(out.scale, 1.0);
  EXPECT_EQ(out.torque, leg.holding + feedback);
}

TEST(SequenceFeedbackWithinCone, AFeedForwardOutsideTheConeTakesTheFeedbackThatHelpsMost) {
  // The feed-forward pushes the foot out of the cone and the feedback back: the largest s that
  // brings the force inside is taken, and none of it if the feedback pushes further out.
  const StandingLeg leg;
  ActuatorVector<double> push(2);
  push << 4.0, 0.0;
  const ActuatorVector<double> outside = leg.holding + push;
  ASSERT_LT(leg.coneMargin(outside), -1.0);
  const detail::ScaledFeedback back =
      detail::feedbackWithinCone(leg.model, leg.foot, leg.ground, leg.state, outside, -push);
  EXPECT_GE(leg.coneMargin(back.torque), 0.0);
  EXPECT_EQ(back.scale, 1.0);  // s = 1 is the holding torque
  const detail::ScaledFeedback further =
      detail::feedbackWithinCone(leg.model, leg.foot, leg.ground, leg.state, outside, push);
  EXPECT_EQ(further.scale, 0.0);
}

TEST(SequenceFeedbackWithinCone, TheMotorClampIsTheForcesTorque) {
  // Per newton metre the hip moves the foot's force by about (3.1, 4.4) N, the knee by
  // (-0.1, -8.8) N. A feedback of (9, -30) N m presses the foot down with the knee while the
  // hip pushes it sideways: unclamped it stays in the cone (μ = 0.2) for every s, but the knee's
  // motor saturates at s ≈ 0.3 (10.08 N m) and beyond it the hip alone tips the force out. The
  // bound must judge the clamped torque the simulator applies: s < 1, on the cone's edge.
  StandingLeg leg;
  leg.ground.mu = 0.2;
  ActuatorVector<double> feedback(2);
  feedback << 9.0, -30.0;
  const ActuatorVector<double> all = leg.holding + feedback;
  ASSERT_NE(sim::clampToMotors(leg.model, all, leg.state.qd), all);
  const Eigen::Vector2d unclamped = leg.force(all, false);
  ASSERT_GT(leg.ground.mu * unclamped.y() - std::abs(unclamped.x()), 1.0);
  ASSERT_LT(leg.coneMargin(all), -1.0);
  const detail::ScaledFeedback out =
      detail::feedbackWithinCone(leg.model, leg.foot, leg.ground, leg.state, leg.holding, feedback);
  EXPECT_GT(out.scale, 0.3);
  EXPECT_LT(out.scale, 1.0);
  // The request is returned unclamped: the final stance's check of the motors sees it whole.
  EXPECT_TRUE(out.torque.isApprox(leg.holding + out.scale * feedback, 1e-14));
  EXPECT_NEAR(leg.coneMargin(out.torque), 1e-4 * leg.weight(), 1e-9 * leg.weight());
}

TEST(PlanTrackingQuintic, TheReferenceFollowsAQuinticThroughItsKnots) {
  // θ(t) = t^5 on knots 0, 0.5, 1: the quintic Hermite through values, rates and accelerations
  // reproduces it (round-off, 1e-12); the cubic through values and rates misses by ~1e-2.
  const Model model = loadRobotFile(kSource + "/robots/biped.yaml");
  const std::vector<double> times = {0.0, 0.5, 1.0};
  Eigen::MatrixXd theta(4, 3), rate(4, 3), accel(4, 3);
  for (int k = 0; k < 3; ++k) {
    const double t = times[k];
    theta.col(k).setConstant(std::pow(t, 5));
    rate.col(k).setConstant(5 * std::pow(t, 4));
    accel.col(k).setConstant(20 * std::pow(t, 3));
  }
  const Eigen::VectorXd gain = Eigen::VectorXd::Ones(4);
  const sim::PlanTracking quintic(model, std::make_unique<sim::ZeroTorque>(model), times, theta,
                                  rate, gain, gain, accel);
  const sim::PlanTracking cubic(model, std::make_unique<sim::ZeroTorque>(model), times, theta, rate,
                                gain, gain);
  ActuatorVector<double> th(4), thd(4);
  double cubic_error = 0.0;
  for (double t = 0.05; t < 1.0; t += 0.1) {
    quintic.reference(t, th, thd);
    EXPECT_NEAR(th[0], std::pow(t, 5), 1e-12) << t;
    EXPECT_NEAR(thd[2], 5 * std::pow(t, 4), 1e-12) << t;
    cubic.reference(t, th, thd);
    cubic_error = std::max(cubic_error, std::abs(thd[0] - 5 * std::pow(t, 4)));
  }
  EXPECT_GT(cubic_error, 1e-2);
}

}  // namespace
}  // namespace jumpopt::trajopt
