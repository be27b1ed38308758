// flowlayer sim — one event loop for every setup: frames, checkpoints, the bed, --stop-at,
// signals and progress, with the setup's own rules (insertion, removal, stop rule, extra
// frames) behind SetupRun. Every setup checkpoints and resumes bit for bit through it.
//
// Between events the steps run as one System::advance (the same bits as single steps): up to one
// step short of the nearest timed event (frame, checkpoint, bed, stop, the setup's own), so each
// event falls on the step a step-by-step loop would put it on, and at most 256 steps (progress,
// signals). A setup's step-count events (a removal check every N steps) are landed on exactly.
#pragma once

#include "analysis/frame.hpp"
#include "analysis/io/provenance.hpp"
#include "dem/factory.hpp"
#include "dem/system.hpp"
#include "sim/checkpoint.hpp"
#include "sim/frame_fields.hpp"
#include "sim/setup.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

namespace fl::sim {

/// A setup's part of a run. The driver calls, per pass: before_steps(), System::advance(k) with
/// k <= max_steps(), after_steps(), the frame and checkpoint schedule, after_frames(), finished().
class SetupRun {
 public:
  SetupRun() = default;
  SetupRun(const SetupRun&) = delete;
  SetupRun& operator=(const SetupRun&) = delete;
  SetupRun(SetupRun&&) = delete;
  SetupRun& operator=(SetupRun&&) = delete;
  virtual ~SetupRun() = default;

  virtual dem::System& system() = 0;
  /// The particle factory (filling), or nullptr.
  virtual dem::Factory* factory() = 0;
  /// The kind stored in checkpoints.
  [[nodiscard]] virtual SetupKind kind() const = 0;
  /// [s] the latest end of the run (its progress bar's total).
  [[nodiscard]] virtual double end_time() const = 0;
  /// Steps that may run in one advance before the setup must look at the run again (>= 1).
  [[nodiscard]] virtual std::int64_t max_steps() const = 0;
  /// Before each advance (the driver inserts due particles itself).
  virtual void before_steps() {}
  /// After each advance, before frames are written (the ledge's removal and stop rule).
  virtual void after_steps() {}
  /// A frame outside the regular schedule is due now (the incline's tilt start).
  [[nodiscard]] virtual bool extra_frame_due() const { return false; }
  /// A frame was written; `extra`: it was the extra one.
  virtual void frame_written(bool /*extra*/) {}
  /// After frames and checkpoints (the incline's removal of escaped particles).
  virtual void after_frames() {}
  /// The stop rule or the end of the protocol holds.
  [[nodiscard]] virtual bool finished() const = 0;
  /// At the end of a complete run, before the closing frame; true: write a closing frame.
  virtual bool finish() = 0;
  /// finish() returns true: the run writes a closing frame whatever the frame schedule.
  [[nodiscard]] virtual bool writes_closing_frame() const = 0;
  /// The setup's own progress (counters), stored in checkpoints and restored on resume.
  [[nodiscard]] virtual std::map<std::string, double> progress() const { return {}; }
  virtual void restore_progress(const std::map<std::string, double>& /*values*/, const std::string& /*file*/) {}
};

struct DriverOptions {
  std::filesystem::path out;  ///< the run file (written as OUT.partial, renamed when complete)
  std::string setup_toml;     ///< the resolved setup, stored in the run file and checkpoints
  analysis::SetupMeta meta;   ///< the run file's setup metadata (meta.setup_text = setup_toml)
  double frame_interval = 0.05;
  FrameFields frame_fields;  ///< the optional per-particle fields of every frame
  /// frame_fields was asked for (--frame-fields): a resumed run refuses fields other than its
  /// checkpoint's; not asked for, it takes the checkpoint's.
  bool frame_fields_given = false;
  double first_frame = 0.0;       ///< [s] time of the first regular frame
  double checkpoint_every = 1.0;  ///< [s] of simulated time between checkpoints; 0 = only at the end
  std::optional<double> stop_at;  ///< [s] stop with a checkpoint (a run split on purpose)
  std::optional<double> bed_at;   ///< [s] save the bed (--save-bed) at this time
  std::filesystem::path bed_out;
  bool overwrite = false;     ///< a new run may replace an unfinished run's checkpoint and frames
  std::string verb;           ///< "drum", "ledge", "incline": for messages and the resume command
  bool show_progress = true;  ///< the progress bar (terminal) or lines on stderr
  /// Called with the simulated time and the run's end time [s] wherever the progress is updated
  /// (about every 256 steps). An exception from it ends the run as a signal does (a checkpoint,
  /// the frames so far in OUT.partial) and is then rethrown to the caller of run_fresh/run_resumed.
  std::function<void(double time, double end_time)> on_progress;
  std::string command;  ///< the command line of this execution, for the provenance (sim/provenance.hpp)
};

struct DriverResult {
  enum class End { Complete, Stopped, Signal };
  End end = End::Complete;
  int signal = 0;  ///< the signal that ended the run (End::Signal)
  long frames = 0;
  double wall_s = 0.0;
  long long particle_steps = 0;
  io::Provenance provenance;  ///< this execution's, as stored in the run file and its checkpoints
  /// The exit status the CLI returns: 0, or 128 + the signal.
  [[nodiscard]] int exit_code() const { return end == End::Signal ? 128 + signal : 0; }
};

/// A setup's progress value `name` from a checkpoint: fl::InputError naming `file` and
/// `/@progress_<name>` when it is missing, not finite or negative.
double progress_value(const std::map<std::string, double>& values, const std::string& name, const std::string& file);

/// OUT.ckpt, the checkpoint file of a run file.
std::filesystem::path checkpoint_path(const std::filesystem::path& out);

/// Run `run` from its current state (a fresh start, or a bed already restored into its system)
/// to its end, a stop or a signal. Throws fl::InputError before anything is written for a
/// refused --out (a directory, or another run's checkpoint there without options.overwrite) and
/// for options that would write no frame (a first frame that is not finite or after the end);
/// a complete run that wrote no frame is an error too (its partial file is kept).
DriverResult run_fresh(SetupRun& run, const DriverOptions& options);

/// Restore the checkpoint `ckpt` of the run file `out` into `run`: system, factory and the
/// setup's progress. fl::InputError naming OUT.ckpt when it is another setup's or has no run
/// identity (written before checkpoints were bound to their run).
void restore_checkpoint(SetupRun& run, const Checkpoint& ckpt, const std::filesystem::path& out);

/// Continue a run restored from `ckpt`: the frames before the checkpoint are kept (its own
/// OUT.partial only), the frame interval and, unless given, the checkpoint interval come from it.
DriverResult run_resumed(SetupRun& run, const Checkpoint& ckpt, DriverOptions options, bool checkpoint_every_given);

/// "SIGINT", "SIGTERM", "SIGHUP": the name of a signal that ends runs.
const char* signal_name(int sig);

}  // namespace fl::sim
