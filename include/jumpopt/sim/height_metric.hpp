#pragma once
/// @file
/// What a jump's height h_max measures: the one choice shared by the simulation-based search
/// (grid_search.hpp) and the trajectory optimizer's task (trajopt::JumpTask). Each keeps its own
/// default: the search the CoM (the paper's eq. 10), the task the body (eq. 11).

#include <optional>
#include <string_view>

namespace jumpopt::sim {

/// The ballistic apex of the take-off state, with g_eff = g + d_f / m_total for a guide friction
/// d_f (with d_f = 0 it is the flight's apex for the CoM).
enum class HeightMetric {
  Body,          ///< the body: z + ż² / (2 g_eff), eq. (11), the paper's Fig. 7 metric
  CentreOfMass,  ///< the centre of mass: z_c + ż_c² / (2 g_eff), eq. (10)
};

/// The name in task files, on the command line, in solution.json and search.json: body | com.
inline const char* toString(HeightMetric metric) {
  return metric == HeightMetric::Body ? "body" : "com";
}

/// The metric of a name toString() gives; none for any other text.
inline std::optional<HeightMetric> heightMetricFromName(std::string_view name) {
  for (const HeightMetric metric : {HeightMetric::Body, HeightMetric::CentreOfMass}) {
    if (name == toString(metric)) return metric;
  }
  return std::nullopt;
}

}  // namespace jumpopt::sim
