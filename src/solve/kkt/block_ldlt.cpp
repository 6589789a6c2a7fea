#include "block_ldlt.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "lapack.hpp"

namespace jumpopt::kkt {

/// The dense front: chain positions [first, chain_end) followed by the border, stored as a full
/// symmetric column-major matrix (both triangles, so that a block's coupling to the rest is read
/// as a contiguous panel).
class BlockLdlt::Front {
 public:
  Front(int chain_size, int border) : chain_size_(chain_size), border_(border) { resize(0, 0); }

  int dim() const { return dim_; }
  int first() const { return first_; }
  int chainEnd() const { return chain_end_; }
  double* data() { return a_.data(); }
  double& at(int i, int j) { return a_[i + static_cast<std::size_t>(j) * dim_]; }

  /// Local index of an elimination position held by the front.
  int local(int position) const {
    if (position < chain_size_) {
      assert(position >= first_ && position < chain_end_);
      return position - first_;
    }
    return (chain_end_ - first_) + (position - chain_size_);
  }

  /// Takes chain positions up to `chain_end` into the front (zero rows and columns).
  void extendTo(int chain_end) {
    if (chain_end <= chain_end_) return;
    const int old_dim = dim_, old_chain = chain_end_ - first_, shift = chain_end - chain_end_;
    old_.swap(a_);
    resize(first_, chain_end);
    auto map = [&](int i) { return i < old_chain ? i : i + shift; };
    for (int j = 0; j < old_dim; ++j)
      for (int i = 0; i < old_dim; ++i) at(map(i), map(j)) = old_[i + std::size_t(j) * old_dim];
  }

  /// Drops the leading `pivots` rows and columns (eliminated), keeping the trailing block.
  void dropLeading(int pivots) {
    const int old_dim = dim_;
    old_.swap(a_);
    resize(first_ + pivots, chain_end_);
    for (int j = 0; j < dim_; ++j)
      for (int i = 0; i < dim_; ++i)
        at(i, j) = old_[(i + pivots) + std::size_t(j + pivots) * old_dim];
  }

 private:
  void resize(int first, int chain_end) {
    first_ = first;
    chain_end_ = chain_end;
    dim_ = (chain_end - first) + border_;
    a_.assign(static_cast<std::size_t>(dim_) * dim_, 0.0);
  }

