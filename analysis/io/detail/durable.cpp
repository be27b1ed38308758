#include "analysis/io/detail/durable.hpp"

#include "analysis/io/crash_point.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace fl::io::detail {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& what, int err) {
  throw std::runtime_error(file.string() + ": " + what + ": " + std::strerror(err));
}

/// FLOWLAYER_SYNC=0 skips fsync (tests, scratch runs): what kill -9 leaves is the same, a power
/// cut may then lose what was written last.
bool syncing() {
  static const bool on = [] {
    const char* v = std::getenv("FLOWLAYER_SYNC");
    return v == nullptr || std::string(v) != "0";
  }();
  return on;
}

int sync_fd(int fd) { return syncing() ? ::fsync(fd) : 0; }

void sync_dir(const fs::path& file) {
  if (!syncing()) return;
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail(dir, "cannot open the directory to sync it", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) fail(dir, "cannot sync the directory", err);
}

/// Write all of `bytes` to `fd`; the errno of the failing write, or 0.
int write_all(int fd, const std::vector<unsigned char>& bytes) {
  std::size_t done = 0;
  bool halfway_reported = false;
  while (done < bytes.size()) {
    const std::size_t chunk = std::min<std::size_t>(bytes.size() - done, std::size_t{1} << 20);
    const std::size_t half = bytes.size() / 2;
    const std::size_t n = !halfway_reported && done < half ? std::min(chunk, half - done) : chunk;
    const ssize_t w = ::write(fd, bytes.data() + done, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    done += static_cast<std::size_t>(w);
    if (!halfway_reported && done >= half) {
      halfway_reported = true;
      crash_point("file half written");
    }
  }
  return 0;
}

}  // namespace

void write_file_durably(const fs::path& target, const fs::path& temp, const std::vector<unsigned char>& bytes) {
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(target, "cannot create " + temp.string(), errno);
  int err = write_all(fd, bytes);
  std::string what = "cannot write " + temp.string();
  if (err == 0) {
    crash_point("file written, not synced");
    if (sync_fd(fd) != 0) {
      err = errno;
      what = "cannot sync " + temp.string();
    }
  }
  if (::close(fd) != 0 && err == 0) {
    err = errno;
    what = "cannot close " + temp.string();
  }
  if (err != 0) {
    ::unlink(temp.c_str());
    fail(target, what, err);
  }
  crash_point("file synced, not renamed");
  try {
    rename_durably(temp, target);
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
}

void sync_file(const fs::path& path) {
  if (!syncing()) return;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, "cannot open to sync", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) fail(path, "cannot sync", err);
}

void rename_durably(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) fail(to, "cannot rename " + from.string() + " onto it", errno);
  crash_point("renamed, directory not synced");
  sync_dir(to);
}

}  // namespace fl::io::detail
