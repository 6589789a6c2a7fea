#pragma once
/// @file
/// gnuplot as a subprocess: the report's static figures are gnuplot scripts (data inline as
/// datablocks), rendered with its svg and pngcairo terminals. gnuplot is found on PATH, or at
/// the path in the environment variable JUMPOPT_GNUPLOT; without it every call throws a
/// GnuplotMissing naming the Debian package to install.

#include <filesystem>
#include <stdexcept>
#include <string>

namespace jumpopt::report {

class GnuplotMissing : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The gnuplot executable: `hint` if not empty, else $JUMPOPT_GNUPLOT, else `gnuplot` on PATH.
/// Throws GnuplotMissing when there is none (or it is not executable).
std::filesystem::path findGnuplot(const std::string& hint = "");

/// Runs `gnuplot script_file` in `work_dir`; throws std::runtime_error with gnuplot's messages
/// (naming `what`) if it fails or prints an error.
void runGnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script_file,
                const std::filesystem::path& work_dir, const std::string& what);

}  // namespace jumpopt::report
