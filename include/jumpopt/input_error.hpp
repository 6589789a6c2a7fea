#pragma once
/// @file
/// The one exception type for bad user input: a robot or task description that cannot be used.

#include <stdexcept>
#include <string>

namespace jumpopt {

/// Bad input, located by the file it came from (may be empty for the C++ API) and the path of the
/// offending field inside it (for example "joints[1].link.mass"). what() reads
/// "FILE: FIELD: MESSAGE", so it can be printed as it is.
class InputError : public std::invalid_argument {
 public:
  InputError(std::string file, std::string field, std::string message)
      : std::invalid_argument(compose(file, field, message)),
        file_(std::move(file)),
        field_(std::move(field)),
        message_(std::move(message)) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

  /// The same error attributed to a file (used when a file loader rethrows a model error).
  InputError inFile(const std::string& file) const { return InputError(file, field_, message_); }

 private:
  static std::string compose(const std::string& file, const std::string& field,
                             const std::string& message) {
    std::string text;
    if (!file.empty()) text += file + ": ";
    if (!field.empty()) text += field + ": ";
    return text + message;
  }

  std::string file_;
  std::string field_;
  std::string message_;
};

}  // namespace jumpopt
