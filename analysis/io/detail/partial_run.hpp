// flowlayer — the files of an unfinished run, each written whole and renamed into place, so that
// kill -9 at any point leaves every frame that was reported written readable (doc/runfile.md,
// "Crash safety"). For the complete file FINAL:
//
//   FINAL.partial      the header: the root attributes of a run file plus
//                      partial_id (the run's identity) and frame_files (the directory's name),
//                      /setup and /provenance; no /frames. Written at start, and again (whole,
//                      renamed over the old one) by each resume that adds /provenance/resume_N
//   FINAL.partial.d/   NNNNNN.h5, one file per frame: root format "flowlayer-frame", version,
//                      partial_id, and the group /frames/NNNNNN exactly as the complete file has it
//
// At completion the frames are copied (H5Ocopy, the stored chunks as they are) into the complete
// file, built in memory, written in the directory, synced and renamed onto FINAL. HDF5 itself
// writes nothing to disk: every file is an in-memory image written with POSIX calls, so a full
// disk is an ordinary error (HDF5 1.10 crashes on write errors inside H5Ocopy and at exit after
// a failed flush). Not a public API.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/io/detail/run_layout.hpp"
#include "analysis/io/provenance.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fl::io::detail {

struct PartialRun {
  std::filesystem::path header;  ///< FINAL.partial
  std::filesystem::path dir;     ///< FINAL.partial.d
  [[nodiscard]] std::filesystem::path frame_file(long index) const;
};

/// The unfinished-run files of the complete file `final_path`.
PartialRun partial_run(const std::filesystem::path& final_path);

/// A new unfinished run: the old header and directory removed, the directory made, the header
/// (setup, identity `run_id` when not empty, /provenance when given) written. std::runtime_error
/// naming the file.
void start_partial(const PartialRun& p, const analysis::SetupMeta& setup, const std::string& run_id,
                   const std::optional<Provenance>& provenance);

/// A resume's execution: the header rewritten (in memory, written, synced, renamed) with
/// /provenance/resume_N added, so the entry survives a later kill -9. std::runtime_error.
void add_resume_provenance(const PartialRun& p, const Provenance& provenance);

/// Frame `index` written as its own file (built in memory, written, synced, renamed).
FrameInfo write_frame_file(const PartialRun& p, long index, const analysis::Frame& frame, int level,
                           const std::string& run_id);

/// Frame `index` from its file, checked as read_frame() checks a frame group, and read when `out`
/// is given; with `run_id`, a file of another run is refused. fl::InputError naming the file.
FrameInfo read_frame_file(const PartialRun& p, long index, const std::string& run_id, analysis::Frame* out);

/// How many frame files 0, 1, 2, ... lie in the directory without a gap.
long count_frame_files(const PartialRun& p);

/// Resume: frames 0 .. keep-1 checked (keep < 0: every frame up to the first missing or unreadable
/// one, which is dropped), and everything else in the directory removed: later frames, files
/// half written, an unfinished complete file. fl::InputError naming the file when a frame to keep
/// is missing, unreadable or another run's, before anything is removed.
std::vector<FrameInfo> keep_frame_files(const PartialRun& p, long keep, const std::string& run_id);

/// The frames of the run file `source` (complete, or an unfinished run's single file written by
/// earlier versions) as an unfinished run's files, its identity and /provenance kept. Copying stops before the
/// first frame that cannot be copied (a half-written last frame is dropped).
void split_run_file(const std::filesystem::path& source, const PartialRun& p);

/// The bytes of the complete run file of frames 0 .. count-1 with the header's /setup and
/// /provenance, built in memory (HDF5 writes
/// nothing to disk, so a full disk cannot fail inside HDF5): write them with
/// write_file_durably(). `name` names the file in messages. std::runtime_error.
std::vector<unsigned char> merge_frame_files(const PartialRun& p, long count, const std::string& name);

/// Remove the header, then the directory.
void remove_partial(const PartialRun& p);

}  // namespace fl::io::detail
