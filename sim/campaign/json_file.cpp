#include "sim/campaign/json_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fl::sim::campaign {

namespace fs = std::filesystem;

void write_text_atomic(const fs::path& path, const std::string& text) {
  const fs::path part(path.string() + ".partial");
  const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(part.string() + ": cannot create: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw std::runtime_error(part.string() + ": cannot write: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw std::runtime_error(part.string() + ": cannot flush: " + std::strerror(errno));
  std::error_code ec;
  fs::rename(part, path, ec);
  if (ec) throw std::runtime_error(part.string() + ": cannot rename onto " + path.string() + ": " + ec.message());
}

nlohmann::json read_json(const fs::path& path, const std::string& format) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "", "cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string(), 0, "", std::string("is not JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != format)
    throw InputError(path.string(), 0, "format", "is not '" + format + "'",
                     j.is_object() && j.contains("format") ? j["format"].dump() : "");
  return j;
}

}  // namespace fl::sim::campaign
