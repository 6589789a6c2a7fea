// One writer per output folder (io/folder_lock.hpp): a claim excludes every other process at
// once, with a message naming the folder and the holder; it is re-entrant in its own process and
// shared with forked workers; it ends with its holder, even a killed one. Also the cleanup of the
// atomic writer's abandoned temporary files that a resume relies on (io/atomic_file.hpp).
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "jumpopt/input_error.hpp"
#include "jumpopt/io/atomic_file.hpp"
#include "jumpopt/io/folder_lock.hpp"
#include "test_support.hpp"

namespace jumpopt {
namespace {

namespace fs = std::filesystem;
using test::freshDir;

/// Whether another open of DIR/.jumpopt.lock is refused its flock. flock(2) treats every open of
/// a file on its own, even in one process, so this probes the kernel's lock, not the registry.
bool lockedAtTheKernel(const fs::path& dir) {
  const int fd = ::open((dir / io::kFolderLockFile).c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const bool refused = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);  // releases the probe's lock if it got one
  return refused;
}

/// A child process that claims `dir` and holds it until its pipe is closed or it is killed.
struct Holder {
  pid_t pid = -1;
  int release_fd = -1;

  explicit Holder(const fs::path& dir) {
    int ready[2], release[2];
    EXPECT_EQ(::pipe(ready), 0);
    EXPECT_EQ(::pipe(release), 0);
    pid = ::fork();
    if (pid == 0) {
      ::close(ready[0]);
      ::close(release[1]);
      int code = 0;
      try {
        const io::FolderLock claim = io::FolderLock::claim(dir);
        [[maybe_unused]] const ssize_t w = ::write(ready[1], "1", 1);
        char byte;
        [[maybe_unused]] const ssize_t r = ::read(release[0], &byte, 1);  // until released
      } catch (...) {
        code = 1;
      }
      ::_exit(code);
    }
    ::close(ready[1]);
    ::close(release[0]);
    release_fd = release[1];
    char byte = 0;
    EXPECT_EQ(::read(ready[0], &byte, 1), 1) << "the holder could not claim the folder";
    ::close(ready[0]);
  }
  /// Lets the holder end normally; returns its exit code.
  int release() {
    ::close(release_fd);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

TEST(FolderLock, AnotherProcessIsRefusedAtOnceWithTheFolderAndTheHoldersPid) {
  const fs::path dir = freshDir("lock_refused");
  Holder holder(dir);
  try {
    io::FolderLock::claim(dir);
    FAIL() << "a second writer was let in";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir.string()), std::string::npos) << what;
    EXPECT_NE(what.find("pid " + std::to_string(holder.pid)), std::string::npos) << what;
    EXPECT_NE(what.find("another jumpopt run"), std::string::npos) << what;
  }
  EXPECT_EQ(holder.release(), 0);
  // The holder ended: the folder is free.
  const io::FolderLock mine = io::FolderLock::claim(dir);
  EXPECT_TRUE(lockedAtTheKernel(dir));
  fs::remove_all(dir);
}

TEST(FolderLock, AKilledHolderLeavesNoStaleClaim) {
  const fs::path dir = freshDir("lock_killed");
  Holder holder(dir);
  EXPECT_TRUE(lockedAtTheKernel(dir));
  ::kill(holder.pid, SIGKILL);
  int status = 0;
  ::waitpid(holder.pid, &status, 0);
  ::close(holder.release_fd);
  EXPECT_FALSE(lockedAtTheKernel(dir));
  EXPECT_NO_THROW(io::FolderLock::claim(dir));
  fs::remove_all(dir);
}

TEST(FolderLock, ReEntrantInItsProcessAndHeldUntilTheLastClaimEnds) {
  const fs::path dir = freshDir("lock_reentrant");
  {
    io::FolderLock outer = io::FolderLock::claim(dir);
    {
      // The CLI claims before solving, the library's writer again while writing.
      const io::FolderLock inner = io::FolderLock::claim(dir / ".");
      EXPECT_TRUE(lockedAtTheKernel(dir));
    }
    EXPECT_TRUE(lockedAtTheKernel(dir));  // the outer claim still holds it
    const io::FolderLock moved = std::move(outer);
    EXPECT_TRUE(lockedAtTheKernel(dir));
  }
  EXPECT_FALSE(lockedAtTheKernel(dir));
  fs::remove_all(dir);
}

TEST(FolderLock, AForkedWorkerWritesUnderItsParentsClaim) {
  const fs::path dir = freshDir("lock_fork");
  const io::FolderLock claim = io::FolderLock::claim(dir);
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 0;
    try {
      const io::FolderLock worker = io::FolderLock::claim(dir);
    } catch (...) {
      code = 1;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "a forked worker was refused its parent's folder";
  EXPECT_TRUE(lockedAtTheKernel(dir));  // the worker's exit did not release the parent's claim
  fs::remove_all(dir);
}

TEST(AtomicTemporaries, ResumeCleanupRemovesOnlyTheWritersTemporaryNames) {
  const fs::path dir = freshDir("temporaries");
  fs::create_directories(dir / "points" / "000_0");
  const auto touch = [](const fs::path& p) { std::ofstream(p) << "x"; };
  const fs::path abandoned[] = {dir / "sweep.csv.tmp-a1B2c3",
                                dir / "points" / "000_0" / "solution.json.tmp-XyZ789"};
  const fs::path kept[] = {dir / "sweep.csv", dir / "notes.tmp-1", dir / "my.tmp-toolong7",
                           dir / "points" / "000_0" / "solution.json", dir / ".tmp-abcdef"};
  for (const fs::path& p : abandoned) touch(p);
  for (const fs::path& p : kept) touch(p);
  EXPECT_TRUE(io::isAtomicTemporaryName("a.tmp-Q9w8E7"));
  EXPECT_FALSE(io::isAtomicTemporaryName("a.tmp-Q9w8E"));
  EXPECT_EQ(io::removeAbandonedTemporaryFiles(dir).size(), 2u);
  for (const fs::path& p : abandoned) EXPECT_FALSE(fs::exists(p)) << p;
  for (const fs::path& p : kept) EXPECT_TRUE(fs::exists(p)) << p;
  EXPECT_TRUE(io::removeAbandonedTemporaryFiles(dir / "missing").empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace jumpopt
