// The plan's contact forces (trajopt::knotContactForces, sequence_knots.csv's f_n and f_t): a
// robot standing at rest carries its weight, m g, in the simulator's frame; a foot in the air
// carries nothing; the knots table writes them and reads them back exactly, and its reader
// names the file and the column of a malformed force column.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/QR>

#include "../test_support.hpp"
#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/files/sequence_files.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#include "jumpopt/trajopt/sequence_forces.hpp"

namespace jumpopt::trajopt {
namespace {

const std::string kSource = JUMPOPT_SOURCE_DIR;

/// The torque that holds `q` at rest on `contacts`: B τ + Jᵀ d = C(q, 0) (eq. 28 with q̈ = 0,
/// q̇ = 0), solved by least squares over (τ, d) independently of the library's forward dynamics
/// (the minimum-norm solution where two feet leave an internal force free).
ActuatorVector<double> holdingTorque(const Model& model, const ConstraintSet& contacts,
                                     const DofVector<double>& q) {
  const DofVector<double> rest = DofVector<double>::Zero(model.dof());
  const auto kin = forwardKinematics(model, q, rest);
  const Eigen::MatrixXd jac = constraintJacobian(model, kin, contacts);
  const Eigen::MatrixXd b = actuationMatrix(model);
  Eigen::MatrixXd a(model.dof(), b.cols() + jac.rows());
  a << b, jac.transpose();
  const Eigen::VectorXd gravity = nonlinearEffects(model, kin);
  const Eigen::VectorXd x = a.completeOrthogonalDecomposition().solve(gravity);
  EXPECT_LT((a * x - gravity).norm(), 1e-10 * gravity.norm()) << "no static solution";
  return x.head(b.cols());
}

/// A task of a stance on `feet` and a flight, and a plan of two knots at rest in `q` for each,
/// the stance's holding `q` with its holding torque.
struct StandingPlan {
  JumpTask task;
  SequencePlan plan;
};
StandingPlan standing(const std::string& robot, const std::vector<int>& feet,
                      const DofVector<double>& q, double slope) {
  StandingPlan s;
  s.task.model = loadRobotFile(kSource + "/robots/" + robot);
  s.task.slope = slope;
  ContactPhase stance, flight;
  stance.contacts = feet;
  s.task.phases = {stance, flight};
  const ActuatorVector<double> tau =
      holdingTorque(s.task.model, ConstraintSet(s.task.model, feet), q);
  const int n = s.task.model.dof();
  s.plan.phase = {0, 0, 1, 1};
  s.plan.t = {0.0, 0.1, 0.1, 0.2};
  s.plan.durations = {0.1, 0.1};
  s.plan.q = q.transpose().replicate(4, 1);
  s.plan.qd = Eigen::MatrixXd::Zero(4, n);
  s.plan.tau = tau.transpose().replicate(4, 1);
  return s;
}

/// The two-DOF leg (x, z, hip, knee) crouched with its foot under the hip, on the ground.
DofVector<double> legCrouch(const Model& model) {
  DofVector<double> q = DofVector<double>::Zero(model.dof());
  q[model.joints[0].index] = -0.8;
  q[model.joints[1].index] = 1.6;
  const auto kin = forwardKinematics(model, q, DofVector<double>::Zero(model.dof()));
  const Vec2<double> foot = pointPosition(kin, footPoint(model, 0));
  q[model.bodyIndex(BodyAxis::X)] = -foot.x();
  q[model.bodyIndex(BodyAxis::Z)] = -foot.y();
  return q;
}

// Forces here are ~10 N, and the Cholesky factors of M and J M⁻¹ Jᵀ (links of 85 g) cost a few
// decades of round-off: 1e-9 of the weight is far above that and far below any wrong row or
// frame (a force in the world's x, z on the 0.2 rad slope is 2 N off; a wrong row, 10 N).
constexpr double kRelative = 1e-9;

TEST(SequenceForces, OneFootAtRestOnFlatGroundCarriesTheWeight) {
  const Model model = loadRobotFile(kSource + "/robots/two_dof_leg.yaml");
  const StandingPlan s = standing("two_dof_leg.yaml", {0}, legCrouch(model), 0.0);
  const double weight = model.totalMass() * model.gravity;
  // The holding torque is static: eq. 28 gives q̈ = 0 at the stance's knots (so the forces
  // below are the weight's; accelerations from a wrong torque would be ~1-1000).
  const std::vector<Acceleration<double>> dynamics = knotDynamics(s.task, s.plan);
  for (int k = 0; k < 2; ++k) {
    ASSERT_TRUE(dynamics[k].ok);
    EXPECT_LT(dynamics[k].qdd.norm(), 1e-8) << k;
  }
  const KnotContactForces f = knotContactForces(s.task, s.plan);
  ASSERT_EQ(f.normal.rows(), 4);
  ASSERT_EQ(f.normal.cols(), 1);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(f.normal(k, 0), weight, kRelative * weight);
    EXPECT_NEAR(f.tangential(k, 0), 0.0, kRelative * weight);
  }
  // In the flight's knots the foot is not in contact: exactly 0.
  for (int k = 2; k < 4; ++k) {
    EXPECT_EQ(f.normal(k, 0), 0.0);
    EXPECT_EQ(f.tangential(k, 0), 0.0);
  }
}

TEST(SequenceForces, OnASlopeTheForcesAreInTheGroundsFrame) {
  // The weight, vertical in the world, is m g cos β along the ground's normal and m g sin β
  // along its tangent (+x up the slope), the frame the simulator judges a slip in.
  const Model model = loadRobotFile(kSource + "/robots/two_dof_leg.yaml");
  const double slope = 0.2;
  const StandingPlan s = standing("two_dof_leg.yaml", {0}, legCrouch(model), slope);
  const double weight = model.totalMass() * model.gravity;
  const KnotContactForces f = knotContactForces(s.task, s.plan);
  EXPECT_NEAR(f.normal(0, 0), weight * std::cos(slope), kRelative * weight);
  EXPECT_NEAR(f.tangential(0, 0), weight * std::sin(slope), kRelative * weight);
}

// One ground for the checker's runs and the forces' frame: taskGround keeps every field of the
// task's ground (fails if it drops the slope, μ, a step or a box), and footForces' components
// are its groundComponents (fails if footForces builds a frame of its own that differs).
TEST(SequenceForces, TheTasksGroundIsTheSimulatorsAndTheForcesFrame) {
  const Model model = loadRobotFile(kSource + "/robots/two_dof_leg.yaml");
  StandingPlan s = standing("two_dof_leg.yaml", {0}, legCrouch(model), 0.2);
  s.task.friction_mu = 0.7;
  s.task.terrain.steps.push_back({"box", 0.3, 0.6, 0.1, 0.5});
  s.task.terrain.keep_out.push_back({"wall", 0.8, 0.0, 0.9, 0.4});
  const sim::Ground ground = taskGround(s.task);
  EXPECT_EQ(ground.slope, 0.2);
  EXPECT_EQ(ground.mu, 0.7);
  ASSERT_EQ(ground.terrain.steps.size(), 1u);
  EXPECT_EQ(ground.terrain.steps[0].mu, 0.5);
  ASSERT_EQ(ground.terrain.keep_out.size(), 1u);
  EXPECT_EQ(ground.terrain.keep_out[0].x1, 0.9);
  const ConstraintSet contacts(model, {0});
  const Acceleration<double> a = knotDynamics(s.task, s.plan)[0];
  ASSERT_TRUE(a.ok);
  ASSERT_EQ(contacts.size(), 2);  // the foot's rows x, z, in that order
  ASSERT_EQ(contacts.rows()[0].axis, BodyAxis::X);
  ASSERT_EQ(contacts.rows()[1].axis, BodyAxis::Z);
  const Vec2<double> world(a.force[0], a.force[1]);
  const Vec2<double> components = ground.groundComponents(world);
  const FootForces f = footForces(s.task, contacts, a);
  EXPECT_EQ(f.tangential[0], components.x());
  EXPECT_EQ(f.normal[0], components.y());
}

TEST(SequenceForces, TwoFeetShareTheWeightAndNoNetTangentialForce) {
  // The biped on both feet: whatever their internal squeeze, the normals sum to m g and the
  // tangential forces cancel.
  const Model model = loadRobotFile(kSource + "/robots/biped.yaml");
  DofVector<double> q = DofVector<double>::Zero(model.dof());
  const double joints[] = {0.3758, 1.9431, 0.8227, 1.9431};  // kBipedHopPhases' seed
  for (int k = 0; k < model.actuatorCount(); ++k)
    q[model.joints[model.actuatedJoints()[k]].index] = joints[k];
  q[model.bodyIndex(BodyAxis::Z)] = 0.22;
  const StandingPlan s = standing("biped.yaml", {0, 1}, q, 0.0);
  const double weight = model.totalMass() * model.gravity;
  const KnotContactForces f = knotContactForces(s.task, s.plan);
  ASSERT_EQ(f.normal.cols(), 2);
  EXPECT_NEAR(f.normal(0, 0) + f.normal(0, 1), weight, kRelative * weight);
  EXPECT_NEAR(f.tangential(0, 0) + f.tangential(0, 1), 0.0, kRelative * weight);
  EXPECT_GT(f.normal(0, 0), 0.0);
  EXPECT_GT(f.normal(0, 1), 0.0);
}

TEST(SequenceForces, TheKnotsTableWritesTheForcesAndReadsThemBack) {
  const Model model = loadRobotFile(kSource + "/robots/two_dof_leg.yaml");
  const StandingPlan s = standing("two_dof_leg.yaml", {0}, legCrouch(model), 0.2);
  const std::filesystem::path dir = test::freshDir("sequence_forces_csv");
  std::ofstream(dir / "sequence_knots.csv", std::ios::binary)
      << files::sequenceKnotsCsv(s.task, s.plan);
  const files::CsvTable csv = files::readSequenceKnotsCsv(dir / "sequence_knots.csv");
  const KnotContactForces f = knotContactForces(s.task, s.plan);
  const std::string foot = model.feet[0].name;
  ASSERT_EQ(csv.rows, 4u);
  EXPECT_EQ(csv.units[csv.names.size() - 2], "N");
  for (std::size_t k = 0; k < csv.rows; ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    // 17 significant digits: the same doubles.
    EXPECT_EQ(csv.column("f_n." + foot, "")[k], f.normal(row, 0));
    EXPECT_EQ(csv.column("f_t." + foot, "")[k], f.tangential(row, 0));
  }
  EXPECT_GT(csv.column("f_n." + foot, "")[0], 9.0);  // the weight, not a column of zeros
}

/// `text` read back as a knots table from a file named edited_knots.csv: its error, if any.
std::string knotsErrorOf(const std::string& text) {
  const std::filesystem::path file = test::freshDir("sequence_forces_bad") / "edited_knots.csv";
  std::ofstream(file, std::ios::binary) << text;
  return test::errorOf([&] { files::readSequenceKnotsCsv(file); });
}

/// `text` with `from` replaced by `to` (the first occurrence; a note if it is not there, so that
/// a changed format fails the test rather than passing on an unedited file).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) return "the test's text '" + from + "' is not in the table";
  return text.replace(at, from.size(), to);
}

