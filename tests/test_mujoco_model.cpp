// The MJCF export (jumpopt/mujoco/mjcf.hpp) read by MuJoCo's own parser: the coordinate map is
// checked against jumpopt's dynamics (mass matrix and bias forces at random states), the
// inertials read back, a foot rail holds, and a standing robot's penetration is small.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/mujoco/engine.hpp"
#include "jumpopt/sim/controllers.hpp"

namespace jumpopt {
namespace {

const std::string kSourceDir = JUMPOPT_SOURCE_DIR;
const std::string kCli = JUMPOPT_CLI;
const std::vector<std::string> kRobots = {"single_dof_leg", "two_dof_leg", "biped", "quadruped"};

Model robot(const std::string& name) {
  return loadRobotFile(kSourceDir + "/robots/" + name + ".yaml");
}

/// A random state high above the ground (no contact), the guided coordinates at their values.
sim::State randomState(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> angle(-2.0, 2.0), rate(-8.0, 8.0);
  sim::State s{DofVector<double>::Zero(model.dof()), DofVector<double>::Zero(model.dof())};
  for (int i = 0; i < model.dof(); ++i) s.q[i] = angle(rng), s.qd[i] = rate(rng);
  for (const BodyCoordinate& c : model.body.coordinates)
    if (c.index >= 0 && c.mode == CoordinateMode::Guided)
      s.q[c.index] = c.value, s.qd[c.index] = 0.0;
  if (model.bodyIndex(BodyAxis::Z) >= 0) s.q[model.bodyIndex(BodyAxis::Z)] = 3.0;
  return s;
}

TEST(MujocoMjcf, MassMatrixAndBiasMatchJumpopt) {
  // The core check of the mapping (axes, signs, frames, inertials): MuJoCo's M(q) (mj_fullM)
  // and bias qfrc_bias = C(q, q̇) (Coriolis, centrifugal, gravity) against jumpopt's at random
  // states. Both are exact rigid-body computations in double, of entries up to about 1 kg and
  // 50 N: 1e-9 leaves room for rounding only, while a wrong sign, axis or lever arm is off by
  // the size of an entry. Rail carriages are separate trees, not coupled in M.
  std::mt19937 rng(20);
  for (const std::string& name : kRobots) {
    SCOPED_TRACE(name);
    const Model model = robot(name);
    mujoco::Robot loaded(model, {});
    const mjModel* m = loaded.mj();
    std::vector<mjtNum> full(m->nv * m->nv);
    for (int trial = 0; trial < 10; ++trial) {
      const sim::State s = randomState(model, rng);
      loaded.setState(s);
      mj_fullM(m, full.data(), loaded.data()->qM);
      const auto kin = forwardKinematics(model, s.q, s.qd);
      const DofMatrix<double> mass = massMatrix(model, kin);
      const DofVector<double> bias = nonlinearEffects(model, kin);
      for (int i = 0; i < model.dof(); ++i) {
        const int a = loaded.address(i);
        if (a < 0) continue;
        EXPECT_NEAR(loaded.data()->qfrc_bias[a], bias[i], 1e-9) << "C row " << i;
        for (int j = 0; j < model.dof(); ++j)
          if (loaded.address(j) >= 0) {
            EXPECT_NEAR(full[a * m->nv + loaded.address(j)], mass(i, j), 1e-9) << i << "," << j;
          }
      }
      const sim::State back = loaded.state();
      EXPECT_LT((back.q - s.q).norm(), 1e-14);
      EXPECT_LT((back.qd - s.qd).norm(), 1e-14);
    }
  }
}

TEST(MujocoMjcf, LoaderReadsBackMassesAndInertias) {
  // MuJoCo's parser and compiler keep what the MJCF says: each frame's mass, centre of mass and
  // inertia about y (the planar one) equal the robot file's to the printed precision.
  for (const std::string& name : kRobots) {
    SCOPED_TRACE(name);
    const Model model = robot(name);
    const mujoco::Robot loaded(model, {});
    const mjModel* m = loaded.mj();
    for (int frame = 0; frame < model.frameCount(); ++frame) {
      const int id = mj_name2id(m, mjOBJ_BODY, model.frameName(frame).c_str());
      ASSERT_GE(id, 0) << model.frameName(frame);
      EXPECT_DOUBLE_EQ(m->body_mass[id], frameMass(model, frame));
      const Vec2<double> com = centreOfMassPoint(model, frame).local;
      EXPECT_NEAR(m->body_ipos[3 * id], com.x(), 1e-15);
      EXPECT_NEAR(m->body_ipos[3 * id + 2], com.y(), 1e-15);
      const double inertia = frameInertia(model, frame);
      if (inertia > 0) {
        EXPECT_DOUBLE_EQ(m->body_inertia[3 * id + 1], inertia);
      }
    }
    EXPECT_EQ(m->nu, model.actuatorCount());
    for (int a = 0; a < m->nu; ++a) {
      const Motor& motor = *model.joints[model.actuatedJoints()[a]].motor;
      EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], motor.gear_ratio);
      EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a + 1], motor.tau_max);
    }
  }
}

