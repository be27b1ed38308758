// flowlayer — internal helpers of the EDEM CSV reader (and format detection): header names,
// units, field splitting. Not a public API. The accepted names are listed in doc/input-formats.md.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace fl::io::detail {

enum class Slot : int {
  Time = 0,
  Id,
  PosX,
  PosY,
  PosZ,
  VelX,
  VelY,
  VelZ,
  AngX,
  AngY,
  AngZ,
  Diameter,
  Radius,
  Mass,
  Type,
  None
};
inline constexpr std::size_t kSlotCount = static_cast<std::size_t>(Slot::None);

struct CsvColumn {
  std::string name;  ///< as written, trimmed, without quotes (used in error messages)
  std::string unit;  ///< text inside [..] or (..), trimmed; empty if none
  Slot slot = Slot::None;
};

/// Split one CSV line on `delim`, honouring double quotes (views into `line`, quotes kept).
void split_csv(std::string_view line, char delim, std::vector<std::string_view>& out);
/// Detect the delimiter (';', tab or ','), split and classify the columns. True if the row looks
/// like a particle header (it names a position-x column).
bool parse_csv_header(std::string_view line, std::vector<CsvColumn>& cols, char& delim);
/// Classify one header name ("Position X [mm]" -> PosX, unit "mm").
CsvColumn classify_column(std::string_view raw);
/// SI factor for the column's unit; false if the unit is not recognised for its quantity.
bool unit_factor(const CsvColumn& c, double& factor);
bool is_length_like(Slot s);
const char* quantity_name(Slot s);
const char* accepted_names(Slot s);
/// The text of a numeric field: trimmed, quotes removed, and with ';' as delimiter a decimal comma
/// turned into a point. May return a view into `buf`.
std::string_view csv_number_text(std::string_view field, char delim, std::string& buf);

}  // namespace fl::io::detail
