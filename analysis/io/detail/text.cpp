#include "analysis/io/detail/text.hpp"

#include "analysis/io/error.hpp"

#include <zlib.h>

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <system_error>

namespace fl::io::detail {

GzFile open_gz_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(file, 0, "", "file does not exist");
  if (std::filesystem::is_directory(path, ec)) throw InputError(file, 0, "", "is a directory, not a file");
  gzFile f = gzopen(file.c_str(), "rb");
  if (f == nullptr) throw InputError(file, 0, "", "cannot open file for reading");
  gzbuffer(f, 1 << 17);
  GzFile out{f, std::filesystem::file_size(path, ec)};
  if (ec) out.size = UINT64_MAX;
  return out;
}

LineSource::LineSource(const std::filesystem::path& path) : file_(path.string()), buf_(1 << 16) {
  const GzFile f = open_gz_file(path);
  gz_ = f.handle;
  file_size_ = f.size;
}

std::uint64_t LineSource::remaining_bound() const {
  auto* f = static_cast<gzFile>(gz_);
  if (file_size_ == UINT64_MAX) return UINT64_MAX;
  if (gzdirect(f) != 0) {
    const z_off_t delivered = gztell(f);  // plain file: the bytes handed out so far
    const auto used = static_cast<std::uint64_t>(delivered < 0 ? 0 : delivered);
    return file_size_ > used ? file_size_ - used : 0;
  }
  constexpr std::uint64_t kDeflateMaxRatio = 1032;
  constexpr std::uint64_t kBuffered = std::uint64_t{1} << 20;  // decompressed but not yet handed out
  const z_off_t consumed = gzoffset(f);
  const auto used = static_cast<std::uint64_t>(consumed < 0 ? 0 : consumed);
  const std::uint64_t left = file_size_ > used ? file_size_ - used : 0;
  return left * kDeflateMaxRatio + kBuffered;
}

LineSource::~LineSource() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

bool LineSource::getline(std::string& line) {
  auto* f = static_cast<gzFile>(gz_);
  line.clear();
  bool got = false;
  for (;;) {
    char* r = gzgets(f, buf_.data(), static_cast<int>(buf_.size()));
    if (r == nullptr) {
      int err = Z_OK;
      const char* msg = gzerror(f, &err);
      if (err != Z_OK && err != Z_STREAM_END) {
        throw InputError(file_, line_no_ + 1, "", std::string("compressed data is corrupt or truncated: ") + msg);
      }
      break;
    }
    got = true;
    line.append(r);
    if (!line.empty() && line.back() == '\n') break;
    if (line.size() > kMaxLineBytes) {
      throw InputError(file_, line_no_ + 1, "",
                       "line is longer than " + std::to_string(kMaxLineBytes >> 20) + " MiB: not a text snapshot?",
                       excerpt(line));
    }
  }
  if (!got) return false;
  ++line_no_;
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return true;
}

void split_blanks(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n) {
    while (i < n && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < n && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > b) out.push_back(line.substr(b, i - b));
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

bool is_blank(std::string_view s) { return trim(s).empty(); }

std::string excerpt(std::string_view s, std::size_t max) {
  if (s.size() <= max) return std::string(s);
  return std::string(s.substr(0, max)) + "...";
}

bool try_parse_double(std::string_view text, double& out) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

bool try_parse_int(std::string_view text, std::int64_t& out) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  auto [p, ec] = std::from_chars(text.data(), end, out);
  if (ec == std::errc() && p == end) return true;
  double d = 0.0;
  if (try_parse_double(text, d) && d == std::floor(d) && std::fabs(d) < 9.0e15) {
    out = static_cast<std::int64_t>(d);
    return true;
  }
  return false;
}

double parse_double(std::string_view text, const std::string& file, long line, const std::string& field) {
  double v = 0.0;
  if (try_parse_double(text, v)) return v;
  const std::string_view t = trim(text);
  if (t.empty()) throw InputError(file, line, field, "is empty, expected a number");
  // Distinguish NaN/inf from text that is not a number at all.
  std::string_view u = t;
  if (u.front() == '+') u.remove_prefix(1);
  double w = 0.0;
  auto [p, ec] = std::from_chars(u.data(), u.data() + u.size(), w);
  if (ec == std::errc() && p == u.data() + u.size()) {
    throw InputError(file, line, field, "is not finite (NaN or infinity)", excerpt(t));
  }
  throw InputError(file, line, field, "is not a number", excerpt(t));
}

std::int64_t parse_int(std::string_view text, const std::string& file, long line, const std::string& field) {
  std::int64_t v = 0;
  if (try_parse_int(text, v)) return v;
  const std::string_view t = trim(text);
  if (t.empty()) throw InputError(file, line, field, "is empty, expected an integer");
  throw InputError(file, line, field, "is not an integer", excerpt(t));
}

void append_number(std::string& out, double v) {
  std::array<char, 32> b{};
  auto [p, ec] = std::to_chars(b.data(), b.data() + b.size(), v);
  out.append(b.data(), p);
}

void append_number(std::string& out, std::int64_t v) {
  std::array<char, 24> b{};
  auto [p, ec] = std::to_chars(b.data(), b.data() + b.size(), v);
  out.append(b.data(), p);
}

}  // namespace fl::io::detail
