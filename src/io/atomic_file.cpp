#include "jumpopt/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace jumpopt::io {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int error) {
  throw std::runtime_error("cannot write '" + path.string() + "': " + what + ": " +
                           std::strerror(error));
}

/// The process's umask, read once (umask() can only be read by setting it, which is not
/// thread-safe, so it is done in a thread-safe static initializer, normally long before any
/// other thread writes files).
mode_t processUmask() {
  static const mode_t mask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return mask;
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& path, std::string_view content) {
  if (path.empty()) throw std::runtime_error("cannot write a file with an empty path");
  // mkstemp wants a writable template ending in XXXXXX; it creates the file with mode 0600.
  const std::string pattern = path.string() + ".tmp-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) fail(path, "cannot create a temporary file in its directory", errno);
  const std::filesystem::path temporary(name.data());
  auto abandon = [&](const std::string& what, int error) {
    ::close(fd);
    ::unlink(temporary.c_str());
    fail(path, what, error);
  };

  // Regular permissions for a result file (rw-rw-rw- less the umask), not mkstemp's 0600.
  if (::fchmod(fd, 0666 & ~processUmask()) != 0) abandon("cannot set the permissions", errno);

  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("write failed", errno);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) abandon("flushing to disk failed", errno);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    fail(path, "closing failed", error);
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) {
    std::filesystem::remove(temporary);
    throw std::runtime_error("cannot write '" + path.string() +
                             "': renaming the temporary file "
                             "failed: " +
                             ec.message());
  }
}

bool isAtomicTemporaryName(const std::string& name) {
  static constexpr std::string_view kMarker = ".tmp-";
  constexpr std::size_t kRandom = 6;  // mkstemp's XXXXXX
  if (name.size() < kMarker.size() + kRandom + 1) return false;
  const std::size_t marker = name.size() - kRandom - kMarker.size();
  if (name.compare(marker, kMarker.size(), kMarker) != 0) return false;
  return std::all_of(name.end() - kRandom, name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; });
}

std::vector<std::filesystem::path> removeAbandonedTemporaryFiles(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> found, removed;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return removed;
  // Not following symbolic links: a link to a folder elsewhere is not this folder's content.
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file(ec) && isAtomicTemporaryName(it->path().filename().string()))
      found.push_back(it->path());
  }
  for (const std::filesystem::path& file : found)  // after the walk, which removal would upset
    if (std::filesystem::remove(file, ec)) removed.push_back(file);
  return removed;
}

}  // namespace jumpopt::io
