#include "dense_front.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace jumpopt::kkt {

void DenseFront::reorder(const std::vector<int>& vars) {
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

void DenseFront::swap(int a, int b) {
  if (a == b) return;
  for (int k = 0; k < size(); ++k)
    if (k != a && k != b) std::swap(at(a, k), at(b, k));
  std::swap(lower(a, a), lower(b, b));
  std::swap(vars_[a], vars_[b]);
  local_of_[vars_[a]] = a;
  local_of_[vars_[b]] = b;
}

namespace {

/// A pivot choice: local index (and partner for 2×2), and its quality, the reciprocal of its
/// largest multiplier (MA27's test accepts quality ≥ u).
struct Choice {
  int first = -1, second = -1;
  double quality = -1;
};

/// Bunch–Kaufman's α: a pivot this good (multipliers at most 1/α ≈ 1.6) is taken at once, without
/// looking for a better one: the search over every candidate costs as much as the update.
constexpr double kGoodPivot = 0.6404;

/// The two largest |entries| of a column (its diagonal left out) and the row of the largest:
/// the largest without any one row, as MA57's 2×2 test needs it, without a second pass.
struct ColumnPeak {
  double first = 0, second = 0;
  int row = -1;
  double without(int r) const { return r == row ? second : first; }
};

/// The peak of column j among rows [from, size). Rows before j are read along row j of the lower
/// triangle, the others down column j.
ColumnPeak columnPeak(const DenseFront& f, int j, int from) {
  ColumnPeak peak;
  auto add = [&](int i, double v) {
    if (v > peak.first) {
      peak.second = peak.first, peak.first = v, peak.row = i;
    } else if (v > peak.second) {
      peak.second = v;
    }
  };
  for (int i = from; i < j; ++i) add(i, std::abs(f.lower(j, i)));
  const double* column = f.column(j);
  for (int i = std::max(from, j + 1); i < f.size(); ++i) add(i, std::abs(column[i]));
  return peak;
}

/// The quality of the 2×2 pivot (j, r), or -1 if its determinant is at most `tiny` relative to
/// it. MA57's test: |D⁻¹| (max of column j, max of column r), both without the pair's own rows.
double twoByTwoQuality(const DenseFront& f, int j, int r, const ColumnPeak& pj,
                       const ColumnPeak& pr, double tiny) {
  const double a = f.at(j, j), b = f.at(r, j), c = f.at(r, r), det = a * c - b * b;
  const double largest = std::abs(a + c) / 2 + std::hypot((a - c) / 2, b);
  if (largest <= 0 || std::abs(det) / largest <= tiny) return -1;
  const double mj = pj.without(r), mr = pr.without(j);
  const double m1 = (std::abs(c) * mj + std::abs(b) * mr) / std::abs(det);
  const double m2 = (std::abs(b) * mj + std::abs(a) * mr) / std::abs(det);
  const double worst = std::max(m1, m2);
  return worst > 0 ? 1.0 / worst : std::numeric_limits<double>::infinity();
}

/// A pivot among candidates [e, p): the first 1×1 at least kGoodPivot, else the best 1×1 or, where
/// a diagonal is too small against its column, a 2×2 with the candidate it is most coupled to.
/// Pivots whose magnitude (a 2×2's smaller eigenvalue) is at most `tiny` are never chosen. Each
/// candidate's column is read once (`peaks`, a scratch vector).
Choice choosePivot(const DenseFront& f, int e, int p, double tiny, std::vector<ColumnPeak>& peaks) {
  Choice best;
  peaks.resize(p - e);
  for (int j = e; j < p; ++j) {
    peaks[j - e] = columnPeak(f, j, e);
    const double d = std::abs(f.lower(j, j)), cmax = peaks[j - e].first;
    if (d <= tiny) continue;
    const double q = cmax > 0 ? d / cmax : std::numeric_limits<double>::infinity();
    if (q >= kGoodPivot) return {j, -1, q};
    if (q > best.quality) best = {j, -1, q};
  }
  for (int j = e; j < p; ++j) {
    int r = -1;
    double coupling = 0;
    for (int i = e; i < p; ++i)
      if (i != j && std::abs(f.at(i, j)) > coupling) coupling = std::abs(f.at(i, j)), r = i;
    if (r < 0) continue;
    const double q = twoByTwoQuality(f, j, r, peaks[j - e], peaks[r - e], tiny);
    if (q > best.quality) best = {std::min(j, r), std::max(j, r), q};
    if (q >= kGoodPivot) break;
  }
  return best;
}

/// Eliminates the 1×1 pivot at local e: the candidates' columns (e, p) get -l d lᵀ, column e the
/// multipliers l. The rest's columns [p, m) wait for updateRest.
void eliminateOne(DenseFront& f, int e, int p, std::vector<double>& col) {
  const int m = f.size();
  const double d = f.lower(e, e);
  col.assign(f.column(e), f.column(e) + m);
  for (int c = e + 1; c < p; ++c) {
    const double factor = col[c] / d;
    if (factor == 0) continue;
    double* target = &f.lower(0, c);
    for (int r = c; r < m; ++r) target[r] -= col[r] * factor;
  }
  for (int r = e + 1; r < m; ++r) f.lower(r, e) = col[r] / d;
}

/// Eliminates the 2×2 pivot at locals e, e + 1, updating the candidates' columns (e + 1, p).
void eliminateTwo(DenseFront& f, int e, int p, std::vector<double>& u, std::vector<double>& v) {
  const int m = f.size();
  const double a = f.lower(e, e), b = f.lower(e + 1, e), c = f.lower(e + 1, e + 1);
  const double det = a * c - b * b;
  u.assign(f.column(e), f.column(e) + m);
  v.assign(f.column(e + 1), f.column(e + 1) + m);
  for (int s = e + 2; s < p; ++s) {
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

/// Columns [first, last) of the lower triangle (rows from `first` on) get −L D Lᵀ of pivots
/// [from, to) in one product, L being those pivots' multipliers in rows [first, m): the sum their
/// rank-1 and rank-2 updates would have made, in another order. Pivots [from, to) hold no half of
/// a 2×2 (a pair is taken whole).
void applyPivots(DenseFront& f, int from, int to, int first, int last, const signed char* kinds) {
  const int m = f.size(), rows = m - first, cols = last - first, count = to - from;
  if (count == 0 || cols == 0) return;
  using Matrix = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  Matrix a(f.data(), m, m, Eigen::OuterStride<>(m));
  const auto l = a.block(first, from, rows, count);
  Eigen::MatrixXd ld(cols, count);  // (L D) in the rows of the updated columns
  for (int j = 0; j < count; ++j) {
    const int pivot = from + j;
    if (kinds[pivot] == 1) {
      ld.col(j) = l.col(j).head(cols) * a(pivot, pivot);
    } else if (kinds[pivot] == 2) {
      const double d11 = a(pivot, pivot), d21 = a(pivot + 1, pivot), d22 = a(pivot + 1, pivot + 1);
      ld.col(j) = l.col(j).head(cols) * d11 + l.col(j + 1).head(cols) * d21;
      ld.col(j + 1) = l.col(j).head(cols) * d21 + l.col(j + 1).head(cols) * d22;
    }
  }
  a.block(first, first, cols, cols).triangularView<Eigen::Lower>() -=
      l.topRows(cols) * ld.transpose();
  if (rows > cols)
    a.block(last, first, rows - cols, cols).noalias() -= l.bottomRows(rows - cols) * ld.transpose();
}

}  // namespace

PivotCounts eliminatePivots(DenseFront& front, int candidates, bool take_all, double u, double tiny,
                            std::vector<signed char>& kinds) {
  // Pivots are sought in a window of the candidates, [e, window), whose columns are kept up to
  // date; the pivots taken since the window last grew update the other candidates' columns in one
  // product when it grows again (a panel), and every pivot updates the rest at the end. Growing
  // the window only when it offers no acceptable pivot keeps MA27's test as it was: a candidate is
  // delayed only when no candidate at all can be taken.
  constexpr int kPanel = 32;
  const int p = candidates;
  const std::size_t kinds_begin = kinds.size();
  std::vector<double> scratch_u, scratch_v;
  std::vector<ColumnPeak> peaks;
  PivotCounts counts;
  int& e = counts.pivots;
  int window = std::min(p, kPanel), applied = 0;
  while (e < p) {
    const Choice c = choosePivot(front, e, window, tiny, peaks);
    if (c.first < 0 || (!take_all && c.quality < u)) {
      if (window == p) break;
      applyPivots(front, applied, e, window, p, kinds.data() + kinds_begin);
      applied = e;
      window = std::min(p, window + kPanel);
      continue;
    }
    front.swap(e, c.first);
    if (c.second < 0) {
      if (front.lower(e, e) < 0) ++counts.negative;
      eliminateOne(front, e, window, scratch_u);
      kinds.push_back(1);
      e += 1;
    } else {
      front.swap(e + 1, c.second == e ? c.first : c.second);
      const double a = front.lower(e, e), b = front.lower(e + 1, e), cc = front.lower(e + 1, e + 1);
      const double det = a * cc - b * b;
      counts.negative += det < 0 ? 1 : (a + cc < 0 ? 2 : 0);
      eliminateTwo(front, e, window, scratch_u, scratch_v);
      kinds.push_back(2);
      kinds.push_back(0);
      e += 2;
    }
  }
  assert(kinds.size() - kinds_begin == std::size_t(e));
  // The candidates left (delayed) are in the window, up to date: only the rest waits.
  assert(window == p || e == p);
  applyPivots(front, 0, e, p, front.size(), kinds.data() + kinds_begin);
  return counts;
}

}  // namespace jumpopt::kkt
