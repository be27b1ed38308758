#include "analysis/io/error.hpp"

#include <string_view>
#include <utility>

namespace fl {
namespace {
std::string compose(const std::string& file, long line, const std::string& field, const std::string& message,
                    const std::string& value) {
  // Built with append() only: GCC 12 gives a false -Wrestrict warning for operator+ chains here.
  std::string s;
  s.append(file.empty() ? std::string_view("<input>") : std::string_view(file));
  if (line > 0) s.append(":").append(std::to_string(line));
  s.append(": ");
  if (!field.empty()) s.append("field '").append(field).append("': ");
  s.append(message);
  if (!value.empty()) s.append(" (value '").append(value).append("')");
  return s;
}
}  // namespace

InputError::InputError(std::string file, long line, std::string field, std::string message, std::string value)
    : std::runtime_error(compose(file, line, field, message, value)),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)),
      value_(std::move(value)),
      message_(std::move(message)) {}

}  // namespace fl
