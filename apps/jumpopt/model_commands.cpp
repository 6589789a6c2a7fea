// `jumpopt model ...`: inspect and validate robot description files.

#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "jumpopt/io/robot_file.hpp"

namespace jumpopt::cli {

void addModelCommands(CLI::App& app, Action& action) {
  CLI::App* model = app.add_subcommand("model", "Inspect and validate robot description files");
  model->require_subcommand(1);

  // Option values live as long as the App (the callbacks run during parsing).
  auto describe_path = std::make_shared<std::string>();
  CLI::App* describe = model->add_subcommand(
      "describe", "Print a robot's coordinates, actuators, feet, guides and a sanity check");
  describe->add_option("robot", *describe_path, "Robot file (YAML)")->required();
  describe->callback([&action, describe_path] {
    action = [describe_path] {
      const Model robot = loadRobotFile(*describe_path);
      std::cout << "file: " << *describe_path << "\n" << describeRobot(robot);
      return 0;
    };
  });

  auto check_path = std::make_shared<std::string>();
  CLI::App* check = model->add_subcommand("check", "Validate a robot file; exit 1 if invalid");
  check->add_option("robot", *check_path, "Robot file (YAML)")->required();
  check->callback([&action, check_path] {
    action = [check_path] {
      const Model robot = loadRobotFile(*check_path);
      std::cout << fmt::format("{}: ok ({} coordinates, {} actuators, {} feet)\n", *check_path,
                               robot.dof(), robot.actuatorCount(), robot.feet.size());
      return 0;
    };
  });

  addModelExportCommand(*model, action);
}

}  // namespace jumpopt::cli
