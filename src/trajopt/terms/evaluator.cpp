// The jets of the terms: the only file that evaluates them in SmallJet and LargeJet outside the
// families' own files.
#include "evaluator.hpp"

#include <algorithm>
#include <map>
#include <random>
#include <string>

#include "jumpopt/input_error.hpp"

namespace jumpopt::trajopt::detail {

/// Derivatives through one jet type (chosen by the largest number of directions of a term).
class DerivativeEngine {
 public:
  virtual ~DerivativeEngine() = default;
  /// Each term's structurally nonzero Jacobian and Hessian entries, found by evaluating at two
  /// points (slots not yet assigned).
  virtual void analyze(const TermList& terms, const Eigen::VectorXd& x1, const Eigen::VectorXd& x2,
                       std::vector<TermEntries>& entries) const = 0;
  /// Jacobian values, objective gradient and the Hessian coefficients of every term at x.
  virtual void evaluate(const TermList& terms, const std::vector<TermEntries>& entries,
                        const Eigen::VectorXd& x, Eigen::VectorXd& jacobian,
                        Eigen::VectorXd& gradient, std::vector<double>& hessian) const = 0;
};

namespace {

/// One term's jets at a point: its inputs, the rows f + G w, and G.
template <class J>
struct TermJets {
  std::vector<J> inputs, rows, g;
};

template <class J>
void evaluateJets(Evaluation<J>& e, const Term& term, const Eigen::VectorXd& x, TermJets<J>& out) {
  const TermShape& shape = term.shape();
  const int k = term.nonlinearCount();
  const int lin = term.linearCount();
  const int rows = term.rowCount();
  out.inputs.resize(k);
  for (int i = 0; i < k; ++i) out.inputs[i] = J::variable(x[shape.nonlinear[i]], i, k);
  out.rows.assign(rows, J(0.0));
  out.g.assign(static_cast<std::size_t>(rows) * lin, J(0.0));
  term.evaluate(e, out.inputs.data(), out.rows.data(), out.g.data());
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j < lin; ++j) {
      const J& coefficient = out.g[r * lin + j];
      if (coefficient.size() == 0 && coefficient.value() == 0.0) continue;
      out.rows[r] += coefficient * x[shape.linear[j]];
    }
}

/// A term without nonlinear inputs (the linear rows) evaluated in double: its f and G do not
/// depend on x, its Jacobian is G and its Hessian zero. Its G in jets took rows x linear inputs
/// LargeJets of 2.6 kB each, though each row reads a few of them: the sequence's one term of
/// linear rows (both counts growing with the knots) made most of the quadruped's 5.1 GB at 48
/// knots (bench/README.md, "The sequence NLP's memory").
struct ConstantTerm {
  std::vector<double> rows, g;
};

void evaluateConstant(Evaluation<double>& e, const Term& term, ConstantTerm& out) {
  out.rows.assign(term.rowCount(), 0.0);
  out.g.assign(static_cast<std::size_t>(term.rowCount()) * term.linearCount(), 0.0);
  term.evaluate(e, nullptr, out.rows.data(), out.g.data());
}

/// A constant term's Jacobian entry: G's coefficient of a linear input (it has no other input).
double entryValue(const Term& term, const ConstantTerm& c, const JacobianEntry& e) {
  return c.g[e.local_row * term.linearCount() + e.input];
}
/// It has no second derivatives (and no Hessian entry asks: it has no nonlinear direction).
double entryValue(const Term& /*term*/, const ConstantTerm& /*c*/, const HessianEntry& /*e*/) {
  return 0.0;
}

/// A Jacobian entry from the term's jets: ∂row/∂u, or G's coefficient of a linear input.
template <class J>
double entryValue(const Term& term, const TermJets<J>& jets, const JacobianEntry& e) {
  const int k = term.nonlinearCount();
  if (e.input < k) return jets.rows[e.local_row].gradient(e.input);
  return jets.g[e.local_row * term.linearCount() + (e.input - k)].value();
}

/// A Hessian coefficient from the term's jets: ∂²row/∂u_a∂u_b, or ∂G/∂u_a of a linear input.
template <class J>
double entryValue(const Term& term, const TermJets<J>& jets, const HessianEntry& e) {
  if (!e.cross) return jets.rows[e.local_row].hessian(e.a, e.b);
  return e.factor * jets.g[e.local_row * term.linearCount() + e.b].gradient(e.a);
}

template <class J>
class JetEngine final : public DerivativeEngine {
 public:
  JetEngine(const Model& model, const ConstraintSet& constraints,
            std::vector<LinkScaling> free_links)
      : plain_model_(model),
        model_(model.cast<J>()),
        constraints_(constraints),
        free_links_(std::move(free_links)) {}

