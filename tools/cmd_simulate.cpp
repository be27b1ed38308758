// flowlayer simulate — run the DEM core on a setup and write an HDF5 run file.
#include "analysis/io/error.hpp"
#include "analysis/io/runfile.hpp"
#include "dem/setups/drum.hpp"
#include "sim/setup_io.hpp"
#include "tools/checkpoint.hpp"
#include "tools/commands.hpp"
#include "tools/progress.hpp"
#include "tools/snapshot.hpp"

#include <fmt/core.h>

#include <algorithm>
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

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int /*sig*/) { g_interrupted = true; }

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
  bool seed_given = false, protocol_given = false, frame_interval_given = false, skip_given = false,
       checkpoint_given = false;
  double checkpoint_every = 1.0;
  std::optional<double> stop_at;
  bool resume = false;
  std::string save_bed, bed;
};

/// The protocols the drum runs on. "paper" is Table 7; "quick" is the reduced protocol of the
/// main job (softer G, faster fill, short settling and rotation) — its bias against the paper
/// protocol is measured in datasets/results/ (drum work).
dem::DrumParams drum_protocol(const std::string& name) {
  dem::DrumParams p;
  if (name == "paper") return p;
  if (name == "quick") {
    p.particle.shear_modulus = 3.3e6;  // G/10: Rayleigh time x sqrt(10)
    // 45 %, not the paper's 60 %: the Rayleigh time grows as G^-1/2 but impact contact times only
    // as G^-2/5, so at G/10 the same fraction resolves the stiffest contacts 10^(1/10) = 1.26x
    // worse; 0.6 x 10^(-1/10) = 0.48. Measured on a 2 g drum over 5 seeds (doc/dem.md, "Contact
    // resolution"): max omega_n dt 0.78-0.91 at 45 % vs 0.84-0.99 for the paper protocol and
    // 1.14-3.4 (one ejection) at 60 %.
    p.timestep_fraction = 0.45;
    p.fill_rate = 0.11;  // 0.25 s fill
    p.fill_time = p.fill_mass / p.fill_rate;
    p.settle_time = 0.25;
    p.rotation_time = 1.0;
    return p;
  }
  throw InputError("", 0, "--protocol", "unknown protocol (choose paper or quick)", name);
}

std::filesystem::path checkpoint_path(const std::string& out) { return out + ".ckpt"; }

dem::DrumParams drum_params_from_text(const std::string& toml, const std::string& source) {
  return sim::drum_from_toml(toml, source, dem::DrumParams{});
}

