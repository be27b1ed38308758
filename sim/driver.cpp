#include "sim/driver.hpp"

#include "analysis/io/crash_point.hpp"
#include "analysis/io/error.hpp"
#include "analysis/io/runfile.hpp"
#include "sim/progress.hpp"
#include "sim/provenance.hpp"
#include "sim/snapshot.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <exception>
#include <stdexcept>

namespace fl::sim {

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int sig) { g_signal = sig; }

/// SIGINT (Ctrl-C), SIGTERM (what a batch scheduler sends at its time limit) and SIGHUP (a
/// closed terminal) end the run with a checkpoint; the old handlers come back on destruction.
class StopSignals {
 public:
  StopSignals() {
    g_signal = 0;
    for (std::size_t k = 0; k < kSignals.size(); ++k) old_[k] = std::signal(kSignals[k], on_stop_signal);
  }
  ~StopSignals() {
    for (std::size_t k = 0; k < kSignals.size(); ++k) std::signal(kSignals[k], old_[k]);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  StopSignals(StopSignals&&) = delete;
  StopSignals& operator=(StopSignals&&) = delete;

 private:
  static constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
  std::array<void (*)(int), 3> old_{};
};

/// A new run must not take over the frames of an unfinished one that OUT.ckpt still refers to:
/// refused unless --overwrite, which deletes that checkpoint before the run writes anything (so a
/// new run that dies before its own first checkpoint leaves no checkpoint pointing at its frames).
void claim_out(const DriverOptions& o) {
  if (fs::is_directory(o.out)) throw InputError(o.out.string(), 0, "--out", "is a directory, not a run file name");
  const fs::path ckpt = checkpoint_path(o.out);
  if (!fs::exists(ckpt)) return;
  if (!o.overwrite) {
    std::string what = "holds a checkpoint that";
    try {
      const Checkpoint c = load_checkpoint(ckpt, "checkpoint");
      what = fmt::format("holds the checkpoint of an unfinished run (t = {:.4g} s) that", c.system.time);
    } catch (const std::exception&) {
      // unreadable: still another run's file, named as such
    }
    throw InputError(ckpt.string(), 0, "--out",
                     fmt::format("{} refers to the frames in {}.partial: continue that run with `flowlayer simulate {} "
                                 "--out {} --resume`, or start this one anew with --overwrite (deletes the checkpoint "
                                 "and those frames)",
                                 what, o.out.string(), o.verb, o.out.string()));
  }
  fs::remove(ckpt);
}

/// The loop over one run, fresh or resumed.
class Loop {
 public:
  Loop(SetupRun& run, const DriverOptions& o, std::string run_id)
      : run_(run),
        sys_(run.system()),
        o_(o),
        run_id_(std::move(run_id)),
        provenance_(run_provenance(sys_, o.command)),
        bed_saved_(o.bed_out.empty()) {}

  void open_fresh() {
    claim_out(o_);
    if (o_.out.has_parent_path()) fs::create_directories(o_.out.parent_path());
    io::RunFileOptions identity;
    identity.run_id = run_id_;
    identity.provenance = provenance_;
    remove_checkpoint_temp();
    writer_.emplace(o_.out, o_.meta, identity);
    next_frame_ = o_.first_frame;
    next_checkpoint_ = o_.checkpoint_every > 0.0 ? sys_.time() + o_.checkpoint_every : HUGE_VAL;
    // A run from a bed: its first frame is the bed.
    if (sys_.particles().size() > 0 && due(next_frame_)) write_frame(false);
    // The run is resumable from its first step on: whatever kills it, --resume finds a checkpoint.
    save_checkpoint(checkpoint_path(o_.out), checkpoint("checkpoint"));
  }

  void open_resumed(const Checkpoint& c, bool every_given) {
    io::RunFileOptions bound;
    bound.run_id = run_id_;
    bound.expect_setup_text = c.setup_toml;
    bound.provenance = provenance_;
    remove_checkpoint_temp();
    writer_.emplace(io::RunFileWriter::resume(o_.out, c.frames_written, bound));
    next_frame_ = c.next_frame;
    if (o_.checkpoint_every <= 0.0) {
      next_checkpoint_ = HUGE_VAL;
    } else if (every_given || !(c.checkpoint_every > 0.0)) {
      next_checkpoint_ = sys_.time() + o_.checkpoint_every;
    } else {
      next_checkpoint_ = c.next_checkpoint;
    }
  }

