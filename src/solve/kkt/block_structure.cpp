#include "block_structure.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

namespace jumpopt::kkt {
namespace {

/// Adjacency lists without self loops or duplicates.
std::vector<std::vector<int>> adjacency(int n, int nz, const int* rows, const int* cols) {
  std::vector<std::vector<int>> adj(n);
  for (int e = 0; e < nz; ++e) {
    const int i = rows[e] - 1, j = cols[e] - 1;
    if (i < 0 || j < 0 || i >= n || j >= n || i == j) continue;
    adj[i].push_back(j);
    adj[j].push_back(i);
  }
  for (auto& list : adj) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return adj;
}

/// The border's candidates: rows whose degree is far above the typical row's. A knot's variables
/// meet a few dozen others; a design variable meets every knot, so its degree grows with the knot
/// count. The factor 4 over the median and the floor of 24 keep most of a knot's own rows out;
/// the rows of a wide robot's dynamics (a mass matrix's row meets every coordinate of two knots
/// and their midpoint) can still pass, which keepFarReaching sorts out.
std::vector<bool> highDegreeRows(const std::vector<std::vector<int>>& adj) {
  const int n = static_cast<int>(adj.size());
  std::vector<int> degree(n);
  for (int i = 0; i < n; ++i) degree[i] = static_cast<int>(adj[i].size());
  std::vector<int> sorted = degree;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const int threshold = std::max(24, 4 * sorted[n / 2]);
  std::vector<bool> high(n, false);
  for (int i = 0; i < n; ++i) high[i] = degree[i] > threshold;
  return high;
}

/// Breadth-first levels from `root` over the non-border rows; returns the last row reached (a
/// far end of the component) and appends the visit order to `visit`.
int breadthFirst(int root, const std::vector<std::vector<int>>& adj, const std::vector<bool>& skip,
                 std::vector<int>& mark, int stamp, std::vector<int>& visit) {
  std::queue<int> queue;
  queue.push(root);
  mark[root] = stamp;
  int last = root;
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop();
    visit.push_back(i);
    last = i;
    std::vector<int> next;
    for (int j : adj[i])
      if (!skip[j] && mark[j] != stamp) {
        mark[j] = stamp;
        next.push_back(j);
      }
    std::sort(next.begin(), next.end(),
              [&](int a, int b) { return adj[a].size() < adj[b].size(); });
    for (int j : next) queue.push(j);
  }
  return last;
}

/// Reverse Cuthill–McKee over the non-border rows, one component at a time, each started from a
/// far end (the last row of a breadth-first search from its lowest-degree row).
std::vector<int> reverseCuthillMcKee(const std::vector<std::vector<int>>& adj,
                                     const std::vector<bool>& border) {
  const int n = static_cast<int>(adj.size());
  std::vector<int> mark(n, -1), done(n, 0), order, scratch;
  int stamp = 0;
  for (int start = 0; start < n; ++start) {
    if (border[start] || done[start]) continue;
    scratch.clear();
    const int far = breadthFirst(start, adj, border, mark, stamp++, scratch);
    std::vector<int> component;
    breadthFirst(far, adj, border, mark, stamp++, component);
    for (int i : component) done[i] = 1;
    order.insert(order.end(), component.rbegin(), component.rend());
  }
  return order;
}

/// The border: of the high-degree rows, those whose neighbours in the chain (ordered without any
/// of them) lie far apart. A design variable meets every knot, so its neighbours span the chain;
/// a knot's own dense row meets its knot and the next, a span like an ordinary row's. A row kept
/// in the chain widens the fronts over its span; one in the border widens every front by one. So
/// a row goes to the border when its span exceeds four times the median row's (the band), and at
/// most about 2√n rows do, widest first (the border's own factor is dense).
std::vector<bool> keepFarReaching(const std::vector<std::vector<int>>& adj,
                                  const std::vector<bool>& high, const std::vector<int>& order) {
  const int n = static_cast<int>(adj.size());
  std::vector<int> position(n, -1);
  for (int p = 0; p < static_cast<int>(order.size()); ++p) position[order[p]] = p;
  auto span = [&](int i) {
    int first = n, last = -1;
    for (int j : adj[i])
      if (position[j] >= 0)
        first = std::min(first, position[j]), last = std::max(last, position[j]);
    return last >= first ? last - first : 0;
  };
  std::vector<int> spans;
  for (int i : order) spans.push_back(span(i));
  if (spans.empty()) return high;
  std::nth_element(spans.begin(), spans.begin() + spans.size() / 2, spans.end());
  const int band = std::max(1, spans[spans.size() / 2]);
  std::vector<std::pair<int, int>> wide;  // (span, row)
  for (int i = 0; i < n; ++i)
    if (high[i] && span(i) > 4 * band) wide.emplace_back(span(i), i);
  std::sort(wide.begin(), wide.end(), std::greater<>());
  const auto limit = static_cast<std::size_t>(2 * std::sqrt(static_cast<double>(n)) + 1);
  if (wide.size() > limit) wide.resize(limit);
  std::vector<bool> border(n, false);
  for (const auto& [width, i] : wide) border[i] = true;
  return border;
}

/// Cuts the chain [0, chain_size) so that the entries of block k reach at most into block k + 1.
/// reach[p]: the last chain position coupled to position p (p itself if none later). Blocks are
/// at least `min_block` long: smaller ones would cost more in calls than they save in flops.
std::vector<int> cutBlocks(const std::vector<int>& reach, int chain_size) {
  constexpr int min_block = 8;
  std::vector<int> start{0};
  if (chain_size == 0) return start;
  int next_end = std::min(chain_size, min_block);  // end of the block after the current one
  int current = 0;
  while (start.back() < chain_size) {
    const int begin = start[current];
    const int end = std::min(chain_size, std::max(next_end, begin + 1));
    start.push_back(end);
    int far = end;
    for (int p = begin; p < end; ++p) far = std::max(far, reach[p] + 1);
    next_end = std::min(chain_size, std::max(far, end + min_block));
    ++current;
  }
  return start;
}

}  // namespace

BlockStructure analyseStructure(int n, int nz, const int* rows, const int* cols) {
  assert(n >= 0 && nz >= 0);
  BlockStructure s;
  s.n = n;
  if (n == 0) {
    s.block_start = {0};
    return s;
  }
  const auto adj = adjacency(n, nz, rows, cols);
  // Ordered twice: once without the high-degree rows to measure their spans, once without the
  // border found from them.
  const std::vector<bool> high = highDegreeRows(adj);
  const std::vector<bool> border = keepFarReaching(adj, high, reverseCuthillMcKee(adj, high));
  s.order = reverseCuthillMcKee(adj, border);
  s.chain_size = static_cast<int>(s.order.size());
  for (int i = 0; i < n; ++i)
    if (border[i]) s.order.push_back(i);
  s.position.assign(n, 0);
  for (int p = 0; p < n; ++p) s.position[s.order[p]] = p;

  std::vector<int> reach(s.chain_size);
  for (int p = 0; p < s.chain_size; ++p) {
    reach[p] = p;
    for (int j : adj[s.order[p]])
      if (s.position[j] < s.chain_size) reach[p] = std::max(reach[p], s.position[j]);
  }
  s.block_start = cutBlocks(reach, s.chain_size);
  return s;
}

}  // namespace jumpopt::kkt
