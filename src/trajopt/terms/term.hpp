#pragma once
// One term of a JumpProblem (internal): the interface every term family implements.
//
// A term fills some rows with f(u) + G(u) w: u are its nonlinear variables (the jet directions of
// its derivatives), w its linear ones, whose coefficients G may depend on u. Its rows and
// variables (its sparsity) are declared once, when the family makes it; evaluating it reads
// nothing but its inputs and an Evaluation, so one term can be evaluated by several threads.
#include <cassert>
#include <optional>
#include <utility>
#include <vector>

#include "../design.hpp"
#include "jumpopt/autodiff/jet.hpp"
#include "jumpopt/autodiff/jet_dynamics.hpp"  // the dynamics in jets: compiled once, elsewhere
#include "jumpopt/model/dynamics.hpp"

namespace jumpopt::trajopt::detail {

/// The row index that means "the objective".
inline constexpr int kObjectiveRow = -1;

/// The rows a term fills and the variables it reads, fixed when the term is made.
struct TermShape {
  std::vector<int> rows;       ///< global row per local row (kObjectiveRow: the objective)
  std::vector<int> nonlinear;  ///< u: the variable of each jet direction
  std::vector<int> linear;     ///< w: the variable of each column of G
};

/// What a term reads besides its inputs, in the scalar S of one evaluation: the model at the
/// reference design, the contact constraints, and with free link lengths the designed model.
/// Each evaluation has its own (the designed model is its scratch), so nothing shared changes.
template <class S>
class Evaluation {
 public:
  Evaluation(const ModelTpl<S>& model, const ConstraintSet& constraints,
             const std::vector<LinkScaling>& free_links)
      : model_(model), constraints_(constraints), free_links_(free_links) {}

  const ModelTpl<S>& model() const { return model_; }
  const ConstraintSet& constraints() const { return constraints_; }

  /// The model with the free links at `lengths` (one per free link, in the order of their
  /// variables; jets of the calling term's directions): its scaled links' fields are rewritten
  /// on each call. `length_offset` < 0 (a task without free links): the model itself.
  const ModelTpl<S>& designedModel(int length_offset, const S* u) {
    if (length_offset < 0) return model_;
    if (!designed_) designed_.emplace(model_);
    for (std::size_t i = 0; i < free_links_.size(); ++i)
      scaleLink(*designed_, free_links_[i], u[length_offset + i]);
    return *designed_;
  }

 private:
  const ModelTpl<S>& model_;
  const ConstraintSet& constraints_;
  const std::vector<LinkScaling>& free_links_;
  std::optional<ModelTpl<S>> designed_;  ///< made at the first designed model asked for
};

/// A term of the NLP: rows = f(u) + G(u) w. Families derive from TermOf, not from this.
class Term {
 public:
  explicit Term(TermShape shape) : shape_(std::move(shape)) {}
  virtual ~Term() = default;
  Term(const Term&) = delete;
  Term& operator=(const Term&) = delete;

  const TermShape& shape() const { return shape_; }
  int rowCount() const { return static_cast<int>(shape_.rows.size()); }
  int linearCount() const { return static_cast<int>(shape_.linear.size()); }
  int nonlinearCount() const { return static_cast<int>(shape_.nonlinear.size()); }

  /// f (one per row) and G (rows x linear, row-major) at the inputs u (one per nonlinear
  /// variable). Both arrive zeroed; entries a term does not write stay structural zeros.
  virtual void evaluate(Evaluation<double>& e, const double* u, double* f, double* G) const = 0;
  virtual void evaluate(Evaluation<SmallJet>& e, const SmallJet* u, SmallJet* f,
                        SmallJet* G) const = 0;
  virtual void evaluate(Evaluation<LargeJet>& e, const LargeJet* u, LargeJet* f,
                        LargeJet* G) const = 0;

 private:
  TermShape shape_;
};

/// The three evaluations of a family's term from its one template
/// `template <class S> void compute(Evaluation<S>&, const S* u, S* f, S* G) const`. They are
/// instantiated in the family's own file, the only one that names the family's class.
template <class Family>
class TermOf : public Term {
 public:
  using Term::Term;
  void evaluate(Evaluation<double>& e, const double* u, double* f, double* G) const final {
    self().compute(e, u, f, G);
  }
  void evaluate(Evaluation<SmallJet>& e, const SmallJet* u, SmallJet* f, SmallJet* G) const final {
    self().compute(e, u, f, G);
  }
  void evaluate(Evaluation<LargeJet>& e, const LargeJet* u, LargeJet* f, LargeJet* G) const final {
    self().compute(e, u, f, G);
  }

 private:
  const Family& self() const { return static_cast<const Family&>(*this); }
};

/// values[offset], ..., values[offset + size - 1] as a vector.
template <class S>
DofVector<S> segment(const S* values, int offset, int size) {
  DofVector<S> out(size);
  for (int i = 0; i < size; ++i) out[i] = values[offset + i];
  return out;
}

/// The stance duration T of a term: its nonlinear input `input`, or held at `held` (input < 0).
struct DurationInput {
  int input = -1;
  double held = 0.1;
  template <class S>
  S at(const S* u) const {
    return input >= 0 ? u[input] : S(held);
  }
};

}  // namespace jumpopt::trajopt::detail
