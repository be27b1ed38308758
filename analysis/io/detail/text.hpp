// flowlayer — internal helpers of the text readers: a line source over plain or gzip files and
// number parsing that reports file, line, field and the offending text. Not a public API.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace fl::io::detail {

/// Reads lines from a plain or gzip-compressed file (zlib detects gzip by its magic number).
/// A plain or gzip file opened for reading through zlib (gzopen reads both): `handle` is its
/// gzFile, `size` the bytes on disk (UINT64_MAX when unknown). fl::InputError naming the file
/// when it does not exist, is a directory or cannot be opened.
struct GzFile {
  void* handle = nullptr;
  std::uint64_t size = UINT64_MAX;
};
GzFile open_gz_file(const std::filesystem::path& path);

class LineSource {
 public:
  /// Longer lines are refused (no snapshot format needs them; a gzip bomb would fill memory).
  static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;
  /// Throws fl::InputError if the file cannot be opened.
  explicit LineSource(const std::filesystem::path& path);
  ~LineSource();
  LineSource(const LineSource&) = delete;
  LineSource& operator=(const LineSource&) = delete;

  /// Next line without its "\n" / "\r\n". False at the end of the file. Throws fl::InputError
  /// when the gzip stream is corrupt or truncated.
  bool getline(std::string& line);
  /// Number of the line last returned by getline (1-based); 0 before the first.
  [[nodiscard]] long line_no() const { return line_no_; }
  [[nodiscard]] const std::string& file() const { return file_; }
  /// An upper bound on the bytes of text still to come: the rest of a plain file; for gzip the
  /// rest of the compressed file times deflate's largest expansion (1032). For refusing a count
  /// that the file cannot hold before allocating for it.
  [[nodiscard]] std::uint64_t remaining_bound() const;

 private:
  void* gz_ = nullptr;  // gzFile
  std::string file_;
  std::uint64_t file_size_ = 0;
  long line_no_ = 0;
  std::vector<char> buf_;
};

/// Split on blanks (space, tab); empty tokens are dropped.
void split_blanks(std::string_view line, std::vector<std::string_view>& out);
std::string_view trim(std::string_view s);
std::string lower(std::string_view s);
bool is_blank(std::string_view s);
/// Shorten a text for an error message.
std::string excerpt(std::string_view s, std::size_t max = 60);

/// Parse a finite double. Throws fl::InputError(file, line, field, "...", text) for text that is
/// not a number or for NaN/inf.
double parse_double(std::string_view text, const std::string& file, long line, const std::string& field);
/// Parse a decimal integer (an integral value written as "3.0" is accepted too).
std::int64_t parse_int(std::string_view text, const std::string& file, long line, const std::string& field);
/// Non-throwing variants: false if the text is not a (finite / integer) number.
bool try_parse_double(std::string_view text, double& out);
bool try_parse_int(std::string_view text, std::int64_t& out);

/// Shortest text that reads back to exactly `v`.
void append_number(std::string& out, double v);
void append_number(std::string& out, std::int64_t v);

}  // namespace fl::io::detail
