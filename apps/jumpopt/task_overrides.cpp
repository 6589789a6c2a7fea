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

void applyMotorEnvelope(trajopt::JumpTask& task, const std::string& text) {
  if (text.empty()) return;
  if (text == "paper") task.motor_envelope = trajopt::MotorEnvelope::Paper;
  else if (text == "robot") task.motor_envelope = trajopt::MotorEnvelope::Robot;
  else throw InputError("--motor-envelope", "", "expected paper or robot, got \"" + text + "\"");
}

}  // namespace jumpopt::cli
