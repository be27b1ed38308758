// flowlayer — internal: a plain or gzip text file read in large blocks, its lines handed out as
// views into the block (one at a time, or many at once for parsing in parallel). Not a public API.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fl::io::detail {

/// One line of a block: its text (without "\n" / "\r\n") and its 1-based number in the file.
struct BlockLine {
  std::string_view text;
  long line_no = 0;
};

/// Lines of a plain or gzip file (zlib detects gzip by its magic number), by the rules of
/// LineSource: trailing "\n" and "\r" removed, lines longer than kMaxLineBytes refused, corrupt
/// or truncated gzip data an fl::InputError at the line after the last good one.
class BlockSource {
 public:
  static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;
  static constexpr std::size_t kDefaultBlock = std::size_t{1} << 20;
  /// Throws fl::InputError if the file cannot be opened. `block`: bytes read at a time.
  explicit BlockSource(const std::filesystem::path& path, std::size_t block = kDefaultBlock);
  ~BlockSource();
  BlockSource(const BlockSource&) = delete;
  BlockSource& operator=(const BlockSource&) = delete;

  /// The next line; the view is valid until the next call of getline or lines. False at the end.
  bool getline(std::string_view& line);
  /// Up to `max` further non-blank lines (blank ones are skipped and counted), in order, into
  /// `out`; stops before a line whose first non-blank characters are `stop`, and at the end of
  /// what one block holds (at least one line is returned unless the file ends or a stop line
  /// comes first). The views are valid until the next call of getline or lines.
  void lines(std::size_t max, std::string_view stop, std::vector<BlockLine>& out);
  /// Number of the line last handed out (1-based); 0 before the first.
  [[nodiscard]] long line_no() const { return line_no_; }
  [[nodiscard]] const std::string& file() const { return file_; }
  /// An upper bound on the bytes of text still to come (see LineSource::remaining_bound).
  [[nodiscard]] std::uint64_t remaining_bound() const;

 private:
  /// The end of the line starting at pos_ (its '\n', or end_ at the end of the file); refills
  /// the buffer when the line is not complete in it. False when no bytes are left.
  bool line_end(std::size_t& end);
  void refill();
  std::string_view take(std::size_t end);

  void* gz_ = nullptr;  // gzFile
  std::string file_;
  std::uint64_t file_size_ = 0;
  std::size_t block_;
  std::vector<char> buf_;
  std::size_t pos_ = 0;  // first byte not handed out
  std::size_t end_ = 0;  // end of the bytes read
  bool eof_ = false;
  std::string error_;  // a read error, raised once the bytes before it are handed out
  long line_no_ = 0;
};

}  // namespace fl::io::detail