/// `text` with the last field of its first data row (line 3: the format, the header, the row)
/// replaced by `value`.
std::string withLastFieldOfFirstRow(const std::string& text, const std::string& value) {
  std::size_t start = 0;
  for (int line = 0; line < 2; ++line) start = text.find('\n', start) + 1;
  const std::size_t end = text.find('\n', start);
  const std::size_t comma = text.rfind(',', end);
  return text.substr(0, comma + 1) + value + text.substr(end);
}

TEST(SequenceForces, TheReaderNamesTheFileAndTheMalformedForceColumn) {
  const Model model = loadRobotFile(kSource + "/robots/two_dof_leg.yaml");
  const StandingPlan s = standing("two_dof_leg.yaml", {0}, legCrouch(model), 0.0);
  const std::string text = files::sequenceKnotsCsv(s.task, s.plan);
  ASSERT_EQ(knotsErrorOf(text), "");
  const std::string foot = model.feet[0].name;
  const std::string fn = "f_n." + foot, ft = "f_t." + foot;
  const std::string header = fn + " [N]," + ft + " [N]";  // the header's last two fields
  struct Case {
    std::string text, column, says;
  };
  const Case cases[] = {
      {replaced(text, header, fn + " [N m]," + ft + " [N]"), fn, "in N"},
      {replaced(text, header, fn + " [N],f_t.other [N]"), fn, "pair"},
      {replaced(text, header, fn + " [N],f_q." + foot + " [N]"), fn, "pair"},
      {replaced(text, header, "f_n. [N]," + ft + " [N]"), "f_n.", "foot's name"},
      {withLastFieldOfFirstRow(text, "inf"), ft, "finite"},
      {withLastFieldOfFirstRow(text, "x"), ft, "number"},
  };
  for (const Case& c : cases) {
    const std::string error = knotsErrorOf(c.text);
    EXPECT_NE(error.find("edited_knots.csv"), std::string::npos) << c.column << ": " << error;
    EXPECT_NE(error.find("column " + c.column), std::string::npos) << c.column << ": " << error;
    EXPECT_NE(error.find(c.says), std::string::npos) << c.column << ": " << error;
  }
  // A table of version 1 (no forces) is another version: refused, naming line 1.
  const std::string error = knotsErrorOf(replaced(text, "version 2", "version 1"));
  EXPECT_NE(error.find("line 1"), std::string::npos) << error;
}

}  // namespace
}  // namespace jumpopt::trajopt