  DriverResult run(double progress_from) {
    const StopSignals signals;
    Progress progress("simulate " + o_.verb, run_.end_time(), "s", o_.show_progress ? stderr : nullptr);
    progress.resume_from(progress_from, sys_.step_count());
    const auto t0 = std::chrono::steady_clock::now();
    DriverResult r;
    r.end = loop(progress, r.particle_steps);
    progress.finish(sys_.time(), sys_.step_count());
    if (r.end == DriverResult::End::Complete) {
      close();
    } else {
      r.signal = g_signal;
      save_checkpoint(checkpoint_path(o_.out), checkpoint("checkpoint"));
      if (callback_error_) std::rethrow_exception(callback_error_);
    }
    r.frames = writer_->frames_written();
    r.provenance = provenance_;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

 private:
  [[nodiscard]] bool due(double t) const { return sys_.time() + 0.5 * sys_.dt() >= t; }
  /// Steps until the loop's own test of an event (`time + dt/2 >= t`) holds, at least 1.
  [[nodiscard]] std::int64_t steps_to(double t) const { return std::max<std::int64_t>(1, sys_.steps_until(t)); }

  DriverResult::End loop(Progress& progress, long long& particle_steps) {
    dem::Factory* factory = run_.factory();
    std::int64_t since_progress = 256;
    const double stop_at = o_.stop_at.value_or(HUGE_VAL);
    while (!run_.finished()) {
      maybe_save_bed();
      if (due(stop_at)) return DriverResult::End::Stopped;
      const bool filling = factory != nullptr && !factory->done();
      if (filling) factory->insert_due(sys_);
      run_.before_steps();
      std::int64_t k = std::min({std::int64_t{256}, steps_to(next_frame_), steps_to(next_checkpoint_),
                                 steps_to(stop_at), bed_saved_ ? std::int64_t{256} : steps_to(*o_.bed_at),
                                 filling ? steps_to(factory->next_event()) : std::int64_t{256}});
      k = std::min(std::max<std::int64_t>(1, k - 1), run_.max_steps());
      sys_.advance(k);
      particle_steps += k * static_cast<long long>(sys_.particles().size());
      run_.after_steps();
      frames_and_checkpoints();
      run_.after_frames();
      since_progress += k;
      if (since_progress >= 256) {
        since_progress = 0;
        if (g_signal != 0) return DriverResult::End::Signal;
        progress.update(sys_.time(), sys_.step_count());
        if (!report_progress()) return DriverResult::End::Stopped;
      }
    }
    return DriverResult::End::Complete;
  }

  /// The caller's progress callback; false when it threw (kept for run() to rethrow).
  bool report_progress() {
    if (!o_.on_progress) return true;
    try {
      o_.on_progress(sys_.time(), run_.end_time());
    } catch (...) {
      callback_error_ = std::current_exception();
      return false;
    }
    return true;
  }

  void frames_and_checkpoints() {
    const bool extra = run_.extra_frame_due();
    if ((due(next_frame_) || extra) && sys_.particles().size() > 0) write_frame(extra);
    if (due(next_checkpoint_)) {
      next_checkpoint_ += o_.checkpoint_every;
      save_checkpoint(checkpoint_path(o_.out), checkpoint("checkpoint"));
    }
  }

  /// A frame; an extra one (a setup's) leaves the regular schedule where it is.
  void write_frame(bool extra) {
    sys_.check_stable();
    writer_->append(snapshot(sys_, o_.meta, o_.frame_fields));
    if (!extra) next_frame_ += o_.frame_interval;
    run_.frame_written(extra);
  }

  void maybe_save_bed() {
    if (bed_saved_ || !due(*o_.bed_at)) return;
    const dem::Factory* factory = run_.factory();
    if (factory != nullptr && !factory->done())
      throw std::runtime_error(
          "the bed is not complete at the rotation start (filling still running): lengthen --settle");
    save_checkpoint(o_.bed_out, checkpoint("bed"));
    fmt::print("  bed saved: {} ({} particles at t = {:.4g} s)\n", o_.bed_out.string(), sys_.particles().size(),
               sys_.time());
    std::fflush(stdout);
    bed_saved_ = true;
  }

  void close() {
    maybe_save_bed();
    if (run_.finish() && sys_.particles().size() > 0) {
      sys_.check_stable();
      writer_->append(snapshot(sys_, o_.meta, o_.frame_fields));
    }
    if (writer_->frames_written() == 0)  // the partial file is kept, nothing is renamed
      throw InputError(o_.out.string(), 0, "--frames-from",
                       fmt::format("no frame was written: the first frame (t = {:.4g} s) is after the run's end "
                                   "(t = {:.4g} s)",
                                   o_.first_frame, sys_.time()));
    sys_.check_stable();
    // Once the complete file is in place its checkpoint is stale: removed before the frame files.
    writer_->close([this] {
      fs::remove(checkpoint_path(o_.out));
      io::crash_point("checkpoint of the complete run removed");
    });
  }

  /// A checkpoint being written when the run was killed.
  void remove_checkpoint_temp() const {
    std::error_code ec;
    fs::remove(checkpoint_path(o_.out).string() + ".partial", ec);
  }

  [[nodiscard]] Checkpoint checkpoint(const char* kind) const {
    Checkpoint c;
    c.kind = kind;
    c.setup_kind = run_.kind();
    c.setup_toml = o_.setup_toml;
    c.system = sys_.checkpoint();
    c.provenance = provenance_;
    if (std::string(kind) == "checkpoint") {
      c.run_id = run_id_;
      const dem::Factory* factory = run_.factory();
      if (factory != nullptr) c.factory = factory->state();
      c.setup_progress = run_.progress();
      c.frames_written = writer_->frames_written();
      c.next_frame = next_frame_;
      c.next_checkpoint = next_checkpoint_;
      c.frame_interval = o_.frame_interval;
      c.checkpoint_every = o_.checkpoint_every;
      c.frame_fields = o_.frame_fields;
    }
    return c;
  }

  SetupRun& run_;
  dem::System& sys_;
  const DriverOptions& o_;
  std::string run_id_;
  io::Provenance provenance_;
  std::optional<io::RunFileWriter> writer_;
  double next_frame_ = 0.0, next_checkpoint_ = HUGE_VAL;
  bool bed_saved_;
  std::exception_ptr callback_error_;
};

}  // namespace

double progress_value(const std::map<std::string, double>& values, const std::string& name, const std::string& file) {
  const auto it = values.find(name);
  if (it == values.end() || !std::isfinite(it->second) || it->second < 0.0)
    throw InputError(file, 0, "/@progress_" + name, "is missing or not a number >= 0");
  return it->second;
}

fs::path checkpoint_path(const fs::path& out) { return fs::path(out.string() + ".ckpt"); }

/// Options that would make a run useless, refused before it starts.
void check_options(const SetupRun& run, const DriverOptions& o) {
  if (!std::isfinite(o.first_frame) || o.first_frame < 0.0)
    throw InputError("", 0, "--frames-from", "must be a time >= 0 s", fmt::format("{}", o.first_frame));
  if (!(o.frame_interval > 0.0) || !std::isfinite(o.frame_interval))
    throw InputError("", 0, "--frame-interval", "must be > 0 s", fmt::format("{}", o.frame_interval));
  if (o.stop_at && !(std::isfinite(*o.stop_at) && *o.stop_at > 0.0))
    throw InputError("", 0, "--stop-at", "must be a time > 0 s", fmt::format("{}", *o.stop_at));
  if (!run.writes_closing_frame() && o.first_frame > run.end_time())
    throw InputError(
        "", 0, "--frames-from",
        fmt::format("the first frame would be after the run's end (t = {:.4g} s): no frame would be written",
                    run.end_time()),
        fmt::format("{}", o.first_frame));
}

DriverResult run_fresh(SetupRun& run, const DriverOptions& options) {
  check_options(run, options);
  Loop loop(run, options, new_run_id());
  loop.open_fresh();
  return loop.run(run.system().time());
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a signal";
  }
}

