#include "jumpopt/study/verified_solve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "jumpopt/files/result_folder.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/files/solution_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/io/robot_file.hpp"
#include "jumpopt/trajopt/verification_verdict.hpp"

namespace jumpopt::study {

namespace {

bool hasDesign(const trajopt::JumpTask& task) {
  return !task.gear_ratio.empty() || !task.link_lengths.empty();
}

}  // namespace

std::string gaitContradiction(const GaitCheck& check) {
  if (!check.one_cycle.completed)
    return "gait: one cycle from the planned post-impact state does not reach its touch-down (" +
           check.one_cycle.message + ")";
  if (!check.runs.empty() && !check.runs.front().closed_loop.completed) {
    const sim::GaitSimulationResult& run = check.runs.front().closed_loop;
    return fmt::format("gait: the closed loop completes {} of {} cycles ({}: {})",
                       run.jumps_completed, check.jumps, run.stop_reason, run.message);
  }
  return "";
}

std::string VerifiedSolve::statusText() const {
  if (contradicted()) return trajopt::toString(trajopt::VerificationStatus::Contradicted);
  return files::statusWord(solution.result);
}

VerifiedSolveOptions optionsFor(const TaskFile& file) {
  VerifiedSolveOptions options;
  options.solve = solveOptions(file);  // the solver's options, IPOPT with the file's, the starts
  // Starts side by side need processes (IPOPT/MUMPS is one solve at a time per process).
  options.solve.processes = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return options;
}

GaitCheck checkGait(const TaskFile& file, const trajopt::JumpSolution& solution, int jumps) {
  // The robot the plan is for (a gait task may optimize γ or link lengths too).
  const Model model = trajopt::designedModel(file.task, solution.trajectory);
  const sim::GaitPlan plan = trajopt::gaitPlan(file.task, solution.trajectory);
  sim::GaitSimulationOptions options;
  options.jumps = jumps;
  // 1 rather than the simulator's default 4: the planned gait presses its foot against the
  // friction cone's edge, and stiffer corrections push it out (measured: 4 slips at the second
  // touch-down with a 5 % mass error, 1 completes 50 jumps with ±5 %).
  options.tracking_bandwidth = kGaitTrackingBandwidth;
  if (std::isfinite(file.task.friction_mu)) options.base.ground.mu = file.task.friction_mu;
  options.base.ground.slope = file.task.slope;
  options.base.ground.terrain = file.task.terrain;
  GaitCheck check;
  check.jumps = jumps;
  check.planned_cost_of_transport = plan.cost_of_transport;
  check.one_cycle = sim::oneCycleError(model, plan, options);
  for (double scale : {1.0, 1.05, 0.95}) {
    GaitMassRun run;
    run.body_mass_scale = scale;
    options.body_mass_scale = scale;
    options.closed_loop = true;
    run.closed_loop = sim::simulateGait(model, plan, options);
    options.closed_loop = false;
    run.open_loop = sim::simulateGait(model, plan, options);
    check.runs.push_back(std::move(run));
  }
  return check;
}

VerifiedSolve solveVerified(const TaskFile& file, const VerifiedSolveOptions& options,
                            const std::string& task_label) {
  VerifiedSolve out;
  try {
    out.solution = trajopt::solveJump(file.task, options.solve);
  } catch (const InputError& e) {
    // Checks of the task against its robot (a gait on a guided body, the posture of the
    // crouch, ...) know the field, not the file.
    if (e.file().empty() && !task_label.empty()) throw e.inFile(task_label);
    throw;
  }
  out.has_design = hasDesign(file.task);
  out.designed_model = trajopt::designedModel(file.task, out.solution.trajectory);
  const bool verified = out.solution.verification.ran;
  if (out.solution.trajectory.gait && out.solution.success() && verified && options.gait_cycles) {
    out.gait = checkGait(file, out.solution, options.gait_jumps);
    const std::string reason = gaitContradiction(*out.gait);
    trajopt::Verification& v = out.solution.verification;
    if (!reason.empty() && !v.contradicted()) {
      v.status = trajopt::VerificationStatus::Contradicted;
      v.reason = reason;
      out.solution.warnings.push_back("the simulation contradicts the plan: " + reason);
    }
  }
  return out;
}

void writeSolutionFolder(const std::filesystem::path& dir, const TaskFile& file,
                         const VerifiedSolve& solve) {
  const io::FolderLock claim = io::FolderLock::claim(dir);
  files::writeSolutionFiles(dir, file, solve.solution);
  const trajopt::JumpTask& task = file.task;
  if (solve.has_design) {
    // The robot the trajectory is for: `jumpopt simulate` and the report's drawings use it.
    const bool friction = task.model.body.coordinates[1].friction > 0;
    io::writeFileAtomically(
        dir / "robot.yaml",
        robotFileText(solve.designed_model,
                      "The robot of " + file.robot_path + " with the design of task '" + task.name +
                          "' (gear ratios, link lengths),\nwritten by `jumpopt solve`" +
                          (friction ? " (with the task's guide friction)" : "")));
  } else {
    files::copyRobotFile(file.robot_path, dir);
  }
  if (solve.gait && !solve.gait->runs.empty()) {
    // The nominal closed-loop run replaces the one-jump verification, so that the report draws
    // its paths (Fig. 11).
    const sim::SimulationResult& run = solve.gait->runs.front().closed_loop.simulation;
    files::writeSimulationJson(dir / "simulation.json", solve.designed_model, run);
    files::writeSimulationCsv(dir / "simulation.csv", solve.designed_model, run);
  }
}

}  // namespace jumpopt::study
