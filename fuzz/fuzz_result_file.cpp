// libFuzzer harnesses: the readers of the result files, one executable per reader. Each harness
// is this file and fuzz_reader_name.cpp compiled with JUMPOPT_FUZZ_READER naming its reader
// (fuzz/CMakeLists.txt), so each reader has its own harness, its own seed corpus
// (fuzz/corpus/NAME/) and its own crash files, and every execution reaches the one reader (a
// first-byte selector would spend most of them in readers rejecting another reader's format line).
//
// Each input is written under the file's own name to a scratch folder (fuzz_input.hpp) and read
// back by the reader, as `jumpopt report DIR` does. A bad file must end in jumpopt::InputError;
// anything else that escapes (another exception, a crash, a sanitizer report, a leak) is a
// finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>

#include "fuzz_input.hpp"
#include "jumpopt/files/search_files.hpp"
#include "jumpopt/files/sequence_data.hpp"
#include "jumpopt/files/simulation_files.hpp"
#include "jumpopt/files/solution_data.hpp"
#include "jumpopt/files/sweep_files.hpp"
#include "jumpopt/files/torque_samples.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/report/results.hpp"

namespace {

namespace files = jumpopt::files;
using Path = std::filesystem::path;

/// A reader under fuzzing: the file name it is given, and the call.
struct ReaderUnderTest {
  std::string_view file_name;
  std::function<void(const Path&)> read;
};

const std::map<std::string_view, ReaderUnderTest>& readers() {
  static const std::map<std::string_view, ReaderUnderTest> table = {
      {"solution_json", {"solution.json", [](const Path& p) { files::readSolutionJson(p); }}},
      {"knots_csv", {"knots.csv", [](const Path& p) { files::readKnotsCsv(p); }}},
      {"midpoints_csv", {"midpoints.csv", [](const Path& p) { files::readMidpointsCsv(p); }}},
      {"torque_csv", {"torque.csv", [](const Path& p) { files::readTorqueCsv(p); }}},
      {"simulation_json", {"simulation.json", [](const Path& p) { files::readSimulationJson(p); }}},
      {"simulation_csv", {"simulation.csv", [](const Path& p) { files::readSimulationCsv(p); }}},
      // search.json names its CSVs, read from beside it: the scratch folder holds valid ones
      // (LLVMFuzzerInitialize), so an input that names them reaches the rest of the reader.
      {"search_json", {"search.json", [](const Path& p) { files::readSearchJson(p); }}},
      {"search_csv", {"grid.csv", [](const Path& p) { files::readSearchCsv(p); }}},
      {"sweep_csv", {"sweep.csv", [](const Path& p) { files::readSweepCsv(p); }}},
      {"sweep_summary_json",
       {"sweep_summary.json", [](const Path& p) { files::readSweepSummary(p); }}},
      // `simulate --torque FILE`: the actuator count comes from the robot; both of the shipped
      // robots' counts of one and two.
      {"torque_samples_csv",
       {"samples.csv",
        [](const Path& p) {
          try {
            files::readTorqueSamplesCsv(p, 1);
          } catch (const jumpopt::InputError&) {
          }
          files::readTorqueSamplesCsv(p, 2);
        }}},
      {"sequence_json", {"sequence.json", [](const Path& p) { files::readSequenceJson(p); }}},
      {"sequence_knots_csv",
       {"sequence_knots.csv", [](const Path& p) { files::readSequenceKnotsCsv(p); }}},
      {"mujoco_csv",
       {"mujoco.csv", [](const Path& p) { jumpopt::report::loadMujocoTrajectory(p); }}},
  };
  return table;
}

const ReaderUnderTest* reader = nullptr;

}  // namespace

namespace jumpopt::fuzz {
extern const char* const kReaderName;  // fuzz_reader_name.cpp
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const auto it = readers().find(jumpopt::fuzz::kReaderName);
  if (it == readers().end()) std::abort();  // a harness built for a reader this file lacks
  reader = &it->second;
  const Path siblings = JUMPOPT_FUZZ_DATA_DIR;
  for (const char* name : {"search.csv", "search_calibrated.csv"})
    std::filesystem::copy_file(siblings / name, jumpopt::fuzz::scratchFolder() / name,
                               std::filesystem::copy_options::overwrite_existing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Path file =
      jumpopt::fuzz::writeInputFile(reader->file_name, jumpopt::fuzz::inputText(data, size));
  try {
    reader->read(file);
  } catch (const jumpopt::InputError&) {
  }
  return 0;
}
