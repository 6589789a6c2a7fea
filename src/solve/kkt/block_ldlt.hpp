#pragma once
/// @file
/// The numeric half of the knot solver: a block LDLᵀ of a symmetric indefinite matrix in the
/// order and blocks of a BlockStructure (block_structure.hpp), with the inertia that an
/// interior-point method reads off it.
///
/// The blocks are eliminated in chain order, each with the next block and the border as its
/// front: the block's pivots are factored densely by LAPACK's Bunch–Kaufman (dsytrf, 1×1 and 2×2
/// pivots), and the rest of the front receives the Schur complement. By Sylvester's law of inertia
/// the matrix's inertia is the sum of the blocks'. A block is accepted only if its factor is
/// nonsingular and its multipliers D⁻¹Fᵀ into the rest of the front stay within 1/u, u being the
/// pivot tolerance (MA27's threshold test, for a block). A block that fails is not eliminated:
/// it stays in the front and is eliminated together with the next block (a delayed pivot of the
/// chain). What is still left when the chain ends is factored with the border as one dense
/// matrix, so a matrix on which merging never helps ends in one dense Bunch–Kaufman of the whole:
/// slow, but with the exact inertia, never a wrong one.

#include <vector>

#include "block_structure.hpp"

namespace jumpopt::kkt {

/// The outcome of one factorization.
struct FactorResult {
  int negative_eigenvalues = 0;
  /// Pivots judged zero (|pivot| at most `zero_pivot` times the largest entry): a singular matrix.
  int zero_pivots = 0;
  int merged_blocks = 0;  ///< blocks delayed into the next one by the threshold test
  int largest_front = 0;  ///< order of the largest dense front factored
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

  /// A pivot is zero when its magnitude is at most this times the matrix's largest entry: far
  /// below rounding (ε ≈ 2.2e-16), so that only a pivot that is noise counts, as MA27 counts only
  /// pivots below its CNTL(3) = 0. IPOPT's barrier terms make entries of 1e10 beside entries of
  /// 1e-6 that are not noise.
  static constexpr double zero_pivot = 1e-20;

 private:
  /// One eliminated block: positions [begin, end), its front's rest being chain positions
  /// [end, rest_end) and then the border.
  struct Eliminated {
    int begin, end, rest_end;
    std::size_t factor_offset, multiplier_offset, pivot_offset;
  };
  class Front;

  void assemble(Front& front, int owner, const double* values) const;
  bool eliminate(Front& front, int pivots, bool last, double multiplier_bound, double tiny,
                 FactorResult& result);

  BlockStructure structure_;
  int nz_ = 0;
  /// Entries grouped by the block in which they are assembled (the border's own last):
  /// entry_begin_[k] .. entry_begin_[k + 1] index entry_value_, entry_row_, entry_col_.
  std::vector<int> entry_begin_, entry_value_, entry_row_, entry_col_;

  std::vector<Eliminated> blocks_;
  std::vector<double> factors_;      ///< each block's dsytrf factor, p×p
  std::vector<double> multipliers_;  ///< each block's D⁻¹Fᵀ, p × (rest)
  std::vector<int> pivots_;          ///< each block's dsytrf pivot indices
  std::vector<double> work_;
  mutable std::vector<double> permuted_;
};

}  // namespace jumpopt::kkt
