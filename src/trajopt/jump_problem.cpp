// JumpProblem: assembles the NLP from the term families (terms/families.hpp), the variables'
// bounds and the derivative evaluator, and answers NlpProblem's callbacks from caches.
#include "jumpopt/trajopt/jump_problem.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "initial_guess.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"
#include "layout.hpp"
#include "terms/evaluator.hpp"
#include "terms/families.hpp"
#include "variable_bounds.hpp"

namespace jumpopt::trajopt {

struct JumpProblem::Impl {
  JumpTask task;
  ConstraintSet constraints;
  detail::Layout layout;
  detail::TermAssembly assembly;
  detail::VariableBounds bounds;
  std::optional<detail::TermEvaluator> evaluator;
  std::vector<std::string> actuator_names;
  Eigen::VectorXd initial;

  // Caches: values (f, g) and derivatives (Jacobian, gradient, Hessian coefficients) at the
  // last points they were computed for.
  Eigen::VectorXd value_x, g;
  double f = 0.0;
  detail::ValueWorkspace value_workspace;
  Eigen::VectorXd derivative_x, jacobian, gradient;
  std::vector<double> hessian;

  explicit Impl(JumpTask t)
      : task(withInitialDesign(std::move(t))),
        constraints(task.model, task.stance_feet),
        layout(task, constraints),
        assembly(task, constraints, layout) {
    validate();
    for (const detail::TermFamily& family : detail::kTermFamilies) family.add(assembly);
    bounds = detail::variableBounds(task, constraints, layout);
    evaluator.emplace(assembly.terms(), task.model, constraints, detail::freeLinkScalings(task),
                      layout.variables());
    for (int j : task.model.actuatedJoints()) actuator_names.push_back(task.model.joints[j].name);
  }

  /// The task with its model at the initial design (gear ratios, link lengths): the NLP's
  /// reference, from which the free design values scale.
  static JumpTask withInitialDesign(JumpTask t) {
    t.model = initialDesignModel(t);
    return t;
  }
  void validate() const;
  void validateDesign() const;
  void validateStartHeight() const;
  int rowCount() const { return assembly.rows().size(); }

