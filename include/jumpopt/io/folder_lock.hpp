#pragma once
/// @file
/// One writer per output folder: every library call that writes a result folder (a solve, a
/// sweep, a search, a report) claims it first, so that a second run into the same folder fails
/// at once instead of mixing its files with the first one's.
///
/// The claim is an exclusive flock(2) on DIR/.jumpopt.lock, held until the FolderLock is
/// destroyed (or the process ends: the kernel releases it even after a kill -9, so a killed run
/// never leaves a stale claim). The file holds the holder's pid, for the message of a refused
/// claim; it stays in the folder after the run (unlinking it would let a waiting run lock a
/// file that the next run no longer sees).
///
/// Within one process a claim is re-entrant: the CLI claims a folder before solving and the
/// library's writer claims it again while writing. Forked workers (io/process_pool.hpp) inherit
/// the parent's lock and its record, so they write under the parent's claim.
#include <filesystem>
#include <string>

namespace jumpopt::io {

/// The lock file's name inside a claimed folder.
inline constexpr const char* kFolderLockFile = ".jumpopt.lock";

class FolderLock {
 public:
  /// Claims `dir` (created if missing) for this process. Throws InputError naming the folder
  /// (and the holder's pid when the lock file records one) if another process holds it, and
  /// std::runtime_error if the lock file cannot be created.
  static FolderLock claim(const std::filesystem::path& dir);

  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  /// Releases this claim; the folder is free once the process's last claim of it is released.
  ~FolderLock();

  const std::filesystem::path& folder() const { return folder_; }

 private:
  explicit FolderLock(std::filesystem::path folder, std::string key)
      : folder_(std::move(folder)), key_(std::move(key)) {}
  void release() noexcept;

  std::filesystem::path folder_;
  std::string key_;  ///< the folder's canonical path; empty once moved from
};

}  // namespace jumpopt::io
