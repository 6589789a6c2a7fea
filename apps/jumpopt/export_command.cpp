// `jumpopt export DIR --mat`: a result folder's files in another program's format (MATLAB's
// .mat, files/mat_files.hpp), and the --mat option of solve and sweep, which end the same way.
// Without matio (JUMPOPT_HAVE_MATIO unset: libmatio-dev was missing at build time) the option is
// still there, so that using it says what is missing instead of "unknown option".
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#ifdef JUMPOPT_HAVE_MATIO
#include "jumpopt/files/mat_files.hpp"
#endif

namespace jumpopt::cli {

namespace {

constexpr const char* kNoMatio =
    "needs matio, and this jumpopt was built without it: install libmatio-dev "
    "(scripts/setup.sh does) and build again";

struct ExportArgs {
  std::string dir;
  bool mat = false;
};

constexpr bool kHaveMatio =
#ifdef JUMPOPT_HAVE_MATIO
    true;
#else
    false;
#endif

}  // namespace

CLI::Option* addMatFlag(CLI::App& cmd, bool& mat, const std::string& what) {
  CLI::Option* flag = cmd.add_flag("--mat", mat,
                                   what + (kHaveMatio ? " (MATLAB, docs/formats.md)"
                                                      : " (unavailable: built without matio)"));
  // Checked while parsing, so that a solve or sweep does not run first and fail at its end.
  if (!kHaveMatio) flag->check([](const std::string&) { return std::string(kNoMatio); });
  return flag;
}

void writeMatFor(const std::string& dir) {
#ifdef JUMPOPT_HAVE_MATIO
  for (const std::filesystem::path& file : files::exportMatFiles(dir))
    std::cout << fmt::format("{:<12}{}\n", "mat", file.string());
#else
  (void)dir;
  throw std::runtime_error(std::string("--mat ") + kNoMatio);
#endif
}

void addExportCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a result folder's solution.json / sweep.csv in another format, beside them");
  cmd->add_option("dir", args->dir, "Result folder (of jumpopt solve or jumpopt sweep)")
      ->required();
  addMatFlag(*cmd, args->mat, "DIR/solution.mat and DIR/sweep.mat");
  cmd->callback([args, &action]() {
    if (!args->mat) throw CLI::ValidationError("export", "choose a format: --mat");
    action = [args]() {
      writeMatFor(args->dir);
      return 0;
    };
  });
}

}  // namespace jumpopt::cli
