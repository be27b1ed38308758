// flowlayer simulate — run the DEM core on a setup and write an HDF5 run file.
#include "analysis/io/error.hpp"
#include "analysis/io/runfile.hpp"
#include "dem/setups/drum.hpp"
#include "sim/checkpoint.hpp"
#include "sim/driver.hpp"
#include "sim/drum_run.hpp"
#include "sim/progress.hpp"
#include "sim/run_meta.hpp"
#include "sim/setup_io.hpp"
#include "sim/snapshot.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"
#include "tools/option_checks.hpp"
#include "tools/run_control.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

namespace fl::tools {

namespace {

struct SimulateOptions {
  std::string protocol = "paper";
  std::string out = "drum.h5";
  std::string setup_file;
  std::optional<double> rpm, fill_mass, fill_rate, settle, rotate;
  ContactOptions contact;
  double frame_interval = 0.05;
  std::optional<double> frames_from;
  double skip_rotation = 0.0;
  int threads = 0;
  std::uint64_t seed = 1;
  bool seed_given = false;
  RunControl control;
  std::string save_bed, bed;
};

dem::DrumParams drum_params_from_text(const std::string& toml, const std::string& source) {
  return sim::drum_from_toml(toml, source, dem::DrumParams{});
}

/// A bed fixes how it was made (PSD, fill, settling, seed, geometry): the run takes those from
/// the bed and rotates from the bed's time on. Options that contradict the bed are errors.
void adopt_bed(dem::DrumParams& p, const SimulateOptions& o, const dem::DrumParams& bed, double bed_time,
               const std::string& bed_file) {
  const std::pair<bool, const char*> given[] = {{o.fill_mass.has_value(), "--fill-mass"},
                                                {o.fill_rate.has_value(), "--fill-rate"},
                                                {o.settle.has_value(), "--settle"},
                                                {o.seed_given, "--seed"}};
  for (const auto& [set, name] : given)
    if (set) throw InputError(bed_file, 0, name, "is fixed by the bed (it was filled and settled already); drop it");
  const auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)); };
  if (!same(p.diameter, bed.diameter))
    throw InputError(bed_file, 0, "geometry.diameter",
                     "the bed was made in another drum (this run: " + std::to_string(p.diameter) + " m)",
                     std::to_string(bed.diameter));
  if (!same(p.width, bed.width))
    throw InputError(bed_file, 0, "geometry.width",
                     "the bed was made in another drum (this run: " + std::to_string(p.width) + " m)",
                     std::to_string(bed.width));
  p.psd = bed.psd;
  p.fill_mass = bed.fill_mass;
  p.fill_rate = bed.fill_rate;
  p.fill_time = bed.fill_time;
  p.settle_time = bed_time - bed.fill_time;  // the rotation starts at the bed's time
  p.seed = bed.seed;
  p.particle.density = bed.particle.density;
}

/// The drum's parameters: the checkpoint's setup (--resume), or protocol, setup file, options
/// and bed.
dem::DrumParams drum_params(SimulateOptions& o, const std::optional<sim::Checkpoint>& resume,
                            const std::optional<sim::Checkpoint>& bed) {
  if (resume) return drum_params_from_text(resume->setup_toml, sim::checkpoint_path(o.out).string() + ":/setup_toml");
  dem::DrumParams p = protocol_params<dem::DrumParams>(sim::SetupKind::Drum, o.protocol, o.setup_file);
  if (o.rpm) p.rpm = *o.rpm;
  if (o.fill_mass) p.fill_mass = *o.fill_mass;
  if (o.fill_rate) p.fill_rate = *o.fill_rate;
  if (o.fill_mass || o.fill_rate) p.fill_time = p.fill_mass / p.fill_rate;
  if (o.settle) p.settle_time = *o.settle;
  if (o.rotate) p.rotation_time = *o.rotate;
  o.contact.apply(p);
  if (o.seed_given) p.seed = o.seed;  // else the setup file's (or the protocol's) seed
  if (bed) adopt_bed(p, o, drum_params_from_text(bed->setup_toml, o.bed + ":/setup_toml"), bed->system.time, o.bed);
  return p;
}

void check_options(const SimulateOptions& o) {
  if (!(o.frame_interval > 0.0))
    throw InputError("", 0, "--frame-interval", "must be > 0 s", std::to_string(o.frame_interval));
  if (!(o.skip_rotation >= 0.0))
    throw InputError("", 0, "--skip-rotation", "must be >= 0 s", std::to_string(o.skip_rotation));
  o.control.check();
}