  void ensureValues(const Eigen::VectorXd& x) {
    if (value_x.size() == x.size() && value_x == x) return;
    evaluator->values(x, value_workspace, rowCount(), f, g);
    value_x = x;
  }
  void ensureDerivatives(const Eigen::VectorXd& x) {
    if (derivative_x.size() == x.size() && derivative_x == x) return;
    evaluator->derivatives(x, jacobian, gradient, hessian);
    derivative_x = x;
  }
};

void JumpProblem::Impl::validate() const {
  checkSequence(task);
  if (task.isSequence())
    throw InputError("", "phases",
                     fmt::format("a sequence of {} phases is solved by SequenceProblem, "
                                 "not JumpProblem (issue 21): give one stance",
                                 task.phases.size()));
  if (task.objective.distance != 0.0)
    throw InputError("", "objective.distance",
                     "the distance is a sequence's objective (two or more phases)");
  if (task.knots < 2)
    throw InputError("", "knots", "need at least 2 knots, got " + std::to_string(task.knots));
  if (task.order < 0) throw InputError("", "order", "the polynomial order must be >= 0");
  if (task.stance_feet.empty())
    throw InputError("", "stance_feet", "at least one foot must be in stance");
  if (task.foot_x.size() != task.stance_feet.size())
    throw InputError("", "feet",
                     "one x position per stance foot is needed (" +
                         std::to_string(task.stance_feet.size()) + " feet, " +
                         std::to_string(task.foot_x.size()) + " positions)");
  if (task.objective.body_height != 0.0 && task.model.bodyIndex(BodyAxis::Z) < 0)
    throw InputError("", "objective.body_height", "the body's z is fixed: use com_height");
  if (task.gait.enabled &&
      (task.model.bodyIndex(BodyAxis::X) < 0 || task.model.bodyIndex(BodyAxis::Z) < 0 ||
       task.model.body.coordinates[0].mode != CoordinateMode::Free))
    throw InputError("", "gait", "a gait needs the body's x and z free (no guides)");
  if (task.objective.cost_of_transport != 0.0 && !task.gait.enabled &&
      task.model.bodyIndex(BodyAxis::Z) < 0)
    throw InputError("", "objective.cost_of_transport",
                     "a jump's cost of transport (eq. 29) divides by h_max − z[1]: the body's z "
                     "must be a coordinate");
  if (task.objective.cost_of_transport != 0.0 && !task.gait.enabled &&
      task.energy_model == EnergyModel::MechanicalPaper)
    throw InputError("", "energy_model",
                     "the cost of transport uses the smooth energy (mechanical or electrical)");
  if (task.gait.enabled && task.energy_model == EnergyModel::MechanicalPaper)
    throw InputError("", "energy_model", "gaits use the smooth energy (mechanical or electrical)");
  if (task.goal_height && task.height_metric == HeightMetric::Body &&
      task.model.bodyIndex(BodyAxis::Z) < 0)
    throw InputError("", "goal_height", "the body's z is fixed: measure the height at the CoM");
  validateStartHeight();
  if (task.seed_posture.size() != task.model.dof())
    throw InputError("", "seed_posture",
                     "expected " + std::to_string(task.model.dof()) + " coordinates");
  // Hermite–Simpson needs per-knot d (its midpoint d mirrors them) and defects without the
  // projection slacks (derived for the trapezoid rule): the acceleration-level transcription.
  if (task.scheme == Scheme::HermiteSimpson &&
      task.transcription != Transcription::AccelerationLevel)
    throw InputError(
        "", "scheme",
        "hermite_simpson is implemented for transcription: acceleration only (paper has d as "
        "a polynomial and is over-determined whatever the scheme; projected's slacks project "
        "the trapezoidal defects)");
  validateDesign();
}

void JumpProblem::Impl::validateStartHeight() const {
  // The simulator stops a plan whose body point starts below the ground as a collision, so the
  // NLP must not start there either. Rejected rather than clamped to 0: a bound the solver
  // quietly moves hides a typo, and the user learns which field to fix. The ground is the
  // plane through the origin, where the stance foot stands at the start.
  const int iz = task.model.bodyIndex(BodyAxis::Z);
  if (iz < 0) return;
  const DesignValue& z1 = task.initial_body_height;
  const double lowest = z1.free ? z1.lower : z1.initial;
  if (lowest < 0.0)
    throw InputError("", z1.free ? "initial_body_height.bounds" : "initial_body_height",
                     fmt::format("z[1] = {} m puts the body below the ground (z = 0), where the "
                                 "simulator stops it as a collision: expected {} >= 0",
                                 lowest, z1.free ? "a lower bound" : "a height"));
}

void JumpProblem::Impl::validateDesign() const {
  const Model& model = task.model;
  if (!task.gear_ratio.empty() && static_cast<int>(task.gear_ratio.size()) != model.actuatorCount())
    throw InputError("", "gear_ratio",
                     "expected one gear ratio per actuator (" +
                         std::to_string(model.actuatorCount()) + "), got " +
                         std::to_string(task.gear_ratio.size()));
  for (std::size_t a = 0; a < task.gear_ratio.size(); ++a) {
    const DesignValue& g = task.gear_ratio[a];
    const std::string field = "gear_ratio." + model.joints[model.actuatedJoints()[a]].name;
    if (g.free && !(g.lower > 0.0 && std::isfinite(g.upper)))
      throw InputError(
          "", field,
          "a free gear ratio needs bounds [lower, upper] with 0 < lower (the motor rows "
          "divide by it, and the per-knot torque bounds use the upper one)");
  }
  for (const auto& l : task.link_lengths) {
    (void)detail::linkScaling(model, l.link, "link_lengths." + l.link);
    if (l.length.free && !(l.length.lower > 0.0))
      throw InputError("", "link_lengths." + l.link,
                       "a free link length needs bounds with 0 < lower");
  }
}

// --- JumpProblem -----------------------------------------------------------------------------

JumpProblem::JumpProblem(JumpTask task) : impl_(std::make_unique<Impl>(std::move(task))) {
  impl_->initial = defaultInitialGuess();
}

JumpProblem::~JumpProblem() = default;
JumpProblem::JumpProblem(JumpProblem&&) noexcept = default;

const JumpTask& JumpProblem::task() const { return impl_->task; }

Eigen::VectorXd JumpProblem::defaultInitialGuess() const {
  return detail::defaultInitialGuess(impl_->task, impl_->constraints, impl_->layout);
}

Eigen::VectorXd JumpProblem::initialGuessFrom(const JumpTrajectory& previous) const {
  return detail::guessFromTrajectory(impl_->task, impl_->constraints, impl_->layout, previous);
}

void JumpProblem::setInitialPoint(Eigen::VectorXd x) {
  if (x.size() != impl_->layout.variables())
    throw std::invalid_argument("JumpProblem::setInitialPoint: wrong size");
  impl_->initial = std::move(x);
}

JumpTrajectory JumpProblem::trajectory(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != impl_->layout.variables())
    throw std::invalid_argument("JumpProblem::trajectory: x has size " + std::to_string(x.size()) +
                                ", expected " + std::to_string(impl_->layout.variables()));
  return detail::extractTrajectory(impl_->task, impl_->constraints, impl_->layout, x);
}

