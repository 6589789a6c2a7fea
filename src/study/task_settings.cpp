#include "jumpopt/study/task_settings.hpp"

#include <optional>
#include <utility>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace jumpopt::study {

int checkedWholeNumber(const std::string& option, int value, int lowest, int highest) {
  if (value < lowest || value > highest)
    throw InputError(option, "",
                     "expected a whole number from " + std::to_string(lowest) + " to " +
                         std::to_string(highest) + ", got " + std::to_string(value));
  return value;
}

void applySettings(TaskFile& file, const std::vector<std::string>& settings,
                   const std::string& option) {
  for (const std::string& setting : settings) {
    const auto [name, value] = io::parseAssignment(setting, option);
    try {
      trajopt::applySweepParameter(file, name, value);
    } catch (const InputError& e) {
      throw e.inFile(option);  // the sweep's checks name --vary
    }
  }
}

void applyGuideFriction(TaskFile& file, double guide_friction, const std::string& option) {
  try {
    trajopt::applySweepParameter(file, "guide_friction", guide_friction);
  } catch (const InputError& e) {
    throw e.inFile(option);
  }
}

void applyMotorEnvelope(trajopt::JumpTask& task, const std::string& text,
                        const std::string& option) {
  if (text.empty()) return;
  for (const trajopt::MotorEnvelope envelope :
       {trajopt::MotorEnvelope::Paper, trajopt::MotorEnvelope::Robot}) {
    if (text == trajopt::motorEnvelopeName(envelope)) {
      task.motor_envelope = envelope;
      return;
    }
  }
  throw InputError(option, "", "expected paper or robot, got \"" + text + "\"");
}

}  // namespace jumpopt::study
