// `jumpopt model export ROBOT.yaml --mjcf -o ROBOT.xml`: the robot for MuJoCo
// (jumpopt/mujoco/mjcf.hpp), checked by MuJoCo's own parser before it is written.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/robot_file.hpp"
#ifdef JUMPOPT_HAVE_MUJOCO
#include "jumpopt/mujoco/engine.hpp"
#endif

namespace jumpopt::cli {

namespace {

struct ExportArgs {
  std::string robot;
  std::string output;
  bool mjcf = false;
  double slope_deg = 0.0;
};

}  // namespace

void addModelExportCommand(CLI::App& model, Action& action) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd =
      model.add_subcommand("export", "Write a robot in another format (--mjcf: MuJoCo)");
  cmd->add_option("robot", args->robot, "Robot file (YAML)")->required();
  cmd->add_flag("--mjcf", args->mjcf, "MuJoCo's MJCF (docs/mujoco.md)");
  cmd->add_option("-o,--output", args->output, "Output file")->required();
  cmd->add_option("--slope", args->slope_deg, "Ground slope [deg] (MJCF)")->capture_default_str();
  cmd->callback([&action, args] {
    action = [args]() -> int {
      if (!args->mjcf) throw InputError("model export", "", "expected a format: --mjcf");
#ifdef JUMPOPT_HAVE_MUJOCO
      const Model robot = loadRobotFile(args->robot);
      mujoco::MjcfOptions options;
      options.slope = args->slope_deg * 3.14159265358979323846 / 180.0;
      const mujoco::Robot loaded(robot, options);  // MuJoCo's parser accepts it, or this throws
      io::writeFileAtomically(args->output, loaded.mjcf());
      std::cout << args->output << ": MJCF of " << robot.name << " (" << loaded.mj()->nq
                << " MuJoCo coordinates, " << loaded.mj()->nu << " motors)\n";
      return 0;
#else
      throw InputError("--mjcf", "",
                       "this jumpopt was built without MuJoCo (scripts/setup.sh installs it)");
#endif
    };
  });
}

}  // namespace jumpopt::cli