void restore_checkpoint(SetupRun& run, const Checkpoint& c, const fs::path& out) {
  const std::string file = checkpoint_path(out).string();
  if (c.setup_kind != run.kind())
    throw InputError(file, 0, "/setup_kind", "is not a " + std::string(to_string(run.kind())) + " checkpoint",
                     std::string(to_string(c.setup_kind)));
  if (c.run_id.empty()) {
    throw InputError(file, 0, "/run_id",
                     "is missing: the checkpoint was written before runs carried an identity, so it cannot be matched "
                     "to " +
                         out.string() + ".partial; start the run anew with --overwrite");
  }
  try {
    run.system().restore(c.system, true);
    dem::Factory* factory = run.factory();
    if (factory != nullptr) {
      if (c.factory) {
        factory->restore(*c.factory);
      } else {
        factory->mark_done();
      }
    }
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, "state", e.what());
  }
  run.restore_progress(c.setup_progress, file);
}

/// The fields a resumed run's frames carry: the checkpoint's (those of the frames already written);
/// --frame-fields naming others is refused. A checkpoint without them (an earlier version) takes
/// the options'.
FrameFields resumed_frame_fields(const Checkpoint& ckpt, const DriverOptions& o) {
  if (!ckpt.frame_fields) return o.frame_fields;
  if (o.frame_fields_given && !(o.frame_fields == *ckpt.frame_fields)) {
    const auto shown = [](const FrameFields& f) { return f == FrameFields{} ? std::string("none") : to_string(f); };
    throw InputError("", 0, "--frame-fields",
                     fmt::format("differs from the fields of the run being resumed ({}, stored in {}): resume without "
                                 "--frame-fields, or start anew with --overwrite",
                                 shown(*ckpt.frame_fields), checkpoint_path(o.out).string()),
                     shown(o.frame_fields));
  }
  return *ckpt.frame_fields;
}

DriverResult run_resumed(SetupRun& run, const Checkpoint& ckpt, DriverOptions options, bool checkpoint_every_given) {
  options.frame_interval = ckpt.frame_interval;
  // The run keeps the setup it started with: the checkpoints of the resumed run carry it, not the
  // resumed process's (--threads may differ), so a run resumed twice still matches its frames.
  options.setup_toml = ckpt.setup_toml;
  options.meta.setup_text = ckpt.setup_toml;
  if (!checkpoint_every_given) options.checkpoint_every = ckpt.checkpoint_every;
  options.frame_fields = resumed_frame_fields(ckpt, options);
  Loop loop(run, options, ckpt.run_id);
  loop.open_resumed(ckpt, checkpoint_every_given);
  return loop.run(run.system().time());
}

}  // namespace fl::sim
