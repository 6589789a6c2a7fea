#include "ma27_entry.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

namespace jumpopt::kkt {
namespace {

/// What the entry points write into IKEEP (after analyse) and IW (after factor): an id and its
/// check word, so that an array the registry did not write is recognized.
constexpr int kStateInts = 2;
constexpr std::uint32_t kCheck = 0x6b6e6f74u;  // "knot"
constexpr std::size_t kKeptAnalyses = 16;

int checkWord(int id) { return static_cast<int>(static_cast<std::uint32_t>(id) ^ kCheck); }

struct Registry {
  std::mutex mutex;
  std::map<int, std::shared_ptr<BlockLdlt>> solvers;
  std::map<int, long> last_use;
  int next_id = 1;
  long clock = 0;
  Ma27Statistics statistics;

  int add(std::shared_ptr<BlockLdlt> solver) {
    const std::lock_guard<std::mutex> lock(mutex);
    while (solvers.size() >= kKeptAnalyses) {
      const auto oldest = std::min_element(last_use.begin(), last_use.end(),
                                           [](auto& a, auto& b) { return a.second < b.second; });
      solvers.erase(oldest->first);
      last_use.erase(oldest);
    }
    const int id = next_id++;
    solvers[id] = std::move(solver);
    last_use[id] = ++clock;
    return id;
  }

  /// The solver whose id `state` holds, or null if it holds none (or a dropped one).
  std::shared_ptr<BlockLdlt> find(const int* state) {
    if (state[1] != checkWord(state[0])) return nullptr;
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = solvers.find(state[0]);
    if (it == solvers.end()) return nullptr;
    last_use[it->first] = ++clock;
    return it->second;
  }
};

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace

Ma27Statistics lastMa27Statistics() {
  const std::lock_guard<std::mutex> lock(registry().mutex);
  return registry().statistics;
}

}  // namespace jumpopt::kkt

using jumpopt::kkt::BlockLdlt;
using jumpopt::kkt::registry;

extern "C" {

void jumpopt_kkt_ma27id(int* icntl, double* cntl) {
  // MA27's defaults in the entries that exist (30 and 5); only CNTL(1), u, is read here.
  std::fill_n(icntl, 30, 0);
  icntl[0] = 6;
  icntl[1] = 6;
  std::fill_n(cntl, 5, 0.0);
  cntl[0] = 0.1;
}

void jumpopt_kkt_ma27ad(int* n, int* nz, const int* irn, const int* icn, int* /*iw*/, int* /*liw*/,
                        int* ikeep, int* /*iw1*/, int* nsteps, int* /*iflag*/, int* /*icntl*/,
                        double* /*cntl*/, int* info, double* ops) {
  std::fill_n(info, 20, 0);
  if (*n < 1 || *nz < 0) {
    info[0] = *n < 1 ? -1 : -2;
    return;
  }
  auto solver = std::make_shared<BlockLdlt>(*n, *nz, irn, icn);
  const int id = registry().add(solver);
  // IKEEP holds 3N integers, N ≥ 1: room for the id and its check word.
  ikeep[0] = id;
  ikeep[1] = jumpopt::kkt::checkWord(id);
  info[4] = std::max(*nz, 1);  // LA: the entries; the factor is kept in the solver
  info[5] = jumpopt::kkt::kStateInts;
  *nsteps = 1;
  *ops = 0;
}

void jumpopt_kkt_ma27bd(int* n, int* nz, const int* /*irn*/, const int* /*icn*/, double* a,
                        int* /*la*/, int* iw, int* liw, int* ikeep, int* /*nsteps*/, int* maxfrt,
                        int* /*iw1*/, int* /*icntl*/, double* cntl, int* info) {
  std::fill_n(info, 20, 0);
  *maxfrt = 1;
  if (*liw < jumpopt::kkt::kStateInts) {
    info[0] = -3;
    info[1] = jumpopt::kkt::kStateInts;
    return;
  }
  const std::shared_ptr<BlockLdlt> solver = registry().find(ikeep);
  if (!solver || solver->structure().n != *n || solver->entryCount() != *nz) {
    info[0] = -1;  // not analysed here, or dropped: IPOPT stops with a fatal error
    return;
  }
  const jumpopt::kkt::FactorResult result = solver->factor(a, cntl[0]);
  iw[0] = ikeep[0];
  iw[1] = ikeep[1];
  info[14] = result.negative_eigenvalues;
  if (result.singular()) {
    info[0] = 3;
    info[1] = *n - result.zero_pivots;
  }
  const std::lock_guard<std::mutex> lock(registry().mutex);
  auto& statistics = registry().statistics;
  ++statistics.factorizations;
  statistics.delayed_pivots = result.delayed_pivots;
  statistics.largest_front = result.largest_front;
  statistics.blocks = solver->structure().blockCount();
  statistics.border = solver->structure().borderSize();
  static const bool trace = std::getenv("JUMPOPT_KKT_TRACE") != nullptr;
  if (trace)
    std::fprintf(stderr, "knot: n %d blocks %d border %d delayed %d front %d neg %d zero %d u %g\n",
                 *n, statistics.blocks, statistics.border, result.delayed_pivots,
                 result.largest_front, result.negative_eigenvalues, result.zero_pivots, cntl[0]);
}

void jumpopt_kkt_ma27cd(int* n, double* /*a*/, int* /*la*/, int* iw, int* /*liw*/, double* /*w*/,
                        int* /*maxfrt*/, double* rhs, int* /*iw1*/, int* /*nsteps*/, int* /*icntl*/,
                        double* /*cntl*/) {
  const std::shared_ptr<BlockLdlt> solver = registry().find(iw);
  // MA27CD has no status argument; a factor that is gone leaves a NaN, which IPOPT rejects.
  if (!solver) {
    std::fill_n(rhs, *n, std::numeric_limits<double>::quiet_NaN());
    return;
  }
  solver->solve(rhs);
}
}
