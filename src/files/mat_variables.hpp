#pragma once
// matio's variables as owned C++ values (internal to jumpopt::mat): numbers, text, cells of
// names and structs built from them, and a MAT-file written to a temporary file and then put in
// place atomically. Every constructor copies its data into the variable (matio frees it).
#include <matio.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace jumpopt::files::mat {

struct VariableDeleter {
  void operator()(matvar_t* variable) const { Mat_VarFree(variable); }
};
/// One matio variable; a struct or a cell owns its fields or elements.
using Variable = std::unique_ptr<matvar_t, VariableDeleter>;

/// `text` (UTF-8) as UTF-16, as MATLAB stores char: one unit per character, U+FFFD for an
/// invalid byte and for a character beyond U+FFFF (which would need two).
std::vector<std::uint16_t> utf16(std::string_view text);

/// A rows×cols double matrix from `column_major` (rows*cols values, column after column).
Variable matrix(std::size_t rows, std::size_t cols, const std::vector<double>& column_major);
/// A 1×1 double.
Variable scalar(double value);
/// A 1×n double row vector.
Variable row(const std::vector<double>& values);
/// A 1×n logical row vector.
Variable logicalRow(const std::vector<bool>& values);
/// A char row vector (0×0 for "", as MATLAB's '').
Variable text(std::string_view value);
/// A cell of char: 1×n (`column` false, a list of names) or n×1 (a table's text column).
Variable cellOfText(const std::vector<std::string>& values, bool column = false);
/// A 1×1 struct with these fields, in this order.
Variable structOf(std::vector<std::pair<std::string, Variable>> fields);

/// A MAT-file (version 5) being written: the variables go to a temporary file beside `path`,
/// and commit() puts the complete file at `path` atomically. A File destroyed before commit()
/// removes its temporary file, so a failed write leaves nothing behind.
class File {
 public:
  /// `header`: the file's descriptive text (MATLAB shows it; at most 116 bytes).
  File(std::filesystem::path path, const std::string& header);
  ~File();
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  /// Writes `variable` under `name` (a MATLAB identifier). Throws std::runtime_error.
  void write(const std::string& name, Variable variable);
  /// Closes the file and renames it over `path`. Throws std::runtime_error naming `path`.
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path temporary_;
  mat_t* mat_ = nullptr;
};

}  // namespace jumpopt::files::mat
