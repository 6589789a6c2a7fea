#include "jumpopt/report/timeline.hpp"

#include <algorithm>

#include "jumpopt/report/sequence.hpp"

namespace jumpopt::report {

std::vector<PhaseInterval> phaseIntervals(const ResultFolder& folder) {
  std::vector<PhaseInterval> out;
  if (folder.simulation && !folder.simulation->phases.empty()) {
    for (const SimulationPhase& p : folder.simulation->phases) {
      if (!(p.end_time > p.start_time)) continue;  // the empty phase a run ends with
      out.push_back({p.start_time, p.end_time, p.kind, p.kind});
    }
    return out;
  }
  if (folder.sequence) return sequencePhaseIntervals(*folder.sequence);  // a planned sequence
  if (folder.solution && folder.solution->t.size() >= 2)
    out.push_back({folder.solution->t.front(), folder.solution->t.back(), "stance", "stance"});
  return out;
}

int countKind(const std::vector<PhaseInterval>& phases, const std::string& kind) {
  return static_cast<int>(std::count_if(phases.begin(), phases.end(),
                                        [&](const PhaseInterval& p) { return p.kind == kind; }));
}

std::pair<double, double> firstCyclesWindow(const std::vector<PhaseInterval>& phases, int cycles) {
  if (phases.empty()) return {0.0, 0.0};
  const double start = phases.front().start;
  int stances = 0;
  double previous = start;
  for (const PhaseInterval& p : phases) {
    if (p.kind != "stance") continue;
    if (stances++ == cycles) return {start, p.start + 0.1 * (p.start - previous)};
    previous = p.start;
  }
  return {start, phases.back().end};
}

}  // namespace jumpopt::report
