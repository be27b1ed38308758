#include "analysis/io/error.hpp"

#include <utility>

namespace fl {
namespace {
std::string compose(const std::string& file, long line, const std::string& field, const std::string& message,
                    const std::string& value) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!field.empty()) s += "field '" + field + "': ";
  s += message;
  if (!value.empty()) s += " (value '" + value + "')";
  return s;
}
}  // namespace

InputError::InputError(std::string file, long line, std::string field, std::string message, std::string value)
    : std::runtime_error(compose(file, line, field, message, value)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      value_(std::move(value)) {}

}  // namespace fl
