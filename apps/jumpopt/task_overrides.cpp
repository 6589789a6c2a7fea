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

void applyFriction(TaskFile& file, double guide_friction) {
  try {
    trajopt::applySweepParameter(file, "guide_friction", guide_friction);
  } catch (const InputError& e) {
    throw e.inFile("--friction");
  }
}

int wholeNumberOption(const std::string& option, int value, int lowest, int highest) {
  if (value < lowest || value > highest)
    throw InputError(option, "", "expected a whole number from " + std::to_string(lowest) + " to " +
                                     std::to_string(highest) + ", got " + std::to_string(value));
  return value;
}

void applyMotorEnvelope(trajopt::JumpTask& task, const std::string& text) {
  if (text.empty()) return;
  for (const trajopt::MotorEnvelope envelope : {trajopt::MotorEnvelope::Paper, trajopt::MotorEnvelope::Robot}) {
    if (text == trajopt::motorEnvelopeName(envelope)) {
      task.motor_envelope = envelope;
      return;
    }
  }
  throw InputError("--motor-envelope", "", "expected paper or robot, got \"" + text + "\"");
}

}  // namespace jumpopt::cli
