#include "analysis/io/error.hpp"

#include <sstream>
#include <utility>

namespace fl {
namespace {
std::string compose(const std::string& file, long line, const std::string& field, const std::string& message,
                    const std::string& value) {
  // A stream, not string concatenation: GCC 12 gives a false -Wrestrict warning for the latter.
  std::ostringstream os;
  os << (file.empty() ? std::string("<input>") : file);
  if (line > 0) os << ':' << line;
  os << ": ";
  if (!field.empty()) os << "field '" << field << "': ";
  os << message;
  if (!value.empty()) os << " (value '" << value << "')";
  return os.str();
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
