// `jumpopt model export ROBOT.yaml --urdf|--mjcf [-o FILE]`: a robot in another format, one flag
// per format, each written by its own library call: URDF (jumpopt/urdf/urdf_export.hpp,
// readable by `model import`) and MuJoCo's MJCF (jumpopt/mujoco/mjcf.hpp, checked by MuJoCo's
// own parser before it is written).
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include "commands.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/urdf/urdf_export.hpp"
#ifdef JUMPOPT_HAVE_MUJOCO
#include "jumpopt/mujoco/engine.hpp"
#endif

namespace jumpopt::cli {

namespace {

struct ExportArgs {
  std::string robot;
  std::string output;  ///< empty or "-": stdout
  bool urdf = false;
  bool mjcf = false;
  double slope_deg = 0.0;
};

std::string mjcfText(const Model& robot, double slope_deg) {
#ifdef JUMPOPT_HAVE_MUJOCO
  mujoco::MjcfOptions options;
  options.slope = slope_deg * std::numbers::pi / 180.0;
  const mujoco::Robot loaded(robot, options);  // MuJoCo's parser accepts it, or this throws
  std::cerr << "MJCF of " << robot.name << ": " << loaded.mj()->nq << " MuJoCo coordinates, "
            << loaded.mj()->nu << " motors\n";
  return loaded.mjcf();
#else
  (void)robot;
  (void)slope_deg;
  throw InputError("--mjcf", "",
                   "this jumpopt was built without MuJoCo (scripts/setup.sh installs it)");
#endif
}

}  // namespace

void addModelExportCommand(CLI::App& model, Action& action) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd =
      model.add_subcommand("export", "Write a robot in another format (--urdf or --mjcf)");
  cmd->add_option("robot", args->robot, "Robot file (YAML)")->required();
  cmd->add_flag("--urdf", args->urdf, "URDF (x-z plane), readable by model import (docs/urdf.md)");
  CLI::Option* mjcf = cmd->add_flag("--mjcf", args->mjcf, "MuJoCo's MJCF (docs/mujoco.md)");
  cmd->add_option("-o,--output", args->output, "File to write (default: stdout)");
  cmd->add_option("--slope", args->slope_deg, "Ground slope [deg] (MJCF)")
      ->capture_default_str()
      ->needs(mjcf);  // the URDF has no ground: a slope there would be ignored
  cmd->callback([&action, args] {
    if (args->urdf == args->mjcf)
      throw CLI::ValidationError("model export", "give one format: --urdf or --mjcf");
    action = [args]() -> int {
      const Model robot = loadRobotFile(args->robot);
      writeOrPrint(args->output,
                   args->urdf ? urdf::exportUrdf(robot) : mjcfText(robot, args->slope_deg));
      return 0;
    };
  });
}

}  // namespace jumpopt::cli
