#include "jumpopt/files/result_folder.hpp"

#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/escape.hpp"
#include "jumpopt/io/text.hpp"

namespace jumpopt::files {

void copyRobotFile(const std::filesystem::path& robot_file, const std::filesystem::path& dir) {
  const std::filesystem::path target = dir / "robot.yaml";
  std::error_code ec;
  if (std::filesystem::exists(target, ec) && std::filesystem::equivalent(robot_file, target, ec))
    return;
  const std::string text = io::readTextFile(robot_file.string());
  io::writeFileAtomically(target,
                          io::yamlComment("Copied by jumpopt from " + robot_file.string()) + text);
}

}  // namespace jumpopt::files
