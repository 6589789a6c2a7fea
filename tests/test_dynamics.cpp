// Physical identities and closed forms of the kinematics and dynamics, for the paper's legs built
// through the C++ API and for every robot file shipped in robots/.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <filesystem>
#include <random>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "paper_robots.hpp"

namespace jumpopt {
namespace {

using Vector = DofVector<double>;

struct NamedRobot {
  std::string name;
  Model model;
};

std::vector<NamedRobot> allRobots() {
  std::vector<NamedRobot> robots{{"api_single_dof_leg", test::paperLeg(true)},
                                 {"api_two_dof_leg", test::paperLeg(false)}};
  const std::filesystem::path dir = std::filesystem::path(JUMPOPT_SOURCE_DIR) / "robots";
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".yaml")
      robots.push_back({entry.path().stem().string(), loadRobotFile(entry.path().string())});
  return robots;
}

/// Random configurations and velocities covering the whole circle of every angle, and body
/// positions and speeds of the order of the robots' size.
class StateSampler {
 public:
  explicit StateSampler(unsigned seed) : rng_(seed) {}
  Vector configuration(const Model& model) { return uniform(model.dof(), M_PI); }
  Vector velocity(const Model& model) { return uniform(model.dof(), 5.0); }
  Vector uniform(int n, double half_width) {
    std::uniform_real_distribution<double> u(-half_width, half_width);
    Vector v(n);
    for (int i = 0; i < n; ++i) v[i] = u(rng_);
    return v;
  }

