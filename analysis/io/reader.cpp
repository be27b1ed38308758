#include "analysis/io/reader.hpp"

#include "analysis/io/detail/csv.hpp"
#include "analysis/io/detail/text.hpp"
#include "analysis/io/edem.hpp"
#include "analysis/io/error.hpp"
#include "analysis/io/liggghts.hpp"
#include "analysis/io/runfile.hpp"

#include <array>
#include <fstream>
#include <system_error>

namespace fl::io {
namespace fs = std::filesystem;

Format parse_format(const std::string& name) {
  const std::string n = detail::lower(detail::trim(name));
  if (n == "auto") return Format::Auto;
  if (n == "run" || n == "hdf5" || n == "h5" || n == "runfile") return Format::RunFile;
  if (n == "liggghts" || n == "lammps" || n == "dump") return Format::LiggghtsDump;
  if (n == "edem" || n == "csv") return Format::EdemCsv;
  throw InputError("", 0, "format", "unknown format; expected auto, run (hdf5), liggghts (lammps, dump) or edem (csv)",
                   name);
}

std::string to_string(Format f) {
  switch (f) {
    case Format::Auto:
      return "auto";
    case Format::RunFile:
      return "run";
    case Format::LiggghtsDump:
      return "liggghts";
    case Format::EdemCsv:
      return "edem";
  }
  return "unknown";
}

Format detect_format(const fs::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(file, 0, "", "file does not exist");
  if (fs::is_directory(path, ec)) throw InputError(file, 0, "", "is a directory, not a file");
  std::array<char, 8> magic{};
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(file, 0, "", "cannot open file for reading");
    in.read(magic.data(), magic.size());
    const std::streamsize got = in.gcount();
    if (got == 0) throw InputError(file, 0, "", "file is empty");
    static constexpr char kHdf5[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
    if (got == 8 && std::equal(magic.begin(), magic.end(), kHdf5)) return Format::RunFile;
  }
  // Text, plain or gzip (LineSource reads both).
  detail::LineSource src(path);
  std::string line;
  std::vector<detail::CsvColumn> cols;
  char delim = ',';
  bool first = true;
  while (src.getline(line) && src.line_no() <= 50) {
    const std::string_view t = detail::trim(line);
    if (t.empty()) continue;
    if (first && t.substr(0, 5) == "ITEM:") return Format::LiggghtsDump;
    first = false;
    if (detail::parse_csv_header(t, cols, delim)) return Format::EdemCsv;
  }
  throw InputError(file, 0, "",
                   "cannot detect the format: not an HDF5 run file, no 'ITEM: TIMESTEP' dump header and no CSV header "
                   "naming position columns; pass the format explicitly");
}

std::unique_ptr<FrameReader> open_frames(const fs::path& path, Format format) {
  ReadOptions o;
  o.format = format;
  return open_frames(path, o);
}

std::unique_ptr<FrameReader> open_frames(const fs::path& path, const ReadOptions& options) {
  const Format f = options.format == Format::Auto ? detect_format(path) : options.format;
  switch (f) {
    case Format::RunFile:
      return open_run_file(path, options);
    case Format::LiggghtsDump:
      return open_liggghts_dump(path, options);
    case Format::EdemCsv:
      return open_edem_csv(path, options);
    case Format::Auto:
      break;
  }
  throw InputError(path.string(), 0, "format", "unknown format");
}

}  // namespace fl::io
