// flowlayer diagnose — given measured data (KPIs with CIs, or frames), what the base model gets
// wrong, which candidate cause explains it, the extended model and its gain (doc/diagnose.md).
// Options and printing only: the loop is sim/diagnose.
#include "analysis/io/error.hpp"
#include "analysis/io/series.hpp"
#include "analysis/kpi/drum_run.hpp"
#include "sim/diagnose/report.hpp"
#include "sim/diagnose/study.hpp"
#include "sim/setup_io.hpp"
#include "sim/setup_runs.hpp"
#include "tools/analysis_options.hpp"
#include "tools/commands.hpp"
#include "tools/option_checks.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace fl::tools {

namespace {

namespace fs = std::filesystem;
namespace dg = sim::diagnose;

struct DiagnoseArgs {
  Common read;  ///< --format, --density, --dt, --length-scale, --drum-radius/-center for other codes' snapshots
  std::string setup_file, measured, causes, fit, dir, out;
  std::vector<std::string> frames;
  std::vector<std::vector<std::string>> frame_repetitions;
  std::optional<double> rpm, from;
  std::size_t repetitions = 3, fit_repetitions = 3, levels = 2, windows = 4, fit_iterations = 3;
  int workers = 0;
  bool retry_failed = false;
  bool no_run = false;
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

dg::MeasuredSet measured_of(const DiagnoseArgs& a, const sim::Setup& base) {
  const sim::SetupKind kind = base.kind();
  const bool frames = !a.frames.empty() || !a.frame_repetitions.empty();
  if (a.measured.empty() != frames)
    throw InputError("command line", 0, "--measured/--frames",
                     "give exactly one of --measured and --frames (or --repetition)");
  if (!a.measured.empty()) return dg::measured_from_toml(a.measured, kind);
  if (kind != sim::SetupKind::Drum)
    throw InputError("command line", 0, "--frames",
                     "frames are diagnosed for the drum; give the ledge's or the "
                     "incline's KPIs with --measured");
  // Other codes' snapshots are read with the base model's drum (geometry, speed) and density.
  dg::FramesOptions o;
  o.read = read_options(a.read);
  const std::string toml = sim::to_toml(base);
  o.read.setup = sim::setup_meta(base, toml);
  if (a.read.drum_radius && !(*a.read.drum_radius > 0.0))
    throw InputError(kCmdLine, 0, "--drum-radius", "must be a positive length [m]",
                     fmt::format("{}", *a.read.drum_radius));
  if (a.read.drum_radius || !a.read.drum_center.empty()) apply_setup(a.read, *o.read.setup, kCmdLine, true);
  if (!o.read.density) o.read.density = base.get<dem::DrumParams>().particle.density;
  o.rpm = a.rpm;
  o.from = a.from;
  o.windows = a.windows;
  return dg::measured_from_frames(io::group_repetitions(a.frames, a.frame_repetitions, o.read.format), o);
}

/// Per repetition of measured frames: the frames used and, as `kpi drum` says it, the start-up.
void print_frames(const dg::MeasuredSet& m) {
  for (const dg::FramesRepetition& r : m.repetitions) {
    fmt::print("measured {} ({}): {} of {} frames", r.name, r.condition, r.frames_used, r.frames_seen);
    if (r.start_up_skipped)
      fmt::print(
          "; start-up left out: frames before t = {:.4g} s (rotation start + spin-up + max({} s, 1/6 "
          "revolution); doc/kpi.md); --from sets the window",
          *r.steady_from, kpi::kStartUpMinSeconds);
    fmt::print("\n");
  }
}

void print_summary(const dg::Diagnosis& d, const std::string& out) {
  fmt::print("flowlayer diagnose: {} runs; {} of {} observables outside the combined CI\n", d.runs,
             std::count_if(d.before.begin(), d.before.end(), [](const dg::Residual& r) { return r.flagged(); }),
             d.before.size());
  int rank = 1;
  for (const auto& c : d.ranking)
    fmt::print("  {}. {:<20} score {:6.3f}  {} = {:.4g} (base {:.4g})\n", rank++, c.cause, c.score, c.parameter,
               c.estimate, c.base_value);
  if (d.extended_value)
    fmt::print("extended model: {} = {:.4g}; chi2 fit set {:.3g} -> {:.3g}, held out {:.3g} -> {:.3g}\n",
               d.ranking.front().parameter, *d.extended_value, d.fit_gain.chi2_before, d.fit_gain.chi2_after,
               d.held_out_gain.chi2_before, d.held_out_gain.chi2_after);
  fmt::print("report: {}/report.md, {}/report.json\n", out, out);
}

int diagnose(const DiagnoseArgs& a) {
  const fs::path file = a.setup_file;
  const sim::Setup base = sim::read_setup(sim::read_text_file(file), file.string());
  const dg::MeasuredSet measured = measured_of(a, base);
  print_frames(measured);
  dg::StudyOptions o;
  o.dir = a.dir.empty() ? fs::path(a.out) / "runs" : fs::path(a.dir);
  o.causes = a.causes;
  o.fit = split_list(a.fit);
  o.repetitions = a.repetitions;
  o.fit_repetitions = a.fit_repetitions;
  o.levels = a.levels;
  o.fit_iterations = a.fit_iterations;
  o.runner.workers = a.workers;
  o.runner.retry_failed = a.retry_failed;
  o.runner.quiet = true;
  o.no_run = a.no_run;
  const dg::Diagnosis d = dg::diagnose(base, file.string(), measured, o);
  dg::write_report(d, a.out);
  print_summary(d, a.out);
  return 0;
}

}  // namespace

void register_diagnose(CLI::App& app) {
  auto a = std::make_shared<DiagnoseArgs>();
  CLI::App* c = app.add_subcommand("diagnose",
                                   "Given measured data: what the simulation gets wrong, the ranked "
                                   "causes, the extended model and its gain (doc/diagnose.md)");
  c->add_option("--setup-file", a->setup_file, "The base model: a complete setup file (kind, parameters, protocol)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--measured", a->measured, "Measured KPIs with CIs (datasets/measured/*.toml)");
  c->add_option("--frames", a->frames,
                "Measured drum frames, as `kpi drum` takes them: each of our run files is one repetition; other "
                "codes' files (LIGGGHTS/LAMMPS dumps, EDEM CSV) and directories of them are together one run, its "
                "frames in time order");
  c->add_option("--repetition", a->frame_repetitions,
                "FILES... of one measured repetition (files or directories: one run, frames in time order); give it "
                "once per repetition")
      ->expected(1, -1);
  c->add_option("--from", a->from,
                "[s] first measured frame time used (default: for run files the end of their start-up, rotation "
                "start + max(0.5 s, 1/6 revolution), doc/kpi.md; other codes' files every frame)");
  c->add_option("--rpm", a->rpm, "Drum speed of other codes' snapshots (default: the base model's)");
  add_reader_options(c, a->read);
  c->add_option("--drum-radius", a->read.drum_radius,
                "[m] inner radius of the measured drum, for other codes' snapshots (default: the base model's)");
  c->add_option("--drum-center", a->read.drum_center,
                "[m] its axis X,Z in the snapshots' coordinates (default: the base model's, 0,0)");
  c->add_option("--windows", a->windows, "CI of a condition with one frames file: over this many time windows")
      ->capture_default_str();
  c->add_option("--causes", a->causes, "Candidate causes, comma-separated (default: every cause of the setup)");
  c->add_option(
      "--fit", a->fit,
      "Observables the extended model's parameter is fitted on, comma-separated (default: the KPIs, and for the "
      "drum the angles and surface speeds per band and the shell ratio; the rest is held out)");
  c->add_option("--repetitions", a->repetitions, "Runs per model and condition")->capture_default_str();
  c->add_option("--fit-repetitions", a->fit_repetitions, "Runs of the extended model per condition")
      ->capture_default_str();
  c->add_option("--fit-iterations", a->fit_iterations, "Extended models run at most while the fit moves")
      ->capture_default_str();
  c->add_option("--levels", a->levels, "Sampled values per cause besides the base value")->capture_default_str();
  c->add_option("--dir", a->dir, "Work directory of the runs (a campaign; default OUT/runs): resumable");
  c->add_option("--workers", a->workers, "Parallel 1-thread runs (0 = one per core)")
      ->capture_default_str()
      ->check(in_range(0, 4096, "a count of runs, 0 = one per core"));
  c->add_flag("--retry-failed", a->retry_failed, "Run failed runs again");
  c->add_flag("--no-run", a->no_run,
              "Run nothing: the report from the records in --dir alone (an error naming the runs without one)");
  c->add_option("--out", a->out, "Report directory (report.md, report.json, residuals.png)")->required();
  c->callback([a]() {
    const int rc = diagnose(*a);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace fl::tools
