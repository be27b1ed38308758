#include "analysis/io/runfile.hpp"

#include "analysis/io/crash_point.hpp"
#include "analysis/io/detail/durable.hpp"
#include "analysis/io/detail/partial_run.hpp"
#include "analysis/io/detail/run_layout.hpp"
#include "analysis/io/detail/xdmf.hpp"
#include "analysis/io/error.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace fl::io {
namespace fs = std::filesystem;
using detail::frame_name;
using detail::FrameInfo;
using detail::H5Id;

namespace {

// ---------------------------------------------------------------- reader

/// A complete run file (frames in /frames), or an unfinished run's header (frames in their files).
class RunFileReader final : public FrameReader {
 public:
  RunFileReader(const fs::path& path, const ReadOptions& options) : path_(path), file_(path.string()) {
    detail::OpenedRun r = detail::open_run(path);
    file_id_ = std::move(r.file);
    frames_ = std::move(r.frames);
    count_ = r.count;
    if (!r.frame_dir.empty()) {
      partial_ = detail::PartialRun{path, r.frame_dir};
      detail::read_attr_string(file_id_.get(), "", detail::kPartialId, run_id_, file_);
      count_ = detail::count_frame_files(*partial_);
    }
    setup_ = options.setup ? *options.setup : detail::read_setup(file_id_.get(), file_);
  }
  bool next(analysis::Frame& out) override {
    if (next_ >= count_) return false;
    const long index = next_++;
    const std::string file = partial_ ? partial_->frame_file(index).string() : file_;
    if (partial_) {
      detail::read_frame_file(*partial_, index, run_id_, &out);
    } else {
      detail::read_frame(frames_.get(), index, file_, &out);
    }
    out.setup = setup_;
    try {
      out.validate(file);
    } catch (const InputError& e) {
      throw InputError(file, 0, "/frames/" + frame_name(index) + "/" + e.field(), e.message(), e.value());
    }
    return true;
  }
  [[nodiscard]] const fs::path& path() const override { return path_; }
  [[nodiscard]] long frame_count() const override { return count_; }

 private:
  fs::path path_;
  std::string file_;
  H5Id file_id_;
  H5Id frames_;
  std::optional<detail::PartialRun> partial_;
  std::string run_id_;
  long count_ = 0;
  long next_ = 0;
  analysis::SetupMeta setup_;
};

// ---------------------------------------------------------------- writer

/// resume(): the unfinished run must be the run's own (options.run_id) and hold its setup.
void check_identity(const detail::OpenedRun& r, const std::string& file, const RunFileOptions& options) {
  if (!options.run_id.empty()) {
    std::string id;
    const std::string field = std::string("/@") + detail::kPartialId;
    if (!detail::read_attr_string(r.file.get(), "", detail::kPartialId, id, file)) {
      throw InputError(file, 0, field,
                       "is missing: this file was not written by run " + options.run_id + " (the checkpoint's run)");
    }
    if (id != options.run_id) {
      throw InputError(
          file, 0, field,
          "belongs to another run: the file is run " + id + "'s, the checkpoint is run " + options.run_id + "'s", id);
    }
  }
  if (options.expect_setup_text) {
    const analysis::SetupMeta stored = detail::read_setup(r.file.get(), file);
    if (stored.setup_text != *options.expect_setup_text) {
      throw InputError(file, 0, "/setup/setup_toml", "differs from the setup of the run being resumed");
    }
  }
}

}  // namespace

struct RunFileWriter::Impl {
  fs::path path;
  detail::PartialRun partial;
  RunFileOptions options;
  std::string run_id;  // the header's identity (frames carry it too)
  std::vector<FrameInfo> records;
  bool closed = false;
};

RunFileWriter::RunFileWriter(const fs::path& path, const analysis::SetupMeta& setup)
    : RunFileWriter(path, setup, RunFileOptions{}) {}

