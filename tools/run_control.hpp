// flowlayer CLI — the options every `simulate` verb shares to control a run: checkpoints,
// a deliberate stop, resuming and starting anew over an unfinished run, and running a setup
// through the one driver with them (sim/driver.hpp).
#pragma once

#include "sim/checkpoint.hpp"
#include "sim/driver.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace fl::tools {

struct RunControl {
  double checkpoint_every = 1.0;  ///< [s] of simulated time; 0 = only on a signal or --stop-at
  std::optional<double> stop_at;
  bool resume = false, overwrite = false;
  std::string frame_fields;         ///< --frame-fields: force, contacts (sim::parse_frame_fields)
  bool checkpoint_given = false;    ///< --checkpoint-every was given (set by the verb's callback)
  bool frame_fields_given = false;  ///< --frame-fields was given (a resume must name the checkpoint's)

  void add_to(CLI::App* cmd);
  /// In the verb's callback: notes whether --checkpoint-every was given and, with --resume,
  /// refuses the options that would change the setup (reject_with_resume).
  void after_parse(const CLI::App& cmd);
  /// fl::InputError for an impossible --checkpoint-every or --stop-at.
  void check() const;
};

/// The driver's options of a run: its run file, frames every `frame_interval` from
/// `first_frame` on, and this control's checkpoints, stop and overwrite. fl::InputError for an
/// impossible frame interval, checkpoint interval or stop time.
sim::DriverOptions driver_options(const std::string& out, const RunControl& c, double frame_interval,
                                  double first_frame, const char* verb);

/// --resume of a run that is complete (OUT exists and OUT.ckpt does not: the run ended, or was
/// killed after its complete file was in place): says so on stdout, removes what is left of its
/// partial files and returns true.
bool resume_finds_complete_run(const std::string& out, const RunControl& c);

/// The checkpoint --resume continues (OUT.ckpt), or nullopt for a new run.
std::optional<sim::Checkpoint> load_resume(const std::string& out, const RunControl& c);

/// Run (or resume) `run` through the driver; on a stop or a signal, print where the frames are
/// and the resume command. Returns the exit status, or -1 for a complete run (its result in r).
int drive(sim::SetupRun& run, const sim::DriverOptions& d, const std::optional<sim::Checkpoint>& resume,
          const RunControl& c, sim::DriverResult& r);

/// --resume takes the whole setup from the checkpoint: any option of `cmd` other than --out,
/// --threads, --checkpoint-every, --frame-fields and --resume itself is an error naming it.
void reject_with_resume(const CLI::App& cmd);

}  // namespace fl::tools
