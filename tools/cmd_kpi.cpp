// flowlayer CLI — `kpi drum`: GranuDrum-style cohesive index, dynamic angle and free surface of
// drum runs (kpi::drum_run_kpis), mean +- 95 % CI over repetitions, comparison with measured
// data. Conventions: doc/kpi.md.
#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/io/series.hpp"
#include "analysis/kpi/compare.hpp"
#include "analysis/kpi/drum.hpp"
#include "analysis/kpi/drum_run.hpp"
#include "analysis/kpi/measured.hpp"
#include "analysis/kpi/stats.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace fl::tools {

namespace {

using fl::InputError;

std::string fmt_num(double v, int prec = 4) { return std::isfinite(v) ? fmt::format("{:.{}g}", v, prec) : "undefined"; }
using kpi::format_ci;

// ---------------------------------------------------------------------------------------------
// kpi drum

struct KpiArgs {
  std::vector<std::string> files;
  std::vector<std::vector<std::string>> repetitions;
  int image_px = 800;
  double crop = 0.10;
  long frames = 0;
  std::optional<double> from, to;
  int windows = 1;
  std::string profile_out;
  std::string compare;
  std::optional<double> rpm;
  std::string out;
  int segments = 4;
  std::string format = "auto";
  std::optional<double> density, dt;
  double length_scale = 1.0;
  std::optional<double> drum_radius;
  std::string drum_center;
};

/// The library's options from the command line (the reader, a drum for files without one, the
/// image); fl::InputError naming the option.
kpi::DrumRunKpiOptions run_options(const KpiArgs& a) {
  kpi::DrumRunKpiOptions o;
  o.read.format = io::parse_format(a.format);
  o.read.density = a.density;
  o.read.timestep = a.dt;
  o.read.length_scale = a.length_scale;
  if (a.drum_radius) {
    analysis::SetupMeta m;
    m.kind = "drum";
    m.drum_radius = *a.drum_radius;
    if (!a.drum_center.empty()) {
      const auto c = a.drum_center.find(',');
      if (c == std::string::npos) throw InputError(kCmdLine, 0, "--drum-center", "expected X,Z", a.drum_center);
      m.drum_center_x = parse_number(a.drum_center.substr(0, c), "--drum-center");
      m.drum_center_z = parse_number(a.drum_center.substr(c + 1), "--drum-center");
    }
    o.read.setup = m;
  }
  o.kpi.image_px = a.image_px;
  o.kpi.crop = a.crop;
  o.kpi.frames = a.frames;
  o.kpi.piecewise_segments = a.segments;
  try {
    o.kpi.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(kCmdLine, 0, "--image-px/--crop/--frames/--segments", e.what());
  }
  o.from = a.from;
  o.to = a.to;
  o.windows = a.windows;
  o.skip_start_up = true;
  return o;
}

/// The repetitions (io::group_repetitions): each of our run files among FILE..., the other FILE
/// arguments together as one series, then each --repetition as one series.
std::vector<std::vector<std::string>> repetitions(const KpiArgs& a) {
  return io::group_repetitions(a.files, a.repetitions, io::parse_format(a.format));
}

/// The line saying which frames the start-up took, or a warning when a given window holds it.
void report_start_up(const std::vector<kpi::DrumRunKpi>& runs) {
  for (const auto& r : runs) {
    if (!r.steady_from) continue;
    if (r.start_up_skipped) {
      fmt::print(
          "  start-up left out: {}: frames before t = {:.4g} s (rotation start + spin-up + max({} s, 1/6 revolution); "
          "doc/kpi.md); --from sets the window\n",
          r.run, *r.steady_from, kpi::kStartUpMinSeconds);
    } else if (r.kpi.frame_times.front() < *r.steady_from - 1e-12) {
      fmt::print(stderr,
                 "flowlayer kpi drum: warning: {}: the window holds start-up frames (from t = {:.4g} s; the bed is in "
                 "its regime from t = {:.4g} s, doc/kpi.md)\n",
                 r.run, r.kpi.frame_times.front(), *r.steady_from);
    }
  }
}

void run_kpi_drum(const KpiArgs& a) {
  if (a.windows < 1) throw InputError(kCmdLine, 0, "--windows", "must be >= 1", std::to_string(a.windows));
  if (a.windows > 1 && !(a.from && a.to && *a.to > *a.from))
    throw InputError(kCmdLine, 0, "--windows", "needs --from and --to (to > from): the range it splits");
  const kpi::DrumRunKpiOptions o = run_options(a);
  std::vector<kpi::DrumRunKpi> runs;
  for (const auto& rep : repetitions(a))
    for (auto& r : kpi::drum_run_kpis(rep, o)) runs.push_back(std::move(r));
  // rpm: --rpm, else the run files' setup.
  std::optional<double> rpm = a.rpm;
  if (!rpm) {
    for (const auto& r : runs) {
      if (!r.rpm) continue;
      if (rpm && std::abs(*rpm - *r.rpm) > 1e-9) {
        throw InputError(r.run, 0, "setup_toml: rpm", fmt::format("differs from the first file's {} rpm", *rpm),
                         fmt::format("{}", *r.rpm));
      }
      rpm = r.rpm;
    }
  }
  const auto& r0 = runs.front().kpi;
  fmt::print("flowlayer kpi drum: D = {:.2f} mm, image {} px across D ({:.4g} mm/px), crop {:.3g} %, rpm {}\n",
             2e3 * r0.geometry.radius, r0.image_px, 2e3 * r0.geometry.radius / r0.image_px, 100.0 * r0.crop,
             rpm ? fmt_num(*rpm) : "unknown");
  fmt::print(
      "  convention: Jenkins granudrum_analysis (find-first interface, CoI in 800-px units, dAoR over D/5 "
      "about the axis); doc/kpi.md\n");
  report_start_up(runs);
  const bool steps = std::any_of(runs.begin(), runs.end(), [](const auto& r) { return r.time_in_steps; });
  fmt::print("  {:<40} {:>7} {:>16} {:>9} {:>11} {:>12}\n", "file", "frames", steps ? "t [steps]" : "t [s]", "CoI",
             "dAoR [deg]", "line [deg]");
  std::vector<double> coi, daor;
  for (const auto& rr : runs) {
    const auto& r = rr.kpi;
    fmt::print("  {:<40} {:>7} {:>16} {:>9} {:>11} {:>12}\n", rr.run,
               fmt::format("{}/{}", r.frames_used, r.frames_seen),
               fmt::format("{:.4g}..{:.4g}", r.frame_times.front(), r.frame_times.back()), fmt_num(r.coi),
               fmt_num(r.daor_deg), fmt_num(r.line_angle_deg));
    coi.push_back(r.coi);
    if (std::isfinite(r.daor_deg)) daor.push_back(r.daor_deg);
    if (r.piecewise) {
      std::string seg;
      for (std::size_t k = 0; k + 1 < r.piecewise->knot_x.size(); ++k) {
        seg += fmt::format("{}{:.1f}", k ? ", " : "", -std::atan(r.piecewise->slope(k)) * 180.0 / std::numbers::pi);
      }
      fmt::print("  {:<40} free surface: piecewise-linear segment angles [deg] (left to right): {}\n", "", seg);
    }
  }
  if (runs.size() > 1) {
    const auto c = kpi::mean_ci(coi);
    fmt::print("  mean ± 95 % CI over {} repetitions (Student t, n-1 = {}): CoI {}", runs.size(), runs.size() - 1,
               format_ci(c.mean, c.half_width));
    if (daor.size() > 1) {
      const auto d = kpi::mean_ci(daor);
      fmt::print(", dAoR {} deg", format_ci(d.mean, d.half_width));
    }
    fmt::print("\n");
  }
  if (!a.compare.empty()) {
    const auto m = kpi::load_measured(a.compare);
    if (!rpm) throw InputError(kCmdLine, 0, "--rpm", "needed for --compare: the run files give no rpm");
    fmt::print("{}", kpi::comparison_header(a.compare, m));
    const auto mc = m.find("CoI", {{"rpm", *rpm}});
    if (mc.empty()) throw InputError(a.compare, 0, "CoI", fmt::format("no entry for rpm = {}", *rpm));
    if (mc.size() > 1)
      throw InputError(a.compare, mc[1]->line, "CoI", fmt::format("several entries for rpm = {}", *rpm));
    fmt::print("{}", kpi::comparison_row(fmt::format("CoI @ {} rpm", fmt_num(*rpm)), kpi::mean_ci(coi), *mc.front()));
    const auto md = m.find("dAoR", {{"rpm", *rpm}});
    if (md.size() == 1 && !daor.empty()) {
      fmt::print("{}",
                 kpi::comparison_row(fmt::format("dAoR @ {} rpm", fmt_num(*rpm)), kpi::mean_ci(daor), *md.front()));
    } else {
      fmt::print("{}", kpi::comparison_missing(
                           "dAoR", "no measured value in this file (the paper does not use the dAoR as a KPI, §2.2)"));
    }
  }
  if (!a.profile_out.empty()) {
    std::string s = kpi::kDrumProfileHeader;
    for (std::size_t k = 0; k < runs.size(); ++k) s += kpi::drum_profile_rows(k, runs[k].kpi);
    write_file_atomic(a.profile_out, s, "--profile-out");
  }
  if (!a.out.empty()) {
    std::string s = "file,rpm,frames_used,frames_seen,t_first,t_last,image_px,crop,coi,daor_deg,line_angle_deg\n";
    for (const auto& rr : runs) {
      const auto& r = rr.kpi;
      s += fmt::format("{},{},{},{},{:.9g},{:.9g},{},{:.9g},{:.9g},{},{:.9g}\n", rr.run,
                       rpm ? fmt::format("{:.9g}", *rpm) : "", r.frames_used, r.frames_seen, r.frame_times.front(),
                       r.frame_times.back(), r.image_px, r.crop, r.coi,
                       std::isfinite(r.daor_deg) ? fmt::format("{:.9g}", r.daor_deg) : "", r.line_angle_deg);
    }
    write_file_atomic(a.out, s, "--out");
  }
}

}  // namespace

