// flowlayer simulate ledge — the paper's ledge test (§2.2, §3.2, Fig. 5, Table 5) through the one
// driver: options, the protocol's setup and the summary. doc/heap.md.
#include "analysis/io/error.hpp"
#include "dem/setups/ledge.hpp"
#include "sim/checkpoint.hpp"
#include "sim/driver.hpp"
#include "sim/ledge_run.hpp"
#include "sim/run_meta.hpp"
#include "sim/setup_io.hpp"
#include "sim/snapshot.hpp"
#include "tools/commands.hpp"
#include "tools/option_checks.hpp"
#include "tools/run_control.hpp"

#include <fmt/core.h>

#include <memory>
#include <optional>
#include <string>

namespace fl::tools {

namespace {

// ---------------------------------------------------------------------------------------------
// simulate ledge

struct LedgeOptions {
  std::string setup_file;
  std::string protocol = "paper";
  std::string out = "ledge.h5";
  std::optional<double> width_over_d50, max_time, fill_mass;
  ContactOptions contact;
  HeapRunOptions run;                 ///< --frame-interval, --frames-from, --threads
  std::optional<std::uint64_t> seed;  ///< given: over the setup file's seed
  RunControl control;
};

dem::LedgeParams ledge_params(const LedgeOptions& o) {
  dem::LedgeParams p = protocol_params<dem::LedgeParams>(sim::SetupKind::Ledge, o.protocol, o.setup_file);
  if (o.width_over_d50) {
    // Table A.1: the mass (and the rate, for a ~1 s fill) scale with the width.
    const double w = *o.width_over_d50 * dem::kLedgeD50;
    p.fill_mass *= w / p.width;
    p.fill_rate *= w / p.width;
    p.width = w;
  }
  if (o.fill_mass) {
    p.fill_rate *= *o.fill_mass / p.fill_mass;
    p.fill_mass = *o.fill_mass;
  }
  o.contact.apply(p);
  if (o.max_time) p.max_time = *o.max_time;
  p.threads = o.run.threads;
  if (o.seed) p.seed = *o.seed;
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", 0, "simulate ledge", e.what());
  }
  return p;
}

int run_ledge(const LedgeOptions& o) {
  if (resume_finds_complete_run(o.out, o.control)) return 0;
  const std::optional<sim::Checkpoint> resume = load_resume(o.out, o.control);
  dem::LedgeParams p =
      resume ? sim::ledge_from_toml(resume->setup_toml, sim::checkpoint_path(o.out).string() + ":/setup_toml")
             : ledge_params(o);
  p.threads = o.run.threads;
  sim::DriverOptions d =
      driver_options(o.out, o.control, o.run.frame_interval, o.run.frames_from.value_or(p.hatch_time), "ledge");
  d.setup_toml = sim::to_toml(p);
  d.meta = sim::ledge_meta(p, d.setup_toml);
  sim::LedgeRun run(p);
  const dem::System& sys = run.system();
  fmt::print(
      "flowlayer simulate ledge: box {:.0f} x {:.0f} mm (y x z), periodic width {:.2f} mm (W/D50 = {:.3g}), "
      "{:.4g} g at {:.4g} kg/s\n",
      p.length * 1e3, p.height * 1e3, p.width * 1e3, p.width / dem::kLedgeD50, p.fill_mass * 1e3, p.fill_rate);
  fmt::print(
      "  ledge {:.1f} mm high at y = {:.1f} mm; hatch opens at t = {:.3g} s ({:.3g} m/s over {:.0f} mm); stop when "
      "nothing has left for {:.3g} s (cap {:.3g} s)\n",
      p.ledge_height * 1e3, p.ledge_position() * 1e3, p.hatch_time, p.hatch_speed, p.hatch_travel * 1e3, p.quiet_time,
      p.max_time);
  fmt::print("  G = {:.3g} MPa; dt = {:.4g} s ({:.0f} % of Rayleigh); [mu_s, mu_r] = [{:.3f}, {:.3f}]\n",
             p.particle.shear_modulus * 1e-6, sys.dt(), 100.0 * p.timestep_fraction, p.particle_particle.mu_s,
             p.particle_particle.mu_r);
  std::fflush(stdout);
  sim::DriverResult r;
  if (const int rc = drive(run, d, resume, o.control, r); rc >= 0) return rc;
  double mass = 0.0;
  for (double m : sys.particles().mass) mass += m;
  fmt::print("summary:\n");
  fmt::print("  stop             {} at t = {:.4g} s (last particle left at {:.4g} s)\n",
             run.capped() ? "CAPPED (particles still leaving)" : "no particle left for the quiet time", sys.time(),
             run.last_exit_time());
  fmt::print("  retained         {} particles, {:.4g} g\n", sys.particles().size(), mass * 1e3);
  fmt::print("  left the box     {} particles, {:.4g} g (inserted {:.4g} g)\n", run.left_count(), run.left_mass() * 1e3,
             run.factory()->inserted_mass() * 1e3);
  fmt::print("  simulated        {:.4g} s in {} steps of {:.4g} s; wall time {:.1f} s ({:.3g} M particle-steps/s)\n",
             sys.time(), sys.step_count(), sys.dt(), r.wall_s, static_cast<double>(r.particle_steps) / r.wall_s * 1e-6);
  sim::print_contact_resolution(sys);
  fmt::print("  run file         {} ({} frames; the last is the final state)\n", o.out, r.frames);
  return 0;
}

}  // namespace

void register_simulate_ledge(CLI::App& app) {
  CLI::App* sim = app.get_subcommand("simulate");
  {
    auto o = std::make_shared<LedgeOptions>();
    CLI::App* c = sim->add_subcommand("ledge", "The paper's ledge test (Fig. 5, Table 5): fill, settle, hatch, heap");
    c->add_option("--setup-file", o->setup_file, "Setup file (TOML, e.g. datasets/setups/ledge.toml)");
    c->add_option("--protocol", o->protocol,
                  "paper (Table 5), quick (G = 3.3 MPa, 32 % T_R) or reduced (box / 3, W/D50 = 5, G / 100, 25 % T_R, "
                  "short phases)")
        ->capture_default_str();
    c->add_option("--out,-o", o->out, "Run file to write (written atomically)")->capture_default_str();
    c->add_option("--width-over-d50", o->width_over_d50,
                  "Periodic width as W/D50 (D50 = 1.52 mm); mass and rate scale with it (Table A.1)")
        ->check(positive_up_to(1e4, "a width in D50"));
    c->add_option("--fill-mass", o->fill_mass, "Fill mass [kg] (rate scaled to keep the fill time)")
        ->check(positive_up_to(100, "a mass in kg"));
    o->contact.add_to(c);
    c->add_option("--max-time", o->max_time, "Cap on the simulated time [s]")
        ->check(positive_up_to(1e6, "a time in s"));
    o->run.add_to(c);
    c->add_option("--seed", o->seed,
                  "Seed of the particle factory (one per repetition) (default: the setup file's, else 1)");
    o->control.add_to(c);
    c->callback([o, c]() {
      o->control.after_parse(*c);
      const int rc = run_ledge(*o);
      if (rc != 0) throw CLI::RuntimeError(rc);
    });
  }
}

}  // namespace fl::tools
