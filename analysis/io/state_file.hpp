// flowlayer — state files: a flat HDF5 file of named scalars, strings and numeric arrays,
// used for checkpoints and reusable particle beds (tools/checkpoint.*). Everything sits at
// the file's root: scalars as attributes, strings and arrays as datasets ([n] or [n, cols]).
// The file is built in memory, written to "PATH.partial", synced and renamed onto PATH, so an
// existing state file is never replaced by a partial one, even by kill -9 or a full disk. Reading checks the root
// attribute `format` and names the file and field of every problem (fl::InputError). An optional /provenance group
// holds the execution that wrote the file (io::Provenance).
#pragma once

#include "analysis/io/provenance.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fl::io {

struct StateFile {
  struct F64Array {
    std::vector<double> data;  ///< row-major
    std::size_t cols = 1;
  };
  struct I64Array {
    std::vector<std::int64_t> data;  ///< row-major
    std::size_t cols = 1;
  };
  std::string format;  ///< root @format, checked on reading
  std::int64_t version = 1;
  std::map<std::string, double> f64;
  std::map<std::string, std::int64_t> i64;
  std::map<std::string, std::string> text;
  std::map<std::string, F64Array> f64_arrays;
  std::map<std::string, I64Array> i64_arrays;
  std::optional<Provenance> provenance;  ///< the /provenance group (nullopt: none)
  std::string path;                      ///< set by read_state_file, for error messages

  // Checked access: a missing entry, or an array of the wrong width or length, throws
  // fl::InputError naming the file and field. rows = 0 accepts any length.
  [[nodiscard]] double get_f64(const std::string& name) const;
  [[nodiscard]] std::int64_t get_i64(const std::string& name) const;
  [[nodiscard]] const std::string& get_text(const std::string& name) const;
  [[nodiscard]] const std::vector<double>& get_f64_array(const std::string& name, std::size_t cols,
                                                         std::size_t rows = 0) const;
  [[nodiscard]] const std::vector<std::int64_t>& get_i64_array(const std::string& name, std::size_t cols,
                                                               std::size_t rows = 0) const;
  [[nodiscard]] bool has(const std::string& name) const;
};

/// Write atomically and durably: the file is built in memory, written to PATH.partial, synced and
/// renamed onto PATH. Throws std::runtime_error naming the file (a full disk, say); PATH is then
/// the old file and PATH.partial is gone.
void write_state_file(const std::filesystem::path& path, const StateFile& s);
/// Read a whole state file; its @format must equal `format`. Throws fl::InputError.
StateFile read_state_file(const std::filesystem::path& path, const std::string& format);

}  // namespace fl::io
