// flowlayer CLI — `simulate ledge`, `simulate incline`, `kpi ledge`, `kpi incline`: the ledge
// test and the inclined surface test of the paper (§2.2, §3.2, §3.4), their heap KPIs (sAoR;
// Psi_1, Psi_3, Psi_2, Psi_max) with mean +- 95 % CI over repetitions. doc/heap.md.
#include "analysis/heap.hpp"
#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/io/runfile.hpp"
#include "analysis/kpi/compare.hpp"
#include "analysis/kpi/heap.hpp"
#include "analysis/kpi/measured.hpp"
#include "analysis/kpi/stats.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"
#include "sim/checkpoint.hpp"
#include "sim/driver.hpp"
#include "sim/incline_run.hpp"
#include "sim/ledge_run.hpp"
#include "sim/progress.hpp"
#include "sim/run_meta.hpp"
#include "sim/setup_io.hpp"
#include "sim/snapshot.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"
#include "tools/run_control.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fl::tools {

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// simulate ledge

struct LedgeOptions {
  std::string setup_file;
  std::string protocol = "paper";
  std::string out = "ledge.h5";
  std::optional<double> width_over_d50, max_time, fill_mass;
  ContactOptions contact;
  double frame_interval = 0.1;
  std::optional<double> frames_from;
  int threads = 0;
  std::uint64_t seed = 1;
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
  p.threads = o.threads;
  p.seed = o.seed;
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError("command line", 0, "simulate ledge", e.what());
  }
  return p;
}

/// The driver's options for a heap setup's run (frames from `first_frame` on).
sim::DriverOptions driver_options(const std::string& out, const RunControl& c, double frame_interval,
                                  double first_frame, const char* verb) {
  if (!(frame_interval > 0.0))
    throw InputError("command line", 0, "--frame-interval", "must be > 0 s", std::to_string(frame_interval));
  c.check();
  sim::DriverOptions d;
  d.out = out;
  d.frame_interval = frame_interval;
  d.first_frame = first_frame;
  d.checkpoint_every = c.checkpoint_every;
  d.stop_at = c.stop_at;
  d.overwrite = c.overwrite;
  d.verb = verb;
  return d;
}

/// Run (or resume) a heap setup through the driver; on a stop or a signal, print where the
/// frames are and the resume command. Returns the exit status, or -1 for a complete run.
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

std::optional<sim::Checkpoint> load_resume(const std::string& out, const RunControl& c) {
  if (!c.resume) return std::nullopt;
  return sim::load_checkpoint(sim::checkpoint_path(out), "checkpoint");
}

