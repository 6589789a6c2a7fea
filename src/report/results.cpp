#include "jumpopt/report/results.hpp"
#include "jumpopt/io/csv.hpp"
#include "jumpopt/io/text.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "../files/csv_fields.hpp"
#include "jumpopt/input_error.hpp"

namespace jumpopt::report {

namespace {

using files::detail::checkedColumnName;
using files::detail::csvNumber;
using io::trim;

}  // namespace

MujocoTrajectory loadMujocoTrajectory(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot open the file");
  MujocoTrajectory columns;
  std::vector<std::string> names;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (trim(line).empty()) continue;
    const std::vector<std::string> fields = io::splitCsvLine(line);
    if (names.empty()) {
      for (std::size_t c = 0; c < fields.size(); ++c)
        names.push_back(checkedColumnName(fields[c], file, line_number, c));
      if (names.front() != "t")
        throw InputError(file.string(), "line 1", "expected a header starting with 't [s]'");
      continue;
    }
    if (fields.size() != names.size())
      throw InputError(file.string(), fmt::format("line {}", line_number),
                       fmt::format("expected {} fields, got {}", names.size(), fields.size()));
    for (std::size_t c = 0; c < fields.size(); ++c)
      columns[names[c]].push_back(csvNumber(fields[c], file, line_number, names[c]));
  }
  if (names.empty()) throw InputError(file.string(), "", "expected a header line and rows");
  return columns;
}

ResultFolder loadResultFolder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir.string(), "", "not a directory (expected a result folder)");
  ResultFolder folder;
  folder.dir = dir;
  auto has = [&](const char* name) { return std::filesystem::is_regular_file(dir / name, ec); };
  if (has("simulation.json"))
    folder.simulation = files::readSimulationJson(dir / "simulation.json");
  if (has("search.json")) folder.search = files::readSearchJson(dir / "search.json");
  if (has("solution.json")) folder.solution = files::readSolutionJson(dir / "solution.json");
  if (has("sweep.csv")) folder.sweep = files::readSweepCsv(dir / "sweep.csv");
  if (has("sequence.json")) folder.sequence = files::readSequenceJson(dir / "sequence.json");
  if (has("study.csv")) folder.study = files::readStudyCsv(dir / "study.csv");
  if (has("mujoco.csv")) folder.mujoco = loadMujocoTrajectory(dir / "mujoco.csv");
  return folder;
}

}  // namespace jumpopt::report