void print_header(const SimulateOptions& o, const dem::DrumParams& p, const dem::System& sys,
                  const std::optional<sim::Checkpoint>& resume, const std::optional<sim::Checkpoint>& bed,
                  double first_frame) {
  fmt::print("flowlayer simulate: rotating drum D = {:.1f} mm, W = {:.1f} mm, {:.4g} g of the Table 4 PSD, {} rpm{}\n",
             p.diameter * 1e3, p.width * 1e3, p.fill_mass * 1e3, p.rpm,
             p.end_plates == dem::EndPlates::Static ? ", static end plates" : "");
  fmt::print(
      "  protocol '{}': fill {:.3g} s, settle {:.3g} s, rotate {:.3g} s; G = {:.3g} MPa; dt = {:.4g} s "
      "({:.0f} % of Rayleigh)\n",
      o.control.resume ? "from checkpoint" : o.protocol, p.fill_time, p.settle_time, p.rotation_time,
      p.particle.shear_modulus * 1e-6, sys.dt(), 100.0 * p.timestep_fraction);
  if (resume)
    fmt::print("  resuming {} at t = {:.4g} s (step {}, {} frames kept)\n", sim::checkpoint_path(o.out).string(),
               sys.time(), sys.step_count(), resume->frames_written);
  if (bed)
    fmt::print("  starting from the bed {} ({} particles, t = {:.4g} s): rotation starts now\n", o.bed,
               sys.particles().size(), sys.time());
  fmt::print("  frames every {:.3g} s from t = {:.3g} s to {}\n", o.frame_interval, first_frame, o.out);
  std::fflush(stdout);
}

void print_summary(const SimulateOptions& o, const sim::DrumRun& run, dem::System& sys, const sim::DriverResult& r) {
  const auto& part = sys.particles();
  double mass = 0.0;
  for (double m : part.mass) mass += m;
  fmt::print("summary:\n");
  fmt::print("  particles        {} ({:.4g} g inserted of {:.4g} g)\n", part.size(), mass * 1e3,
             run.params().fill_mass * 1e3);
  fmt::print("  simulated        {:.4g} s in {} steps of {:.4g} s\n", sys.time(), sys.step_count(), sys.dt());
  fmt::print("  wall time        {:.1f} s ({:.3g} M particle-steps/s)\n", r.wall_s,
             r.wall_s > 0.0 ? static_cast<double>(r.particle_steps) / r.wall_s * 1e-6 : 0.0);
  fmt::print("  contacts at end  {} particle-particle, {} particle-wall\n", sys.last_stats().pair_contacts,
             sys.last_stats().wall_contacts);
  fmt::print("  kinetic energy   {:.4g} J at end\n", sys.kinetic_energy());
  sim::print_contact_resolution(sys);
  fmt::print("  run file         {} ({} frames; ParaView: {})\n", o.out, r.frames,
             io::xdmf_sidecar_path(o.out).string());
}

