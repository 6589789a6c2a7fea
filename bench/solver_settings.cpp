// IPOPT iterations, solve time, status and optimum of every shipped example task under one set of
// IPOPT options given on the command line, beside the task's own settings: the measurement of
// issue 22's third lever (fewer iterations), bench/README.md "Solver settings". Each task is solved
// from its default guess with the task file's solver options, then with the options below added
// (passed through IpoptOptions, so they override the task's); both solves of a task run back to
// back, so a busy machine slows them alike.
//
//   build/bench/solver_settings s:mu_strategy=adaptive s:mu_oracle=probing
//   build/bench/solver_settings n:mu_init=0.01 --tasks biped,quadruped
//
// An option is s:NAME=VALUE (a string option), n:NAME=VALUE (a number) or i:NAME=VALUE (an
// integer), in IPOPT's names. --tasks A,B solves only the tasks whose names contain A or B;
// --no-baseline skips the solve with the task's own settings (its iterations do not change).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "jumpopt/io/task_file.hpp"
#include "jumpopt/solve/ipopt_solver.hpp"
#include "jumpopt/trajopt/jump_problem.hpp"

namespace {

using namespace jumpopt;

/// Adds one s:/n:/i: option to `ipopt`; false for a malformed argument.
bool addOption(const std::string& argument, IpoptOptions& ipopt) {
  const auto equals = argument.find('=');
  if (argument.size() < 3 || argument[1] != ':' || equals == std::string::npos) return false;
  const std::string name = argument.substr(2, equals - 2);
  const std::string value = argument.substr(equals + 1);
  switch (argument[0]) {
    case 's':
      ipopt.string_options[name] = value;
      return true;
    case 'n':
      ipopt.numeric_options[name] = std::strtod(value.c_str(), nullptr);
      return true;
    case 'i':
      ipopt.integer_options[name] = std::atoi(value.c_str());
      return true;
    default:
      return false;
  }
}

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    if (end > start) parts.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

/// The shipped example tasks, by name, optionally only those containing one of `filters`.
std::vector<std::string> exampleTasks(const std::vector<std::string>& filters) {
  std::vector<std::string> names;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks")) {
    const std::string name = entry.path().stem().string();
    bool wanted = filters.empty();
    for (const std::string& f : filters) wanted = wanted || name.find(f) != std::string::npos;
    if (wanted && entry.path().extension() == ".yaml") names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// Solves and prints one row: the wall time and the process's CPU time (the steadier figure on a
/// shared machine).
void solveAndPrint(const char* label, trajopt::JumpProblem& problem, const TaskFile& file,
                   const IpoptOptions& ipopt) {
  const std::clock_t start = std::clock();
  const SolveResult r = solveWithIpopt(problem, file.solver, ipopt);
  const double cpu = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  std::printf("  %-8s %4d iterations %9.1f ms wall %9.1f ms CPU  %-16s objective %.9g\n", label,
              r.iterations, 1e3 * r.wall_time, 1e3 * cpu, std::string(toString(r.status)).c_str(),
              r.objective);
}

}  // namespace

int main(int argc, char** argv) {
  IpoptOptions extra;
  std::vector<std::string> filters;
  bool baseline = true;
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--no-baseline") {
      baseline = false;
    } else if (argument == "--tasks" && i + 1 < argc) {
      filters = splitCommas(argv[++i]);
    } else if (!addOption(argument, extra)) {
      std::fprintf(
          stderr,
          "expected s:NAME=VALUE, n:NAME=VALUE, i:NAME=VALUE, --tasks A,B or --no-baseline: %s\n",
          argument.c_str());
      return 2;
    }
  }
  for (const std::string& name : exampleTasks(filters)) {
    const TaskFile file =
        loadTaskFile(std::string(JUMPOPT_SOURCE_DIR) + "/examples/tasks/" + name + ".yaml");
    trajopt::JumpProblem problem(file.task);
    IpoptOptions changed = file.ipopt;
    for (const auto& [key, value] : extra.string_options) changed.string_options[key] = value;
    for (const auto& [key, value] : extra.numeric_options) changed.numeric_options[key] = value;
    for (const auto& [key, value] : extra.integer_options) changed.integer_options[key] = value;
    std::printf("%s (%d variables)\n", name.c_str(), problem.numVariables());
    if (baseline) solveAndPrint("task's", problem, file, file.ipopt);
    solveAndPrint("changed", problem, file, changed);
    std::fflush(stdout);
  }
  return 0;
}
