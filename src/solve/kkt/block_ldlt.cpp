#include "block_ldlt.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace jumpopt::kkt {

/// The dense front: its variables (elimination positions) in local order, candidates first, and
/// their matrix, of which only the lower triangle is kept (column-major).
class BlockLdlt::Front {
 public:
  explicit Front(int n) : local_of_(n, -1) {}

  int size() const { return static_cast<int>(vars_.size()); }
  int var(int local) const { return vars_[local]; }
  int local(int position) const { return local_of_[position]; }
  /// Entry (i, j) of the symmetric matrix, either triangle.
  double& at(int i, int j) { return i >= j ? lower(i, j) : lower(j, i); }
  double& lower(int i, int j) { return a_[i + std::size_t(j) * size()]; }
  const double* column(int j) const { return a_.data() + std::size_t(j) * size(); }

  /// Makes `vars` the front's variables in that order: those already held keep their values,
  /// the others start at zero; those not in `vars` must have been eliminated (recorded).
  void reorder(const std::vector<int>& vars) {
    const int old_size = size();
    old_.swap(a_);
    std::vector<int> old_vars;
    old_vars.swap(vars_);
    std::vector<int> moved(old_size, -1);
    for (int i = 0; i < old_size; ++i) local_of_[old_vars[i]] = -1;
    vars_ = vars;
    for (int i = 0; i < size(); ++i) local_of_[vars_[i]] = i;
    for (int i = 0; i < old_size; ++i) moved[i] = local_of_[old_vars[i]];
    a_.assign(std::size_t(size()) * size(), 0.0);
    for (int j = 0; j < old_size; ++j) {
      if (moved[j] < 0) continue;
      for (int i = j; i < old_size; ++i)
        if (moved[i] >= 0) at(moved[i], moved[j]) = old_[i + std::size_t(j) * old_size];
    }
  }

  /// Exchanges local variables a and b (rows and columns, the multipliers of earlier pivots in
  /// their rows included).
  void swap(int a, int b) {
    if (a == b) return;
    for (int k = 0; k < size(); ++k)
      if (k != a && k != b) std::swap(at(a, k), at(b, k));
    std::swap(lower(a, a), lower(b, b));
    std::swap(vars_[a], vars_[b]);
    local_of_[vars_[a]] = a;
    local_of_[vars_[b]] = b;
  }

 private:
  std::vector<int> vars_, local_of_;
  std::vector<double> a_, old_;
};

