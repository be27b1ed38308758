// flowlayer — input errors that say what and where (file, line, field, value).
#pragma once

#include <stdexcept>
#include <string>

namespace fl {

/// A problem with user input. what() reads "FILE:LINE: field 'F': MESSAGE (value 'V')",
/// leaving out the parts that are unknown (line 0, empty field/value).
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, long line, std::string field, std::string message, std::string value = {});
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] long line() const { return line_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& value() const { return value_; }
  /// The message alone, without file/line/field/value (for re-throwing with more context).
  [[nodiscard]] const std::string& message() const { return message_; }

 private:
  std::string file_;
  long line_;
  std::string field_;
  std::string value_;
  std::string message_;
};

}  // namespace fl
