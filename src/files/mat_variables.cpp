#include "mat_variables.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "jumpopt/io/atomic_file.hpp"

namespace jumpopt::files::mat {

namespace {

constexpr std::uint16_t kReplacement = 0xFFFD;

/// matio copies `data` (opt 0); a null result means it could not allocate.
Variable create(matio_classes kind, matio_types type, std::size_t rows, std::size_t cols,
                const void* data, int flags = 0) {
  std::size_t dims[2] = {rows, cols};
  matvar_t* variable = Mat_VarCreate(nullptr, kind, type, 2, dims, const_cast<void*>(data), flags);
  if (variable == nullptr) throw std::runtime_error("matio could not create a variable");
  return Variable(variable);
}

/// The code point of the UTF-8 sequence at `text[i]`, advancing `i`; U+FFFD if it is invalid.
char32_t decodeUtf8(std::string_view text, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i++);
  if (lead < 0x80) return lead;
  const int extra = lead >= 0xF0 ? 3 : lead >= 0xE0 ? 2 : lead >= 0xC0 ? 1 : -1;
  if (extra < 0 || lead >= 0xF8 || i + extra > text.size()) return kReplacement;
  char32_t code = lead & (0x3F >> extra);
  for (int k = 0; k < extra; ++k) {
    if ((byte(i) & 0xC0) != 0x80) return kReplacement;
    code = (code << 6) | (byte(i++) & 0x3F);
  }
  // Overlong forms, surrogates and values past U+10FFFF are not characters.
  constexpr char32_t kLeast[] = {0, 0x80, 0x800, 0x10000};
  if (code < kLeast[extra] || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF)
    return kReplacement;
  return code;
}

}  // namespace

std::vector<std::uint16_t> utf16(std::string_view text) {
  std::vector<std::uint16_t> out;
  out.reserve(text.size());
  // One unit per character: scipy.io.loadmat sizes a char array by its characters, so a
  // surrogate pair (legal in MATLAB) would make the whole file unreadable there.
  for (std::size_t i = 0; i < text.size();) {
    const char32_t code = decodeUtf8(text, i);
    out.push_back(code < 0x10000 ? static_cast<std::uint16_t>(code) : kReplacement);
  }
  return out;
}

Variable matrix(std::size_t rows, std::size_t cols, const std::vector<double>& column_major) {
  if (column_major.size() != rows * cols)
    throw std::invalid_argument("mat::matrix: expected rows * cols values");
  return create(MAT_C_DOUBLE, MAT_T_DOUBLE, rows, cols, column_major.data());
}

Variable scalar(double value) { return create(MAT_C_DOUBLE, MAT_T_DOUBLE, 1, 1, &value); }

Variable row(const std::vector<double>& values) { return matrix(1, values.size(), values); }

Variable logicalRow(const std::vector<bool>& values) {
  const std::vector<std::uint8_t> bytes(values.begin(), values.end());
  return create(MAT_C_UINT8, MAT_T_UINT8, 1, bytes.size(), bytes.data(), MAT_F_LOGICAL);
}

Variable text(std::string_view value) {
  const std::vector<std::uint16_t> units = utf16(value);
  const std::uint16_t none = 0;  // matio copies nothing for 0×0, but wants a pointer
  return create(MAT_C_CHAR, MAT_T_UINT16, units.empty() ? 0 : 1, units.size(),
                units.empty() ? &none : units.data());
}

Variable cellOfText(const std::vector<std::string>& values, bool column) {
  const std::size_t n = values.size();
  Variable cell = create(MAT_C_CELL, MAT_T_CELL, column ? n : 1, column ? 1 : n, nullptr);
  for (std::size_t i = 0; i < n; ++i)
    Mat_VarSetCell(cell.get(), static_cast<int>(i), text(values[i]).release());
  return cell;
}

Variable structOf(std::vector<std::pair<std::string, Variable>> fields) {
  std::vector<const char*> names;
  for (const auto& field : fields) names.push_back(field.first.c_str());
  names.push_back(nullptr);
  const std::size_t dims[2] = {1, 1};
  matvar_t* made = Mat_VarCreateStruct2(nullptr, 2, dims, names.data());
  if (made == nullptr) throw std::runtime_error("matio could not create a struct");
  Variable result(made);
  for (auto& [name, value] : fields)
    Mat_VarSetStructFieldByName(result.get(), name.c_str(), 0, value.release());
  return result;
}

File::File(std::filesystem::path path, const std::string& header) : path_(std::move(path)) {
  // mkstemp reserves a name nobody else writes to; matio then writes the file under it.
  std::string pattern = path_.string() + ".matio-XXXXXX";
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw std::runtime_error("cannot write '" + path_.string() + "': " + std::strerror(errno));
  ::close(fd);
  temporary_ = pattern;
  mat_ = Mat_CreateVer(temporary_.c_str(), header.c_str(), MAT_FT_MAT5);
  if (mat_ == nullptr) {
    std::filesystem::remove(temporary_);
    throw std::runtime_error("cannot write '" + path_.string() + "': matio cannot create it");
  }
}

File::~File() {
  if (mat_ != nullptr) Mat_Close(mat_);
  if (!temporary_.empty()) {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void File::write(const std::string& name, Variable variable) {
  std::free(variable->name);
  variable->name = ::strdup(name.c_str());
  if (variable->name == nullptr || Mat_VarWrite(mat_, variable.get(), MAT_COMPRESSION_NONE) != 0)
    throw std::runtime_error("cannot write '" + path_.string() + "': matio failed on " + name);
}

void File::commit() {
  const int closed = Mat_Close(mat_);
  mat_ = nullptr;
  if (closed != 0) throw std::runtime_error("cannot write '" + path_.string() + "': close failed");
  // The one atomic writer (its permissions, fsync and rename) puts the bytes in place; the
  // files are a few kilobytes to a megabyte, so reading them back costs nothing that matters.
  std::ifstream in(temporary_, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) throw std::runtime_error("cannot write '" + path_.string() + "': cannot read it back");
  io::writeFileAtomically(path_, bytes.str());
}

}  // namespace jumpopt::files::mat