int run_drum(const SimulateOptions& options) {
  SimulateOptions o = options;
  if (resume_finds_complete_run(o.out, o.control)) return 0;
  const std::string ckpt_file = sim::checkpoint_path(o.out).string();
  std::optional<sim::Checkpoint> resume, bed;
  if (o.control.resume) {
    resume = sim::load_checkpoint(ckpt_file, "checkpoint");
  } else if (!o.bed.empty()) {
    bed = sim::load_checkpoint(o.bed, "bed");
    if (bed->setup_kind != sim::SetupKind::Drum)
      throw InputError(o.bed, 0, "/setup_kind", "is not a drum bed", std::string(to_string(bed->setup_kind)));
  }
  dem::DrumParams p = drum_params(o, resume, bed);
  p.threads = o.threads;
  check_options(o);
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("", 0, "simulate", e.what());
  }
  sim::DrumRun run(p);
  dem::System& sys = run.system();
  sim::DriverOptions d;
  d.out = o.out;
  d.setup_toml = sim::to_toml(p);
  d.meta = sim::drum_meta(p, d.setup_toml);
  d.frame_interval = o.frame_interval;
  d.frame_fields = sim::parse_frame_fields(o.control.frame_fields, "--frame-fields");
  d.frame_fields_given = o.control.frame_fields_given;
  d.first_frame = o.frames_from.value_or(p.rotation_start() + o.skip_rotation);
  d.checkpoint_every = o.control.checkpoint_every;
  d.stop_at = o.control.stop_at;
  if (!o.save_bed.empty()) {
    d.bed_at = p.rotation_start();
    d.bed_out = o.save_bed;
  }
  d.overwrite = o.control.overwrite;
  d.verb = "drum";
  d.command = command_line();
  if (bed) {
    try {
      sys.restore(bed->system, false);  // forces recomputed with this run's contact parameters
    } catch (const std::invalid_argument& e) {
      throw InputError(o.bed, 0, "state", e.what());
    }
    run.factory()->mark_done();
  }
  sim::DriverResult r;
  if (resume) {
    sim::restore_checkpoint(run, *resume, o.out);
    print_header(o, p, sys, resume, bed, resume->next_frame);
    r = sim::run_resumed(run, *resume, d, o.control.checkpoint_given);
  } else {
    print_header(o, p, sys, resume, bed, d.first_frame);
    r = sim::run_fresh(run, d);
  }
  if (r.end != sim::DriverResult::End::Complete) {
    fmt::print(stderr,
               "flowlayer simulate: {} at t = {:.4g} s; {} was not touched (frames so far in {}.partial); "
               "checkpoint {}: continue with\n  flowlayer simulate drum --out {} --resume\n",
               r.end == sim::DriverResult::End::Stopped ? std::string("stopped (--stop-at)")
                                                        : std::string("interrupted by ") + sim::signal_name(r.signal),
               sys.time(), o.out, o.out, ckpt_file, o.out);
    return r.exit_code();
  }
  print_summary(o, run, sys, r);
  return 0;
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sim = app.add_subcommand("simulate", "Run a DEM setup and write an HDF5 run file (+ XDMF for ParaView)");
  sim->require_subcommand(1);
  CLI::App* cmd = sim->add_subcommand("drum", "The paper's rotating drum (Fig. 6, Table 7)");
  cmd->add_option("--protocol", o->protocol,
                  "paper (Table 7: 1 s fill, 1 s settle, 20 s rotation, G = 33 MPa) or "
                  "quick (G = 3.3 MPa, dt = 45 % of Rayleigh, 0.25 s fill, 0.25 s settle, 1 s rotation)")
      ->capture_default_str();
  cmd->add_option("--setup-file", o->setup_file,
                  "Setup file (TOML, e.g. datasets/setups/drum.toml) applied over the protocol; the options below "
                  "override it");
  cmd->add_option("--out,-o", o->out, "Run file to write (written atomically)")->capture_default_str();
  cmd->add_option("--rpm", o->rpm, "Drum speed [rpm]")->check(in_range(-1000, 1000, "a drum speed in rpm"));
  cmd->add_option("--fill-mass", o->fill_mass, "Mass of particles to fill [kg] (default 0.0275)")
      ->check(positive_up_to(100, "a mass in kg"));
  cmd->add_option("--fill-rate", o->fill_rate, "Filling rate [kg/s]")->check(positive_up_to(1000, "a rate in kg/s"));
  cmd->add_option("--settle", o->settle, "Settling time after filling [s]")->check(in_range(0, 1e4, "a time in s"));
  cmd->add_option("--rotate", o->rotate, "Rotation time [s]")->check(in_range(0, 1e4, "a time in s"));
  o->contact.add_to(cmd);
  cmd->add_option("--frame-interval", o->frame_interval, "Time between written frames [s]")
      ->capture_default_str()
      ->check(positive_up_to(1e6, "a time in s"));
  cmd->add_option("--frames-from", o->frames_from, "Write frames from this time on [s] (default: rotation start)")
      ->check(in_range(0, 1e6, "a time in s"));
  cmd->add_option("--skip-rotation", o->skip_rotation,
                  "Write frames from this long after the rotation starts [s] (ignored with --frames-from)")
      ->capture_default_str()
      ->check(in_range(0, 1e6, "a time in s"));
  cmd->add_option("--threads", o->threads, "OpenMP threads (0 = all cores)")
      ->capture_default_str()
      ->check(in_range(0, 4096, "a thread count, 0 = all cores"));
  cmd->add_option("--seed", o->seed, "Seed of the particle factory (default: the setup file's, else 1)");
  o->control.add_to(cmd);
  cmd->add_option("--save-bed", o->save_bed,
                  "Also save the settled bed at the rotation start to this file (reuse it with --bed; --rotate 0 "
                  "makes only the bed)");
  cmd->add_option("--bed", o->bed,
                  "Start from a saved bed: no filling or settling, the rotation starts at once (fill, PSD and seed "
                  "come from the bed)");
  cmd->callback([o, cmd]() {
    o->seed_given = cmd->count("--seed") > 0;
    o->control.after_parse(*cmd);
    const int rc = run_drum(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fl::tools
