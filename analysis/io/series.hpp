// flowlayer — a series: several snapshot files, or a directory of them, read as one run whose
// frames come in time order (another code's run dumped one file per step or per time range).
// Rules: doc/input-formats.md ("Series").
#pragma once

#include "analysis/io/reader.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace fl::io {

/// The files of a series from command-line arguments: a file as given, a directory as its
/// regular files sorted by name (hidden files and our run files' companions *.xdmf, *.partial,
/// *.ckpt left out). Throws fl::InputError for a path that does not exist or an empty directory.
std::vector<std::filesystem::path> series_files(const std::vector<std::string>& args);

/// Frames of several files as one series in time order. The files are ordered by the time of
/// their first frame (each file's first frame is read once to learn it; the earliest file's
/// reader and first frame are kept, so that file is not read twice); the frames of a file
/// keep the file's order, and every frame after a change of file must be later than the frame
/// before it. Equal first times, or a file whose frames reach into the next file's, are an
/// fl::InputError naming both files and the times; so is a series mixing times in seconds
/// with step numbers (Frame::time_in_steps).
class SeriesReader : public FrameReader {
 public:
  SeriesReader(std::vector<std::filesystem::path> files, const ReadOptions& options);
  bool next(analysis::Frame& out) override;
  /// The file of the frame last returned (the first file before any).
  [[nodiscard]] const std::filesystem::path& path() const override;
  /// The format of the file of the frame last returned.
  [[nodiscard]] Format format() const;
  /// The sum of the files' frame counts when every reader knows its own, else -1.
  [[nodiscard]] long frame_count() const override { return count_; }
  /// The files in time order.
  [[nodiscard]] const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  void open(std::size_t k);
  /// The first frame of a file after the last frame of the file before it, in the same unit.
  void check_join(const analysis::Frame& f) const;
  std::vector<std::filesystem::path> files_;
  std::vector<Format> formats_;
  ReadOptions options_;
  std::unique_ptr<FrameReader> reader_;
  std::unique_ptr<FrameReader> held_reader_;  // while constructing: the earliest file's reader
  analysis::Frame held_frame_;                // that file's first frame, returned by the first next()
  bool have_held_ = false;
  std::size_t current_ = 0;
  long count_ = 0;
  bool any_ = false;        // a frame was returned
  double last_time_ = 0.0;  // of the frame last returned
  bool last_in_steps_ = false;
};

/// series_files(args) opened as one SeriesReader.
std::unique_ptr<SeriesReader> open_series(const std::vector<std::string>& args, const ReadOptions& options);

/// The repetitions of a verb's inputs, one rule for `kpi drum`, `kpi ledge|incline` and
/// `diagnose --frames`: each of our run files among `files` is one repetition (unless `format`
/// names another format), the other files and directories together one series (one
/// repetition), then each of `groups` (the --repetition options) as one series. Throws
/// fl::InputError (field "FILE") when there are none.
std::vector<std::vector<std::string>> group_repetitions(const std::vector<std::string>& files,
                                                        const std::vector<std::vector<std::string>>& groups,
                                                        Format format);

/// A series' name in results and errors: the one argument, or "FIRST .. LAST (N files)" in time
/// order.
std::string series_name(const std::vector<std::string>& args, const SeriesReader& reader);

}  // namespace fl::io