  int chain_size_, border_;
  int first_ = 0, chain_end_ = 0, dim_ = 0;
  std::vector<double> a_, old_;
};

namespace {

/// The block that position p belongs to; the border counts as block `blockCount()`.
int blockOf(const BlockStructure& s, int position) {
  if (position >= s.chain_size) return s.blockCount();
  const auto it = std::upper_bound(s.block_start.begin(), s.block_start.end(), position);
  return static_cast<int>(it - s.block_start.begin()) - 1;
}

/// Inertia and zero pivots of a Bunch–Kaufman factor (LAPACK's lower form: a negative pivot
/// index marks a 2×2 block). Returns false if a pivot is at most `tiny`.
bool countInertia(const double* d, int p, const int* ipiv, double tiny, int& negative, int& zero) {
  bool nonzero = true;
  for (int i = 0; i < p;) {
    const double a = d[i + std::size_t(i) * p];
    if (ipiv[i] > 0) {
      if (std::abs(a) <= tiny) {
        ++zero;
        nonzero = false;
      } else if (a < 0) {
        ++negative;
      }
      i += 1;
      continue;
    }
    // 2×2 block [a b; b c]: its eigenvalues have product det and sum a + c.
    const double b = d[(i + 1) + std::size_t(i) * p], c = d[(i + 1) + std::size_t(i + 1) * p];
    const double det = a * c - b * b;
    const double largest = std::abs(a + c) / 2 + std::hypot((a - c) / 2, b);
    const double smallest = largest > 0 ? std::abs(det) / largest : 0.0;
    if (smallest <= tiny) {
      ++zero;
      nonzero = false;
      if (largest > tiny && a + c < 0) ++negative;
    } else if (det < 0) {
      ++negative;
    } else if (a + c < 0) {
      negative += 2;
    }
    i += 2;
  }
  return nonzero;
}

}  // namespace

BlockLdlt::BlockLdlt(int n, int nz, const int* rows, const int* cols)
    : structure_(analyseStructure(n, nz, rows, cols)), nz_(nz) {
  const int owners = structure_.blockCount() + 1;
  std::vector<int> owner(nz, -1), count(owners + 1, 0);
  for (int e = 0; e < nz; ++e) {
    const int i = rows[e] - 1, j = cols[e] - 1;
    if (i < 0 || j < 0 || i >= n || j >= n) continue;
    owner[e] = blockOf(structure_, std::min(structure_.position[i], structure_.position[j]));
    ++count[owner[e] + 1];
  }
  for (int k = 0; k < owners; ++k) count[k + 1] += count[k];
  entry_begin_ = count;
  entry_value_.resize(count[owners]);
  entry_row_.resize(count[owners]);
  entry_col_.resize(count[owners]);
  for (int e = 0; e < nz; ++e) {
    if (owner[e] < 0) continue;
    const int slot = count[owner[e]]++;
    entry_value_[slot] = e;
    entry_row_[slot] = structure_.position[rows[e] - 1];
    entry_col_[slot] = structure_.position[cols[e] - 1];
  }
  permuted_.resize(n);
}

void BlockLdlt::assemble(Front& front, int owner, const double* values) const {
  for (int s = entry_begin_[owner]; s < entry_begin_[owner + 1]; ++s) {
    const int i = front.local(entry_row_[s]), j = front.local(entry_col_[s]);
    const double v = values[entry_value_[s]];
    front.at(i, j) += v;
    if (i != j) front.at(j, i) += v;
  }
}

/// Tries to eliminate the front's leading `pivots` rows. A block that is not `last` is kept only
/// if its factor has no zero pivot and its multipliers stay within `multiplier_bound`; the last
/// is always kept, and its zero pivots are counted.
bool BlockLdlt::eliminate(Front& front, int pivots, bool last, double multiplier_bound, double tiny,
                          FactorResult& result) {
  const int p = pivots, m = front.dim(), r = m - p;
  const std::size_t factor_offset = factors_.size(), multiplier_offset = multipliers_.size(),
                    pivot_offset = pivots_.size();
  factors_.resize(factor_offset + std::size_t(p) * p);
  pivots_.resize(pivot_offset + p);
  double* d = factors_.data() + factor_offset;
  int* ipiv = pivots_.data() + pivot_offset;
  for (int j = 0; j < p; ++j) std::copy_n(&front.at(0, j), p, d + std::size_t(j) * p);

  auto reject = [&] {
    factors_.resize(factor_offset);
    pivots_.resize(pivot_offset);
    multipliers_.resize(multiplier_offset);
    return false;
  };
  int info = 0;
  const int lwork = static_cast<int>(work_.size());
  dsytrf_("L", &p, d, &p, ipiv, work_.data(), &lwork, &info);
  assert(info >= 0);
  int negative = 0, zero = 0;
  const bool nonsingular = countInertia(d, p, ipiv, tiny, negative, zero);
  if (!last && !nonsingular) return reject();

  multipliers_.resize(multiplier_offset + std::size_t(p) * r);
  double* g = multipliers_.data() + multiplier_offset;
  if (r > 0) {
    for (int j = 0; j < r; ++j) std::copy_n(&front.at(0, p + j), p, g + std::size_t(j) * p);
    dsytrs_("L", &p, &r, d, &p, ipiv, g, &p, &info);
    const double largest = *std::max_element(g, g + std::size_t(p) * r, [](double x, double y) {
      return std::abs(x) < std::abs(y);
    });
    if (!(std::abs(largest) <= multiplier_bound)) return reject();  // also rejects NaN
    // The rest's Schur complement: R -= F G, with F = front(p:, 0:p).
    const double minus_one = -1.0, one = 1.0;
    dgemm_("N", "N", &r, &r, &p, &minus_one, &front.at(p, 0), &m, g, &p, &one, &front.at(p, p), &m);
  }
  result.negative_eigenvalues += negative;
  result.zero_pivots += zero;
  result.largest_front = std::max(result.largest_front, m);
  blocks_.push_back({front.first(), front.first() + p, front.chainEnd(), factor_offset,
                     multiplier_offset, pivot_offset});
  front.dropLeading(p);
  return true;
}

FactorResult BlockLdlt::factor(const double* values, double pivot_tolerance) {
  const BlockStructure& s = structure_;
  blocks_.clear();
  factors_.clear();
  multipliers_.clear();
  pivots_.clear();
  FactorResult result;
  if (s.n == 0) return result;

  double largest = 0;
  for (int e : entry_value_) largest = std::max(largest, std::abs(values[e]));
  const double tiny = zero_pivot * largest;
  const double bound =
      pivot_tolerance > 0 ? 1.0 / pivot_tolerance : std::numeric_limits<double>::infinity();
  // dsytrf's blocked code wants n × 64 of workspace; the fronts never exceed n.
  work_.resize(std::size_t(64) * s.n);

  const int blocks = s.blockCount();
  Front front(s.chain_size, s.borderSize());
  assemble(front, blocks, values);  // the border's own entries
  for (int k = 0; k < blocks; ++k) {
    front.extendTo(s.block_start[std::min(k + 2, blocks)]);
    assemble(front, k, values);
    const int pivots = s.block_start[k + 1] - front.first();
    if (!eliminate(front, pivots, false, bound, tiny, result)) ++result.merged_blocks;
  }
  if (front.dim() > 0) eliminate(front, front.dim(), true, bound, tiny, result);
  return result;
}

void BlockLdlt::solve(double* rhs) const {
  const BlockStructure& s = structure_;
  double* y = permuted_.data();
  for (int p = 0; p < s.n; ++p) y[p] = rhs[s.order[p]];
  const int border = s.borderSize(), one_step = 1;
  const double minus_one = -1.0, one = 1.0;
  int info = 0;
  for (const Eliminated& b : blocks_) {  // forward: y_rest -= Gᵀ y_p, then y_p = D⁻¹ y_p
    const int p = b.end - b.begin, chain_rest = b.rest_end - b.end;
    const double* g = multipliers_.data() + b.multiplier_offset;
    if (chain_rest > 0)
      dgemv_("T", &p, &chain_rest, &minus_one, g, &p, y + b.begin, &one_step, &one, y + b.end,
             &one_step);
    if (border > 0 && b.end <= s.chain_size)  // the last block holds the border itself
      dgemv_("T", &p, &border, &minus_one, g + std::size_t(p) * chain_rest, &p, y + b.begin,
             &one_step, &one, y + s.chain_size, &one_step);
    dsytrs_("L", &p, &one_step, factors_.data() + b.factor_offset, &p,
            pivots_.data() + b.pivot_offset, y + b.begin, &p, &info);
  }
  for (auto it = blocks_.rbegin(); it != blocks_.rend(); ++it) {  // backward: y_p -= G x_rest
    const Eliminated& b = *it;
    const int p = b.end - b.begin, chain_rest = b.rest_end - b.end;
    const double* g = multipliers_.data() + b.multiplier_offset;
    if (chain_rest > 0)
      dgemv_("N", &p, &chain_rest, &minus_one, g, &p, y + b.end, &one_step, &one, y + b.begin,
             &one_step);
    if (border > 0 && b.end <= s.chain_size)
      dgemv_("N", &p, &border, &minus_one, g + std::size_t(p) * chain_rest, &p, y + s.chain_size,
             &one_step, &one, y + b.begin, &one_step);
  }
  for (int p = 0; p < s.n; ++p) rhs[s.order[p]] = y[p];
}

}  // namespace jumpopt::kkt
