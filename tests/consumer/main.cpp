// A user's program against the installed jumpopt package: loads a robot, runs the verified solve
// of the paper's max-height task and a 3-point sweep that is stopped after its first point and
// resumed, all in-process, and checks their numbers. Prints "dof N", then one line per check;
// exit code 1 when a check fails or the input is invalid, 2 on bad usage.
//   jumpopt_consumer ROBOT.yaml [TASK.yaml SCRATCH_DIR]

#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/model/dynamics.hpp"
#ifdef JUMPOPT_CONSUMER_WITH_TRAJOPT
#include "jumpopt/io/task_file.hpp"
#include "jumpopt/study/sweep_runner.hpp"
#include "jumpopt/study/verified_solve.hpp"
#endif

namespace {

bool check(bool ok, const std::string& what) {
  std::cout << (ok ? "ok     " : "FAILED ") << what << "\n";
  return ok;
}

#ifdef JUMPOPT_CONSUMER_WITH_TRAJOPT
/// The paper's N = 15 jump: 2.0025 m predicted, 2.0687 m simulated (docs/results.md).
bool verifiedSolve(const std::string& task_path, const std::filesystem::path& dir) {
  const jumpopt::TaskFile task = jumpopt::loadTaskFile(task_path);
  const jumpopt::study::VerifiedSolve jump =
      jumpopt::study::solveVerified(task, jumpopt::study::optionsFor(task));
  const auto& v = jump.solution.verification;
  std::printf("verified solve %s: h_max %.4f m predicted, %.4f m simulated\n",
              jump.statusText().c_str(), jump.solution.predicted_apex, v.simulated_apex);
  jumpopt::study::writeSolutionFolder(dir / "solve", task, jump);
  return check(jump.success() && std::abs(jump.solution.predicted_apex - 2.0025) < 5e-5 &&
                   std::abs(v.simulated_apex - 2.0687) < 5e-5,
               "the verified solve reproduces 2.0025 m / 2.0687 m") &&
         check(std::filesystem::exists(dir / "solve" / "solution.json"),
               "its solution.json was written");
}

jumpopt::study::SweepRun sweep(const jumpopt::study::SweepRequest& request,
                               const std::filesystem::path& dir, bool resume,
                               bool stop_after_first) {
  std::atomic<bool> stop{false};
  jumpopt::study::SweepRunOptions options;
  options.output = dir;
  options.existing =
      resume ? jumpopt::study::ExistingSweep::Resume : jumpopt::study::ExistingSweep::Refuse;
  options.processes = 1;
  options.stop = jumpopt::io::StopToken(&stop);
  options.on_point = [&](const jumpopt::study::SweepProgress&) {
    if (stop_after_first) stop.store(true);
  };
  return jumpopt::study::runSweep(request, options);
}

/// Three guide frictions at N = 10: stopped after one point, resumed, against one run.
bool resumableSweep(const std::string& task_path, const std::filesystem::path& dir) {
  jumpopt::study::SweepSetup setup;
  setup.task_path = task_path;
  setup.vary = "guide_friction=0:2:1";
  setup.knots = 10;
  setup.no_verify = true;
  const jumpopt::study::SweepRequest request = jumpopt::study::prepareSweep(setup);
  const auto whole = sweep(request, dir / "whole", false, false);
  const auto first = sweep(request, dir / "parts", false, true);
  const auto rest = sweep(request, dir / "parts", true, false);
  bool same = whole.table.rows.size() == 3 && rest.table.rows.size() == 3;
  for (std::size_t i = 0; same && i < 3; ++i)
    same = whole.table.rows[i].solved() && rest.table.rows[i].solved() &&
           std::abs(whole.table.rows[i].objective - rest.table.rows[i].objective) <=
               1e-9 * std::abs(whole.table.rows[i].objective);
  std::printf("sweep %zu points, stopped after %zu, resumed %d\n", whole.table.rows.size(),
              first.table.rows.size(), rest.plan.to_run);
  return check(first.interrupted && first.table.rows.size() == 1,
               "the stop token stopped the sweep after a point") &&
         check(same, "the resumed sweep's rows equal the uninterrupted one's");
}
#endif

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 4) {
    std::cerr << "usage: jumpopt_consumer ROBOT.yaml [TASK.yaml SCRATCH_DIR]\n";
    return 2;
  }
  try {
    const jumpopt::Model model = jumpopt::loadRobotFile(argv[1]);
    std::cout << "dof " << model.dof() << "\n";
    // Uses the dynamics as well, so that the instantiations in the library are linked.
    const jumpopt::DofVector<double> zero = jumpopt::DofVector<double>::Zero(model.dof());
    const auto kin = jumpopt::forwardKinematics(model, zero, zero);
    std::cout << "mass matrix " << jumpopt::massMatrix(model, kin).rows() << "x"
              << jumpopt::massMatrix(model, kin).cols() << "\n";
    bool ok = true;
#ifdef JUMPOPT_CONSUMER_WITH_TRAJOPT
    if (argc == 4) {
      const std::filesystem::path dir(argv[3]);
      std::filesystem::remove_all(dir);
      ok = verifiedSolve(argv[2], dir) && resumableSweep(argv[2], dir);
    }
#endif
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "jumpopt_consumer: error: " << e.what() << "\n";
    return 1;
  }
}
