#pragma once
// Task files of the two-DOF leg on terrain for the terrain tests (test_terrain_task.cpp,
// test_sequence_terrain.cpp): the forward jump of examples/tasks/two_dof_leg_forward_jump.yaml
// with a platform, keys added per test.
#include <string>

#include "../test_support.hpp"
#include "jumpopt/io/task_file.hpp"

namespace jumpopt::trajopt::test_terrain {

inline const std::string kTasks = std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks";

/// The two-DOF leg's forward jump (examples/tasks/two_dof_leg_forward_jump.yaml) with `extra`
/// keys, the landing phase's own keys `land` and the flight's `flight` (", key: value").
inline std::string platformTask(const std::string& extra, const std::string& land = "surface: box",
                                int knots = 8, const std::string& flight = "") {
  const std::string n = std::to_string(knots);
  return "robot: ../../robots/two_dof_leg.yaml\n"
         "phases:\n"
         "  - {name: push, contacts: [foot], duration: {min: 0.05, max: 0.3, initial: 0.12}, "
         "knots: " +
         n +
         "}\n"
         "  - {name: flight, contacts: [], duration: {min: 0.05, max: 0.5, initial: 0.2}, "
         "knots: " +
         n + flight +
         "}\n"
         "  - {name: land, contacts: [foot], duration: {min: 0.1, max: 0.4, initial: 0.2}, "
         "knots: " +
         n + ", " + land +
         "}\n"
         "objective: {distance: 1.0}\n"
         "order: 3\n"
         "torque_regularization: 1e-4\n"
         "feet: {foot: {x: 0.0}}\n"
         "initial_body_height: {initial: 0.2, free: true, bounds: [0.05, 0.4]}\n"
         "seed_posture: {z: 0.2, hip: -0.8, knee: 1.8}\n"
         "ground: {mu: 1.0}\n"
         "solver: {tolerance: 1e-6, max_iterations: 3000}\n" +
         extra;
}

inline const std::string kPlatform =
    "terrain:\n"
    "  steps: [{name: box, x: [0.1, 0.25], height: 0.05, mu: 0.6}]\n";

inline TaskFile parse(const std::string& yaml) { return parseTaskFile(yaml, "task.yaml", kTasks); }
inline std::string parseError(const std::string& yaml) {
  return test::errorOf([&] { parse(yaml); });
}

}  // namespace jumpopt::trajopt::test_terrain
