#include "linear_rows.hpp"

namespace jumpopt::trajopt::detail {

namespace {

/// G w with G constant, row-major in `coefficients`.
class LinearRows final : public TermOf<LinearRows> {
 public:
  LinearRows(TermShape shape, std::vector<double> coefficients)
      : TermOf(std::move(shape)), coefficients_(std::move(coefficients)) {}

  template <class S>
  void compute(Evaluation<S>& /*e*/, const S* /*u*/, S* /*f*/, S* G) const {
    for (std::size_t i = 0; i < coefficients_.size(); ++i) G[i] = S(coefficients_[i]);
  }

 private:
  std::vector<double> coefficients_;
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
  std::vector<double> coefficients(entries_.size() * lin, 0.0);
  for (std::size_t r = 0; r < entries_.size(); ++r)
    for (const auto& [var, weight] : entries_[r]) coefficients[r * lin + column[var]] = weight;
  return std::make_unique<LinearRows>(std::move(shape), std::move(coefficients));
}

}  // namespace jumpopt::trajopt::detail
