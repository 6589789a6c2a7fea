#pragma once
/// @file
/// The symbolic half of the knot solver: an elimination order and a block partition found from a
/// symmetric matrix's sparsity pattern alone, so that nothing couples it to how a problem lays out
/// its variables.
///
/// A collocation KKT matrix is a chain of knots, each coupled to its neighbours, plus a few
/// variables that couple with every knot (a design's duration, gear ratio or link lengths). Those
/// dense columns are set aside as a border, eliminated last. The rest is ordered by reverse
/// Cuthill–McKee, which recovers the chain as a band, and cut into consecutive blocks such that
/// a block's entries reach no further than the next block: the matrix is then block tridiagonal
/// plus the border, and a block elimination fills nothing outside those blocks.

#include <vector>

namespace jumpopt::kkt {

struct BlockStructure {
  int n = 0;
  /// order[p]: the (0-based) row of the original matrix at position p of the elimination order.
  std::vector<int> order;
  /// position[i]: the inverse of `order`.
  std::vector<int> position;
  /// Positions [0, chain_size) are the banded chain, [chain_size, n) the border.
  int chain_size = 0;
  /// Block k is positions [block_start[k], block_start[k + 1]); block_start.back() == chain_size.
  std::vector<int> block_start;

  int blockCount() const { return static_cast<int>(block_start.size()) - 1; }
  int borderSize() const { return n - chain_size; }
};

/// The order and blocks of an n×n symmetric pattern given as `nz` (row, column) pairs, 1-based as
/// MA27 takes them, either triangle, duplicates allowed; pairs out of range are ignored.
BlockStructure analyseStructure(int n, int nz, const int* rows, const int* cols);

}  // namespace jumpopt::kkt
