// flowlayer — LIGGGHTS/LAMMPS "dump custom" text files (plain or gzip): reader and writer.
// Columns and rules: doc/input-formats.md.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/io/reader.hpp"

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace fl::io {

/// Streamed reader of a dump (plain or gzip). Prefer open_frames(); this skips detection.
std::unique_ptr<FrameReader> open_liggghts_dump(const std::filesystem::path& path, const ReadOptions& options = {});

struct DumpWriteOptions {
  /// Box bounds xlo xhi ylo yhi zlo zhi [m]; default: the particles' bounding box grown by
  /// one largest diameter on every side.
  std::optional<std::array<double, 6>> box;
  /// The boundary flags written after "ITEM: BOX BOUNDS".
  std::string boundary = "ff ff ff";
  /// LIGGGHTS atom type = Frame::material + type_offset (types must be >= 1). The reader maps
  /// type -> material unchanged, so the default 0 round-trips. An empty Frame::material writes
  /// type 1 for every atom.
  int type_offset = 0;
};

/// Write one frame as "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius mass"
/// with 17 significant digits (lossless). gzip-compressed when the path ends in ".gz".
/// Written to PATH.partial and renamed onto PATH, so an existing PATH is never left half
/// written. Angular velocities are written as 0 when the frame has none; TIMESTEP is
/// Frame::step (0 when unknown). Throws std::invalid_argument for an empty or invalid frame
/// or an atom type < 1, std::runtime_error if the file cannot be written.
void write_liggghts_dump(const std::filesystem::path& path, const analysis::Frame& frame,
                         const DumpWriteOptions& options = {});

}  // namespace fl::io
