#include "jumpopt/io/names.hpp"

#include <fmt/format.h>

namespace jumpopt::io {

namespace {

/// The code point at `text[at]` and its length in bytes; length 0 for invalid UTF-8 (a bad
/// lead or continuation byte, an overlong form, a surrogate, beyond U+10FFFF).
std::pair<char32_t, std::size_t> decode(std::string_view text, std::size_t at) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char lead = byte(at);
  if (lead < 0x80) return {lead, 1};
  std::size_t length = 0;
  char32_t cp = 0;
  if ((lead & 0xE0) == 0xC0)
    length = 2, cp = lead & 0x1F;
  else if ((lead & 0xF0) == 0xE0)
    length = 3, cp = lead & 0x0F;
  else if ((lead & 0xF8) == 0xF0)
    length = 4, cp = lead & 0x07;
  else
    return {0, 0};
  if (at + length > text.size()) return {0, 0};
  for (std::size_t i = 1; i < length; ++i) {
    if ((byte(at + i) & 0xC0) != 0x80) return {0, 0};
    cp = (cp << 6) | (byte(at + i) & 0x3F);
  }
  constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kSmallest[length] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return {0, 0};
  return {cp, length};
}

bool forbidden(char32_t cp) {
  return cp < 0x20 || (cp >= 0x7F && cp <= 0x9F) || cp == 0x2028 || cp == 0x2029 ||
         (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069);
}

}  // namespace

std::string nameProblem(std::string_view name) {
  if (name.empty()) return "is empty";
  if (name.size() > kMaxNameBytes)
    return fmt::format("is {} bytes long (at most {})", name.size(), kMaxNameBytes);
  for (std::size_t at = 0; at < name.size();) {
    const auto [cp, length] = decode(name, at);
    if (length == 0) return fmt::format("is not valid UTF-8 (byte {})", at);
    if (forbidden(cp))
      return fmt::format("contains a control character (U+{:04X}) at byte {}",
                         static_cast<unsigned>(cp), at);
    at += length;
  }
  return {};
}

}  // namespace jumpopt::io
