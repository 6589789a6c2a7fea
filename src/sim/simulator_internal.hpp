#pragma once
// Library-internal entry points of the simulator (not installed).

#include "jumpopt/sim/simulator.hpp"

namespace jumpopt::sim {

/// sim::simulate appending to `into` instead of returning a new result: the run's phases, events
/// and history samples are pushed onto `into`'s (times shifted by `time_offset`, phase indices
/// continuing after `into`'s phases), its steps and evaluations added, and its status, message
/// and ground replace `into`'s. For runs chained one after the other (the gait's cycles): the
/// history is written once, where it ends up, instead of into a result of its own that is then
/// copied over (with the history at every step that copy cost more than the integration).
void simulateAppend(SimulationResult& into, double time_offset, const Model& model,
                    const State& initial, const std::vector<int>& initial_stance,
                    const Controller& stance, const Controller& flight,
                    const SimulationOptions& options);

}  // namespace jumpopt::sim
