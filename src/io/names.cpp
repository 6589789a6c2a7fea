#include "jumpopt/io/names.hpp"

#include <fmt/format.h>

#include "utf8.hpp"

namespace jumpopt::io {

std::string nameProblem(std::string_view name, std::size_t max_bytes) {
  if (name.empty()) return "is empty";
  if (name.size() > max_bytes)
    return fmt::format("is {} bytes long (at most {})", name.size(), max_bytes);
  if (name.front() == ' ' || name.back() == ' ') return "begins or ends with a space";
  for (std::size_t at = 0; at < name.size();) {
    const auto [cp, length] = detail::decodeUtf8(name, at);
    if (length == 0) return fmt::format("is not valid UTF-8 (byte {})", at);
    if (detail::isLayoutControl(cp))
      return fmt::format("contains a control character (U+{:04X}) at byte {}",
                         static_cast<unsigned>(cp), at);
    at += length;
  }
  return {};
}

}  // namespace jumpopt::io