  void analyze(const TermList& terms, const Eigen::VectorXd& x1, const Eigen::VectorXd& x2,
               std::vector<TermEntries>& entries) const override {
    Evaluation<J> e(model_, constraints_, free_links_);
    Evaluation<double> d(plain_model_, constraints_, free_links_);
    TermJets<J> a, b;
    ConstantTerm constant;
    entries.assign(terms.size(), {});
    for (std::size_t t = 0; t < terms.size(); ++t) {
      const Term& term = *terms[t];
      if (term.nonlinearCount() == 0) {  // G is the same at both points
        evaluateConstant(d, term, constant);
        findEntries(term, constant, constant, entries[t]);
        keepConstantValues(term, constant, entries[t]);
        continue;
      }
      evaluateJets(e, term, x1, a);
      evaluateJets(e, term, x2, b);
      findEntries(term, a, b, entries[t]);
    }
  }

  void evaluate(const TermList& terms, const std::vector<TermEntries>& entries,
                const Eigen::VectorXd& x, Eigen::VectorXd& jacobian, Eigen::VectorXd& gradient,
                std::vector<double>& hessian) const override {
    jacobian.setZero();
    gradient.setZero();
    Evaluation<J> e(model_, constraints_, free_links_);
    // Kept between calls: a term's G holds rows x linear-inputs jets, and allocating it afresh
    // each call spent most of an iteration in the kernel's page faults (bench/README.md,
    // "Sequences on terrain"; most of it was the linear rows' G, now constant_jacobian).
    thread_local TermJets<J> jets;
    for (std::size_t t = 0; t < terms.size(); ++t) {
      const Term& term = *terms[t];
      const TermEntries& out = entries[t];
      if (out.constant) {
        addConstantJacobian(term, out, jacobian, gradient);
        continue;
      }
      evaluateJets(e, term, x, jets);
      addJacobian(term, jets, out, jacobian, gradient);
      for (std::size_t i = 0; i < out.hessian.size(); ++i)
        hessian[out.hessian_offset + i] = entryValue(term, jets, out.hessian[i]);
    }
  }

 private:
  /// The term's structurally nonzero entries: those nonzero at either point, a or b.
  template <class Values>
  static void findEntries(const Term& term, const Values& a, const Values& b, TermEntries& out) {
    const auto nonzero = [&](const auto& entry) {
      return entryValue(term, a, entry) != 0.0 || entryValue(term, b, entry) != 0.0;
    };
    const int k = term.nonlinearCount();
    const int lin = term.linearCount();
    for (int r = 0; r < term.rowCount(); ++r) {
      for (int input = 0; input < k + lin; ++input)
        if (const JacobianEntry entry{-1, r, input}; nonzero(entry)) out.jacobian.push_back(entry);
      for (int i = 0; i < k; ++i) {
        for (int j = 0; j <= i; ++j)
          if (const HessianEntry entry{-1, r, i, j, false, 1.0}; nonzero(entry))
            out.hessian.push_back(entry);
        for (int j = 0; j < lin; ++j)
          if (const HessianEntry entry{-1, r, i, j, true, 1.0}; nonzero(entry))
            out.hessian.push_back(entry);
      }
    }
  }

