// flowlayer — the HDF5 run file (schema in doc/runfile.md).
//
//   /                     attrs: format="flowlayer-run", version=1, software
//   /provenance           group; attrs: the build, command, threads, kernel, dt, host, date
//                         (io::Provenance; resume_1, resume_2, ... groups for resumed runs)
//   /setup                group; attrs: kind, drum_radius, drum_center_x, drum_center_z,
//                         ledge_axis, ledge_position, ledge_sign, gravity; dataset "setup_toml" (string)
//   /frames/NNNNNN        one group per frame (zero-padded index), attrs: time, step
//       id [N] int64, position [N,3] f64, velocity [N,3] f64, angular_velocity [N,3] f64,
//       diameter [N] f64, mass [N] f64, material [N] int32
//       (angular_velocity and material only when the frame has them); optional force [N,3] f64,
//       contacts [N] int32 and walls/ (vertices [V,3] f64, triangles [T,3] int32, wall [T] int32)
//   every dataset has a string attribute "units" (SI: "m", "m/s", "rad/s", "kg"; "1" none)
//   FILE.xdmf             XDMF sidecar (temporal collection) so ParaView opens the run.
// While the run is unfinished its frames are files of their own (FILE.partial + FILE.partial.d/,
// detail/partial_run.hpp): kill -9 at any point loses no frame that append() returned from.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/io/provenance.hpp"
#include "analysis/io/reader.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace fl::io {

struct RunFileOptions {
  /// deflate level 0..9 (0: contiguous, uncompressed datasets). Chunked + shuffle + deflate is
  /// read by h5py, HDF5 tools and ParaView's XDMF readers with the standard HDF5 build.
  int compression = 4;
  /// The identity of the run that writes the file (empty: none). While the run is in progress it
  /// is stored in PATH.partial as the root attribute `partial_id` (close() removes it, so complete
  /// runs of the same setup stay comparable with h5diff); resume() with an identity refuses a
  /// partial file of another run before it changes anything.
  std::string run_id;
  /// resume() only: when set, the setup stored in the file must be this text.
  std::optional<std::string> expect_setup_text;
  /// The execution that writes: a new file stores it as /provenance, resume() adds it as
  /// /provenance/resume_N (nothing when unset).
  std::optional<Provenance> provenance;
};

/// Writes a run file without ever leaving a corrupt file in place of a good one, whatever
/// interrupts it (an exception, kill -9, a full disk): the run's setup goes to the header
/// "PATH.partial", each frame to its own file in "PATH.partial.d/" (built in memory, written,
/// synced, renamed), and close() copies the frames into the complete file, renames it onto PATH
/// and removes the partial files. If the writer is destroyed without close(), PATH is untouched
/// and the partial files are kept for inspection (open_frames("PATH.partial")) or resume(). The
/// XDMF sidecar "PATH.xdmf" is written by close(), atomically too.
class RunFileWriter {
 public:
  RunFileWriter(const std::filesystem::path& path, const analysis::SetupMeta& setup);
  RunFileWriter(const std::filesystem::path& path, const analysis::SetupMeta& setup, const RunFileOptions& options);
  ~RunFileWriter();
  RunFileWriter(const RunFileWriter&) = delete;
  RunFileWriter& operator=(const RunFileWriter&) = delete;
  RunFileWriter(RunFileWriter&&) noexcept;
  RunFileWriter& operator=(RunFileWriter&&) noexcept;

  /// Reopen a run to continue it after a checkpoint: keeps the first `keep_frames` frames
  /// (-1: all that are readable; a damaged last frame is dropped), deletes the later ones and
  /// any file half written, and appends after them. `path` may be the final path or
  /// "PATH.partial": the partial files are used when they exist (an interrupted run; a single
  /// PATH.partial of earlier versions is split into frame files, a damaged last frame dropped),
  /// else PATH's frames are copied into them (PATH itself stays untouched until close()). The
  /// setup stored in the file is kept. Throws fl::InputError if the file is not a readable run
  /// file, has fewer than keep_frames frames, or a kept frame is incomplete; with options.run_id, if
  /// the partial file is not that run's (its `partial_id` differs or is missing; both named), and
  /// with options.expect_setup_text, if its stored setup differs — in both cases before any
  /// frame is deleted.
  static RunFileWriter resume(const std::filesystem::path& path, long keep_frames, const RunFileOptions& options = {});

  /// Append one frame (validated first: fl::InputError; an empty frame: std::invalid_argument).
  /// The frame's file is synced and in place when append() returns; a failed write (a full
  /// disk) leaves nothing of it and throws std::runtime_error naming the file.
  void append(const analysis::Frame& frame);
  [[nodiscard]] long frames_written() const;
  /// The final path (without ".partial").
  [[nodiscard]] const std::filesystem::path& path() const;
  /// Copy the frames into the complete file (written in PATH.partial.d, synced), rename it onto
  /// PATH, write the XDMF sidecar likewise, call `on_complete` (the driver removes the run's
  /// checkpoint there), then remove the partial files. Idempotent. On failure PATH and the partial
  /// files are as they were before (std::runtime_error naming the file).
  void close(const std::function<void()>& on_complete = {});

 private:
  struct Impl;
  explicit RunFileWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Remove the files of an unfinished run of PATH (PATH.partial, PATH.partial.d/), if any.
void remove_partial_files(const std::filesystem::path& path);

/// Streamed reader of a run file (one frame in memory; frame_count() known). Prefer open_frames().
std::unique_ptr<FrameReader> open_run_file(const std::filesystem::path& path, const ReadOptions& options = {});

/// The XDMF sidecar path of a run file: PATH + ".xdmf".
std::filesystem::path xdmf_sidecar_path(const std::filesystem::path& run_file);

}  // namespace fl::io