RunFileWriter::RunFileWriter(const fs::path& path, const analysis::SetupMeta& setup, const RunFileOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (options.compression < 0 || options.compression > 9) {
    throw std::invalid_argument("RunFileOptions::compression must be 0..9, got " + std::to_string(options.compression));
  }
  Impl& m = *impl_;
  m.path = path;
  m.partial = detail::partial_run(path);
  m.options = options;
  m.run_id = options.run_id;
  std::error_code ec;
  fs::remove(detail::with_suffix(xdmf_sidecar_path(path), ".partial"), ec);  // earlier versions' temporary
  detail::start_partial(m.partial, setup, options.run_id, options.provenance);
}

RunFileWriter::RunFileWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

RunFileWriter::~RunFileWriter() = default;

RunFileWriter::RunFileWriter(RunFileWriter&&) noexcept = default;
RunFileWriter& RunFileWriter::operator=(RunFileWriter&&) noexcept = default;

long RunFileWriter::frames_written() const { return static_cast<long>(impl_->records.size()); }
const fs::path& RunFileWriter::path() const { return impl_->path; }

void RunFileWriter::append(const analysis::Frame& frame) {
  Impl& m = *impl_;
  if (m.closed) throw std::logic_error(m.path.string() + ": append() after close()");
  if (frame.size() == 0) {
    throw std::invalid_argument(m.path.string() + ": frame at time " + std::to_string(frame.time) +
                                " has no particles; run files hold no empty frames");
  }
  frame.validate(m.path.string());
  const long index = static_cast<long>(m.records.size());
  m.records.push_back(detail::write_frame_file(m.partial, index, frame, m.options.compression, m.run_id));
}

void RunFileWriter::close(const std::function<void()>& on_complete) {
  Impl& m = *impl_;
  if (m.closed) return;
  detail::write_file_durably(
      m.path, m.partial.dir / "complete.h5",
      detail::merge_frame_files(m.partial, static_cast<long>(m.records.size()), m.path.string()));
  const std::string x = detail::xdmf_text(m.path.filename().string(), m.records);
  detail::write_file_durably(xdmf_sidecar_path(m.path), m.partial.dir / "xdmf.partial",
                             std::vector<unsigned char>(x.begin(), x.end()));
  if (on_complete) on_complete();
  detail::remove_partial(m.partial);
  m.closed = true;
}

RunFileWriter RunFileWriter::resume(const fs::path& path, long keep_frames, const RunFileOptions& options) {
  auto m = std::make_unique<Impl>();
  fs::path final_path = path;
  if (final_path.extension() == ".partial") final_path.replace_extension();
  m->path = final_path;
  m->partial = detail::partial_run(final_path);
  m->options = options;
  const detail::PartialRun& p = m->partial;
  const std::string file = p.header.string();
  std::error_code ec;
  if (!fs::exists(p.header, ec)) {
    if (!options.run_id.empty()) {
      throw InputError(file, 0, std::string("/@") + detail::kPartialId,
                       "does not exist: the frames of run " + options.run_id +
                           " are gone (a complete run file carries no run identity to resume)");
    }
    if (!fs::exists(final_path, ec)) {
      throw InputError(final_path.string(), 0, "", "no run file to resume (neither it nor its .partial exists)");
    }
    detail::split_run_file(final_path, p);
  }
  bool single_file = false;
  {
    const detail::OpenedRun r = detail::open_run(p.header);
    check_identity(r, file, options);
    detail::read_attr_string(r.file.get(), "", detail::kPartialId, m->run_id, file);
    single_file = r.frame_dir.empty();
  }
  // An unfinished run of an earlier version holds its frames in the file itself: split it.
  if (single_file) detail::split_run_file(p.header, p);
  std::error_code ignore;
  fs::remove(detail::with_suffix(xdmf_sidecar_path(final_path), ".partial"), ignore);
  m->records = detail::keep_frame_files(p, keep_frames, m->run_id);
  if (options.provenance) detail::add_resume_provenance(p, *options.provenance);
  return RunFileWriter(std::move(m));
}

std::unique_ptr<FrameReader> open_run_file(const fs::path& path, const ReadOptions& options) {
  return std::make_unique<RunFileReader>(path, options);
}

void remove_partial_files(const fs::path& path) { detail::remove_partial(detail::partial_run(path)); }

fs::path xdmf_sidecar_path(const fs::path& run_file) { return detail::with_suffix(run_file, ".xdmf"); }

}  // namespace fl::io