  /// The term's Jacobian values added to the constraints' Jacobian or the objective's gradient.
  static void addJacobian(const Term& term, const TermJets<J>& jets, const TermEntries& out,
                          Eigen::VectorXd& jacobian, Eigen::VectorXd& gradient) {
    for (const JacobianEntry& entry : out.jacobian)
      addEntry(term, entry, entryValue(term, jets, entry), jacobian, gradient);
  }
  static void addConstantJacobian(const Term& term, const TermEntries& out,
                                  Eigen::VectorXd& jacobian, Eigen::VectorXd& gradient) {
    for (std::size_t i = 0; i < out.jacobian.size(); ++i)
      addEntry(term, out.jacobian[i], out.constant_jacobian[i], jacobian, gradient);
  }
  static void addEntry(const Term& term, const JacobianEntry& entry, double value,
                       Eigen::VectorXd& jacobian, Eigen::VectorXd& gradient) {
    if (term.shape().rows[entry.local_row] == kObjectiveRow)
      gradient[entry.slot] += value;
    else
      jacobian[entry.slot] += value;
  }

  /// A constant term's f and its Jacobian entries' values, kept so that no call evaluates it
  /// again (its G is dense: rows x linear inputs, a few of them nonzero in each row).
  static void keepConstantValues(const Term& term, const ConstantTerm& c, TermEntries& out) {
    out.constant = true;
    out.constant_rows = c.rows;
    for (const JacobianEntry& entry : out.jacobian)
      out.constant_jacobian.push_back(entryValue(term, c, entry));
  }

  const Model& plain_model_;  ///< the terms without nonlinear inputs are evaluated in double
  const ModelTpl<J> model_;
  const ConstraintSet& constraints_;
  const std::vector<LinkScaling> free_links_;
};

std::unique_ptr<DerivativeEngine> engineFor(const TermList& terms, const Model& model,
                                            const ConstraintSet& constraints,
                                            const std::vector<LinkScaling>& free_links) {
  int directions = 0;
  for (const auto& term : terms) directions = std::max(directions, term->nonlinearCount());
  if (directions <= SmallJet::kCapacity)
    return std::make_unique<JetEngine<SmallJet>>(model, constraints, free_links);
  if (directions <= LargeJet::kCapacity)
    return std::make_unique<JetEngine<LargeJet>>(model, constraints, free_links);
  throw InputError("", "",
                   "a knot of this robot has " + std::to_string(directions) +
                       " derivative directions (2 n, plus the free link lengths); at most " +
                       std::to_string(LargeJet::kCapacity) + " are supported");
}

}  // namespace

TermEvaluator::TermEvaluator(const TermList& terms, const Model& model,
                             const ConstraintSet& constraints, std::vector<LinkScaling> free_links,
                             int variables)
    : terms_(&terms),
      model_(&model),
      constraints_(&constraints),
      free_links_(std::move(free_links)) {
  engine_ = engineFor(terms, model, constraints, free_links_);
  // Two generic points: structural zeros are exact zeros of the jet arithmetic at both, any
  // other entry is nonzero at a random point with probability one. The second point is small,
  // so that saturating functions (the tanh of the smoothed guide friction, flat to the last bit
  // at speeds of 1 m/s) still show their derivatives.
  std::mt19937 random(12345);
  std::uniform_real_distribution<double> uniform(0.3, 1.3);
  Eigen::VectorXd x1(variables), x2(variables);
  for (int i = 0; i < variables; ++i) {
    x1[i] = uniform(random);
    x2[i] = 1e-4 * uniform(random);
  }
  engine_->analyze(terms, x1, x2, entries_);
  assignSlots();
}

TermEvaluator::~TermEvaluator() = default;
TermEvaluator::TermEvaluator(TermEvaluator&&) noexcept = default;

/// Numbers the distinct (row, variable) pairs of the Jacobian and (variable, variable) pairs of
/// the Hessian's lower triangle in the order the terms first meet them.
void TermEvaluator::assignSlots() {
  std::map<std::pair<int, int>, int> jacobian_slot, hessian_slots;
  for (std::size_t t = 0; t < terms_->size(); ++t) {
    const TermShape& shape = (*terms_)[t]->shape();
    TermEntries& entries = entries_[t];
    const int k = static_cast<int>(shape.nonlinear.size());
    const auto variable = [&](int input) {
      return input < k ? shape.nonlinear[input] : shape.linear[input - k];
    };
    for (JacobianEntry& e : entries.jacobian) {
      const int row = shape.rows[e.local_row];
      const int col = variable(e.input);
      if (row == kObjectiveRow) {
        e.slot = col;
        continue;
      }
      auto [it, inserted] =
          jacobian_slot.emplace(std::make_pair(row, col), jacobian_pattern_.size());
      if (inserted) jacobian_pattern_.add(row, col);
      e.slot = it->second;
    }
    entries.hessian_offset = static_cast<int>(hessian_slot_.size());
    for (HessianEntry& e : entries.hessian) {
      const int va = shape.nonlinear[e.a];
      const int vb = e.cross ? shape.linear[e.b] : shape.nonlinear[e.b];
      if (e.cross && va == vb) e.factor = 2.0;
      const auto key = std::make_pair(std::max(va, vb), std::min(va, vb));
      auto [it, inserted] = hessian_slots.emplace(key, hessian_pattern_.size());
      if (inserted) hessian_pattern_.add(key.first, key.second);
      e.slot = it->second;
      hessian_slot_.push_back(e.slot);
      hessian_row_.push_back(shape.rows[e.local_row]);
    }
  }
}

