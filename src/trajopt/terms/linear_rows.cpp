#include "linear_rows.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// One coefficient of G: its place in G (row-major) and its weight.
struct Coefficient {
  std::size_t index;
  double weight;
};

/// G w with G constant, its coefficients listed: each row reads a few of the term's linear
/// inputs, and G whole (rows x inputs, both growing with the knots) took 25.5 MB of the
/// quadruped's 84-knot NLP (bench/README.md, "The sequence NLP's memory"). G arrives zeroed.
class LinearRows final : public TermOf<LinearRows> {
 public:
  LinearRows(TermShape shape, std::vector<Coefficient> coefficients)
      : TermOf(std::move(shape)), coefficients_(std::move(coefficients)) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* /*u*/, S* /*f*/, S* G) const {
    for (const Coefficient& c : coefficients_) G[c.index] = S(c.weight);
  }

 private:
  std::vector<Coefficient> coefficients_;
};

}  // namespace

Combination scaled(Combination c, double factor) {
  for (auto& entry : c) entry.second *= factor;
  return c;
}

Combination plus(Combination a, const Combination& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

void LinearRowsBuilder::add(int row_index, const Combination& combination) {
  rows_.push_back(row_index);
  entries_.emplace_back();
  for (const auto& [var, weight] : combination) entries_.back()[var] += weight;
}

std::unique_ptr<Term> LinearRowsBuilder::finish() {
  TermShape shape;
  shape.rows = rows_;
  std::map<int, int> column;
  for (const auto& row : entries_)
    for (const auto& [var, weight] : row)
      if (column.emplace(var, static_cast<int>(shape.linear.size())).second)
        shape.linear.push_back(var);
  const std::size_t lin = shape.linear.size();
  std::vector<Coefficient> coefficients;
  for (std::size_t r = 0; r < entries_.size(); ++r)
    for (const auto& [var, weight] : entries_[r])
      coefficients.push_back({r * lin + column[var], weight});
  return std::make_unique<LinearRows>(std::move(shape), std::move(coefficients));
}

}  // namespace jumpopt::trajopt::detail
