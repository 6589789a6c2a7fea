#include "block_ldlt.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace jumpopt::kkt {

namespace {

/// The block that position p belongs to; the border counts as block `blockCount()`.
int blockOf(const BlockStructure& s, int position) {
  if (position >= s.chain_size) return s.blockCount();
  const auto it = std::upper_bound(s.block_start.begin(), s.block_start.end(), position);
  return static_cast<int>(it - s.block_start.begin()) - 1;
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
  findReach();
}

/// Which positions of block k + 1 block k's entries reach: the only ones of block k + 1 that its
/// front must hold, since the others get no update from block k's pivots (nor from the pivots
/// delayed into it, whose rows reach no further than block k and the border).
void BlockLdlt::findReach() {
  const BlockStructure& s = structure_;
  const int blocks = s.blockCount();
  reach_begin_.assign(1, 0);
  reach_.clear();
  std::vector<int> mark(s.n, -1);
  for (int k = 0; k < blocks; ++k) {
    const std::size_t first = reach_.size();
    const int next_end = s.block_start[std::min(k + 2, blocks)];
    for (int e = entry_begin_[k]; e < entry_begin_[k + 1]; ++e) {
      const int q = std::max(entry_row_[e], entry_col_[e]);
      if (q < s.block_start[k + 1] || q >= next_end || mark[q] == k) continue;
      assert(q < s.chain_size);
      mark[q] = k;
      reach_.push_back(q);
    }
    std::sort(reach_.begin() + first, reach_.end());
    reach_begin_.push_back(static_cast<int>(reach_.size()));
  }
}

void BlockLdlt::assemble(DenseFront& front, int owner, const double* values) const {
  for (int s = entry_begin_[owner]; s < entry_begin_[owner + 1]; ++s)
    front.at(front.local(entry_row_[s]), front.local(entry_col_[s])) += values[entry_value_[s]];
}

/// Eliminates what it can of the front's leading `candidates` variables, moving the pivots to
/// the front's start, and records them; the rest of the candidates stay, delayed. In the `last`
/// front (nothing after it) every pivot above `tiny` is taken and what remains is counted as zero
/// pivots.
void BlockLdlt::eliminate(DenseFront& front, int candidates, bool last, double u, double tiny,
                          FactorResult& result) {
  const std::size_t kinds_begin = kinds_.size();
  const PivotCounts counts = eliminatePivots(front, candidates, last, u, tiny, kinds_);
  const int e = counts.pivots;
  result.negative_eigenvalues += counts.negative;
  if (last) {
    result.zero_pivots += candidates - e;
  } else {
    result.delayed_pivots += candidates - e;
  }
  result.largest_front = std::max(result.largest_front, front.size());
  if (e == 0) return;
  const int m = front.size();
  fronts_.push_back({m, e, front_vars_.size(), panels_.size(), kinds_begin});
  for (int i = 0; i < m; ++i) front_vars_.push_back(structure_.order[front.var(i)]);
  for (int j = 0; j < e; ++j) panels_.insert(panels_.end(), front.column(j), front.column(j) + m);
}

FactorResult BlockLdlt::factor(const double* values, double pivot_tolerance) {
  const BlockStructure& s = structure_;
  fronts_.clear();
  front_vars_.clear();
  panels_.clear();
  kinds_.clear();
  FactorResult result;
  if (s.n == 0) return result;

  const double tiny = zero_pivot;
  const double u = std::max(pivot_tolerance, 0.0);

  const int blocks = s.blockCount();
  DenseFront front(s.n);
  std::vector<int> vars, delayed;
  auto appendRange = [&](int from, int to) {
    for (int p = from; p < to; ++p) vars.push_back(p);
  };
  vars.clear();
  appendRange(s.chain_size, s.n);
  front.reorder(vars);
  assemble(front, blocks, values);  // the border's own entries
  for (int k = 0; k < blocks; ++k) {
    // Candidates: the delayed and block k; then what block k reaches of block k + 1, the border.
    vars = delayed;
    appendRange(s.block_start[k], s.block_start[k + 1]);
    const int candidates = static_cast<int>(vars.size());
    vars.insert(vars.end(), reach_.begin() + reach_begin_[k], reach_.begin() + reach_begin_[k + 1]);
    appendRange(s.chain_size, s.n);
    front.reorder(vars);
    assemble(front, k, values);
    const std::size_t before = kinds_.size();
    eliminate(front, candidates, false, u, tiny, result);
    const int eliminated = static_cast<int>(kinds_.size() - before);
    delayed.clear();
    for (int i = eliminated; i < candidates; ++i) delayed.push_back(front.var(i));
  }
  vars = delayed;
  appendRange(s.chain_size, s.n);
  front.reorder(vars);
  eliminate(front, front.size(), true, u, tiny, result);
  return result;
}

void BlockLdlt::solve(double* rhs) const {
  std::vector<double>& y = local_;
  for (const Eliminated& f : fronts_) {  // L z = b, then D w = z, front by front
    const int* vars = front_vars_.data() + f.vars;
    const double* panel = panels_.data() + f.panel;
    const signed char* kinds = kinds_.data() + f.kinds;
    y.resize(f.size);
    for (int i = 0; i < f.size; ++i) y[i] = rhs[vars[i]];
    for (int j = 0; j < f.pivots; ++j) {
      const double* l = panel + std::size_t(j) * f.size;
      if (kinds[j] == 1) {
        for (int i = j + 1; i < f.size; ++i) y[i] -= l[i] * y[j];
      } else if (kinds[j] == 2) {
        const double* l2 = l + f.size;
        for (int i = j + 2; i < f.size; ++i) y[i] -= l[i] * y[j] + l2[i] * y[j + 1];
      }
    }
    for (int j = 0; j < f.pivots; ++j) {
      const double* l = panel + std::size_t(j) * f.size;
      if (kinds[j] == 1) {
        y[j] /= l[j];
      } else if (kinds[j] == 2) {
        const double a = l[j], b = l[j + 1], c = l[f.size + j + 1], det = a * c - b * b;
        const double y0 = y[j], y1 = y[j + 1];
        y[j] = (c * y0 - b * y1) / det;
        y[j + 1] = (a * y1 - b * y0) / det;
      }
    }
    for (int i = 0; i < f.size; ++i) rhs[vars[i]] = y[i];
  }
  for (auto it = fronts_.rbegin(); it != fronts_.rend(); ++it) {  // Lᵀ x = w
    const Eliminated& f = *it;
    const int* vars = front_vars_.data() + f.vars;
    const double* panel = panels_.data() + f.panel;
    const signed char* kinds = kinds_.data() + f.kinds;
    y.resize(f.size);
    for (int i = 0; i < f.size; ++i) y[i] = rhs[vars[i]];
    for (int j = f.pivots - 1; j >= 0; --j) {
      const double* l = panel + std::size_t(j) * f.size;
      const int from = kinds[j] == 1 ? j + 1 : (kinds[j] == 2 ? j + 2 : j + 1);
      if (kinds[j] == 0) {  // second of a 2×2: its rows start after the pair
        double sum = 0;
        for (int i = j + 1; i < f.size; ++i) sum += l[i] * y[i];
        y[j] -= sum;
        continue;
      }
      double sum = 0;
      for (int i = from; i < f.size; ++i) sum += l[i] * y[i];
      y[j] -= sum;
    }
    for (int i = 0; i < f.size; ++i) rhs[vars[i]] = y[i];
  }
}

}  // namespace jumpopt::kkt