void register_kpi_commands(CLI::App& app) {
  // kpi ---------------------------------------------------------------------------------------
  auto* kpi_cmd = app.add_subcommand("kpi", "KPIs of runs as the instruments measure them (drum: CoI, dAoR)");
  kpi_cmd->require_subcommand(1);
  {
    auto a = std::make_shared<KpiArgs>();
    auto* c =
        kpi_cmd->add_subcommand("drum",
                                "GranuDrum-style cohesive index and dynamic angle of repose of drum runs (several "
                                "repetitions: mean ± 95 % CI over them)");
    c->add_option("FILE", a->files,
                  "Each of our drum run files (.h5) is one repetition; other codes' files (LIGGGHTS/LAMMPS dumps, "
                  "EDEM CSV) and directories of them are together one run, its frames in time order");
    c->add_option("--repetition", a->repetitions,
                  "FILES... of one repetition (files or directories: one run, frames in time order); give it once "
                  "per repetition")
        ->expected(1, -1);
    c->add_option("--image-px", a->image_px, "Image size: pixels across the drum diameter (default 800)");
    c->add_option("--crop", a->crop, "Fraction of the diameter cropped at the drum edge (default 0.10)");
    c->add_option("--frames", a->frames, "Use N evenly spaced frames (default 0 = all)");
    c->add_option("--from", a->from,
                  "[s] first frame time used (default: the run's setup's end of the start-up, rotation start + "
                  "max(0.5 s, 1/6 revolution), else the first frame)");
    c->add_option("--to", a->to, "[s] last frame time used");
    c->add_option("--windows", a->windows,
                  "Split [--from, --to] of each file into K consecutive windows, each one repetition (mean ± 95 % "
                  "CI over them)");
    c->add_option("--profile-out", a->profile_out,
                  "Write the averaged free surface (m) with cubic and piecewise-linear fits to this CSV");
    c->add_option("--segments", a->segments, "Segments of the piecewise-linear surface fit (default 4)");
    c->add_option("--compare", a->compare, "Measured-data TOML, e.g. datasets/measured/table1_ledge_drum.toml");
    c->add_option("--rpm", a->rpm, "Drum speed [rpm] for --compare (default: the run file's setup)");
    c->add_option("--out", a->out, "Also write the per-repetition results to this CSV");
    c->add_option("--format", a->format, "Input format: auto, run, liggghts, edem");
    c->add_option("--density", a->density, "[kg/m^3] particle density for dumps/CSV without a mass column");
    c->add_option("--dt", a->dt, "[s] LIGGGHTS/LAMMPS time step: frame time = TIMESTEP * dt (needed for --from/--to)");
    c->add_option("--length-scale", a->length_scale, "[m per file unit] for dumps/CSV in other units");
    c->add_option("--drum-radius", a->drum_radius, "[m] drum inner radius, for files without drum setup metadata");
    c->add_option("--drum-center", a->drum_center, "[m] drum axis X,Z (default 0,0; with --drum-radius)");
    c->footer(
        "--out CSV columns (units): file [path, or FIRST .. LAST (N files) of a series], rpm [rpm], frames_used, "
        "frames_seen [count], t_first, t_last [s; TIMESTEP step number for a dump read without --dt], image_px [px "
        "across D], crop [fraction of D], coi [800-px units], "
        "daor_deg, line_angle_deg [deg]. --profile-out: run [index], x_m, z_m, sigma_m [m], n_frames [count], "
        "z_cubic_m, z_piecewise_m [m]. doc/kpi.md\n");
    c->callback([a] { run_kpi_drum(*a); });
  }
}

}  // namespace fl::tools
