#pragma once
// The task file's terrain (issue 21): `terrain:` (steps, keep-out boxes, smoothing), each
// phase's `surface:` and `landing_targets:`. Private to the task-file reader (task_file.cpp),
// the one reader of task files; docs/formats.md documents the keys.
#include "jumpopt/trajopt/jump_task.hpp"
#include "yaml_reader.hpp"

namespace jumpopt::io {

/// `terrain: {steps: [...], keep_out: [...], smoothing}` into task.terrain, checked
/// (checkTerrain) with the errors' lines.
void readTerrain(const YamlValue& value, trajopt::JumpTask& task);
/// Each `phases[i].surface:` (a step's name or "ground") into task.phases[i].surface, after the
/// phases and the terrain are read. A phase that names a surface must start with a touch-down,
/// or be the first phase.
void readPhaseSurfaces(const YamlValue& phases, trajopt::JumpTask& task);
/// `landing_targets: [{point, at, x, z, tolerance}]` into task.landing_targets (a sequence's).
void readLandingTargets(const YamlValue& value, trajopt::JumpTask& task);

}  // namespace jumpopt::io