TranscriptionCounts JumpProblem::counts() const {
  TranscriptionCounts c;
  c.variables = impl_->layout.variables();
  for (int i = 0; i < c.variables; ++i)
    if (impl_->bounds.lower[i] == impl_->bounds.upper[i]) ++c.fixed_variables;
  const detail::RowTable& rows = impl_->assembly.rows();
  for (int r = 0; r < rows.size(); ++r)
    (rows.lower[r] == rows.upper[r] ? c.equalities : c.inequalities) += 1;
  return c;
}

std::string JumpProblem::variableName(int i) const {
  const Impl& p = *impl_;
  return p.layout.name(i, p.assembly.coordinateNames(), p.actuator_names, p.assembly.rowLabels());
}
std::string JumpProblem::constraintName(int r) const { return impl_->assembly.rows().names.at(r); }

int JumpProblem::DoNumVariables() const { return impl_->layout.variables(); }
int JumpProblem::DoNumConstraints() const { return impl_->rowCount(); }

void JumpProblem::DoVariableBounds(Ref lower, Ref upper) const {
  lower = impl_->bounds.lower;
  upper = impl_->bounds.upper;
}

void JumpProblem::DoConstraintBounds(Ref lower, Ref upper) const {
  const detail::RowTable& rows = impl_->assembly.rows();
  for (int r = 0; r < rows.size(); ++r) {
    lower[r] = rows.lower[r];
    upper[r] = rows.upper[r];
  }
}

void JumpProblem::DoInitialPoint(Ref x) const { x = impl_->initial; }

double JumpProblem::DoObjective(const ConstRef& x) {
  impl_->ensureValues(x);
  return impl_->f;
}

void JumpProblem::DoObjectiveGradient(const ConstRef& x, Ref gradient) {
  impl_->ensureDerivatives(x);
  gradient = impl_->gradient;
}

void JumpProblem::DoConstraints(const ConstRef& x, Ref g) {
  impl_->ensureValues(x);
  g = impl_->g;
}

SparsityPattern JumpProblem::DoJacobianSparsity() const {
  return impl_->evaluator->jacobianPattern();
}

void JumpProblem::DoJacobianValues(const ConstRef& x, Ref values) {
  impl_->ensureDerivatives(x);
  values = impl_->jacobian;
}

SparsityPattern JumpProblem::DoHessianSparsity() const {
  return impl_->evaluator->hessianPattern();
}

void JumpProblem::DoHessianValues(const ConstRef& x, double sigma_f, const ConstRef& lambda,
                                  Ref values) {
  impl_->ensureDerivatives(x);
  impl_->evaluator->hessianValues(impl_->hessian, sigma_f, lambda, values);
}

}  // namespace jumpopt::trajopt
