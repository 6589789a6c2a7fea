#pragma once
/// @file
/// What a name may be (robot, body, link, joint, foot, task): names reach figures, pages, CSV
/// headers and the terminal, so they are checked where they are read. A name is 1 to
/// kMaxNameBytes bytes of valid UTF-8 without control characters (C0, DEL, C1), line or
/// paragraph separators (U+2028, U+2029) or bidirectional controls (U+202A–U+202E,
/// U+2066–U+2069), which could make one name look like another or break a line.
#include <cstddef>
#include <string>
#include <string_view>

namespace jumpopt::io {

inline constexpr std::size_t kMaxNameBytes = 64;

/// Empty when `name` is a valid name; else what is wrong with it, e.g. "contains a control
/// character (U+000A) at byte 4".
std::string nameProblem(std::string_view name);

}  // namespace jumpopt::io
