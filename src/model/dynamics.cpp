#include "jumpopt/model/dynamics_impl.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jumpopt {

JUMPOPT_DYNAMICS_INSTANTIATIONS(, double)
JUMPOPT_DYNAMICS_INSTANTIATIONS(, ADScalar)

std::string ConstraintRow::label(const Model& model) const {
  const std::string axis_name = kBodyAxisNames[static_cast<int>(axis)];
  switch (kind) {
    case Kind::BodyGuide:
      return model.body.name + "." + axis_name;
    case Kind::FootRail:
      return model.feet[foot].name + ".rail." + axis_name;
    case Kind::FootContact:
      break;
  }
  return model.feet[foot].name + "." + axis_name;
}

ConstraintSet::ConstraintSet(const Model& model, const std::vector<int>& stance_feet,
                             const std::vector<ConstraintRow>& extra_rows)
    : stance_feet_(stance_feet) {
  const int foot_count = static_cast<int>(model.feet.size());
  for (std::size_t k = 0; k < stance_feet.size(); ++k) {
    const int foot = stance_feet[k];
    if (foot < 0 || foot >= foot_count)
      throw std::invalid_argument("stance foot index " + std::to_string(foot) + " does not exist");
    if (std::count(stance_feet.begin(), stance_feet.end(), foot) > 1)
      throw std::invalid_argument("foot '" + model.feet[foot].name + "' is listed twice in stance");
    rows_.push_back({ConstraintRow::Kind::FootContact, foot, BodyAxis::X});
    rows_.push_back({ConstraintRow::Kind::FootContact, foot, BodyAxis::Z});
  }
  for (int a = 0; a < 3; ++a)
    if (model.body.coordinates[a].mode == CoordinateMode::Guided)
      rows_.push_back({ConstraintRow::Kind::BodyGuide, -1, static_cast<BodyAxis>(a)});
  for (int foot = 0; foot < foot_count; ++foot)
    if (model.feet[foot].rail && !inStance(foot))
      rows_.push_back({ConstraintRow::Kind::FootRail, foot, model.feet[foot].rail->held});
  rows_.insert(rows_.end(), extra_rows.begin(), extra_rows.end());
  if (size() > kMaxConstraints)
    throw std::invalid_argument("the constraint set has " + std::to_string(size()) +
                                " rows; at most " + std::to_string(kMaxConstraints) +
                                " are supported");
}

ConstraintSet ConstraintSet::forFeet(const Model& model, const std::vector<std::string>& names) {
  std::vector<int> feet;
  for (const std::string& name : names) {
    const int foot = model.findFoot(name);
    if (foot < 0) throw std::invalid_argument("the robot has no foot named '" + name + "'");
    feet.push_back(foot);
  }
  return ConstraintSet(model, feet);
}

ConstraintSet ConstraintSet::allFeet(const Model& model) {
  std::vector<int> feet(model.feet.size());
  for (std::size_t f = 0; f < feet.size(); ++f) feet[f] = static_cast<int>(f);
  return ConstraintSet(model, feet);
}

bool ConstraintSet::holds(ConstraintRow::Kind kind, int foot, BodyAxis axis) const {
  return std::any_of(rows_.begin(), rows_.end(), [&](const ConstraintRow& row) {
    return row.kind == kind && row.axis == axis &&
           (kind == ConstraintRow::Kind::BodyGuide || row.foot == foot);
  });
}

bool ConstraintSet::inStance(int foot) const {
  return std::find(stance_feet_.begin(), stance_feet_.end(), foot) != stance_feet_.end();
}

Eigen::MatrixXd actuationMatrix(const Model& model) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(model.dof(), model.actuatorCount());
  for (int k = 0; k < model.actuatorCount(); ++k)
    b(model.joints[model.actuatedJoints()[k]].index, k) = 1.0;
  return b;
}

namespace {

/// The description field responsible for a coordinate, for error messages.
std::string coordinateField(const Model& model, int index) {
  for (int a = 0; a < 3; ++a)
    if (model.body.coordinates[a].index == index)
      return std::string("body.coordinates.") + kBodyAxisNames[a];
  for (std::size_t j = 0; j < model.joints.size(); ++j)
    if (model.joints[j].index == index) return "joint '" + model.joints[j].name + "'";
  return "coordinate " + std::to_string(index);
}

}  // namespace

void checkMassMatrix(const Model& model) {
  const DofVector<double> zero = DofVector<double>::Zero(model.dof());
  const DofMatrix<double> mass = massMatrix(model, forwardKinematics(model, zero, zero));
  // A coordinate that moves nothing has a zero row and column; relative to the largest diagonal
  // entry, 1e-12 is far below any physical ratio (a 1 g point 1 mm from a joint next to a 100 kg
  // body still gives 1e-8) and far above rounding (1e-16).
  const double scale = mass.diagonal().cwiseAbs().maxCoeff();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen{Eigen::MatrixXd(mass)};
  if (scale > 0.0 && eigen.eigenvalues()[0] > 1e-12 * scale) return;
  // The coordinate that the null direction moves most is the one without inertia.
  int weakest = 0;
  eigen.eigenvectors().col(0).cwiseAbs().maxCoeff(&weakest);
  throw InputError("", coordinateField(model, weakest),
                   "the mass matrix is singular: this coordinate moves no mass and no inertia "
                   "(expected mass away from the joint axis, or a positive inertia, on what it "
                   "moves)");
}

}  // namespace jumpopt
