#include "tools/run_control.hpp"
#include "tools/option_checks.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/runfile.hpp"
#include "tools/cli_util.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string_view>

namespace fl::tools {

namespace fs = std::filesystem;

void RunControl::add_to(CLI::App* cmd) {
  cmd->add_option("--checkpoint-every", checkpoint_every,
                  "Write OUT.ckpt every this many simulated seconds (0 = only on a signal or --stop-at)")
      ->capture_default_str()
      ->check(in_range(0, 1e6, "a time in s, 0 = only at the end"));
  cmd->add_option("--stop-at", stop_at,
                  "Stop at this simulated time [s] with a checkpoint (split a long run; continue with --resume)")
      ->check(positive_up_to(1e6, "a time in s"));
  cmd->add_flag("--resume", resume,
                "Continue the run named by --out from OUT.ckpt (interrupted or stopped), with the setup stored in it");
  cmd->add_flag("--overwrite", overwrite,
                "Start anew even though OUT.ckpt holds the checkpoint of an unfinished run (deletes it and its "
                "frames in OUT.partial); without it such a run is refused");
  cmd->add_option("--frame-fields", frame_fields,
                  "Also write these per-particle fields in every frame: force (the contact force [N], gravity not "
                  "included), contacts (touching particles and walls); comma-separated (default: none)");
}

void RunControl::after_parse(const CLI::App& cmd) {
  checkpoint_given = cmd.count("--checkpoint-every") > 0;
  frame_fields_given = cmd.count("--frame-fields") > 0;
  if (resume) reject_with_resume(cmd);
}

void RunControl::check() const {
  if (!(checkpoint_every >= 0.0))
    throw InputError("", 0, "--checkpoint-every", "must be >= 0 s (0 = only on interrupt)",
                     std::to_string(checkpoint_every));
  if (stop_at && !(*stop_at > 0.0)) throw InputError("", 0, "--stop-at", "must be > 0 s", std::to_string(*stop_at));
}

void reject_with_resume(const CLI::App& cmd) {
  constexpr std::array<std::string_view, 6> kAllowed = {"--out",    "--threads", "--checkpoint-every",
                                                        "--resume", "--help",    "--frame-fields"};
  for (const CLI::Option* opt : cmd.get_options()) {
    if (opt->count() == 0) continue;
    const std::string name = opt->get_name();
    if (std::find(kAllowed.begin(), kAllowed.end(), name) == kAllowed.end())
      throw InputError("", 0, name,
                       "cannot be combined with --resume: the run continues with the setup in its checkpoint");
  }
}

sim::DriverOptions driver_options(const std::string& out, const RunControl& c, double frame_interval,
                                  double first_frame, const char* verb) {
  if (!(frame_interval > 0.0))
    throw InputError("command line", 0, "--frame-interval", "must be > 0 s", std::to_string(frame_interval));
  c.check();
  sim::DriverOptions d;
  d.out = out;
  d.frame_interval = frame_interval;
  d.frame_fields = sim::parse_frame_fields(c.frame_fields, "--frame-fields");
  d.frame_fields_given = c.frame_fields_given;
  d.first_frame = first_frame;
  d.checkpoint_every = c.checkpoint_every;
  d.stop_at = c.stop_at;
  d.overwrite = c.overwrite;
  d.verb = verb;
  d.command = command_line();
  return d;
}

int drive(sim::SetupRun& run, const sim::DriverOptions& d, const std::optional<sim::Checkpoint>& resume,
          const RunControl& c, sim::DriverResult& r) {
  if (resume) {
    sim::restore_checkpoint(run, *resume, d.out);
    fmt::print("  resuming {} at t = {:.4g} s (step {}, {} frames kept)\n", sim::checkpoint_path(d.out).string(),
               run.system().time(), run.system().step_count(), resume->frames_written);
    std::fflush(stdout);
    r = sim::run_resumed(run, *resume, d, c.checkpoint_given);
  } else {
    r = sim::run_fresh(run, d);
  }
  if (r.end == sim::DriverResult::End::Complete) return -1;
  fmt::print(stderr,
             "flowlayer simulate {}: {} at t = {:.4g} s; {} was not touched (frames so far in {}.partial); "
             "checkpoint {}: continue with\n  flowlayer simulate {} --out {} --resume\n",
             d.verb,
             r.end == sim::DriverResult::End::Stopped ? std::string("stopped (--stop-at)")
                                                      : std::string("interrupted by ") + sim::signal_name(r.signal),
             run.system().time(), d.out.string(), d.out.string(), sim::checkpoint_path(d.out).string(), d.verb,
             d.out.string());
  return r.exit_code();
}

bool resume_finds_complete_run(const std::string& out, const RunControl& c) {
  if (!c.resume || fs::exists(sim::checkpoint_path(out)) || !fs::is_regular_file(out)) return false;
  io::remove_partial_files(out);
  fmt::print("  nothing to resume: {} is complete (no checkpoint {})\n", out, sim::checkpoint_path(out).string());
  return true;
}

std::optional<sim::Checkpoint> load_resume(const std::string& out, const RunControl& c) {
  if (!c.resume) return std::nullopt;
  return sim::load_checkpoint(sim::checkpoint_path(out), "checkpoint");
}

}  // namespace fl::tools
