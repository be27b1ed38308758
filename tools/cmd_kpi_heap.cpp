// flowlayer kpi ledge | kpi incline — the heap KPIs (sAoR; Psi_1, Psi_3, Psi_2, Psi_max) of run
// files with mean +- 95 % CI over repetitions: options and printing; the KPIs are fl::kpi
// (analysis/kpi/heap.hpp). doc/heap.md.
#include "analysis/io/error.hpp"
#include "analysis/io/series.hpp"
#include "analysis/kpi/compare.hpp"
#include "analysis/kpi/heap.hpp"
#include "analysis/kpi/heap_run.hpp"
#include "analysis/kpi/measured.hpp"
#include "analysis/kpi/stats.hpp"
#include "sim/setup_io.hpp"
#include "tools/analysis_options.hpp"
#include "tools/cli_util.hpp"
#include "tools/commands.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fl::tools {

namespace {

namespace fs = std::filesystem;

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

/// The runs of a heap verb: FILE... and --repetition FILES... as io::group_repetitions makes
/// repetitions of them, read with the reader options, other codes' files with --setup-file.
struct HeapInputs {
  std::vector<std::string> files;
  std::vector<std::vector<std::string>> repetitions;
  Common read;
  std::string setup_file;
};

std::vector<kpi::HeapRun> heap_runs(const HeapInputs& in) {
  kpi::HeapRun proto;
  proto.read = read_options(in.read);
  if (!in.setup_file.empty()) {
    proto.setup_toml = sim::read_text_file(in.setup_file);
    proto.setup_source = in.setup_file;
  }
  std::vector<kpi::HeapRun> runs;
  for (auto& series : io::group_repetitions(in.files, in.repetitions, proto.read.format)) {
    runs.push_back(proto);
    runs.back().series = std::move(series);
  }
  return runs;
}

/// FILE..., --repetition, --setup-file and the reader options of a heap verb.
void add_heap_inputs(CLI::App* c, HeapInputs& in, const std::string& kind) {
  c->add_option("FILE", in.files,
                "Each of our " + kind +
                    " run files (.h5) is one repetition; other codes' files (LIGGGHTS/LAMMPS dumps, EDEM CSV) and "
                    "directories of them are together one run, its frames in time order (give --setup-file)");
  c->add_option("--repetition", in.repetitions,
                "FILES... of one repetition (files or directories: one run, frames in time order); give it once "
                "per repetition")
      ->expected(1, -1);
  c->add_option("--setup-file", in.setup_file,
                "The " + kind +
                    "'s setup file (geometry, PSD, protocol; doc/setups.md) for other codes' files, which carry "
                    "none; our run files use their stored setup")
      ->check(CLI::ExistingFile);
  add_reader_options(c, in.read);
}

struct LedgeKpiOptions {
  HeapInputs in;
  kpi::LedgeKpiOptions opt;
  std::string profile_out;
  std::vector<std::string> compare;
};

int kpi_ledge(const LedgeKpiOptions& o) {
  std::vector<double> angles;
  std::string profiles = kpi::kLedgeProfileHeader;
  fmt::print("flowlayer kpi ledge: sAoR = atan|slope| of the least-squares line through the heap surface\n");
  for (const kpi::HeapRun& run : heap_runs(o.in)) {
    const kpi::LedgeKpi k = kpi::ledge_kpi(run, o.opt);
    const std::string& path = k.run;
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
  HeapInputs in;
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
  for (const kpi::HeapRun& run : heap_runs(o.in)) {
    const kpi::InclineKpi k = kpi::incline_kpi(run, o.opt);
    const std::string& path = k.run;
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

void register_kpi_heap(CLI::App& app) {
  CLI::App* kpi = app.get_subcommand("kpi");
  {
    auto o = std::make_shared<LedgeKpiOptions>();
    CLI::App* c = kpi->add_subcommand("ledge", "Static angle of repose of ledge runs (mean +- 95 % CI)");
    add_heap_inputs(c, o->in, "ledge");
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
    c->footer(
        "--profile-out CSV columns (units): run [path, or FIRST .. LAST (N files) of a series], s_m [m: y from the "
        "back "
        "plate], top_m [m: z of the surface bin's top], fit_m [m: the fitted line's z at s_m]. doc/heap.md\n");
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
    add_heap_inputs(c, o->in, "incline");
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
    c->footer(
        "--profile-out CSV columns (units): run [path, or FIRST .. LAST (N files) of a series], kpi [name: psi1|psi3], "
        "time_s [s], s_m [m: x], top_m [m: z of the surface bin's top], in_fit [0|1], fit_m [m: the fitted line's z at "
        "s_m]. doc/heap.md\n");
    c->callback([o]() { kpi_incline(*o); });
  }
}

}  // namespace fl::tools
