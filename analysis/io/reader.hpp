// flowlayer — streamed snapshot readers: one frame in memory at a time.
// Formats, column names, time and mass rules and error reporting: doc/input-formats.md.
#pragma once

#include "analysis/frame.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace fl::io {

enum class Format { Auto, RunFile, LiggghtsDump, EdemCsv };

/// Parse "auto", "run"/"hdf5"/"h5", "liggghts"/"lammps"/"dump", "edem"/"csv" (case-insensitive).
/// Throws fl::InputError (field "format") for anything else.
Format parse_format(const std::string& name);
/// "auto", "run", "liggghts", "edem".
std::string to_string(Format f);

/// Detect the format from the file's content: the HDF5 signature, gzip (looks inside),
/// "ITEM: TIMESTEP" (also "ITEM: UNITS"/"ITEM: TIME" first), otherwise a delimited header row
/// naming position columns. Throws fl::InputError if the file cannot be read or is none of these.
Format detect_format(const std::filesystem::path& path);

/// How to read other codes' snapshots. Every field has a default that suits our own run files.
struct ReadOptions {
  Format format = Format::Auto;
  /// [kg/m^3] particle density, used for mass = density * pi d^3 / 6 when the file has no mass
  /// column. Without it, a file lacking mass is an InputError naming the missing column.
  std::optional<double> density;
  /// [s] integration time step of a LIGGGHTS/LAMMPS run: Frame::time = TIMESTEP * timestep.
  /// Without it, an "ITEM: TIME" value is used if the dump has one, else time = TIMESTEP (the
  /// step number). Frame::step is always the TIMESTEP value. Ignored for run files and CSV.
  std::optional<double> timestep;
  /// [m per file unit] factor applied to lengths (positions, radius/diameter) and velocities
  /// (and nothing else) in dumps and in CSV columns whose header gives no unit. E.g. 1e-3 for mm.
  double length_scale = 1.0;
  /// Setup metadata attached to every frame. For run files the file's /setup is used unless
  /// this is given; for dumps and CSV the default SetupMeta is used unless this is given.
  std::optional<analysis::SetupMeta> setup;
  /// Frames with zero particles in dumps and CSV (e.g. a dump written before insertion) are
  /// skipped when true, an InputError when false. A file with no particle at all is always an
  /// InputError. Run files never hold empty frames (the writer refuses them).
  bool skip_empty_frames = true;
};

class FrameReader {
 public:
  virtual ~FrameReader() = default;
  /// Read the next frame into `out`. Returns false at the clean end of the data.
  /// Throws fl::InputError (file, line, field, value) on malformed or truncated data.
  /// Every frame returned has passed Frame::validate.
  virtual bool next(analysis::Frame& out) = 0;
  [[nodiscard]] virtual const std::filesystem::path& path() const = 0;
  /// Number of frames if known without reading them all (run files), else -1.
  [[nodiscard]] virtual long frame_count() const { return -1; }
};

/// Open a snapshot file. Throws fl::InputError if it cannot be opened or the format is unknown.
std::unique_ptr<FrameReader> open_frames(const std::filesystem::path& path, Format format = Format::Auto);
/// Open a snapshot file with options (format, density, time step, length scale, setup).
std::unique_ptr<FrameReader> open_frames(const std::filesystem::path& path, const ReadOptions& options);

}  // namespace fl::io
