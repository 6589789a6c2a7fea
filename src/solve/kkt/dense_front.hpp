#pragma once
/// @file
/// The dense front of the knot solver's elimination (block_ldlt.hpp): a symmetric matrix over
/// some of the elimination's positions, candidates first, and the pivoting that eliminates what it
/// can of its candidates.
///
/// The front's variables split in two: the candidates [0, p), which may be pivots, and the rest
/// [p, m) (the next block and the border), which only receive the update. Pivots are sought in a
/// window of the candidates whose columns are kept up to date, pivot by pivot (rank-1 and rank-2
/// updates over the window's columns only); the other candidates' columns receive the window's
/// pivots in one matrix product when the window grows, and the rest's lower triangle, most of a
/// wide front, receives all of the front's pivots in one product at the end (BLAS-3 steps, Eigen's
/// kernels). Only the order of the sums differs from updating everything after every pivot.

#include <cstddef>
#include <vector>

namespace jumpopt::kkt {

class DenseFront {
 public:
  explicit DenseFront(int n) : local_of_(n, -1) {}

  int size() const { return static_cast<int>(vars_.size()); }
  int var(int local) const { return vars_[local]; }
  int local(int position) const { return local_of_[position]; }
  /// Entry (i, j) of the symmetric matrix, either triangle.
  double& at(int i, int j) { return i >= j ? lower(i, j) : lower(j, i); }
  double at(int i, int j) const { return i >= j ? lower(i, j) : lower(j, i); }
  double& lower(int i, int j) { return a_[i + std::size_t(j) * size()]; }
  double lower(int i, int j) const { return a_[i + std::size_t(j) * size()]; }
  const double* column(int j) const { return a_.data() + std::size_t(j) * size(); }
  double* data() { return a_.data(); }

  /// Makes `vars` the front's variables in that order: those already held keep their values,
  /// the others start at zero; those not in `vars` must have been eliminated (recorded).
  void reorder(const std::vector<int>& vars);

  /// Exchanges local variables a and b (rows and columns, the multipliers of earlier pivots in
  /// their rows included).
  void swap(int a, int b);

 private:
  std::vector<int> vars_, local_of_;
  std::vector<double> a_, old_;
};

/// What one call of eliminatePivots did.
struct PivotCounts {
  int pivots = 0;    ///< variables eliminated, moved to the front's start in pivot order
  int negative = 0;  ///< negative eigenvalues among their pivots
};

/// Eliminates what it can of the front's leading `candidates` variables with 1×1 and 2×2 pivots
/// whose multipliers stay within 1/u (MA27's threshold test; u ≤ 0 takes any pivot above `tiny`),
/// and applies their update to the rest of the front. Column j < pivots then holds the pivot's
/// D entries on and below its diagonal block and its multipliers below; `kinds` gets 1 (1×1),
/// 2 (first of a 2×2) or 0 (its second) for each pivot. With `take_all` (the last front) every
/// pivot above `tiny` is taken whatever its multipliers. The candidates not taken stay at
/// [pivots, candidates), updated.
PivotCounts eliminatePivots(DenseFront& front, int candidates, bool take_all, double u, double tiny,
                            std::vector<signed char>& kinds);

}  // namespace jumpopt::kkt
