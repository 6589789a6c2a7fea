#pragma once
/// @file
/// The phases of a run as a list of time intervals, for the time plots' shaded bands: a
/// simulation's stance and flight phases today; a multi-phase plan can pass its own (each
/// interval a kind, which picks the band's colour, and a label, which names it).

#include <string>
#include <utility>
#include <vector>

#include "jumpopt/report/results.hpp"

namespace jumpopt::report {

struct PhaseInterval {
  double start = 0.0, end = 0.0;  ///< [s]
  std::string kind;               ///< "stance", "flight", or a multi-phase task's own kind
  std::string label;              ///< what the band is called ("stance", "flight (rear feet)")
};

/// The simulation's phases (stance and flight, in order), else one stance over the solution's
/// knots; empty when the folder has neither.
std::vector<PhaseInterval> phaseIntervals(const ResultFolder& folder);

/// The number of intervals of `kind`.
int countKind(const std::vector<PhaseInterval>& phases, const std::string& kind);

/// The time window of the first `cycles` cycles, a cycle running from one stance's start to the
/// next's: from the first interval's start to a tenth of a cycle past the start of stance number
/// cycles + 1; the whole list's span when it has no more stances than that.
std::pair<double, double> firstCyclesWindow(const std::vector<PhaseInterval>& phases, int cycles);

}  // namespace jumpopt::report
