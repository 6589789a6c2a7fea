// `jumpopt validate OUTDIR --engine mujoco`: replays a solution in MuJoCo (jumpopt/mujoco/validate.hpp)
// and writes OUTDIR/mujoco.json and OUTDIR/mujoco.csv. A thin layer: the library does the work.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/report/results.hpp"
#ifdef JUMPOPT_HAVE_MUJOCO
#include "jumpopt/mujoco/validate.hpp"
#endif

namespace jumpopt::cli {

namespace {

struct ValidateArgs {
  std::string dir;
  std::string engine = "mujoco";
  bool tracking = false;
  int jumps = 1;
  double timestep = 0.0;  ///< 0: the library's default
  std::string integrator;
};

#ifdef JUMPOPT_HAVE_MUJOCO
std::string ms(double seconds) {
  return std::isfinite(seconds) ? fmt::format("{:.2f} ms", 1e3 * seconds) : "-";
}
std::string m(double metres) {
  return std::isfinite(metres) ? fmt::format("{:.5f} m", metres) : "-";
}

void printResult(const mujoco::ValidationResult& r, const report::SolutionData& s,
                 const report::SimulationData* sim) {
  std::cout << fmt::format("engine      {} (timestep {} s, {}{})\n", r.engine,
                           r.options.contact.timestep, r.options.contact.integrator,
                           r.options.tracking ? ", joint tracking" : ", open loop");
  std::cout << fmt::format("status      {}{}\n", r.status,
                           r.message.empty() ? "" : " (" + r.message + ")");
  std::cout << fmt::format("                      mujoco        simulator     nlp\n");
  std::cout << fmt::format("take-off    {:>14}  {:>12}  {:>12} (T)\n", ms(r.take_off_time),
                           ms(sim ? sim->take_off_time : NAN), ms(s.T));
  std::cout << fmt::format("CoM apex    {:>14}  {:>12}\n", m(r.com_apex),
                           m(sim ? sim->com_apex : NAN));
  std::cout << fmt::format("body apex   {:>14}  {:>12}\n", m(r.body_apex),
                           m(sim ? sim->body_apex : NAN));
  std::cout << fmt::format("eq. 10/11   {:>14}  {:>12}  {:>12} (ballistic CoM)\n",
                           m(r.ballistic_com_apex), m(sim ? sim->ballistic_com_apex : NAN),
                           m(s.h_max_predicted));
  std::cout << fmt::format("energy      {:>12.4f} J  {:>12}  {:>10.4f} J\n", r.stance_energy, "",
                           s.energy);
  std::cout << fmt::format("peak force  {:>12.2f} N\n", r.peak_normal_force);
  std::cout << fmt::format("slip        {:.3g} m, deepest penetration {:.3g} m\n", r.max_slip,
                           r.max_penetration);
  if (r.options.jumps > 1)
    std::cout << fmt::format("jumps       {} of {}\n", r.jumps_completed, r.options.jumps);
}

int runValidate(const ValidateArgs& args) {
  if (args.engine != "mujoco")
    throw InputError("--engine", "", "expected mujoco, got '" + args.engine + "'");
  const std::filesystem::path dir(args.dir);
  const report::SolutionData solution = files::readSolutionJson(dir / "solution.json");
  std::optional<report::SimulationData> simulation;
  std::error_code ec;
  if (std::filesystem::is_regular_file(dir / "simulation.json", ec))
    simulation = files::readSimulationJson(dir / "simulation.json");
  const report::SimulationData* sim = simulation ? &*simulation : nullptr;
  const Model model = mujoco::resultFolderModel(dir, sim);
  mujoco::ValidateOptions options;
  options.tracking = args.tracking || args.jumps > 1;
  if (args.jumps < 1 || args.jumps > 1000)
    throw InputError("--jumps", "", "expected a whole number from 1 to 1000");
  options.jumps = args.jumps;
  if (args.timestep != 0.0) {
    if (!(args.timestep > 0 && args.timestep <= 1e-2))
      throw InputError("--timestep", "", "expected (0, 0.01] s");
    options.contact.timestep = args.timestep;
  }
  if (!args.integrator.empty()) {
    if (args.integrator != "Euler" && args.integrator != "RK4")
      throw InputError("--integrator", "", "expected Euler or RK4");
    options.contact.integrator = args.integrator;
  }
  if (sim && std::isfinite(sim->ground_slope)) options.slope = sim->ground_slope;
  if (sim && sim->mu) options.mu = *sim->mu;
  const mujoco::ValidationResult result = mujoco::validate(solution, model, options);
  mujoco::writeValidationFiles(dir, result, solution, sim);
  printResult(result, solution, sim);
  std::cout << "results     " << (dir / "mujoco.json").string() << ", "
            << (dir / "mujoco.csv").string() << "\n";
  return result.ok() ? 0 : 1;
}
#endif

}  // namespace

void addValidateCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd =
      app.add_subcommand("validate", "Replay a solution (OUTDIR/solution.json) in MuJoCo; writes "
                                     "OUTDIR/mujoco.json and mujoco.csv");
  cmd->add_option("dir", args->dir, "Result folder of `jumpopt solve`")->required();
  cmd->add_option("--engine", args->engine, "Physics engine: mujoco")->capture_default_str();
  cmd->add_flag("--tracking", args->tracking,
                "Joint PD on the planned joint angles (else open loop)");
  cmd->add_option("--jumps", args->jumps, "Touch-downs to replay (a gait; implies --tracking)")
      ->capture_default_str();
  cmd->add_option("--timestep", args->timestep, "MuJoCo timestep [s] (default 1e-4)");
  cmd->add_option("--integrator", args->integrator, "Euler (default) or RK4");
  cmd->callback([&action, args] {
    action = [args]() -> int {
#ifdef JUMPOPT_HAVE_MUJOCO
      return runValidate(*args);
#else
      throw InputError("validate", "",
                       "this jumpopt was built without MuJoCo (scripts/setup.sh installs it)");
#endif
    };
  });
}

}  // namespace jumpopt::cli
