// flowlayer — a small CSV table reader for the files our own verbs write (layer, quiver, kpi
// profiles) and the PSD table: a header row, '#' comment lines, comma-separated fields, double
// quotes around fields holding commas. Every error names the file, line and column.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fl::kpi {

struct CsvTable {
  std::string path;
  std::vector<std::string> comments;  ///< text of '#' lines, without the '#'
  std::vector<std::string> header;
  long header_line = 0;  ///< line number of the header row (1-based)
  std::vector<std::vector<std::string>> rows;
  std::vector<long> row_line;  ///< line number of each row in the file (1-based)

  /// Index of a header column; fl::InputError naming the file and the missing column otherwise.
  [[nodiscard]] std::size_t column(const std::string& name) const;
  [[nodiscard]] std::optional<std::size_t> find_column(const std::string& name) const;
  /// The field as a finite number; fl::InputError (file, line, column, value) when it is not.
  [[nodiscard]] double number(std::size_t row, std::size_t col) const;
  /// Empty field -> nullopt; otherwise as number().
  [[nodiscard]] std::optional<double> optional_number(std::size_t row, std::size_t col) const;
};

/// Read a whole CSV file. Throws fl::InputError for an unreadable or empty file, a row with a
/// different number of fields than the header, or an unterminated quote.
CsvTable read_csv_table(const std::filesystem::path& path);

/// Parse a finite number (surrounding blanks allowed); fl::InputError(file, line, field, ...) otherwise.
double parse_csv_number(const std::string& text, const std::string& file, long line, const std::string& field);

}  // namespace fl::kpi
