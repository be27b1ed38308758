// flowlayer simulate — run the DEM core on a setup and write an HDF5 run file.
#include "analysis/io/error.hpp"
#include "analysis/io/runfile.hpp"
#include "dem/setups/drum.hpp"
#include "tools/commands.hpp"
#include "tools/progress.hpp"
#include "tools/snapshot.hpp"

#include <fmt/core.h>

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
  std::optional<double> rpm, fill_mass, fill_rate, settle, rotate, shear_modulus, timestep_fraction, mu_s, mu_r;
  double frame_interval = 0.05;
  std::optional<double> frames_from;
  double skip_rotation = 0.0;
  int threads = 0;
  std::uint64_t seed = 1;
};

/// The protocols the drum runs on. "paper" is Table 7; "quick" is the reduced protocol of the
/// main job (softer G, faster fill, short settling and rotation) — its bias against the paper
/// protocol is measured in datasets/results/ (drum work).
dem::DrumParams drum_protocol(const std::string& name) {
  dem::DrumParams p;
  if (name == "paper") return p;
  if (name == "quick") {
    p.particle.shear_modulus = 3.3e6;  // G/10: time step x sqrt(10)
    p.fill_rate = 0.11;                // 0.25 s fill
    p.fill_time = p.fill_mass / p.fill_rate;
    p.settle_time = 0.25;
    p.rotation_time = 1.0;
    return p;
  }
  throw InputError("", 0, "--protocol", "unknown protocol (choose paper or quick)", name);
}

int run_drum(const SimulateOptions& o) {
  dem::DrumParams p = drum_protocol(o.protocol);
  if (!o.setup_file.empty()) {
    std::ifstream in(o.setup_file);
    if (!in) throw InputError(o.setup_file, 0, "", "cannot open the setup file");
    std::ostringstream text;
    text << in.rdbuf();
    p = drum_from_toml(text.str(), o.setup_file, p);
  }
  if (o.rpm) p.rpm = *o.rpm;
  if (o.fill_mass) p.fill_mass = *o.fill_mass;
  if (o.fill_rate) p.fill_rate = *o.fill_rate;
  if (o.fill_mass || o.fill_rate) p.fill_time = p.fill_mass / p.fill_rate;
  if (o.settle) p.settle_time = *o.settle;
  if (o.rotate) p.rotation_time = *o.rotate;
  if (o.shear_modulus) p.particle.shear_modulus = *o.shear_modulus;
  if (o.timestep_fraction) p.timestep_fraction = *o.timestep_fraction;
  if (o.mu_s) p.particle_particle.mu_s = *o.mu_s;
  if (o.mu_r) p.particle_particle.mu_r = *o.mu_r;
  p.threads = o.threads;
  p.seed = o.seed;
  if (!(o.frame_interval > 0.0))
    throw InputError("", 0, "--frame-interval", "must be > 0 s", std::to_string(o.frame_interval));
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("", 0, "simulate", e.what());
  }

  dem::DrumSim sim = dem::build_drum(p);
  dem::System& sys = *sim.system;
  const std::string toml = drum_to_toml(p);
  const analysis::SetupMeta meta = drum_meta(p, toml);
  const double t_end = p.end_time();
  if (!(o.skip_rotation >= 0.0))
    throw InputError("", 0, "--skip-rotation", "must be >= 0 s", std::to_string(o.skip_rotation));
  const double frames_from = o.frames_from.value_or(p.rotation_start() + o.skip_rotation);

  fmt::print("flowlayer simulate: rotating drum D = {:.1f} mm, W = {:.1f} mm, {:.4g} g of the Table 4 PSD, {} rpm\n",
             p.diameter * 1e3, p.width * 1e3, p.fill_mass * 1e3, p.rpm);
  fmt::print(
      "  protocol '{}': fill {:.3g} s, settle {:.3g} s, rotate {:.3g} s; G = {:.3g} MPa; dt = {:.4g} s "
      "({:.0f} % of Rayleigh)\n",
      o.protocol, p.fill_time, p.settle_time, p.rotation_time, p.particle.shear_modulus * 1e-6, sys.dt(),
      100.0 * p.timestep_fraction);
  fmt::print("  frames every {:.3g} s from t = {:.3g} s to {}\n", o.frame_interval, frames_from, o.out);
  std::fflush(stdout);

  std::filesystem::path out(o.out);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  io::RunFileWriter writer(out, meta);

  g_interrupted = false;
  auto old_handler = std::signal(SIGINT, on_sigint);
  Progress progress("simulate", t_end, "s");
  const auto t0 = std::chrono::steady_clock::now();
  long long particle_steps = 0;
  double next_frame = frames_from;
  const long long steps_total = std::llround(t_end / sys.dt());
  for (long long s = 0; s < steps_total; ++s) {
    if (!sim.factory->done()) sim.factory->insert_due(sys);
    sys.step();
    particle_steps += static_cast<long long>(sys.particles().size());
    if (sys.time() + 0.5 * sys.dt() >= next_frame && sys.particles().size() > 0) {
      sys.check_stable();
      writer.append(snapshot(sys, meta));
      next_frame += o.frame_interval;
    }
    if ((s & 255) == 0) {
      if (g_interrupted) break;
      progress.update(sys.time(), sys.step_count());
    }
  }
  std::signal(SIGINT, old_handler);
  if (g_interrupted) {
    progress.finish(sys.time(), sys.step_count());
    fmt::print(stderr,
               "flowlayer simulate: interrupted at t = {:.4g} s; {} was not touched (partial data in "
               "{}.partial)\n",
               sys.time(), o.out, o.out);
    return 130;
  }
  progress.finish(sys.time(), sys.step_count());
  sys.check_stable();
  const long frames = writer.frames_written();
  writer.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto& part = sys.particles();
  double mass = 0.0;
  for (double m : part.mass) mass += m;
  fmt::print("summary:\n");
  fmt::print("  particles        {} ({:.4g} g inserted of {:.4g} g)\n", part.size(), mass * 1e3, p.fill_mass * 1e3);
  fmt::print("  simulated        {:.4g} s in {} steps of {:.4g} s\n", sys.time(), sys.step_count(), sys.dt());
  fmt::print("  wall time        {:.1f} s ({:.3g} M particle-steps/s)\n", wall,
             static_cast<double>(particle_steps) / wall * 1e-6);
  fmt::print("  contacts at end  {} particle-particle, {} particle-wall\n", sys.last_stats().pair_contacts,
             sys.last_stats().wall_contacts);
  fmt::print("  kinetic energy   {:.4g} J at end\n", sys.kinetic_energy());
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
                  "quick (G = 3.3 MPa, 0.25 s fill, 0.25 s settle, 1 s rotation)")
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
  cmd->add_option("--shear-modulus", o->shear_modulus, "Particle shear modulus G [Pa]");
  cmd->add_option("--timestep-fraction", o->timestep_fraction, "Time step as a fraction of the Rayleigh time");
  cmd->add_option("--mu-s", o->mu_s, "Particle-particle static friction");
  cmd->add_option("--mu-r", o->mu_r, "Particle-particle rolling friction");
  cmd->add_option("--frame-interval", o->frame_interval, "Time between written frames [s]")->capture_default_str();
  cmd->add_option("--frames-from", o->frames_from, "Write frames from this time on [s] (default: rotation start)");
  cmd->add_option("--skip-rotation", o->skip_rotation,
                  "Write frames from this long after the rotation starts [s] (ignored with --frames-from)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads (0 = all cores)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the particle factory")->capture_default_str();
  cmd->callback([o]() {
    const int rc = run_drum(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fl::tools