int run_ledge(const LedgeOptions& o) {
  const std::optional<sim::Checkpoint> resume = load_resume(o.out, o.control);
  dem::LedgeParams p =
      resume ? sim::ledge_from_toml(resume->setup_toml, sim::checkpoint_path(o.out).string() + ":/setup_toml")
             : ledge_params(o);
  p.threads = o.threads;
  sim::DriverOptions d =
      driver_options(o.out, o.control, o.frame_interval, o.frames_from.value_or(p.hatch_time), "ledge");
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

// ---------------------------------------------------------------------------------------------
// simulate incline

struct InclineOptions {
  std::string setup_file;
  std::string protocol = "paper";
  std::string out = "incline.h5";
  std::optional<double> rate, periodic_width, fill_mass, tilt_angle, after_tilt;
  ContactOptions contact;
  double frame_interval = 0.1;
  std::optional<double> frames_from;
  int threads = 0;
  std::uint64_t seed = 1;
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
  p.threads = o.threads;
  p.seed = o.seed;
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
  const std::optional<sim::Checkpoint> resume = load_resume(o.out, o.control);
  dem::InclineParams p =
      resume ? sim::incline_from_toml(resume->setup_toml, sim::checkpoint_path(o.out).string() + ":/setup_toml")
             : incline_params(o);
  p.threads = o.threads;
  sim::DriverOptions d =
      driver_options(o.out, o.control, o.frame_interval, o.frames_from.value_or(p.hatch_time()), "incline");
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

// ---------------------------------------------------------------------------------------------
// kpi ledge / kpi incline: options and printing; the KPIs are fl::kpi (analysis/kpi/heap.hpp).

/// Compare simulated means (+- CI) with every entry of the measured/reference files that has
/// this setup and KPI name and whose numeric conditions include `where` (datasets/measured/,
/// loaded through fl::kpi::load_measured; the paper's numbers are never re-typed here): one
/// table per file, as every `kpi` verb prints it (analysis/kpi/compare.hpp).
void compare(const std::vector<std::string>& files, const std::string& setup,
             const std::vector<std::pair<std::string, kpi::MeanCI>>& sims, const std::map<std::string, double>& where) {
  for (const std::string& file : files) {
    const kpi::MeasuredData data = kpi::load_measured(file);
    std::string out = kpi::comparison_header(file, data);
    for (const auto& [name, sim] : sims) {
      int matched = 0;
      for (const kpi::MeasuredKpi* k : data.find(name, where)) {
        if (k->setup != setup) continue;
        ++matched;
        std::string label = name;
        if (!k->condition.empty()) label += " " + k->condition;
        if (k->attributes.count("table")) label += " (Tab. " + k->attributes.at("table") + ")";
        out += kpi::comparison_row(label, sim, *k);
      }
      if (matched == 0)
        out += kpi::comparison_missing(name, "no " + setup + " entry for these conditions in this file");
    }
    fmt::print("{}", out);
  }
}

std::string ci_text(const kpi::MeanCI& m) {
  return m.half_width ? fmt::format("{:.2f} +- {:.2f} deg (n = {})", m.mean, *m.half_width, m.n)
                      : fmt::format("{:.2f} deg (n = 1, no CI)", m.mean);
}

struct LedgeKpiOptions {
  std::vector<std::string> runs;
  kpi::LedgeKpiOptions opt;
  std::string profile_out;
  std::vector<std::string> compare;
};

int kpi_ledge(const LedgeKpiOptions& o) {
  std::vector<double> angles;
  std::string profiles = kpi::kLedgeProfileHeader;
  fmt::print("flowlayer kpi ledge: sAoR = atan|slope| of the least-squares line through the heap surface\n");
  for (const std::string& path : o.runs) {
    const kpi::LedgeKpi k = kpi::ledge_kpi(path, o.opt);
    angles.push_back(k.saor_deg());
    fmt::print(
        "  {}: t = {:.3g} s, {} particles, window y = {:.1f}..{:.1f} mm, {} bins: sAoR = {:.2f} deg (rmse {:.2f} mm)\n",
        path, k.time, k.particles, k.window.lo * 1e3, k.window.hi * 1e3, k.fit.profile.size(), k.saor_deg(),
        k.fit.line.rmse * 1e3);
    profiles += kpi::ledge_profile_rows(path, k);
  }
  const kpi::MeanCI m = kpi::mean_ci(angles);
  fmt::print("  sAoR   {}\n", ci_text(m));
  compare(o.compare, "ledge", {{"sAoR", m}}, {});
  if (!o.profile_out.empty()) write_file_atomic(o.profile_out, profiles, "--profile-out");
  return 0;
}

struct InclineKpiOptions {
  std::vector<std::string> runs;
  kpi::InclineKpiOptions opt;
  std::string profile_out;
  std::vector<std::string> compare;
};

int kpi_incline(const InclineKpiOptions& o) {
  std::vector<double> psi1, psi3, psi2, psimax, rates;
  std::string profiles = kpi::kInclineProfileHeader;
  fmt::print(
      "flowlayer kpi incline: Psi_1 (full heap at the tilt start), Psi_3 (central {:.0f} % of the receiving "
      "bin, final frame), Psi_2 / Psi_max from the discharge history (not for validation)\n",
      100.0 * o.opt.psi3_fraction);
  for (const std::string& path : o.runs) {
    const kpi::InclineKpi k = kpi::incline_kpi(path, o.opt);
    profiles += k.profile_rows;
    psi1.push_back(k.psi1);
    psi3.push_back(k.psi3);
    rates.push_back(k.rate);
    if (k.discharge.psi2_deg) psi2.push_back(*k.discharge.psi2_deg);
    if (k.discharge.psi_max_deg) psimax.push_back(*k.discharge.psi_max_deg);
    fmt::print("  {} ({:.3g} deg/s): Psi_1 = {:.2f}, Psi_3 = {:.2f}, Psi_2 = {}, Psi_max = {}\n", path, k.rate, k.psi1,
               k.psi3, k.discharge.psi2_deg ? fmt::format("{:.2f}", *k.discharge.psi2_deg) : "none",
               k.discharge.psi_max_deg ? fmt::format("{:.2f}", *k.discharge.psi_max_deg) : "none");
    if (k.psi3_falling) {
      const analysis::FallingFlank& ff = *k.psi3_falling;
      fmt::print(
          "    receiving bin: the window's surface is highest at x = {:.1f} mm ({:.0f} % of the bin's length); from "
          "there on it falls at {:.2f} deg ({} bins)\n",
          ff.peak_s * 1e3, 100.0 * k.psi3_peak_fraction, ff.angle_deg, ff.bins);
    }
    if (k.psi3_peak) {
      const analysis::PeakFlanks& pk = *k.psi3_peak;
      fmt::print(
          "    note: the receiving-bin surface peaks inside the Psi_3 window (x = {:.1f} mm), so the one line "
          "averages two flanks: upstream {:.2f} deg, downstream {:.2f} deg (--profile-out shows the surface)\n",
          pk.peak_s * 1e3, pk.low_side_deg, pk.high_side_deg);
    }
  }
  const auto m1 = kpi::mean_ci(psi1), m3 = kpi::mean_ci(psi3);
  fmt::print("  Psi_1   {}\n", ci_text(m1));
  fmt::print("  Psi_3   {}\n", ci_text(m3));
  if (!psi2.empty()) fmt::print("  Psi_2   {}\n", ci_text(kpi::mean_ci(psi2)));
  if (!psimax.empty()) fmt::print("  Psi_max {}\n", ci_text(kpi::mean_ci(psimax)));
  const std::map<std::string, double> where{{"tilt_rate_deg_s", rates.front()}};
  for (double r : rates)
    if (std::abs(r - rates.front()) > 1e-9)
      fmt::print("  note: the runs mix tilting rates; the comparison uses {:.3g} deg/s\n", rates.front());
  compare(o.compare, "incline", {{"Psi1", m1}, {"Psi3", m3}}, where);
  if (!o.profile_out.empty()) write_file_atomic(o.profile_out, profiles, "--profile-out");
  return 0;
}

}  // namespace

void register_heap_commands(CLI::App& app) {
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
                  "Periodic width as W/D50 (D50 = 1.52 mm); mass and rate scale with it (Table A.1)");
    c->add_option("--fill-mass", o->fill_mass, "Fill mass [kg] (rate scaled to keep the fill time)");
    o->contact.add_to(c);
    c->add_option("--max-time", o->max_time, "Cap on the simulated time [s]");
    c->add_option("--frame-interval", o->frame_interval, "Time between frames [s]")->capture_default_str();
    c->add_option("--frames-from", o->frames_from, "Write frames from this time on [s] (default: hatch time)");
    c->add_option("--threads", o->threads, "OpenMP threads (0 = all cores)")->capture_default_str();
    c->add_option("--seed", o->seed, "Seed of the particle factory (one per repetition)")->capture_default_str();
    o->control.add_to(c);
    c->callback([o, c]() {
      o->control.checkpoint_given = c->count("--checkpoint-every") > 0;
      if (o->control.resume) reject_with_resume(*c);
      const int rc = run_ledge(*o);
      if (rc != 0) throw CLI::RuntimeError(rc);
    });
  }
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
    c->add_option("--rate", o->rate, "Tilting rate [deg/s] (0.556 or 1.90)");
    c->add_option("--periodic-width", o->periodic_width,
                  "Reduction: a periodic slice of this width [m] instead of the walled channel (mass scaled)");
    c->add_option("--fill-mass", o->fill_mass, "Fill mass [kg] (rate scaled to keep the fill time)");
    c->add_option("--tilt-angle", o->tilt_angle, "Final tilt angle [deg] (default 39.9 = 21 s at 1.90 deg/s)");
    c->add_option("--after-tilt", o->after_tilt, "Time after the tilt stops [s]");
    o->contact.add_to(c);
    c->add_option("--frame-interval", o->frame_interval, "Time between frames [s]")->capture_default_str();
    c->add_option("--frames-from", o->frames_from, "Write frames from this time on [s] (default: hatch time)");
    c->add_option("--threads", o->threads, "OpenMP threads (0 = all cores)")->capture_default_str();
    c->add_option("--seed", o->seed, "Seed of the particle factory")->capture_default_str();
    o->control.add_to(c);
    c->callback([o, c]() {
      o->control.checkpoint_given = c->count("--checkpoint-every") > 0;
      if (o->control.resume) reject_with_resume(*c);
      const int rc = run_incline(*o);
      if (rc != 0) throw CLI::RuntimeError(rc);
    });
  }
  CLI::App* kpi = app.get_subcommand("kpi");
  {
    auto o = std::make_shared<LedgeKpiOptions>();
    CLI::App* c = kpi->add_subcommand("ledge", "Static angle of repose of ledge runs (mean +- 95 % CI)");
    c->add_option("runs", o->runs, "Ledge run files (repetitions); the last frame of each is used")->required();
    c->add_option("--window-lo", o->opt.window_lo, "Fit window start, fraction of back plate -> ledge")
        ->capture_default_str();
    c->add_option("--window-hi", o->opt.window_hi, "Fit window end, fraction of back plate -> ledge")
        ->capture_default_str();
    c->add_option("--bin-width", o->opt.bin_width,
                  "Surface bin width [m] (default 2 D50 of the run's PSD: 3.04 mm for Table 4)");
    c->add_option("--max-speed", o->opt.max_speed, "Ignore particles faster than this [m/s]");
    c->add_option("--profile-out", o->profile_out, "CSV of the surface bins and the fitted line");
    c->add_option("--compare", o->compare,
                  "Measured/reference TOML(s), e.g. datasets/measured/table1_ledge_drum.toml "
                  "datasets/measured/reference_paper_simulations.toml");
    c->callback([o]() {
      const kpi::LedgeKpiOptions& k = o->opt;
      if (!(k.window_lo >= 0.0 && k.window_lo < k.window_hi && k.window_hi <= 1.0))
        throw InputError("command line", 0, "--window-lo/--window-hi", "need 0 <= lo < hi <= 1",
                         std::to_string(k.window_lo) + ", " + std::to_string(k.window_hi));
      kpi_ledge(*o);
    });
  }
  {
    auto o = std::make_shared<InclineKpiOptions>();
    CLI::App* c = kpi->add_subcommand("incline", "Psi_1, Psi_3 (and Psi_2, Psi_max) of inclined-surface runs");
    c->add_option("runs", o->runs, "Incline run files (repetitions)")->required();
    c->add_option("--psi3-fraction", o->opt.psi3_fraction, "Central fraction of the receiving bin for Psi_3")
        ->capture_default_str();
    c->add_option("--bin-width", o->opt.bin_width,
                  "Surface bin width [m] (default 2 D50 of the run's PSD: 3.04 mm for Table 4)");
    c->add_option("--initiation-fraction", o->opt.initiation_fraction,
                  "Psi_2: passed mass fraction that marks flow initiation")
        ->capture_default_str();
    c->add_option("--collapse-rate-fraction", o->opt.collapse_rate_fraction,
                  "Psi_max: fraction of the peak discharge rate that marks the collapse")
        ->capture_default_str();
    c->add_option("--profile-out", o->profile_out,
                  "CSV of both surfaces (Psi_1 at the tilt start, the whole receiving bin at the end): bins, fit "
                  "window, fitted line");
    c->add_option("--compare", o->compare,
                  "Measured/reference TOML(s), e.g. datasets/measured/table2_inclined_surface.toml "
                  "datasets/measured/reference_paper_simulations.toml");
    c->callback([o]() { kpi_incline(*o); });
  }
}

}  // namespace fl::tools
