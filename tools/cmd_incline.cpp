// flowlayer simulate incline — the paper's inclined surface test (§2.2, §3.4, Fig. 7, Table 9)
// through the one driver: options, the protocol's setup and the summary. doc/heap.md.
#include "analysis/io/error.hpp"
#include "dem/setups/incline.hpp"
#include "sim/checkpoint.hpp"
#include "sim/driver.hpp"
#include "sim/incline_run.hpp"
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
// simulate incline

struct InclineOptions {
  std::string setup_file;
  std::string protocol = "paper";
  std::string out = "incline.h5";
  std::optional<double> rate, periodic_width, fill_mass, tilt_angle, after_tilt;
  ContactOptions contact;
  HeapRunOptions run;                 ///< --frame-interval, --frames-from, --threads
  std::optional<std::uint64_t> seed;  ///< given: over the setup file's seed
  RunControl control;
};

dem::InclineParams incline_params(const InclineOptions& o) {
  dem::InclineParams p = protocol_params<dem::InclineParams>(sim::SetupKind::Incline, o.protocol, o.setup_file);
  if (o.rate) p.tilt_rate_deg = *o.rate;
  if (o.periodic_width) {
    // The slice holds the bin's mass per width (fill rate scaled alike).
    const double f = *o.periodic_width / (p.periodic_width > 0.0 ? p.periodic_width : p.bin_width);
    p.periodic_width = *o.periodic_width;
    p.fill_mass *= f;
    p.fill_rate *= f;
  }
  if (o.fill_mass) {
    p.fill_rate *= *o.fill_mass / p.fill_mass;
    p.fill_mass = *o.fill_mass;
  }
  o.contact.apply(p);
  if (o.tilt_angle) p.tilt_angle_deg = *o.tilt_angle;
  if (o.after_tilt) p.after_tilt = *o.after_tilt;
  p.threads = o.run.threads;
  if (o.seed) p.seed = *o.seed;
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", 0, "simulate incline", e.what());
  }
  return p;
}

void print_incline_summary(sim::InclineRun& run, const dem::System& sys, const sim::DriverResult& r,
                           const std::string& out) {
  const dem::InclineParams& p = run.params();
  double m_surface = 0.0, m_receiver = 0.0, m_other = 0.0;
  const auto& part = sys.particles();
  for (std::size_t i = 0; i < part.size(); ++i) {
    switch (dem::incline_place(p, part.position[i], sys.time())) {
      case dem::InclinePlace::Surface:
        m_surface += part.mass[i];
        break;
      case dem::InclinePlace::Receiver:
        m_receiver += part.mass[i];
        break;
      case dem::InclinePlace::Lost:
        m_other += part.mass[i];
        break;
    }
  }
  fmt::print("summary:\n");
  fmt::print("  inserted         {:.4g} g ({} particles)\n", run.factory()->inserted_mass() * 1e3,
             run.factory()->inserted_count());
  fmt::print("  on the surface   {:.4g} g; in the receiving bin {:.4g} g; elsewhere {:.4g} g; escaped {} ({:.4g} g)\n",
             m_surface * 1e3, m_receiver * 1e3, m_other * 1e3, run.escaped(), run.escaped_mass() * 1e3);
  fmt::print("  simulated        {:.4g} s in {} steps of {:.4g} s; wall time {:.1f} s\n", sys.time(), sys.step_count(),
             sys.dt(), r.wall_s);
  sim::print_contact_resolution(sys);
  fmt::print("  run file         {} ({} frames)\n", out, r.frames);
}

int run_incline(const InclineOptions& o) {
  if (resume_finds_complete_run(o.out, o.control)) return 0;
  const std::optional<sim::Checkpoint> resume = load_resume(o.out, o.control);
  dem::InclineParams p =
      resume ? sim::incline_from_toml(resume->setup_toml, sim::checkpoint_path(o.out).string() + ":/setup_toml")
             : incline_params(o);
  p.threads = o.run.threads;
  sim::DriverOptions d =
      driver_options(o.out, o.control, o.run.frame_interval, o.run.frames_from.value_or(p.hatch_time()), "incline");
  d.setup_toml = sim::to_toml(p);
  d.meta = sim::incline_meta(p, d.setup_toml);
  sim::InclineRun run(p);
  const dem::System& sys = run.system();
  fmt::print("flowlayer simulate incline: {:.4g} g, {}; tilt {:.3g} deg/s to {:.3g} deg ({:.3g} s), {:.3g} s in all\n",
             p.fill_mass * 1e3,
             p.periodic_width > 0.0 ? fmt::format("periodic slice {:.1f} mm wide", p.periodic_width * 1e3)
                                    : std::string("full width with side walls"),
             p.tilt_rate_deg, p.tilt_angle_deg, p.tilt_time(), p.end_time());
  fmt::print("  hatch at t = {:.3g} s, tilt from {:.3g} s; G = {:.3g} MPa; dt = {:.4g} s ({:.0f} % of Rayleigh)\n",
             p.hatch_time(), p.tilt_start(), p.particle.shear_modulus * 1e-6, sys.dt(), 100.0 * p.timestep_fraction);
  std::fflush(stdout);
  sim::DriverResult r;
  if (const int rc = drive(run, d, resume, o.control, r); rc >= 0) return rc;
  print_incline_summary(run, sys, r, o.out);
  return 0;
}

}  // namespace

void register_simulate_incline(CLI::App& app) {
  CLI::App* sim = app.get_subcommand("simulate");
  {
    auto o = std::make_shared<InclineOptions>();
    CLI::App* c =
        sim->add_subcommand("incline", "The paper's inclined surface test (Fig. 7, Table 9): bin, hatch, tilt");
    c->add_option("--setup-file", o->setup_file, "Setup file (TOML, e.g. datasets/setups/incline.toml)");
    c->add_option("--protocol", o->protocol,
                  "paper (Table 9), quick (G = 3.3 MPa, 45 % T_R) or reduced (lengths / 3, periodic 7.6 mm slice, G / "
                  "100, 38 % T_R)")
        ->capture_default_str();
    c->add_option("--out,-o", o->out, "Run file to write (written atomically)")->capture_default_str();
    c->add_option("--rate", o->rate, "Tilting rate [deg/s] (0.556 or 1.90)")
        ->check(positive_up_to(1000, "a tilting rate in deg/s"));
    c->add_option("--periodic-width", o->periodic_width,
                  "Reduction: a periodic slice of this width [m] instead of the walled channel (mass scaled)")
        ->check(in_range(0, 10, "a width in m, 0 = the walled channel"));
    c->add_option("--fill-mass", o->fill_mass, "Fill mass [kg] (rate scaled to keep the fill time)")
        ->check(positive_up_to(100, "a mass in kg"));
    c->add_option("--tilt-angle", o->tilt_angle, "Final tilt angle [deg] (default 39.9 = 21 s at 1.90 deg/s)")
        ->check(positive_up_to(80, "an angle in deg"));
    c->add_option("--after-tilt", o->after_tilt, "Time after the tilt stops [s]")
        ->check(in_range(0, 1e6, "a time in s"));
    o->contact.add_to(c);
    o->run.add_to(c);
    c->add_option("--seed", o->seed, "Seed of the particle factory (default: the setup file's, else 1)");
    o->control.add_to(c);
    c->callback([o, c]() {
      o->control.after_parse(*c);
      const int rc = run_incline(*o);
      if (rc != 0) throw CLI::RuntimeError(rc);
    });
  }
}

}  // namespace fl::tools