 private:
  std::mt19937 rng_;
};

FrameKinematics<double> kinematics(const Model& model, const Vector& q, const Vector& qd) {
  return forwardKinematics(model, q, qd);
}

double lagrangian(const Model& model, const Vector& q, const Vector& qd) {
  const auto kin = kinematics(model, q, qd);
  return kineticEnergy(model, kin) - potentialEnergy(model, kin);
}

// ∂L/∂q̇ by central differences. L is quadratic in q̇, so the central difference has no truncation
// error: what remains is rounding, about 1e-16 |L| / step.
Vector momentum(const Model& model, const Vector& q, const Vector& qd) {
  const double step = 1e-4;
  Vector p(model.dof());
  for (int i = 0; i < model.dof(); ++i) {
    Vector plus = qd, minus = qd;
    plus[i] += step;
    minus[i] -= step;
    p[i] = (lagrangian(model, q, plus) - lagrangian(model, q, minus)) / (2 * step);
  }
  return p;
}

TEST(Dynamics, SingleDofLegReproducesPaperEq24And25) {
  const Model model = test::paperLeg(true);
  ASSERT_EQ(model.coordinateNames(), (std::vector<std::string>{"x", "z", "hip", "knee"}));
  const ConstraintSet stance = ConstraintSet::allFeet(model);
  ASSERT_EQ(stance.size(), 3);
  EXPECT_EQ(stance.rows()[2].label(model), "body.x");
  StateSampler sampler(1);
  const double l = 0.2;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector q = sampler.configuration(model);
    const double x = q[0], z = q[1], t1 = q[2], t12 = q[2] + q[3];
    const auto kin = kinematics(model, q, Vector::Zero(4));
    const ConstraintVector<double> h = constraintValues(model, kin, stance);
    EXPECT_NEAR(h[0], x + l * std::cos(t1) + l * std::cos(t12), 1e-15);
    EXPECT_NEAR(h[1], z - l * std::sin(t1) - l * std::sin(t12), 1e-15);
    EXPECT_NEAR(h[2], x, 0.0);
    Eigen::Matrix<double, 3, 4> expected;
    expected << 1, 0, -l * (std::sin(t1) + std::sin(t12)), -l * std::sin(t12),  //
        0, 1, -l * (std::cos(t1) + std::cos(t12)), -l * std::cos(t12),          //
        1, 0, 0, 0;
    EXPECT_LT((constraintJacobian(model, kin, stance) - expected).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Dynamics, TwoDofLegReproducesPaperEq30And31) {
  const Model model = test::paperLeg(false);
  const ConstraintSet stance = ConstraintSet::allFeet(model);
  ASSERT_EQ(stance.size(), 2);
  StateSampler sampler(2);
  const double l = 0.2;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector q = sampler.configuration(model);
    const double x = q[0], z = q[1], t1 = q[2], t12 = q[2] + q[3];
    const auto kin = kinematics(model, q, Vector::Zero(4));
    const ConstraintVector<double> h = constraintValues(model, kin, stance);
    EXPECT_NEAR(h[0], x + l * std::cos(t1) + l * std::cos(t12), 1e-15);
    EXPECT_NEAR(h[1], z - l * std::sin(t1) - l * std::sin(t12), 1e-15);
    Eigen::Matrix<double, 2, 4> expected;
    expected << 1, 0, -l * (std::sin(t1) + std::sin(t12)), -l * std::sin(t12),  //
        0, 1, -l * (std::cos(t1) + std::cos(t12)), -l * std::cos(t12);
    EXPECT_LT((constraintJacobian(model, kin, stance) - expected).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Dynamics, ActuationMatrixSelectsActuatedJoints) {
  // Paper Sec. IV-A: B tau = [0, 0, tau, 0]; Sec. V: [0, 0, tau1, tau2].
  Eigen::MatrixXd single(4, 1), two(4, 2);
  single << 0, 0, 1, 0;
  two << 0, 0, 0, 0, 1, 0, 0, 1;
  EXPECT_EQ(actuationMatrix(test::paperLeg(true)), single);
  EXPECT_EQ(actuationMatrix(test::paperLeg(false)), two);
}

TEST(Dynamics, FlightRailKeepsOnlyTheFootX) {
  const Model model = test::paperLeg(true);
  const ConstraintSet flight = ConstraintSet::flight(model);
  ASSERT_EQ(flight.size(), 2);
  EXPECT_EQ(flight.rows()[0].label(model), "body.x");
  EXPECT_EQ(flight.rows()[1].label(model), "foot.rail.x");
}

class EveryRobot : public ::testing::Test {
 protected:
  std::vector<NamedRobot> robots_ = allRobots();
};

TEST_F(EveryRobot, ShipsTheFourPaperRobots) {
  // Two API models plus robots/*.yaml: at least the four files of the paper.
  EXPECT_GE(robots_.size(), 6u);
}

TEST_F(EveryRobot, MassMatrixIsSymmetricPositiveDefinite) {
  for (const auto& [name, model] : robots_) {
    StateSampler sampler(3);
    for (int trial = 0; trial < 200; ++trial) {
      const Vector q = sampler.configuration(model);
      const DofMatrix<double> mass =
          massMatrix(model, kinematics(model, q, Vector::Zero(model.dof())));
      const double scale = mass.cwiseAbs().maxCoeff();
      EXPECT_LE((mass - mass.transpose()).cwiseAbs().maxCoeff(), 1e-15 * scale) << name;
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen{Eigen::MatrixXd(mass)};
      EXPECT_GT(eigen.eigenvalues()[0], 0.0) << name << " q = " << q.transpose();
    }
  }
}

TEST_F(EveryRobot, KineticEnergyIsHalfQdotMQdot) {
  // kineticEnergy sums the bodies' ½ m v² + ½ I ω² directly; equality checks M entry by entry.
  for (const auto& [name, model] : robots_) {
    StateSampler sampler(4);
    for (int trial = 0; trial < 50; ++trial) {
      const Vector q = sampler.configuration(model), qd = sampler.velocity(model);
      const auto kin = kinematics(model, q, qd);
      const double quadratic = 0.5 * qd.dot(massMatrix(model, kin) * qd);
      EXPECT_NEAR(kineticEnergy(model, kin), quadratic, 1e-12 * quadratic) << name;
    }
  }
}

TEST_F(EveryRobot, EquationsOfMotionMatchLagrangian) {
  // M q̈ + C = d/dt(∂L/∂q̇) − ∂L/∂q along q(t) = q + q̇ t + q̈ t²/2, all derivatives of L taken by
  // central differences. Errors: ∂L/∂q̇ is exact to rounding ~1e-16·|L|/1e-4 = 1e-12·|L|; the
  // outer time difference (step 1e-4) divides that by 1e-4 → 1e-8·|L| and adds a truncation
  // of ~1e-8 · (third time derivative); ∂L/∂q (step 1e-6) is good to ~1e-10·|L|. Robots here have
  // |L| ≲ 100 J and generalized forces of order 1..100, so 1e-5 absolute plus 1e-6 relative
  // leaves a margin of 10-100 and still catches any wrong term (each is ≳ 1e-2 here).
  for (const auto& [name, model] : robots_) {
    StateSampler sampler(5);
    for (int trial = 0; trial < 20; ++trial) {
      const Vector q = sampler.configuration(model), qd = sampler.velocity(model);
      const Vector qdd = sampler.uniform(model.dof(), 20.0);
      const auto kin = kinematics(model, q, qd);
      const Vector lhs = massMatrix(model, kin) * qdd + nonlinearEffects(model, kin);

      const double dt = 1e-4;
      // `&model = model` here and below: clang 14 cannot capture a structured binding (C++20
      // allows it; clang 16 does), and the sanitized stage of scripts/test.sh builds with clang.
      auto momentum_at = [&, &model = model](double t) {
        return momentum(model, Vector(q + qd * t + 0.5 * qdd * t * t), Vector(qd + qdd * t));
      };
      const Vector dp_dt = (momentum_at(dt) - momentum_at(-dt)) / (2 * dt);
      Vector dl_dq(model.dof());
      const double step = 1e-6;
      for (int i = 0; i < model.dof(); ++i) {
        Vector plus = q, minus = q;
        plus[i] += step;
        minus[i] -= step;
        dl_dq[i] = (lagrangian(model, plus, qd) - lagrangian(model, minus, qd)) / (2 * step);
      }
      const Vector rhs = dp_dt - dl_dq;
      for (int i = 0; i < model.dof(); ++i)
        EXPECT_NEAR(lhs[i], rhs[i], 1e-5 + 1e-6 * std::abs(rhs[i])) << name << " coordinate " << i;
    }
  }
}

TEST_F(EveryRobot, GravityForcesAreGradientOfPotential) {
  for (const auto& [name, model] : robots_) {
    StateSampler sampler(6);
    const Vector q = sampler.configuration(model), zero = Vector::Zero(model.dof());
    const Vector g = gravityForces(model, kinematics(model, q, zero));
    for (int i = 0; i < model.dof(); ++i) {
      const double step = 1e-6;
      Vector plus = q, minus = q;
      plus[i] += step;
      minus[i] -= step;
      const double fd = (potentialEnergy(model, kinematics(model, plus, zero)) -
                         potentialEnergy(model, kinematics(model, minus, zero))) /
                        (2 * step);
      EXPECT_NEAR(g[i], fd, 1e-7) << name;
    }
    // With q̇ = 0, C is gravity alone.
    EXPECT_LT((nonlinearEffects(model, kinematics(model, q, zero)) - g).norm(), 1e-13) << name;
  }
}

TEST_F(EveryRobot, ConstraintJacobianMatchesFiniteDifferencesOfH) {
  // Central differences with step 1e-6 on functions with O(1) third derivatives: truncation
  // ~1e-12, rounding ~1e-16/1e-6 = 1e-10. Tolerance 1e-8.
  for (const auto& [name, model] : robots_) {
    const ConstraintSet stance = ConstraintSet::allFeet(model);
    StateSampler sampler(7);
    for (int trial = 0; trial < 20; ++trial) {
      const Vector q = sampler.configuration(model), zero = Vector::Zero(model.dof());
      const auto jac = constraintJacobian(model, kinematics(model, q, zero), stance);
      for (int i = 0; i < model.dof(); ++i) {
        const double step = 1e-6;
        Vector plus = q, minus = q;
        plus[i] += step;
        minus[i] -= step;
        const ConstraintVector<double> fd =
            (constraintValues(model, kinematics(model, plus, zero), stance) -
             constraintValues(model, kinematics(model, minus, zero), stance)) /
            (2 * step);
        EXPECT_LT((jac.col(i) - fd).cwiseAbs().maxCoeff(), 1e-8) << name << " column " << i;
      }
    }
  }
}

TEST_F(EveryRobot, JdotQdotMatchesDirectionalDerivativeOfJQdot) {
  // J̇q̇ = d/dε [J(q + ε q̇) q̇] at ε = 0; central difference, step 1e-6, values of order
  // |q̇|² l ≈ 25 · 0.4: tolerance 1e-6 covers rounding 1e-16·10/1e-6 = 1e-9 and truncation.
  for (const auto& [name, model] : robots_) {
    const ConstraintSet stance = ConstraintSet::allFeet(model);
    StateSampler sampler(8);
    for (int trial = 0; trial < 20; ++trial) {
      const Vector q = sampler.configuration(model), qd = sampler.velocity(model);
      const ConstraintVector<double> bias =
          constraintBiasAcceleration(model, kinematics(model, q, qd), stance);
      const double step = 1e-6;
      auto jq = [&, &model = model](double eps) -> ConstraintVector<double> {
        const Vector shifted = q + eps * qd;
        return constraintJacobian(model, kinematics(model, shifted, qd), stance) * qd;
      };
      const ConstraintVector<double> fd = (jq(step) - jq(-step)) / (2 * step);
      EXPECT_LT((bias - fd).cwiseAbs().maxCoeff(), 1e-6) << name;
      const auto kin = kinematics(model, q, qd);
      EXPECT_LT((constraintVelocities(model, kin, stance) - jq(0.0)).cwiseAbs().maxCoeff(), 1e-14)
          << name;
    }
  }
}

TEST_F(EveryRobot, CentreOfMassVelocityIsItsJacobianTimesQdot) {
  for (const auto& [name, model] : robots_) {
    StateSampler sampler(9);
    const Vector q = sampler.configuration(model), qd = sampler.velocity(model);
    const auto kin = kinematics(model, q, qd);
    EXPECT_LT((comVelocity(model, kin) - comJacobian(model, kin) * qd).norm(), 1e-13) << name;
    const double step = 1e-6;
    const Vec2<double> fd = (comPosition(model, kinematics(model, Vector(q + step * qd), qd)) -
                             comPosition(model, kinematics(model, Vector(q - step * qd), qd))) /
                            (2 * step);
    EXPECT_LT((comVelocity(model, kin) - fd).norm(), 1e-8) << name;
  }
}

TEST_F(EveryRobot, ConstrainedForwardDynamicsSolvesEq28) {
  // The solution must satisfy both block rows of eq. (28) to rounding (≈1e-12 of the terms).
  for (const auto& [name, model] : robots_) {
    const ConstraintSet stance = ConstraintSet::allFeet(model);
    StateSampler sampler(10);
    for (int trial = 0; trial < 20; ++trial) {
      Vector q = sampler.configuration(model), qd = sampler.velocity(model);
      const ActuatorVector<double> tau = sampler.uniform(model.actuatorCount(), 5.0);
      const auto kin = kinematics(model, q, qd);
      const Acceleration<double> acc = forwardDynamics(model, kin, tau, stance);
      ASSERT_TRUE(acc.ok) << name;
      const auto jac = constraintJacobian(model, kin, stance);
      const Vector residual = massMatrix(model, kin) * acc.qdd + nonlinearEffects(model, kin) -
                              actuationForces(model, tau) - jac.transpose() * acc.force;
      EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9) << name;
      const ConstraintVector<double> constraint_acc =
          jac * acc.qdd + constraintBiasAcceleration(model, kin, stance);
      EXPECT_LT(constraint_acc.cwiseAbs().maxCoeff(), 1e-9) << name;
    }
  }
}

TEST_F(EveryRobot, AutomaticDifferentiationAgreesWithAnalyticJacobian) {
  // The ADScalar instantiation differentiates h exactly: its derivative must equal J to rounding.
  for (const auto& [name, model] : robots_) {
    const ModelTpl<ADScalar> ad_model = model.cast<ADScalar>();
    const ConstraintSet stance = ConstraintSet::allFeet(model);
    StateSampler sampler(11);
    const Vector q = sampler.configuration(model);
    const int n = model.dof();
    DofVector<ADScalar> q_ad(n), qd_ad(n);
    for (int i = 0; i < n; ++i) {
      q_ad[i] = ADScalar(q[i], n, i);
      qd_ad[i] = ADScalar(0.0, Eigen::VectorXd::Zero(n));
    }
    const auto h = constraintValues(ad_model, forwardKinematics(ad_model, q_ad, qd_ad), stance);
    const auto jac = constraintJacobian(model, kinematics(model, q, Vector::Zero(n)), stance);
    for (int r = 0; r < stance.size(); ++r)
      EXPECT_LT((h[r].derivatives().transpose() - jac.row(r)).cwiseAbs().maxCoeff(), 1e-14) << name;
  }
}

TEST_F(EveryRobot, UnactuatedFlightConservesEnergy) {
  // Free flight (no contact and no guide: a guide's rail can reach a singular posture of the closed
  // chain, which is the simulator's business), zero torque: T + V must stay constant. Dormand–Prince with
  // relative and absolute tolerance 1e-11 over 2 s (a few thousand steps) accumulates a global
  // error of order 1e-11 · steps ≈ 1e-8 of the energy scale; 1e-6 of the largest kinetic energy
  // leaves margin while any wrong term in M or C (an error of ≥ 1e-3 relative) drifts far more.
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<double>;
  for (const auto& [name, model] : robots_) {
    const int n = model.dof();
    const ConstraintSet unconstrained;
    StateSampler sampler(12);
    const Vector q0 = sampler.configuration(model), qd0 = sampler.velocity(model);
    State x(2 * n);
    for (int i = 0; i < n; ++i) x[i] = q0[i], x[n + i] = qd0[i];
    auto energy = [&, &model = model](const State& s) {
      const Vector q = Eigen::Map<const Eigen::VectorXd>(s.data(), n);
      const Vector qd = Eigen::Map<const Eigen::VectorXd>(s.data() + n, n);
      const auto kin = kinematics(model, q, qd);
      return std::pair{kineticEnergy(model, kin) + potentialEnergy(model, kin),
                       kineticEnergy(model, kin)};
    };
    auto rhs = [&, &model = model](const State& s, State& ds, double) {
      const Vector q = Eigen::Map<const Eigen::VectorXd>(s.data(), n);
      const Vector qd = Eigen::Map<const Eigen::VectorXd>(s.data() + n, n);
      const auto acc =
          forwardDynamics(model, kinematics(model, q, qd),
                          ActuatorVector<double>::Zero(model.actuatorCount()), unconstrained);
      for (int i = 0; i < n; ++i) ds[i] = qd[i], ds[n + i] = acc.qdd[i];
    };
    const double e0 = energy(x).first;
    double max_kinetic = energy(x).second, max_drift = 0.0;
    int steps = 0;
    auto observe = [&](const State& s, double) {
      if (++steps > 1000000) throw std::runtime_error("integration does not progress");
      const auto [e, t] = energy(s);
      max_kinetic = std::max(max_kinetic, t);
      max_drift = std::max(max_drift, std::abs(e - e0));
    };
    odeint::integrate_adaptive(odeint::make_controlled<odeint::runge_kutta_dopri5<State>>(1e-11,
                                                                                          1e-11),
                               rhs, x, 0.0, 2.0, 1e-3, observe);
    EXPECT_LT(max_drift, 1e-6 * max_kinetic) << name << " after " << steps << " steps";
  }
}

}  // namespace
}  // namespace jumpopt
