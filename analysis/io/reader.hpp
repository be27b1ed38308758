// flowlayer — streamed snapshot readers: one frame in memory at a time.
#pragma once

#include "analysis/frame.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace fl::io {

enum class Format { Auto, RunFile, LiggghtsDump, EdemCsv };

/// Parse "auto", "run"/"hdf5", "liggghts"/"lammps"/"dump", "edem"/"csv". Throws fl::InputError.
Format parse_format(const std::string& name);
std::string to_string(Format f);

/// Detect the format from the file's content (HDF5 signature, "ITEM: TIMESTEP", CSV header).
Format detect_format(const std::filesystem::path& path);

class FrameReader {
 public:
  virtual ~FrameReader() = default;
  /// Read the next frame into `out`. Returns false at the clean end of the data.
  /// Throws fl::InputError (file, line, field, value) on malformed or truncated data.
  virtual bool next(analysis::Frame& out) = 0;
  [[nodiscard]] virtual const std::filesystem::path& path() const = 0;
  /// Number of frames if known without reading them all (run files), else -1.
  [[nodiscard]] virtual long frame_count() const { return -1; }
};

/// Open a snapshot file. Throws fl::InputError if it cannot be opened or the format is unknown.
std::unique_ptr<FrameReader> open_frames(const std::filesystem::path& path, Format format = Format::Auto);

}  // namespace fl::io