TEST(MujocoMjcf, CliExportIsAFileMujocoLoads) {
  // `jumpopt model export --mjcf` writes a file that MuJoCo's loader reads from disk, with the
  // robot's total mass (the world body, index 0, carries none; rails' carriages are not there).
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) /
                                     ("jumpopt_biped_" + std::to_string(::getpid()) + ".xml");
  const std::string command = kCli + " model export " + kSourceDir +
                              "/robots/biped.yaml --mjcf -o " + file.string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  char error[1000] = "";
  mjModel* m = mj_loadXML(file.string().c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  double mass = 0.0;
  for (int b = 1; b < m->nbody; ++b) mass += m->body_mass[b];
  EXPECT_NEAR(mass, robot("biped").totalMass(), 1e-12);
  EXPECT_EQ(m->nu, 4);
  mj_deleteModel(m);
}

TEST(MujocoMjcf, GuideFrictionIsTheSlidesFrictionLoss) {
  Model model = robot("single_dof_leg");
  model.body.coordinates[1].friction = 9.126;
  const mujoco::Robot loaded(model, {});
  const int z = mj_name2id(loaded.mj(), mjOBJ_JOINT, "z");
  ASSERT_GE(z, 0);
  EXPECT_DOUBLE_EQ(loaded.mj()->dof_frictionloss[loaded.mj()->jnt_dofadr[z]], 9.126);
  EXPECT_EQ(mj_name2id(loaded.mj(), mjOBJ_JOINT, "x"), -1) << "a guided x has no MuJoCo joint";
}

TEST(MujocoMjcf, BadMjcfIsRejectedWithMujocosMessage) {
  EXPECT_THROW(mujoco::loadMjcfText(
                   "<mujoco><worldbody><body><geom type='nosuch'/></body></worldbody></mujoco>"),
               std::runtime_error);
}

/// Runs `seconds` of MuJoCo with joint PD holding the state's joint angles; returns the deepest
/// penetration seen after the first 0.1 s (the drop onto the contact settles by then).
double standingPenetration(mujoco::Robot& loaded, const sim::State& start, double seconds) {
  const Model& model = loaded.model();
  Eigen::VectorXd target(model.actuatorCount());
  for (int a = 0; a < model.actuatorCount(); ++a)
    target[a] = start.q[model.joints[model.actuatedJoints()[a]].index];
  const sim::JointPd pd(model, target, 20.0, 0.5);
  loaded.setState(start);
  double deepest = 0.0;
  while (loaded.data()->time < seconds) {
    const sim::State s = loaded.state();
    loaded.setJointTorques(sim::clampToMotors(model, pd.torque(0.0, s), s.qd));
    mj_step(loaded.mj(), loaded.data());
    if (loaded.data()->time > 0.1) deepest = std::max(deepest, loaded.maxPenetration());
  }
  return deepest;
}

TEST(MujocoContact, StandingPenetrationIsUnderOneMillimetre) {
  // docs/mujoco.md's contact settings: a stiff contact (solref 2 ms, critically damped,
  // impedance 0.99-0.999) holds the standing two-DOF leg and quadruped well under 1 mm (the
  // biped's two feet would meet at one point here, a pivot it cannot stand on).
  for (const std::string& name : {std::string("two_dof_leg"), std::string("quadruped")}) {
    SCOPED_TRACE(name);
    const Model model = robot(name);
    sim::State s{DofVector<double>::Zero(model.dof()), DofVector<double>::Zero(model.dof())};
    // Hips 0.3 rad, knees 2 rad: crouched legs; the body is lowered until the lowest foot touches.
    for (const auto& joint : model.joints)
      s.q[joint.index] = joint.name.find("knee") != std::string::npos ? 2.0 : 0.3;
    auto kin = forwardKinematics(model, s.q, s.qd);
    double lowest = 1e9;
    for (int f = 0; f < static_cast<int>(model.feet.size()); ++f)
      lowest = std::min(lowest, pointPosition(kin, footPoint(model, f)).y());
    s.q[model.bodyIndex(BodyAxis::Z)] -= lowest;
    mujoco::Robot loaded(model, {});
    const double deepest = standingPenetration(loaded, s, 0.5);
    EXPECT_GT(deepest, 0.0);
    EXPECT_LT(deepest, 1e-3);
    EXPECT_GT(loaded.bodyHeight(), 0.05) << "the robot stands";
  }
}

TEST(MujocoMjcf, FootRailHoldsTheFootAtThePosturesX) {
  // The single-DOF leg in the air: the foot's rail (carriage + connect + held slide) keeps the
  // foot at the posture's x while the leg falls and swings. The equality is soft (2 ms time
  // constant): 1e-4 m bounds its give under the swinging leg's few newtons.
  const Model model = robot("single_dof_leg");
  sim::State s{DofVector<double>::Zero(model.dof()), DofVector<double>::Zero(model.dof())};
  s.q << 0.0, 0.5, -1.0, 2.7;
  mujoco::MjcfOptions options;
  options.posture = s.q;
  mujoco::Robot loaded(model, options);
  loaded.setState(s);
  const double x0 = loaded.footPositions()[0].x();
  const auto kin = forwardKinematics(model, s.q, s.qd);
  EXPECT_NEAR(x0, pointPosition(kin, footPoint(model, 0)).x(), 1e-12);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    mj_step(loaded.mj(), loaded.data());
    worst = std::max(worst, std::abs(loaded.footPositions()[0].x() - x0));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_LT(loaded.state().q[1], 0.5) << "the leg fell";
}

}  // namespace
}  // namespace jumpopt
