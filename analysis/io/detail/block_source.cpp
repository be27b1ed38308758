#include "analysis/io/detail/block_source.hpp"

#include "analysis/huge_pages.hpp"
#include "analysis/io/detail/text.hpp"
#include "analysis/io/error.hpp"

#include <zlib.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <system_error>

namespace fl::io::detail {

namespace {

bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r'; }

/// Blank (only white space), and whether the first non-blank characters are `stop`.
bool blank_or_stop(std::string_view s, std::string_view stop, bool& is_stop) {
  std::size_t i = 0;
  while (i < s.size() && space(s[i])) ++i;
  is_stop = i < s.size() && !stop.empty() && s[i] == stop.front() && s.substr(i, stop.size()) == stop;
  return i == s.size();
}

}  // namespace

BlockSource::BlockSource(const std::filesystem::path& path, std::size_t block)
    : file_(path.string()), block_(std::max<std::size_t>(block, 16)) {
  analysis::resize_huge(buf_, block_);
  const GzFile f = open_gz_file(path);
  gz_ = f.handle;
  file_size_ = f.size;
}

BlockSource::~BlockSource() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

std::uint64_t BlockSource::remaining_bound() const {
  auto* f = static_cast<gzFile>(gz_);
  if (file_size_ == UINT64_MAX) return UINT64_MAX;
  const std::uint64_t held = end_ - pos_;
  if (gzdirect(f) != 0) {
    const z_off_t read = gztell(f);  // plain file: the bytes read so far, `held` of them not handed out
    const auto used = static_cast<std::uint64_t>(read < 0 ? 0 : read) - held;
    return file_size_ > used ? file_size_ - used : 0;
  }
  constexpr std::uint64_t kDeflateMaxRatio = 1032;
  constexpr std::uint64_t kBuffered = std::uint64_t{1} << 20;  // decompressed inside zlib, not yet read
  const z_off_t consumed = gzoffset(f);
  const auto used = static_cast<std::uint64_t>(consumed < 0 ? 0 : consumed);
  const std::uint64_t left = file_size_ > used ? file_size_ - used : 0;
  return left * kDeflateMaxRatio + kBuffered + held;
}

void BlockSource::refill() {
  if (pos_ > 0) {
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    end_ -= pos_;
    pos_ = 0;
  }
  if (end_ == buf_.size()) analysis::resize_huge(buf_, 2 * buf_.size());  // one line longer than a block
  auto* f = static_cast<gzFile>(gz_);
  const auto room = static_cast<unsigned>(std::min<std::size_t>(buf_.size() - end_, INT_MAX));
  const int got = gzread(f, buf_.data() + end_, room);
  if (got > 0) end_ += static_cast<std::size_t>(got);
  int err = Z_OK;
  const char* msg = gzerror(f, &err);
  if (err != Z_OK && err != Z_STREAM_END) {
    error_ = msg;
    eof_ = true;
  } else if (got <= 0) {
    eof_ = true;
  }
}

bool BlockSource::line_end(std::size_t& end) {
  std::size_t scanned = 0;  // bytes after pos_ known to hold no '\n'
  for (;;) {
    const char* from = buf_.data() + pos_ + scanned;
    const void* nl = std::memchr(from, '\n', end_ - pos_ - scanned);
    if (nl != nullptr) {
      end = static_cast<std::size_t>(static_cast<const char*>(nl) - buf_.data());
      return true;
    }
    scanned = end_ - pos_;
    if (scanned > kMaxLineBytes) {
      throw InputError(file_, line_no_ + 1, "",
                       "line is longer than " + std::to_string(kMaxLineBytes >> 20) + " MiB: not a text snapshot?",
                       excerpt(std::string_view(buf_.data() + pos_, 61)));
    }
    if (eof_) {
      if (!error_.empty()) {
        throw InputError(file_, line_no_ + 1, "", "compressed data is corrupt or truncated: " + error_);
      }
      end = end_;
      return pos_ < end_;
    }
    refill();
  }
}

std::string_view BlockSource::take(std::size_t end) {
  std::string_view s(buf_.data() + pos_, end - pos_);
  pos_ = std::min(end + 1, end_);
  ++line_no_;
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

bool BlockSource::getline(std::string_view& line) {
  std::size_t end = 0;
  if (!line_end(end)) return false;
  line = take(end);
  return true;
}

void BlockSource::lines(std::size_t max, std::string_view stop, std::vector<BlockLine>& out) {
  out.clear();
  while (out.size() < max) {
    std::size_t end = 0;
    const void* nl = std::memchr(buf_.data() + pos_, '\n', end_ - pos_);
    if (nl != nullptr) {
      end = static_cast<std::size_t>(static_cast<const char*>(nl) - buf_.data());
    } else if (!out.empty() || !line_end(end)) {
      return;  // the block's lines first (a refill would move them), or the end of the file
    }
    bool is_stop = false;
    const std::size_t start = pos_;
    if (blank_or_stop(std::string_view(buf_.data() + start, end - start), stop, is_stop)) {
      take(end);
      continue;
    }
    if (is_stop) return;
    const std::string_view text = take(end);
    out.push_back({text, line_no_});
  }
}

}  // namespace fl::io::detail
