#pragma once
/// @file
/// The numeric half of the knot solver: an LDLᵀ of a symmetric indefinite matrix in the order
/// and blocks of a BlockStructure (block_structure.hpp), with the inertia that an interior-point
/// method reads off it.
///
/// A frontal elimination along the chain: the front holds the pivots still to be eliminated
/// (block k and any delayed from before), what block k reaches of the next block, and the border,
/// as one dense matrix (dense_front.hpp). Its candidates are eliminated by 1×1 or 2×2 pivots
/// (Bunch–Kaufman's two kinds), each accepted only if its multipliers stay within 1/u, u being the
/// pivot tolerance (MA27's threshold test; 2×2 as in MA57), their updates applied in panels. A
/// candidate that no pivot can take yet (a constraint row whose variables are in the next block,
/// say) is delayed: it stays in the front and becomes a candidate of the next block. What is left when the chain
/// ends is eliminated with the border, where every pivot above rounding is taken. Each pivot is a
/// congruence, so by Sylvester's law the inertia is exact; a matrix on which delaying never helps
/// ends in one dense factorization of the whole: slow, but never a wrong inertia.

#include <cstddef>
#include <limits>
#include <vector>

#include "block_structure.hpp"
#include "dense_front.hpp"

namespace jumpopt::kkt {

/// The outcome of one factorization.
struct FactorResult {
  int negative_eigenvalues = 0;
  /// Pivots judged zero (|pivot| at most `zero_pivot`): a singular matrix.
  int zero_pivots = 0;
  int delayed_pivots = 0;  ///< candidates passed on to the next front, summed over the fronts
  int largest_front = 0;   ///< order of the largest dense front factored
  bool singular() const { return zero_pivots > 0; }
};

class BlockLdlt {
 public:
  /// The pattern in MA27's form: `nz` 1-based (row, column) pairs of either triangle, duplicates
  /// summed; pairs out of range are ignored.
  BlockLdlt(int n, int nz, const int* rows, const int* cols);

  /// Factors the matrix whose entries are `values` (in the pattern's order). `pivot_tolerance` is
  /// u of the threshold test (IPOPT's ma27_pivtol, 1e-8 by default); u ≤ 0 accepts every
  /// nonsingular block.
  FactorResult factor(const double* values, double pivot_tolerance);

  /// Solves A x = rhs in place with the last factorization (which must not have been singular).
  void solve(double* rhs) const;

  const BlockStructure& structure() const { return structure_; }
  int entryCount() const { return nz_; }

  /// A pivot is zero when its magnitude is at most this (absolute), as MA27 counts only pivots at
  /// most its CNTL(3) = 0. Not relative to the matrix's largest entry: IPOPT's matrices put a
  /// barrier term of 1e10 (or a Hessian regularization of 1e20 and more) beside a constraint
  /// regularization −δc of 1e-10 that must count, and a relative test (1e-20 of the largest
  /// entry) made the paper's N = 60 solve fail in restoration. A pivot of rounding noise is left
  /// to IPOPT's inertia check, as with MA27.
  static constexpr double zero_pivot = std::numeric_limits<double>::min();

 private:
  /// One front's eliminated pivots. Its variables (original rows) are front_vars_[vars, vars +
  /// size), the pivots first; its panel (size × pivots, column-major) holds in column j the pivot
  /// on the diagonal (a 2×2 block over two columns) and the multipliers below it; kinds_ marks each
  /// pivot 1 (1×1), 2 (first of a 2×2) or 0 (its second).
  struct Eliminated {
    int size, pivots;
    std::size_t vars, panel, kinds;
  };

  void findReach();
  void assemble(DenseFront& front, int owner, const double* values) const;
  void eliminate(DenseFront& front, int candidates, bool last, double u, double tiny,
                 FactorResult& result);

  BlockStructure structure_;
  int nz_ = 0;
  /// Entries grouped by the block in which they are assembled (the border's own last):
  /// entry_begin_[k] .. entry_begin_[k + 1] index entry_value_, entry_row_, entry_col_ (positions).
  std::vector<int> entry_begin_, entry_value_, entry_row_, entry_col_;
  /// Block k's front holds of block k + 1 the positions reach_[reach_begin_[k], reach_begin_[k + 1]).
  std::vector<int> reach_begin_, reach_;

  std::vector<Eliminated> fronts_;
  std::vector<int> front_vars_;
  std::vector<double> panels_;
  std::vector<signed char> kinds_;
  mutable std::vector<double> local_;
};

}  // namespace jumpopt::kkt
