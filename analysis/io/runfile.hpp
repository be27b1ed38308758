// flowlayer — the HDF5 run file (schema in doc/runfile.md).
//
//   /                     attrs: format="flowlayer-run", version=1, software
//   /setup                group; attrs: kind, drum_radius, drum_center_x, drum_center_z,
//                         ledge_axis, ledge_position, ledge_sign, gravity; dataset "setup_toml" (string)
//   /frames/NNNNNN        one group per frame (zero-padded index), attrs: time, step
//       id [N] int64, position [N,3] f64, velocity [N,3] f64, angular_velocity [N,3] f64,
//       diameter [N] f64, mass [N] f64, material [N] int32
//   FILE.xdmf             XDMF sidecar (temporal collection) so ParaView opens the run.
#pragma once

#include "analysis/frame.hpp"

#include <filesystem>
#include <memory>

namespace fl::io {

/// Writes a run file without ever leaving a corrupt file in place of a good one: data goes to
/// "PATH.partial" and is renamed onto PATH by close() (or by finish on destruction after a
/// successful close). If the writer is destroyed without close(), PATH is untouched and the
/// partial file is kept for inspection.
class RunFileWriter {
 public:
  RunFileWriter(const std::filesystem::path& path, const analysis::SetupMeta& setup);
  ~RunFileWriter();
  RunFileWriter(const RunFileWriter&) = delete;
  RunFileWriter& operator=(const RunFileWriter&) = delete;

  void append(const analysis::Frame& frame);
  [[nodiscard]] long frames_written() const;
  /// Flush, write the XDMF sidecar, and atomically move the file into place.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fl::io
