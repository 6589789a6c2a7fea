#pragma once
/// @file
/// The folder a command writes its results to (`-o DIR`), created up front with a message that
/// says what is wrong with the path, rather than std::filesystem's raw "File exists".
#include <filesystem>

namespace jumpopt::io {

/// Creates `dir` and its missing parents (nothing to do if it is a folder already). Throws
/// InputError naming the path: "output folder 'DIR' is a file" when it is a file, "... cannot
/// be created: 'P' is a file" when a parent P is one, and the system's reason (permissions, a
/// full disk) for any other failure.
void createOutputFolder(const std::filesystem::path& dir);

}  // namespace jumpopt::io