/// --resume takes the whole setup from the checkpoint: any option that would change it is an error.
void reject_with_resume(const SimulateOptions& o) {
  const std::pair<bool, const char*> given[] = {{!o.setup_file.empty(), "--setup-file"},
                                                {o.rpm.has_value(), "--rpm"},
                                                {o.fill_mass.has_value(), "--fill-mass"},
                                                {o.fill_rate.has_value(), "--fill-rate"},
                                                {o.settle.has_value(), "--settle"},
                                                {o.rotate.has_value(), "--rotate"},
                                                {o.contact.shear_modulus.has_value(), "--shear-modulus"},
                                                {o.contact.timestep_fraction.has_value(), "--timestep-fraction"},
                                                {o.contact.mu_s.has_value(), "--mu-s"},
                                                {o.contact.mu_r.has_value(), "--mu-r"},
                                                {o.frames_from.has_value(), "--frames-from"},
                                                {!o.bed.empty(), "--bed"},
                                                {o.seed_given, "--seed"},
                                                {o.protocol_given, "--protocol"},
                                                {o.frame_interval_given, "--frame-interval"},
                                                {o.skip_given, "--skip-rotation"},
                                                {!o.save_bed.empty(), "--save-bed"}};
  for (const auto& [set, name] : given)
    if (set)
      throw InputError("", 0, name,
                       "cannot be combined with --resume: the run continues with the setup in its checkpoint");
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

int run_drum(const SimulateOptions& options) {
  SimulateOptions o = options;
  dem::DrumParams p = drum_protocol(o.protocol);
  std::optional<Checkpoint> resume;
  std::optional<Checkpoint> bed;
  const std::string ckpt_file = checkpoint_path(o.out).string();
  if (o.resume) {
    reject_with_resume(o);
    resume = load_checkpoint(ckpt_file, "checkpoint");
    if (resume->setup_kind != "drum")
      throw InputError(ckpt_file, 0, "/setup_kind", "is not a drum checkpoint", resume->setup_kind);
    p = drum_params_from_text(resume->setup_toml, ckpt_file + ":/setup_toml");
    o.frame_interval = resume->frame_interval;
    if (!o.checkpoint_given) o.checkpoint_every = resume->checkpoint_every;
  } else {
    if (!o.setup_file.empty()) {
      std::ifstream in(o.setup_file);
      if (!in) throw InputError(o.setup_file, 0, "", "cannot open the setup file");
      std::ostringstream text;
      text << in.rdbuf();
      p = sim::drum_from_toml(text.str(), o.setup_file, p);
    }
    if (o.rpm) p.rpm = *o.rpm;
    if (o.fill_mass) p.fill_mass = *o.fill_mass;
    if (o.fill_rate) p.fill_rate = *o.fill_rate;
    if (o.fill_mass || o.fill_rate) p.fill_time = p.fill_mass / p.fill_rate;
    if (o.settle) p.settle_time = *o.settle;
    if (o.rotate) p.rotation_time = *o.rotate;
    o.contact.apply(p);
    p.seed = o.seed;
    if (!o.bed.empty()) {
      bed = load_checkpoint(o.bed, "bed");
      if (bed->setup_kind != "drum") throw InputError(o.bed, 0, "/setup_kind", "is not a drum bed", bed->setup_kind);
      adopt_bed(p, o, drum_params_from_text(bed->setup_toml, o.bed + ":/setup_toml"), bed->system.time, o.bed);
    }
  }
  p.threads = o.threads;
  if (!(o.frame_interval > 0.0))
    throw InputError("", 0, "--frame-interval", "must be > 0 s", std::to_string(o.frame_interval));
  if (!(o.checkpoint_every >= 0.0))
    throw InputError("", 0, "--checkpoint-every", "must be >= 0 s (0 = only on interrupt)",
                     std::to_string(o.checkpoint_every));
  if (!(o.skip_rotation >= 0.0))
    throw InputError("", 0, "--skip-rotation", "must be >= 0 s", std::to_string(o.skip_rotation));
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("", 0, "simulate", e.what());
  }

  dem::DrumSim sim = dem::build_drum(p);
  dem::System& sys = *sim.system;
  const std::string toml = sim::to_toml(p);
  const analysis::SetupMeta meta = drum_meta(p, toml);
  const double t_end = p.end_time();
  if (o.stop_at && !(*o.stop_at > 0.0))
    throw InputError("", 0, "--stop-at", "must be > 0 s", std::to_string(*o.stop_at));

  double next_frame = o.frames_from.value_or(p.rotation_start() + o.skip_rotation);
  double next_checkpoint = o.checkpoint_every > 0.0 ? o.checkpoint_every : HUGE_VAL;
  std::filesystem::path out(o.out);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  std::optional<io::RunFileWriter> writer;
  if (resume) {
    try {
      sys.restore(resume->system, true);
      if (resume->factory) {
        sim.factory->restore(*resume->factory);
      } else {
        sim.factory->mark_done();
      }
    } catch (const std::invalid_argument& e) {
      throw InputError(ckpt_file, 0, "state", e.what());
    }
    writer.emplace(io::RunFileWriter::resume(out, resume->frames_written));
    next_frame = resume->next_frame;
    if (o.checkpoint_every > 0.0)
      next_checkpoint = resume->checkpoint_every > 0.0 ? resume->next_checkpoint : sys.time() + o.checkpoint_every;
    else
      next_checkpoint = HUGE_VAL;
  } else {
    if (bed) {
      try {
        sys.restore(bed->system, false);  // forces recomputed with this run's contact parameters
      } catch (const std::invalid_argument& e) {
        throw InputError(o.bed, 0, "state", e.what());
      }
      sim.factory->mark_done();
      if (o.checkpoint_every > 0.0) next_checkpoint = sys.time() + o.checkpoint_every;
    }
    if (std::filesystem::exists(ckpt_file))
      fmt::print(stderr,
                 "flowlayer simulate: note: {} (a checkpoint of an earlier run) will be replaced; use --resume to "
                 "continue that run instead\n",
                 ckpt_file);
    writer.emplace(out, meta);
  }

  fmt::print("flowlayer simulate: rotating drum D = {:.1f} mm, W = {:.1f} mm, {:.4g} g of the Table 4 PSD, {} rpm\n",
             p.diameter * 1e3, p.width * 1e3, p.fill_mass * 1e3, p.rpm);
  fmt::print(
      "  protocol '{}': fill {:.3g} s, settle {:.3g} s, rotate {:.3g} s; G = {:.3g} MPa; dt = {:.4g} s "
      "({:.0f} % of Rayleigh)\n",
      o.resume ? "from checkpoint" : o.protocol, p.fill_time, p.settle_time, p.rotation_time,
      p.particle.shear_modulus * 1e-6, sys.dt(), 100.0 * p.timestep_fraction);
  if (resume)
    fmt::print("  resuming {} at t = {:.4g} s (step {}, {} frames kept)\n", ckpt_file, sys.time(), sys.step_count(),
               resume->frames_written);
  if (bed)
    fmt::print("  starting from the bed {} ({} particles, t = {:.4g} s): rotation starts now\n", o.bed,
               sys.particles().size(), sys.time());
  fmt::print("  frames every {:.3g} s from t = {:.3g} s to {}\n", o.frame_interval, next_frame, o.out);
  std::fflush(stdout);

  const auto make_checkpoint = [&](const char* kind) {
    Checkpoint c;
    c.kind = kind;
    c.setup_toml = toml;
    c.system = sys.checkpoint();
    if (std::string(kind) == "checkpoint") {
      c.factory = sim.factory->state();
      c.frames_written = writer->frames_written();
      c.next_frame = next_frame;
      c.next_checkpoint = next_checkpoint;
      c.frame_interval = o.frame_interval;
      c.checkpoint_every = o.checkpoint_every;
    }
    return c;
  };
  bool bed_saved = o.save_bed.empty();
  const auto maybe_save_bed = [&]() {
    if (bed_saved || sys.time() + 0.5 * sys.dt() < p.rotation_start()) return;
    if (!sim.factory->done())
      throw std::runtime_error(
          "the bed is not complete at the rotation start (filling still running): lengthen --settle");
    save_checkpoint(o.save_bed, make_checkpoint("bed"));
    fmt::print("  bed saved: {} ({} particles at t = {:.4g} s)\n", o.save_bed, sys.particles().size(), sys.time());
    std::fflush(stdout);
    bed_saved = true;
  };

  g_interrupted = false;
  auto old_handler = std::signal(SIGINT, on_sigint);
  Progress progress("simulate", t_end, "s");
  progress.resume_from(sys.time(), sys.step_count());
  const auto t0 = std::chrono::steady_clock::now();
  long long particle_steps = 0;
  const double stop_at = o.stop_at.value_or(HUGE_VAL);
  bool stopped = false;
  if (!resume && sys.particles().size() > 0 && sys.time() + 0.5 * sys.dt() >= next_frame) {
    writer->append(snapshot(sys, meta));  // a run from a bed: its first frame is the bed
    next_frame += o.frame_interval;
  }
  // Steps until the loop's own test of an event (`time + dt/2 >= t`) holds, at least 1.
  const auto steps_to = [&](double t) { return std::max<long long>(1, sys.steps_until(t)); };
  long long since_progress = 256;
  while (sys.time() + 0.5 * sys.dt() < t_end) {
    maybe_save_bed();
    if (sys.time() + 0.5 * sys.dt() >= stop_at) {
      stopped = true;
      break;
    }
    // Between events the steps run as one System::advance (the same bits as single steps):
    // up to one step short of the nearest event (frame, checkpoint, bed, stop, end), so every
    // event falls on the step it fell on before, and at most 256 steps (progress, Ctrl-C).
    // While particles are being inserted, the next insertion event is one of the events
    // (insert_due's own test, time + 1e-12 >= event, cannot hold one step short of it).
    const bool filling = !sim.factory->done();
    if (filling) sim.factory->insert_due(sys);
    long long k = std::min({256LL, steps_to(next_frame), steps_to(next_checkpoint), steps_to(stop_at), steps_to(t_end),
                            bed_saved ? 256LL : steps_to(p.rotation_start()),
                            filling ? steps_to(sim.factory->next_event()) : 256LL});
    k = std::max(1LL, k - 1);
    sys.advance(k);
    particle_steps += k * static_cast<long long>(sys.particles().size());
    if (sys.time() + 0.5 * sys.dt() >= next_frame && sys.particles().size() > 0) {
      sys.check_stable();
      writer->append(snapshot(sys, meta));
      next_frame += o.frame_interval;
    }
    if (sys.time() + 0.5 * sys.dt() >= next_checkpoint) {
      next_checkpoint += o.checkpoint_every;
      save_checkpoint(ckpt_file, make_checkpoint("checkpoint"));
    }
    since_progress += k;
    if (since_progress >= 256) {
      since_progress = 0;
      if (g_interrupted) break;
      progress.update(sys.time(), sys.step_count());
    }
  }
  std::signal(SIGINT, old_handler);
  if (g_interrupted || stopped) {
    progress.finish(sys.time(), sys.step_count());
    save_checkpoint(ckpt_file, make_checkpoint("checkpoint"));
    fmt::print(stderr,
               "flowlayer simulate: {} at t = {:.4g} s; {} was not touched (frames so far in {}.partial); "
               "checkpoint {}: continue with\n  flowlayer simulate drum --out {} --resume\n",
               stopped ? "stopped (--stop-at)" : "interrupted", sys.time(), o.out, o.out, ckpt_file, o.out);
    return stopped ? 0 : 130;
  }
  maybe_save_bed();
  progress.finish(sys.time(), sys.step_count());
  sys.check_stable();
  const long frames = writer->frames_written();
  writer->close();
  std::error_code ec;
  std::filesystem::remove(ckpt_file, ec);  // the run is complete: its checkpoint is stale
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto& part = sys.particles();
  double mass = 0.0;
  for (double m : part.mass) mass += m;
  fmt::print("summary:\n");
  fmt::print("  particles        {} ({:.4g} g inserted of {:.4g} g)\n", part.size(), mass * 1e3, p.fill_mass * 1e3);
  fmt::print("  simulated        {:.4g} s in {} steps of {:.4g} s\n", sys.time(), sys.step_count(), sys.dt());
  fmt::print("  wall time        {:.1f} s ({:.3g} M particle-steps/s)\n", wall,
             wall > 0.0 ? static_cast<double>(particle_steps) / wall * 1e-6 : 0.0);
  fmt::print("  contacts at end  {} particle-particle, {} particle-wall\n", sys.last_stats().pair_contacts,
             sys.last_stats().wall_contacts);
  fmt::print("  kinetic energy   {:.4g} J at end\n", sys.kinetic_energy());
  print_contact_resolution(sys);
  fmt::print("  run file         {} ({} frames; ParaView: {})\n", o.out, frames, io::xdmf_sidecar_path(out).string());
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
  cmd->add_option("--rpm", o->rpm, "Drum speed [rpm]");
  cmd->add_option("--fill-mass", o->fill_mass, "Mass of particles to fill [kg] (default 0.0275)");
  cmd->add_option("--fill-rate", o->fill_rate, "Filling rate [kg/s]");
  cmd->add_option("--settle", o->settle, "Settling time after filling [s]");
  cmd->add_option("--rotate", o->rotate, "Rotation time [s]");
  o->contact.add_to(cmd);
  cmd->add_option("--frame-interval", o->frame_interval, "Time between written frames [s]")->capture_default_str();
  cmd->add_option("--frames-from", o->frames_from, "Write frames from this time on [s] (default: rotation start)");
  cmd->add_option("--skip-rotation", o->skip_rotation,
                  "Write frames from this long after the rotation starts [s] (ignored with --frames-from)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the particle factory")->capture_default_str();
  cmd->add_option("--checkpoint-every", o->checkpoint_every,
                  "Write OUT.ckpt every this many simulated seconds (0 = only on interrupt or --stop-at)")
      ->capture_default_str();
  cmd->add_option("--stop-at", o->stop_at,
                  "Stop at this simulated time [s] with a checkpoint (split a long run; continue with --resume)");
  cmd->add_flag("--resume", o->resume,
                "Continue the run named by --out from OUT.ckpt (interrupted or stopped), with the setup stored in it");
  cmd->add_option("--save-bed", o->save_bed,
                  "Also save the settled bed at the rotation start to this file (reuse it with --bed; --rotate 0 "
                  "makes only the bed)");
  cmd->add_option("--bed", o->bed,
                  "Start from a saved bed: no filling or settling, the rotation starts at once (fill, PSD and seed "
                  "come from the bed)");
  cmd->callback([o, cmd]() {
    o->seed_given = cmd->count("--seed") > 0;
    o->protocol_given = cmd->count("--protocol") > 0;
    o->frame_interval_given = cmd->count("--frame-interval") > 0;
    o->skip_given = cmd->count("--skip-rotation") > 0;
    o->checkpoint_given = cmd->count("--checkpoint-every") > 0;
    const int rc = run_drum(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fl::tools
