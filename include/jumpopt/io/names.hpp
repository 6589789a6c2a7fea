#pragma once
/// @file
/// What a name may be (robot, body, link, joint, foot, task): names reach figures, pages, CSV
/// headers and the terminal, so they are checked where they are read. A name is 1 to
/// kMaxNameBytes bytes of valid UTF-8 without control characters (C0, DEL, C1), line or
/// paragraph separators (U+2028, U+2029) or bidirectional controls (U+202A–U+202E,
/// U+2066–U+2069), which could make one name look like another or break a line, and without a
/// space at either end (the CSV readers trim fields, so " hip" would come back as "hip").
/// Result files are checked with the same rule: their readers call nameProblem() on every name
/// and, with kMaxLabelBytes, on every label built from names ("q.hip", "foot.rail.x").
#include <cstddef>
#include <string>
#include <string_view>

namespace jumpopt::io {

inline constexpr std::size_t kMaxNameBytes = 64;
/// Longest label built from names in a result file: a history column "guide.FOOT.rail.x", a
/// constraint row "FOOT.x", a sweep's parameter "gear_ratio.JOINT".
inline constexpr std::size_t kMaxLabelBytes = 4 * kMaxNameBytes;

/// Empty when `name` is a valid name of at most `max_bytes` bytes; else what is wrong with it,
/// e.g. "contains a control character (U+000A) at byte 4". The text never quotes the name, so
/// it is safe to print whatever the name holds.
std::string nameProblem(std::string_view name, std::size_t max_bytes = kMaxNameBytes);

}  // namespace jumpopt::io
