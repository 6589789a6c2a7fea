#pragma once
// Walking UTF-8 text (internal to jumpopt::io): the name validator (names.cpp) and the
// escaping of every output language (escape.cpp) read text with the same decoder and agree on
// which code points are controls.
#include <cstddef>
#include <string_view>
#include <utility>

namespace jumpopt::io::detail {

/// The code point at `text[at]` and its length in bytes; length 0 for invalid UTF-8 (a bad
/// lead or continuation byte, a truncated sequence, an overlong form, a surrogate, beyond
/// U+10FFFF).
inline std::pair<char32_t, std::size_t> decodeUtf8(std::string_view text, std::size_t at) {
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

/// A code point that changes how text is laid out rather than showing a glyph: C0 controls
/// (newline, tab, escape, NUL), DEL, C1 controls, the line and paragraph separators U+2028 and
/// U+2029, and the bidirectional controls U+202A–U+202E and U+2066–U+2069 (which can make one
/// string look like another).
inline bool isLayoutControl(char32_t cp) {
  return cp < 0x20 || (cp >= 0x7F && cp <= 0x9F) || cp == 0x2028 || cp == 0x2029 ||
         (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069);
}

}  // namespace jumpopt::io::detail
