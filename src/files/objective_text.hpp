#pragma once
// The objective's name as the result files write it, "a + 2 x (b)", from its weighted terms
// (internal; objectiveName and sequenceObjectiveName share it).
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace jumpopt::files::detail {

/// The terms of nonzero weight joined by " + ", a weight other than 1 written before its term;
/// "0 (feasibility only)" when no term has a weight (a task with a goal height and no weight:
/// any feasible jump to the goal).
inline std::string objectiveText(const std::vector<std::pair<double, std::string>>& terms) {
  std::string out;
  for (const auto& [weight, name] : terms) {
    if (weight == 0.0) continue;
    out += out.empty() ? "" : " + ";
    out += weight == 1.0 ? name : fmt::format("{:g} x ({})", weight, name);
  }
  return out.empty() ? std::string("0 (feasibility only)") : out;
}

}  // namespace jumpopt::files::detail