void TermEvaluator::values(const Eigen::VectorXd& x, ValueWorkspace& workspace, int rows, double& f,
                           Eigen::VectorXd& g) const {
  g.setZero(rows);
  f = 0.0;
  Evaluation<double> e(*model_, *constraints_, free_links_);
  for (std::size_t t = 0; t < terms_->size(); ++t) {
    const auto& term = (*terms_)[t];
    if (entries_[t].constant) {
      addConstantValues(*term, entries_[t], x, workspace, f, g);
      continue;
    }
    const TermShape& shape = term->shape();
    const int k = term->nonlinearCount();
    const int lin = term->linearCount();
    const int nrows = term->rowCount();
    workspace.inputs.resize(k);
    for (int i = 0; i < k; ++i) workspace.inputs[i] = x[shape.nonlinear[i]];
    workspace.rows.assign(nrows, 0.0);
    workspace.coefficients.assign(static_cast<std::size_t>(nrows) * lin, 0.0);
    term->evaluate(e, workspace.inputs.data(), workspace.rows.data(),
                   workspace.coefficients.data());
    for (int r = 0; r < nrows; ++r) {
      double value = workspace.rows[r];
      for (int j = 0; j < lin; ++j)
        value += workspace.coefficients[r * lin + j] * x[shape.linear[j]];
      if (shape.rows[r] == kObjectiveRow)
        f += value;
      else
        g[shape.rows[r]] += value;
    }
  }
}

/// f + G w of a constant term from its kept values, each row summed in the order of the full
/// evaluation (its G's columns in turn, the zeros left out).
void TermEvaluator::addConstantValues(const Term& term, const TermEntries& entries,
                                      const Eigen::VectorXd& x, ValueWorkspace& workspace,
                                      double& f, Eigen::VectorXd& g) {
  const TermShape& shape = term.shape();
  workspace.rows.assign(entries.constant_rows.begin(), entries.constant_rows.end());
  for (std::size_t i = 0; i < entries.jacobian.size(); ++i) {
    const JacobianEntry& entry = entries.jacobian[i];
    workspace.rows[entry.local_row] += entries.constant_jacobian[i] * x[shape.linear[entry.input]];
  }
  for (int r = 0; r < term.rowCount(); ++r) {
    if (shape.rows[r] == kObjectiveRow)
      f += workspace.rows[r];
    else
      g[shape.rows[r]] += workspace.rows[r];
  }
}

void TermEvaluator::derivatives(const Eigen::VectorXd& x, Eigen::VectorXd& jacobian,
                                Eigen::VectorXd& gradient, std::vector<double>& hessian) const {
  jacobian.resize(jacobian_pattern_.size());
  gradient.resize(x.size());
  hessian.resize(hessian_slot_.size());
  engine_->evaluate(*terms_, entries_, x, jacobian, gradient, hessian);
}

void TermEvaluator::hessianValues(const std::vector<double>& coefficients, double sigma_f,
                                  const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                  Eigen::Ref<Eigen::VectorXd> values) const {
  values.setZero();
  for (std::size_t i = 0; i < hessian_slot_.size(); ++i) {
    const int row = hessian_row_[i];
    const double weight = row == kObjectiveRow ? sigma_f : lambda[row];
    values[hessian_slot_[i]] += weight * coefficients[i];
  }
}

}  // namespace jumpopt::trajopt::detail
