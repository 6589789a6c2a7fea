// `jumpopt solve` on a task of two or more phases (issue 21): parse the flags that apply, call
// the library's sequence solve, print its summary, write its folder and report, exit by status.
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "jumpopt/files/sequence_files.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "jumpopt/study/sequence_solve.hpp"
#include "jumpopt/study/task_settings.hpp"
#include "solve_sequence.hpp"

namespace jumpopt::cli {

int runSequenceSolve(const TaskFile& file, const SequenceSolveArgs& args) {
  // What a single jump's solve has and a sequence's not yet: an error naming the flag, not a
  // flag silently ignored.
  if (args.mat) throw InputError("--mat", "", "a sequence's .mat file is not written yet");
  trajopt::SequenceSolveOptions options = study::sequenceSolveOptions(file);
  if (args.print_level != kNotGiven)
    options.solver.print_level =
        study::checkedWholeNumber("--print-level", args.print_level, 0, 12);
  if (args.starts != kNotGiven)
    options.flight_speeds =
        trajopt::sequenceFlightSpeeds(file.task,
                                      study::checkedWholeNumber("--starts", args.starts, 1, 100));
  options.verify = !args.no_verify;
  if (!args.warm_start.empty())
    options.warm_start = files::readSequenceWarmStart(args.warm_start, file.task);
  const std::filesystem::path dir(args.output);
  const io::FolderLock claim = io::FolderLock::claim(dir);  // before minutes of solving
  const trajopt::SequenceResult result = trajopt::solveSequence(file.task, options);
  study::writeSequenceFolder(dir, file, result);
  for (const study::SummaryLine& line : study::sequenceSummaryLines(file, result))
    std::cout << fmt::format("{:<12}{}\n", line.label, line.text);
  std::cout << "results     " << (dir / "sequence.json").string() << "\n";
  if (!args.no_report) writeReportFor(dir.string(), "");
  std::string message;
  const int code = study::sequenceExitCode(result, args.accept_unverified, message);
  if (!message.empty())
    std::cerr << "jumpopt: " << (code == 0 ? "warning: " : "error: ") << message << "\n";
  return code;
}

}  // namespace jumpopt::cli
