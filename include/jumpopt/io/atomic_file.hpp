#pragma once
/// @file
/// Writing result files whole or not at all.

#include <filesystem>
#include <string_view>

namespace jumpopt::io {

/// Writes `content` to `path` atomically: the bytes go to a new temporary file
/// `path.tmp-XXXXXX` in the same directory, which is flushed to disk and then renamed over
/// `path` (std::filesystem::rename, atomic on POSIX within one file system). A reader therefore
/// sees either the old file or the complete new one, never a partial file, and a failure leaves
/// no temporary file behind. Throws std::runtime_error naming `path` and the reason (for example
/// a missing or unwritable directory, or a full disk).
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

}  // namespace jumpopt::io
