// libFuzzer harness: the task file reader (parseTaskFile). The task names its robot by a path
// relative to the task: it resolves against examples/tasks/, so the seeds (the shipped tasks)
// load the shipped robots. A bad file must end in jumpopt::InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/task_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)jumpopt::parseTaskFile(jumpopt::fuzz::inputText(data, size), "fuzz_task.yaml",
                                 JUMPOPT_FUZZ_TASK_DIR);
  } catch (const jumpopt::InputError&) {
  }
  return 0;
}
