#pragma once
/// @file
/// Small text helpers every reader shares: one trim, one split, one way to read a whole file.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace jumpopt::io {

/// Largest robot or task file accepted (a real one is a few kilobytes).
inline constexpr std::uintmax_t kMaxInputFileBytes = 16u << 20;
/// Largest result file accepted (a 50-jump gait's simulation.json is a few megabytes).
inline constexpr std::uintmax_t kMaxResultFileBytes = 512u << 20;

/// The text without leading and trailing blanks (space, tab, CR, LF).
std::string trim(std::string_view text);

/// Splits at every separator; "a,,b," gives {"a", "", "b", ""} and "" gives {""}.
std::vector<std::string> split(std::string_view text, char separator);

/// A whole file's bytes. InputError(path, "", ...) if it is missing, a directory or not a
/// regular file, unreadable, or larger than `max_bytes`.
std::string readTextFile(const std::string& path, std::uintmax_t max_bytes = kMaxInputFileBytes);

}  // namespace jumpopt::io
