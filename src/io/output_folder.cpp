#include "jumpopt/io/output_folder.hpp"

#include <system_error>

#include <fmt/format.h>

#include "jumpopt/input_error.hpp"

namespace jumpopt::io {

void createOutputFolder(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const std::string name = dir.string();
  std::error_code ec;
  // The nearest existing path, the folder itself or a parent, must be a folder. (Following
  // symbolic links: a link to a folder is a folder to write in.)
  for (fs::path at = dir; !at.empty(); at = at.parent_path()) {
    const fs::file_status status = fs::status(at, ec);
    if (fs::exists(status)) {
      if (fs::is_directory(status)) break;
      if (at == dir)
        throw InputError("", "",
                         fmt::format("output folder '{}' is a file (expected a folder, or a path "
                                     "where one can be created)",
                                     name));
      throw InputError("", "",
                       fmt::format("output folder '{}' cannot be created: '{}' is a file", name,
                                   at.string()));
    }
    if (at == at.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec)
    throw InputError("", "",
                     fmt::format("output folder '{}' cannot be created: {}", name, ec.message()));
}

}  // namespace jumpopt::io
