#pragma once
// Rows linear in the variables with constant coefficients (internal): the held motor
// polyhedron, the friction cone, the normal force and the take-off force.
#include <map>
#include <memory>
#include <vector>

#include "assembly.hpp"

namespace jumpopt::trajopt::detail {

/// Σ weight · x over the combination's variables, times `factor`.
Combination scaled(Combination c, double factor);
/// The combination a + b (a variable in both keeps two entries, summed where rows are made).
Combination plus(Combination a, const Combination& b);

/// Collects rows, each a combination of variables, into one term over the variables they use.
class LinearRowsBuilder {
 public:
  /// Row `row_index` (from TermAssembly::addRow) is `combination`.
  void add(int row_index, const Combination& combination);
  bool empty() const { return entries_.empty(); }
  /// The term of the rows added (G constant, no nonlinear input).
  std::unique_ptr<Term> finish();

 private:
  std::vector<int> rows_;
  std::vector<std::map<int, double>> entries_;
};

}  // namespace jumpopt::trajopt::detail
