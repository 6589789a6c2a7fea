// libFuzzer harness: the robot file reader (parseRobot: YAML, validation, finalization and the
// mass-matrix check). A bad file must end in jumpopt::InputError; anything else that escapes
// (another exception, a crash, a sanitizer report, a leak) is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/robot_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const jumpopt::Model model =
        jumpopt::parseRobot(jumpopt::fuzz::inputText(data, size), "fuzz.yaml");
    // A model the reader accepted must describe itself and write itself back.
    (void)jumpopt::describeRobot(model);
    (void)jumpopt::robotFileText(model);
  } catch (const jumpopt::InputError&) {
  }
  return 0;
}
