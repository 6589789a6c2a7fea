#pragma once
// What every harness shares: the fuzzer's bytes as text, and as a file for the readers that take
// a path. The readers read files (the file layer checks the size and the file type, then the
// parser reads the text), so a harness writes each input to a file and calls the reader exactly
// as `jumpopt report DIR` does: the file layer is fuzzed with the parser, and no reader needs a
// second, fuzzing-only entry point.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

namespace jumpopt::fuzz {

/// The input as a string (any bytes, NUL included: the readers take text of any content).
inline std::string inputText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// This process's scratch folder under TMPDIR, created on first use: one per process, so
/// harnesses run side by side (-jobs=, -fork=) never share a file. libFuzzer ends a run with
/// _Exit (no atexit, no destructors), so run_fuzzers.sh gives each run a TMPDIR of its own on
/// /dev/shm and removes it.
inline const std::filesystem::path& scratchFolder() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("jumpopt-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

/// Writes `text` to scratchFolder()/name (replacing it) and returns the path. Aborts if it cannot:
/// a harness that silently stopped writing its input would fuzz nothing.
inline std::filesystem::path writeInputFile(std::string_view name, std::string_view text) {
  const std::filesystem::path path = scratchFolder() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) std::abort();
  return path;
}

}  // namespace jumpopt::fuzz
