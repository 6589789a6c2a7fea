#include "jumpopt/report/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

extern char** environ;

namespace jumpopt::report {

namespace {

bool executable(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0;
}

const char* kInstall =
    "install it (Debian: apt-get install gnuplot-nox, or run scripts/setup.sh), or set "
    "JUMPOPT_GNUPLOT to its path; or skip the report with --no-report";

}  // namespace

std::filesystem::path findGnuplot(const std::string& hint) {
  std::string wanted = hint;
  if (wanted.empty())
    if (const char* env = std::getenv("JUMPOPT_GNUPLOT"); env && *env) wanted = env;
  if (!wanted.empty()) {
    if (wanted.find('/') != std::string::npos) {
      if (!executable(wanted))
        throw GnuplotMissing("gnuplot '" + wanted + "' is not an executable file: " + kInstall);
      return wanted;
    }
  } else {
    wanted = "gnuplot";
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / wanted;
    if (executable(candidate)) return candidate;
  }
  throw GnuplotMissing("the report's figures need gnuplot, and '" + wanted +
                       "' was not found on PATH: " + kInstall);
}

void runGnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script_file,
                const std::filesystem::path& work_dir, const std::string& what) {
  const std::filesystem::path log = work_dir / (script_file.stem().string() + ".log");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  // gnuplot resolves relative paths against its working directory: run it in work_dir.
  const std::string dir = std::filesystem::absolute(work_dir).string();
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  const std::string program = gnuplot.string();
  const std::string script = std::filesystem::absolute(script_file).string();
  std::vector<char*> argv = {const_cast<char*>(program.c_str()), const_cast<char*>(script.c_str()),
                             nullptr};
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw GnuplotMissing("cannot run gnuplot '" + program + "': " + std::strerror(spawned));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR)
      throw std::runtime_error("waiting for gnuplot failed: " + std::string(std::strerror(errno)));
  std::ifstream in(log);
  std::stringstream messages;
  messages << in.rdbuf();
  const std::string text = messages.str();
  const bool failed = !WIFEXITED(status) || WEXITSTATUS(status) != 0;
  // gnuplot reports some errors (a bad data line in a plot) without failing the whole script.
  const bool error_message =
      text.find("line ") != std::string::npos &&
      (text.find(": undefined") != std::string::npos || text.find("invalid") != std::string::npos ||
       text.find("unexpected") != std::string::npos);
  if (failed || error_message)
    throw std::runtime_error("gnuplot failed on the figure '" + what + "' (script " +
                             script_file.string() + "):\n" + text);
}

}  // namespace jumpopt::report
