// libFuzzer harness: the URDF importer (importUrdf: XML check, urdfdom, the planar tree, the
// model). Default options: the plane, the base and the feet come from the URDF's own <jumpopt>
// element, so the fuzzer reaches them through the text. A bad file must end in
// jumpopt::InputError; anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/urdf/urdf_import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    jumpopt::urdf::UrdfImportOptions options;
    options.file_label = "fuzz.urdf";
    jumpopt::urdf::ImportReport report;
    (void)jumpopt::urdf::importUrdf(jumpopt::fuzz::inputText(data, size), options, &report);
    (void)report.text();
  } catch (const jumpopt::InputError&) {
  }
  return 0;
}
