// `jumpopt solve` on a sequence task: its options, result folder, summary and exit code.
#include "jumpopt/study/sequence_solve.hpp"

#include <sstream>

#include <fmt/format.h>

#include "jumpopt/files/result_folder.hpp"
#include "jumpopt/files/sequence_files.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/trajopt/contact_phases.hpp"

namespace jumpopt::study {

trajopt::SequenceSolveOptions sequenceSolveOptions(const TaskFile& file) {
  trajopt::SequenceSolveOptions options;
  options.solver = file.solver;
  options.nlp_solver = std::make_shared<const IpoptNlpSolver>(file.ipopt);
  options.flight_speeds = trajopt::sequenceFlightSpeeds(file.task, file.starts);
  const TaskVerification& verification = file.verification;
  if (verification.quintic_reference)
    options.verification.quintic_reference = *verification.quintic_reference;
  if (verification.tracking_bandwidth)
    options.verification.tracking_bandwidth = *verification.tracking_bandwidth;
  if (verification.feedback_within_cone)
    options.verification.feedback_within_cone = *verification.feedback_within_cone;
  return options;
}

void writeSequenceFolder(const std::filesystem::path& dir, const TaskFile& file,
                         const trajopt::SequenceResult& result) {
  const io::FolderLock claim = io::FolderLock::claim(dir);
  files::writeSequenceFiles(dir, file.task, result);
  files::copyRobotFile(file.robot_path, dir);
}

namespace {

/// Where the best start began: its guess's flight speed, or the warm start.
std::string bestStartOrigin(const trajopt::SequenceResult& s) {
  if (s.starts.empty()) return "no start";
  const trajopt::SequenceStart& best = s.starts[s.best_start];
  if (best.warm_start) return "warm start";
  return fmt::format("flight speed {:g} m/s", best.flight_speed);
}

}  // namespace

std::vector<SummaryLine> sequenceSummaryLines(const TaskFile& file,
                                              const trajopt::SequenceResult& s) {
  const trajopt::JumpTask& task = file.task;
  const trajopt::SequenceFigures& f = s.figures;
  std::vector<SummaryLine> out;
  out.push_back(
      {"task", fmt::format("{} ({} phases, {} knots, {} variables, {} constraints)", task.name,
                           task.phases.size(), s.plan.t.size(), s.variables, s.constraints)});
  out.push_back(
      {"status", fmt::format("{} ({}), {} iterations, {:.1f} s", s.statusText(),
                             s.result.solver_status, s.result.iterations, s.result.wall_time)});
  if (!s.result.message.empty() && !s.success()) out.push_back({"message", s.result.message});
  out.push_back({"objective", fmt::format("{:.6f} = {}", s.result.objective,
                                          files::sequenceObjectiveName(task))});
  out.push_back(
      {"distance", fmt::format("{:.4f} m (the body's x, last knot - first)", f.distance)});
  out.push_back({"flight", fmt::format("{:.1f} ms", 1e3 * f.flight_time)});
  out.push_back({"apex", fmt::format("{:.4f} m (the body's highest z at the knots)", f.apex)});
  out.push_back(
      {"energy", fmt::format("{:.4f} J (eq. 13, |tau thetadot| on the knots)", f.energy)});
  for (std::size_t p = 0; p < f.durations.size() && p < task.phases.size(); ++p) {
    const trajopt::ContactPhase& phase = task.phases[p];
    const std::string where =
        phase.isFlight() ? "flight" : "on " + trajopt::contactNames(task.model, phase.contacts);
    out.push_back({"phase", fmt::format("{}: {:.1f} ms, {}",
                                        trajopt::phaseLabel(task.phases, static_cast<int>(p)),
                                        1e3 * f.durations[p], where)});
  }
  out.push_back(
      {"starts",
       fmt::format("{} of {} converged{}, best start {} ({})", s.converged_starts, s.starts.size(),
                   s.simulation ? fmt::format(", {} confirmed", s.confirmed_starts) : "",
                   s.best_start, bestStartOrigin(s))});
  if (s.simulation) {
    for (const trajopt::SequenceRun* run : {&s.simulation->open_loop, &s.simulation->tracking}) {
      std::istringstream lines(trajopt::describe(*run));
      std::string label = run == &s.simulation->open_loop ? "open loop" : "tracking";
      for (std::string line; std::getline(lines, line); label.clear()) {
        line.erase(0, line.find_first_not_of(' '));
        // describe()'s first line names the run, which the label already says.
        if (!label.empty() && line.starts_with(label + ": ")) line.erase(0, label.size() + 2);
        out.push_back({label, line});
      }
    }
  }
  out.push_back(
      {"verdict", s.verification == trajopt::VerificationStatus::NotRun
                      ? std::string("not run")
                      : std::string(trajopt::toString(s.verification)) +
                            (s.verification_reason.empty() ? "" : ": " + s.verification_reason)});
  return out;
}

int sequenceExitCode(const trajopt::SequenceResult& s, bool accept_unverified,
                     std::string& message) {
  message.clear();
  if (!s.success()) {
    message = fmt::format("the solve failed: {} ({}){}", s.statusText(), s.result.solver_status,
                          s.result.message.empty() ? "" : ": " + s.result.message);
    return 1;
  }
  if (!s.contradicted()) return 0;
  if (accept_unverified) {
    message = "the simulation contradicts the plan (" + s.verification_reason +
              "); accepted (--accept-unverified)";
    return 0;
  }
  message = "the simulation contradicts the plan: " + s.verification_reason +
            " (pass --accept-unverified to accept it)";
  return 3;
}

}  // namespace jumpopt::study
