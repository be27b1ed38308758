// flowlayer — the HDF5 layout of run files (doc/runfile.md): writing and reading their parts
// (root attributes, /setup, one frame group), shared by the complete run file and the files of
// an unfinished run (detail/partial_run.hpp). Not a public API.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/io/detail/hdf5.hpp"
#include "analysis/io/detail/xdmf.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace fl::io::detail {

inline constexpr const char* kRunFormat = "flowlayer-run";
inline constexpr const char* kFrameFormat = "flowlayer-frame";
inline constexpr const char* kPartialId = "partial_id";
inline constexpr const char* kFrameFiles = "frame_files";
inline constexpr int kRunVersion = 1;

/// What the XDMF sidecar and resume need to know of a written frame.
using FrameInfo = FrameRecord;

/// "000123": the name of frame `i`'s group (7 digits from 1000000 on).
std::string frame_name(long i);
std::filesystem::path with_suffix(const std::filesystem::path& p, const char* suffix);
[[noreturn]] void write_fail(const std::string& file, const std::string& what);

void write_attr(hid_t loc, const std::string& where, const char* name, double v, const std::string& file);
void write_attr(hid_t loc, const std::string& where, const char* name, std::int64_t v, const std::string& file);
void write_attr(hid_t loc, const std::string& where, const char* name, int v, const std::string& file);
void write_attr(hid_t loc, const std::string& where, const char* name, const std::string& v, const std::string& file);
/// The root attributes format, version and software of a run file.
void write_run_attrs(hid_t file_id, const std::string& file);
/// The group /setup with its attributes and setup_toml.
void write_setup(hid_t file_id, const analysis::SetupMeta& setup, const std::string& file);
/// The group frames/NAME of frame `index` (attributes time and step, the per-particle datasets,
/// the optional force, contacts and walls/, each dataset with its `units` attribute; chunked,
/// shuffled and deflated at `level`, 0: contiguous). std::invalid_argument for a wall mesh whose
/// triangles name missing vertices.
FrameInfo write_frame_group(hid_t frames, long index, const analysis::Frame& frame, int level, const std::string& file);

/// A string attribute of `loc`; false when absent. fl::InputError when it is not one string.
bool read_attr_string(hid_t loc, const std::string& where, const char* name, std::string& out, const std::string& file);
/// Check frame `index` of the group `frames` and, when `out` is given, read it (time_in_steps
/// false: run files hold times in seconds). fl::InputError
/// naming `file` and the frame's path for anything missing, misshapen or unreadable.
FrameInfo read_frame(hid_t frames, long index, const std::string& file, analysis::Frame* out);
analysis::SetupMeta read_setup(hid_t file_id, const std::string& file);

struct OpenedRun {
  H5Id file;
  H5Id frames;  ///< /frames of a complete file (invalid for an unfinished run's header)
  long count = 0;
  /// An unfinished run's header: the directory of its frame files (root attribute frame_files).
  std::filesystem::path frame_dir;
};
/// Open a run file (read-only: run files are never changed in place): an HDF5 file whose @format is "flowlayer-run" of
/// a version this build reads; /frames opened and its frames counted, or for an unfinished run's header (root attribute
/// frame_files) only frame_dir set (its frames: detail/partial_run.hpp). fl::InputError naming the file otherwise.
OpenedRun open_run(const std::filesystem::path& path);

}  // namespace fl::io::detail
