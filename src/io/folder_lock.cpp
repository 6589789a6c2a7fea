#include "jumpopt/io/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/output_folder.hpp"

namespace jumpopt::io {

namespace {

/// The folders this process holds: the lock file's descriptor and how many claims share it.
struct HeldFolder {
  int fd = -1;
  int claims = 0;
};

std::mutex& registryMutex() {
  static std::mutex mutex;
  return mutex;
}

std::map<std::string, HeldFolder>& registry() {
  static std::map<std::string, HeldFolder> held;
  return held;
}

/// The pid the lock file records, as text ("" if it holds none).
std::string recordedHolder(int fd) {
  char buffer[32] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  if (n <= 0) return "";
  std::string text(buffer, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text.find_first_not_of("0123456789") == std::string::npos ? text : "";
}

void recordHolder(int fd) {
  const std::string pid = std::to_string(::getpid()) + "\n";
  // Best effort: the pid only improves the message a refused run prints.
  if (::ftruncate(fd, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd, pid.data(), pid.size(), 0);
  }
}

}  // namespace

FolderLock FolderLock::claim(const std::filesystem::path& dir) {
  createOutputFolder(dir);  // says what is wrong with the path (a file, a parent a file)
  std::string key = std::filesystem::weakly_canonical(dir).string();
  const std::lock_guard<std::mutex> guard(registryMutex());
  HeldFolder& held = registry()[key];
  if (held.claims > 0) {
    ++held.claims;
    return FolderLock(dir, std::move(key));
  }
  const std::filesystem::path file = dir / kFolderLockFile;
  // O_CLOEXEC: programs this process runs (gnuplot) must not hold the claim after it ends.
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int error = errno;
    registry().erase(key);
    throw std::runtime_error("cannot claim the folder '" + dir.string() + "': cannot open " +
                             file.string() + ": " + std::strerror(error));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = recordedHolder(fd);
    ::close(fd);
    registry().erase(key);
    if (error == EWOULDBLOCK)
      throw InputError(dir.string(), "",
                       "is being written by another jumpopt run" +
                           (holder.empty() ? std::string() : " (pid " + holder + ")") +
                           ": wait for it to finish, or write to another folder");
    throw std::runtime_error("cannot lock " + file.string() + ": " + std::strerror(error));
  }
  recordHolder(fd);
  held = {fd, 1};
  return FolderLock(dir, std::move(key));
}

FolderLock::FolderLock(FolderLock&& other) noexcept
    : folder_(std::move(other.folder_)), key_(std::move(other.key_)) {
  other.key_.clear();
}

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    release();
    folder_ = std::move(other.folder_);
    key_ = std::move(other.key_);
    other.key_.clear();
  }
  return *this;
}

FolderLock::~FolderLock() { release(); }

void FolderLock::release() noexcept {
  if (key_.empty()) return;
  const std::lock_guard<std::mutex> guard(registryMutex());
  const auto it = registry().find(key_);
  key_.clear();
  if (it == registry().end() || --it->second.claims > 0) return;
  // Closing the descriptor releases the flock (forked workers' copies close with them).
  ::close(it->second.fd);
  registry().erase(it);
}

}  // namespace jumpopt::io
