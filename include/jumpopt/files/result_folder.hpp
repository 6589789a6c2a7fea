#pragma once
/// @file
/// A result folder's own robot file: every command that writes results puts the robot beside
/// them (robot.yaml), so the folder can be reported, simulated and replayed on its own.
#include <filesystem>

namespace jumpopt::files {

/// Copies `robot_file` to DIR/robot.yaml (unless it is that file already), atomically, with a
/// comment line naming where it came from. Throws InputError if it cannot be read.
void copyRobotFile(const std::filesystem::path& robot_file, const std::filesystem::path& dir);

}  // namespace jumpopt::files
