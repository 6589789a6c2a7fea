#pragma once
// What the sweep runner and the design-study runner share: the overrides every point of a run
// takes from the command line, and the solving of a shard's points, in this process or as
// warm-started chains in worker processes. Each runner's state (SweepRunState, StudyRunState)
// decides the points, their blocks, their warm starts and their rows; these templates only
// drive it, so that both runners stop, fail and record the same way.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "jumpopt/io/process_pool.hpp"
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/task_settings.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace jumpopt::study::detail {

/// The task overrides of a run's options (--knots, --friction, --set, --motor-envelope) applied
/// to `file`, and --starts and --print-level checked; errors name the option. `Setup` is a
/// SweepSetup or a StudySetup.
template <class Setup>
void applyRunOverrides(TaskFile& file, const Setup& setup) {
  if (setup.knots) file.task.knots = checkedWholeNumber("--knots", *setup.knots, 2, 2000);
  if (setup.starts) checkedWholeNumber("--starts", *setup.starts, 1, 10000);
  if (setup.print_level) checkedWholeNumber("--print-level", *setup.print_level, 0, 12);
  if (setup.friction) applyGuideFriction(file, *setup.friction, "--friction");
  applySettings(file, setup.sets, "--set");
  applyMotorEnvelope(file.task, setup.motor_envelope, "--motor-envelope");
}

/// How each point of the run is solved: the task's solver settings with the run's options.
template <class Setup>
trajopt::SweepPointOptions runPointOptions(const TaskFile& file, const Setup& setup) {
  trajopt::SweepPointOptions point;
  point.solver = file.solver;
  if (setup.print_level) point.solver->print_level = *setup.print_level;
  if (setup.starts) point.starts = *setup.starts;
  point.verify = !setup.no_verify;
  point.multipliers = !setup.primal_only;
  return point;
}

/// The points of each block, each block solved in a worker process; rows recorded as they come.
/// Returns the workers' failures as one text (empty: none).
template <class State>
std::string runBlocksInWorkers(State& state, const io::StopToken& stop) {
  std::vector<std::vector<int>> blocks(state.workers());
  for (int k : state.todo()) blocks[state.blockOf(k)].push_back(k);
  blocks.erase(std::remove_if(blocks.begin(), blocks.end(),
                              [](const auto& b) { return b.empty(); }),
               blocks.end());
  const auto wire = state.wire();
  io::ProcessPoolJobs jobs;
  jobs.count = static_cast<int>(blocks.size());
  jobs.max_parallel = jobs.count;
  jobs.run = [&](int job, const io::SendMessage& send, const io::StopToken& worker_stop) {
    for (int k : blocks[job]) {
      if (worker_stop.requested()) break;
      if (!send(wire.encode(state.solvePoint(k)))) return 4;  // the parent stopped reading
    }
    return 0;
  };
  jobs.receive = [&](int, std::string_view payload) { state.record(wire.decode(payload)); };
  const std::vector<std::string> failures = io::runInWorkerProcesses(jobs, stop);
  std::string failure;
  for (std::size_t b = 0; b < failures.size(); ++b) {
    if (failures[b].empty()) continue;
    if (!failure.empty()) failure += "; ";
    failure += fmt::format("the worker for points {} to {}: {}", blocks[b].front(),
                           blocks[b].back(), failures[b]);
  }
  return failure;
}

/// Solves the shard's points left (state.todo()): in this process with one worker, else in
/// worker processes; stops after the current point when `stop` is requested. Returns the
/// workers' failures (empty: none).
template <class State>
std::string solveShardPoints(State& state, const io::StopToken& stop) {
  if (state.workers() > 1) return runBlocksInWorkers(state, stop);
  for (int k : state.todo()) {
    if (stop.requested()) break;
    state.record(state.solvePoint(k));
  }
  return {};
}

}  // namespace jumpopt::study::detail
