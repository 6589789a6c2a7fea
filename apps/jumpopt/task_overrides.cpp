#include "task_overrides.hpp"

#include "jumpopt/input_error.hpp"
#include "jumpopt/trajopt/sweep.hpp"
#include "text_parsing.hpp"

namespace jumpopt::cli {

void applySettings(TaskFile& file, const std::vector<std::string>& settings) {
  for (const std::string& setting : settings) {
    const auto [name, value] = parseAssignment(setting, "--set");
    try {
      trajopt::applySweepParameter(file, name, value);
    } catch (const InputError& e) {
      throw e.inFile("--set");  // the sweep's checks name --vary
    }
  }
}

}  // namespace jumpopt::cli
