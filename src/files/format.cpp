#include "jumpopt/files/format.hpp"

#include <fmt/format.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files {

std::string csvFormatLine(Format format) {
  return fmt::format("# format: {}, version {}\n", format.name, format.version);
}

void checkCsvFormat(std::string_view text, Format format, const std::string& file) {
  const std::string first = io::trim(text.substr(0, text.find('\n')));
  const std::string expected = io::trim(csvFormatLine(format));
  if (first == expected) return;
  const std::string prefix = "# format: " + std::string(format.name) + ",";
  const std::string what =
      first.rfind(prefix, 0) == 0
          ? fmt::format("expected version {} of {}, got '{}'", format.version, format.name, first)
          : fmt::format("expected a {} file (first line '{}'), got '{}'", format.name, expected,
                        first.substr(0, 80));
  throw InputError(file, "line 1", what);
}

}  // namespace jumpopt::files
