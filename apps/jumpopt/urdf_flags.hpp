#pragma once
// The flags of `jumpopt model import` and `model describe ROBOT.urdf` that say what a URDF does
// not (its plane, base, feet, rails, locked joints, motor data), and the library's import options
// they make (docs/urdf.md).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "jumpopt/urdf/urdf_import.hpp"

namespace jumpopt::cli {

// The import flags as given; toOptions() turns them into the library's options.
struct ImportFlags {
  std::string plane = "xz";
  std::string base = "floating";
  std::vector<std::string> guide, fix, friction, feet, rails, lock, passive, gear, corner;
  std::string gravity;
  std::string name;
};

/// Registers the flags on a subcommand.
void addImportFlags(CLI::App& command, ImportFlags& flags);

/// The import options of the flags; InputError naming the flag for a bad value.
urdf::UrdfImportOptions toOptions(const ImportFlags& flags);

}  // namespace jumpopt::cli
