#pragma once
// The paper's Sec. IV-B task built in code (the task file of examples/ says the same in YAML).
#include <string>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/trajopt/jump_task.hpp"

namespace jumpopt::test {

inline trajopt::JumpTask singleLegMaxHeightTask(int knots = 15, int order = 5) {
  trajopt::JumpTask task;
  task.name = "single_dof_leg_max_height";
  task.model = loadRobotFile(std::string(JUMPOPT_SOURCE_DIR) + "/robots/single_dof_leg.yaml");
  task.stance_feet = {0};
  task.knots = knots;
  task.order = order;
  task.objective.body_height = 1.0;
  task.duration = {0.09, 0.03, 0.2, true};
  task.foot_x = {{0.0775, 0.0, 0.3, true}};
  task.initial_body_height = {0.03, 0.03, 0.35, true};
  task.seed_posture = DofVector<double>::Zero(task.model.dof());
  task.seed_posture << 0.0, 0.03, -1.0, 2.7;
  return task;
}

}  // namespace jumpopt::test