namespace {

/// The block that position p belongs to; the border counts as block `blockCount()`.
int blockOf(const BlockStructure& s, int position) {
  if (position >= s.chain_size) return s.blockCount();
  const auto it = std::upper_bound(s.block_start.begin(), s.block_start.end(), position);
  return static_cast<int>(it - s.block_start.begin()) - 1;
}

/// A pivot choice: local index (and partner for 2×2), and its quality, the reciprocal of its
/// largest multiplier (MA27's test accepts quality ≥ u).
struct Choice {
  int first = -1, second = -1;
  double quality = -1;
};

/// Largest |entry| of column j among rows [from, size), leaving out rows j and `skip`.
double columnMax(BlockLdlt::Front& f, int j, int from, int skip) {
  double largest = 0;
  for (int i = from; i < f.size(); ++i)
    if (i != j && i != skip) largest = std::max(largest, std::abs(f.at(i, j)));
  return largest;
}

/// The best pivot among candidates [e, p): a 1×1 or, where a diagonal is too small against its
/// column, a 2×2 with the candidate it is most coupled to. Pivots whose magnitude (a 2×2's
/// smaller eigenvalue) is at most `tiny` are never chosen.
Choice choosePivot(BlockLdlt::Front& f, int e, int p, double tiny) {
  Choice best;
  for (int j = e; j < p; ++j) {
    const double d = std::abs(f.at(j, j)), cmax = columnMax(f, j, e, -1);
    if (d > tiny) {
      const double q = cmax > 0 ? d / cmax : std::numeric_limits<double>::infinity();
      if (q > best.quality) best = {j, -1, q};
    }
  }
  // Bunch–Kaufman's α: a 1×1 this good needs no 2×2 (its multipliers are at most 1/α ≈ 1.6).
  constexpr double good = 0.6404;
  if (best.quality >= good) return best;
  for (int j = e; j < p; ++j) {
    int r = -1;
    double coupling = 0;
    for (int i = e; i < p; ++i)
      if (i != j && std::abs(f.at(i, j)) > coupling) coupling = std::abs(f.at(i, j)), r = i;
    if (r < 0) continue;
    const double a = f.at(j, j), b = f.at(r, j), c = f.at(r, r), det = a * c - b * b;
    const double largest = std::abs(a + c) / 2 + std::hypot((a - c) / 2, b);
    if (largest <= 0 || std::abs(det) / largest <= tiny) continue;
    // MA57's test: |D⁻¹| (max of column j, max of column r), both without the pair's own rows.
    const double mj = columnMax(f, j, e, r), mr = columnMax(f, r, e, j);
    const double m1 = (std::abs(c) * mj + std::abs(b) * mr) / std::abs(det);
    const double m2 = (std::abs(b) * mj + std::abs(a) * mr) / std::abs(det);
    const double worst = std::max(m1, m2);
    const double q = worst > 0 ? 1.0 / worst : std::numeric_limits<double>::infinity();
    if (q > best.quality) best = {std::min(j, r), std::max(j, r), q};
  }
  return best;
}

/// Eliminates a 1×1 pivot at local e: the trailing lower triangle gets -l d lᵀ, column e the
/// multipliers l.
void eliminateOne(BlockLdlt::Front& f, int e, std::vector<double>& col) {
  const int m = f.size();
  const double d = f.lower(e, e);
  col.assign(f.column(e), f.column(e) + m);
  for (int c = e + 1; c < m; ++c) {
    const double factor = col[c] / d;
    if (factor == 0) continue;
    double* target = &f.lower(0, c);
    for (int r = c; r < m; ++r) target[r] -= col[r] * factor;
  }
  for (int r = e + 1; r < m; ++r) f.lower(r, e) = col[r] / d;
}

/// Eliminates a 2×2 pivot at locals e, e + 1.
void eliminateTwo(BlockLdlt::Front& f, int e, std::vector<double>& u, std::vector<double>& v) {
  const int m = f.size();
  const double a = f.lower(e, e), b = f.lower(e + 1, e), c = f.lower(e + 1, e + 1);
  const double det = a * c - b * b;
  u.assign(f.column(e), f.column(e) + m);
  v.assign(f.column(e + 1), f.column(e + 1) + m);
  for (int s = e + 2; s < m; ++s) {
    const double l1 = (u[s] * c - v[s] * b) / det, l2 = (v[s] * a - u[s] * b) / det;
    if (l1 == 0 && l2 == 0) continue;
    double* target = &f.lower(0, s);
    for (int r = s; r < m; ++r) target[r] -= u[r] * l1 + v[r] * l2;
  }
  for (int r = e + 2; r < m; ++r) {
    f.lower(r, e) = (u[r] * c - v[r] * b) / det;
    f.lower(r, e + 1) = (v[r] * a - u[r] * b) / det;
  }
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
}

void BlockLdlt::assemble(Front& front, int owner, const double* values) const {
  for (int s = entry_begin_[owner]; s < entry_begin_[owner + 1]; ++s)
    front.at(front.local(entry_row_[s]), front.local(entry_col_[s])) += values[entry_value_[s]];
}

/// Eliminates what it can of the front's leading `candidates` variables, moving the pivots to
/// the front's start; the rest of the candidates stay, delayed. In the `last` front (nothing
/// after it) every pivot above `tiny` is taken and what remains is counted as zero pivots.
void BlockLdlt::eliminate(Front& front, int candidates, bool last, double u, double tiny,
                          FactorResult& result) {
  const std::size_t kinds_begin = kinds_.size();
  std::vector<double> scratch_u, scratch_v;
  int e = 0;
  while (e < candidates) {
    const Choice c = choosePivot(front, e, candidates, tiny);
    if (c.first < 0 || (!last && c.quality < u)) break;
    if (c.second < 0) {
      front.swap(e, c.first);
      const double d = front.lower(e, e);
      if (d < 0) ++result.negative_eigenvalues;
      eliminateOne(front, e, scratch_u);
      kinds_.push_back(1);
      e += 1;
    } else {
      front.swap(e, c.first);
      front.swap(e + 1, c.second == e ? c.first : c.second);
      const double a = front.lower(e, e), b = front.lower(e + 1, e), cc = front.lower(e + 1, e + 1);
      const double det = a * cc - b * b;
      result.negative_eigenvalues += det < 0 ? 1 : (a + cc < 0 ? 2 : 0);
      eliminateTwo(front, e, scratch_u, scratch_v);
      kinds_.push_back(2);
      kinds_.push_back(0);
      e += 2;
    }
  }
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
  Front front(s.n);
  std::vector<int> vars, delayed;
  auto appendRange = [&](int from, int to) {
    for (int p = from; p < to; ++p) vars.push_back(p);
  };
  vars.clear();
  appendRange(s.chain_size, s.n);
  front.reorder(vars);
  assemble(front, blocks, values);  // the border's own entries
  for (int k = 0; k < blocks; ++k) {
    // Candidates: the delayed and block k; then block k + 1 (block k reaches into it), the border.
    vars = delayed;
    appendRange(s.block_start[k], s.block_start[k + 1]);
    const int candidates = static_cast<int>(vars.size());
    appendRange(s.block_start[k + 1], s.block_start[std::min(k + 2, blocks)]);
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
