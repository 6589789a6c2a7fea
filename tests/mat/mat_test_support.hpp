#pragma once
// Reading a .mat file back through matio, independently of the writer's own helpers: the tests
// see a variable's class, shape and values as MATLAB would, and text decoded from UTF-16.
#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace jumpopt::test {

struct MatVariableFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatVariable = std::unique_ptr<matvar_t, MatVariableFree>;

/// A .mat file open for reading; read() returns a variable with its data, or null.
class MatFileReader {
 public:
  explicit MatFileReader(const std::filesystem::path& path)
      : mat_(Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {}
  ~MatFileReader() {
    if (mat_ != nullptr) Mat_Close(mat_);
  }
  MatFileReader(const MatFileReader&) = delete;
  MatFileReader& operator=(const MatFileReader&) = delete;
  bool open() const { return mat_ != nullptr; }
  MatVariable read(const std::string& name) const {
    return MatVariable(mat_ ? Mat_VarRead(mat_, name.c_str()) : nullptr);
  }
  /// Every variable's name, in the file's order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    if (mat_ == nullptr) return out;
    Mat_Rewind(mat_);
    while (matvar_t* v = Mat_VarReadNextInfo(mat_)) {
      out.push_back(v->name);
      Mat_VarFree(v);
    }
    return out;
  }

 private:
  mat_t* mat_;
};

inline std::vector<std::size_t> dimsOf(const matvar_t* v) {
  return std::vector<std::size_t>(v->dims, v->dims + v->rank);
}

/// A double variable's values, column after column; fails the test for another class.
inline std::vector<double> doublesOf(const matvar_t* v) {
  EXPECT_EQ(v->class_type, MAT_C_DOUBLE) << (v->name ? v->name : "");
  if (v->class_type != MAT_C_DOUBLE) return {};
  const auto* data = static_cast<const double*>(v->data);
  std::size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  return std::vector<double>(data, data + n);
}

/// A char variable as UTF-8 (UTF-16 decoded, surrogate pairs included).
inline std::string textOf(const matvar_t* v) {
  EXPECT_EQ(v->class_type, MAT_C_CHAR);
  std::size_t n = v->rank == 2 ? v->dims[0] * v->dims[1] : 0;
  if (v->class_type != MAT_C_CHAR || n == 0) return "";
  EXPECT_EQ(v->dims[0], 1u) << "text is a row";
  const auto* units = static_cast<const std::uint16_t*>(v->data);
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    char32_t c = units[i];
    if (c >= 0xD800 && c < 0xDC00 && i + 1 < n)
      c = 0x10000 + ((c - 0xD800) << 10) + (units[++i] - 0xDC00);
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

/// A cell of char as strings, in MATLAB's linear order.
inline std::vector<std::string> textsOf(matvar_t* v) {
  EXPECT_EQ(v->class_type, MAT_C_CELL);
  std::vector<std::string> out;
  if (v->class_type != MAT_C_CELL) return out;
  const std::size_t n = v->dims[0] * v->dims[1];
  for (std::size_t i = 0; i < n; ++i) out.push_back(textOf(Mat_VarGetCell(v, static_cast<int>(i))));
  return out;
}

/// A struct's field (owned by the struct); null when it has none of that name.
inline matvar_t* fieldOf(matvar_t* s, const std::string& name) {
  EXPECT_EQ(s->class_type, MAT_C_STRUCT);
  return Mat_VarGetStructFieldByName(s, name.c_str(), 0);
}

/// A struct's field names, in order.
inline std::vector<std::string> fieldNamesOf(const matvar_t* s) {
  std::vector<std::string> out;
  const unsigned n = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(s));
  char* const* names = Mat_VarGetStructFieldnames(s);
  for (unsigned i = 0; i < n; ++i) out.push_back(names[i]);
  return out;
}

/// Equal as doubles, NaN equal to NaN (the files keep both exactly).
inline bool sameNumber(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

}  // namespace jumpopt::test
