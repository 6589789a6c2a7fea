// `jumpopt model ...`: inspect and validate robot description files, import a URDF as a robot
// file and export a robot as URDF (the library's jumpopt::urdf does the work).

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/urdf/urdf_export.hpp"
#include "jumpopt/urdf/urdf_import.hpp"
#include "urdf_flags.hpp"

namespace jumpopt::cli {

namespace {

bool isUrdfPath(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".urdf") == 0;
}

std::string withoutLastNewline(std::string text) {
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

}  // namespace

void writeOrPrint(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text;
  } else {
    io::writeFileAtomically(path, text);
    std::cerr << "wrote " << path << "\n";
  }
}

void addModelCommands(CLI::App& app, Action& action) {
  CLI::App* model = app.add_subcommand("model", "Inspect, validate, import and export robots");
  model->require_subcommand(1);

  // Option values live as long as the App (the callbacks run during parsing).
  auto describe_path = std::make_shared<std::string>();
  auto describe_flags = std::make_shared<ImportFlags>();
  CLI::App* describe = model->add_subcommand(
      "describe", "Print a robot's coordinates, actuators, feet, guides and a sanity check; for "
                  "a .urdf also what its import merged, locked, dropped and assumed");
  describe->add_option("robot", *describe_path, "Robot file (YAML) or URDF (.urdf)")->required();
  addImportFlags(*describe, *describe_flags);
  describe->callback([&action, describe_path, describe_flags] {
    action = [describe_path, describe_flags] {
      urdf::ImportReport report;
      const bool is_urdf = isUrdfPath(*describe_path);
      const Model robot =
          is_urdf ? urdf::loadUrdfFile(*describe_path, toOptions(*describe_flags), &report)
                  : loadRobotFile(*describe_path);
      std::cout << "file: " << io::terminalText(*describe_path) << "\n"
                << io::terminalText(describeRobot(robot));
      if (is_urdf) std::cout << io::terminalText(report.text());
      return 0;
    };
  });

  auto check_path = std::make_shared<std::string>();
  CLI::App* check = model->add_subcommand("check", "Validate a robot file; exit 1 if invalid");
  check->add_option("robot", *check_path, "Robot file (YAML)")->required();
  check->callback([&action, check_path] {
    action = [check_path] {
      const Model robot = loadRobotFile(*check_path);
      std::cout << fmt::format("{}: ok ({} coordinates, {} actuators, {} feet)\n",
                               io::terminalText(*check_path), robot.dof(), robot.actuatorCount(),
                               robot.feet.size());
      return 0;
    };
  });

  auto import_paths = std::make_shared<std::pair<std::string, std::string>>();
  auto import_flags = std::make_shared<ImportFlags>();
  CLI::App* importer =
      model->add_subcommand("import",
                            "Write the robot file of a URDF's planar model (docs/urdf.md)");
  importer->add_option("urdf", import_paths->first, "URDF file")->required();
  importer->add_option("-o,--output", import_paths->second,
                       "Robot file to write (default: stdout)");
  addImportFlags(*importer, *import_flags);
  importer->callback([&action, import_paths, import_flags] {
    action = [import_paths, import_flags] {
      urdf::ImportReport report;
      const Model robot =
          urdf::loadUrdfFile(import_paths->first, toOptions(*import_flags), &report);
      const std::string comment = "Imported by jumpopt model import from " + import_paths->first +
                                  "\n" + withoutLastNewline(report.text());
      writeOrPrint(import_paths->second, robotFileText(robot, comment));
      return 0;
    };
  });

  addModelExportCommand(*model, action);  // --urdf and --mjcf: model_export_command.cpp
}

}  // namespace jumpopt::cli
