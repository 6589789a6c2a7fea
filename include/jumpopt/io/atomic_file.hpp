#pragma once
/// @file
/// Writing result files whole or not at all.

#include <filesystem>
#include <string_view>
#include <vector>

namespace jumpopt::io {

/// Writes `content` to `path` atomically: the bytes go to a new temporary file
/// `path.tmp-XXXXXX` in the same directory, which is flushed to disk and then renamed over
/// `path` (std::filesystem::rename, atomic on POSIX within one file system). A reader therefore
/// sees either the old file or the complete new one, never a partial file, and a failure leaves
/// no temporary file behind. Throws std::runtime_error naming `path` and the reason (for example
/// a missing or unwritable directory, or a full disk).
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

/// Whether `name` is a temporary file name of writeFileAtomically(): "NAME.tmp-" and six
/// letters or digits (mkstemp's).
bool isAtomicTemporaryName(const std::string& name);

/// Removes the temporary files that writeFileAtomically() left in `dir` and its subfolders when
/// its process was killed between creating one and renaming it. Call it only on a folder this
/// process holds (io/folder_lock.hpp): a live writer's temporary file would go too. Returns the
/// files removed; a missing `dir` has none.
std::vector<std::filesystem::path> removeAbandonedTemporaryFiles(const std::filesystem::path& dir);

}  // namespace jumpopt::io
