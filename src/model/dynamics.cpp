#include "jumpopt/model/dynamics_impl.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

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
  const Eigen::MatrixXd mass = massMatrix(model, forwardKinematics(model, zero, zero));
  const Eigen::VectorXd diagonal = mass.diagonal();
  int largest = 0;
  const double scale = diagonal.maxCoeff(&largest);
  // A diagonal entry is a sum of non-negative terms (m |r|² + I over what the coordinate
  // moves), so it is zero only when every term is: rounding cannot make a moved mass vanish.
  // 1e-30 of the largest entry is below any robot (a 1 mg point 1 µm from its joint next to a
  // 1000 kg body is 1e-21) and above the rounding of a position meant to be on the axis.
  constexpr double kNothing = 1e-30;
  // Entries further apart than 1e-12 leave the small coordinate's acceleration to the last few
  // digits of a double (the old test's threshold, now on the entries themselves).
  constexpr double kTooFarApart = 1e-12;
  for (int i = 0; i < model.dof(); ++i) {
    if (!(diagonal[i] > kNothing * scale))
      throw InputError("", coordinateField(model, i),
                       "the mass matrix is singular: this coordinate moves no mass and no inertia "
                       "(expected mass away from the joint axis, or a positive inertia, on what "
                       "it moves)");
  }
  int smallest = 0;
  if (diagonal.minCoeff(&smallest) < kTooFarApart * scale)
    throw InputError(
        "", coordinateField(model, smallest),
        fmt::format("the masses are too far apart for double precision: what this coordinate "
                    "moves has a mass-matrix entry of {:.3g}, {:.1e} times the {:.3g} of {}; "
                    "expected at least {:g} of it (is a mass or an inertia in the wrong unit?)",
                    diagonal[smallest], diagonal[smallest] / scale, scale,
                    coordinateField(model, largest), kTooFarApart));
  // Scaled to a unit diagonal, the matrix is singular only when coordinates move the same
  // masses the same way, whatever the masses' sizes.
  const Eigen::VectorXd inverse_root = diagonal.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd scaled = inverse_root.asDiagonal() * mass * inverse_root.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scaled);
  if (eigen.eigenvalues()[0] > kTooFarApart) return;
  // The coordinate that the null direction moves most is the redundant one.
  int weakest = 0;
  eigen.eigenvectors().col(0).cwiseAbs().maxCoeff(&weakest);
  throw InputError("", coordinateField(model, weakest),
                   "the mass matrix is singular: this coordinate moves the same masses, the same "
                   "way, as a combination of the other coordinates (expected each coordinate to "
                   "move some mass or inertia of its own)");
}

}  // namespace jumpopt
