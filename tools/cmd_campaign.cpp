// flowlayer campaign — run | propose | exec | status | slurm | report: a campaign file's runs in a
// directory (doc/campaigns.md), executed by local workers or a Slurm job array, with one small
// record per run and the tables made from them.
#include "analysis/diagnose/drum_observables.hpp"
#include "analysis/io/error.hpp"
#include "analysis/kpi/plot_style.hpp"
#include "sim/campaign/adaptive_campaign.hpp"
#include "sim/campaign/adaptive_step.hpp"
#include "sim/campaign/calibrate.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/exec.hpp"
#include "sim/campaign/json_file.hpp"
#include "sim/campaign/report_files.hpp"
#include "sim/campaign/runner.hpp"
#include "sim/campaign/slurm.hpp"
#include "tools/commands.hpp"
#include "tools/option_checks.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fl::tools {

namespace {

namespace fs = std::filesystem;
namespace cp = sim::campaign;

struct CampaignArgs {
  std::string file, dir, out, id, reference, formats = "png,svg";
  std::vector<std::string> compare;
  int workers = 0;
  bool retry_failed = false, json = false, no_plots = false;
  cp::SlurmOptions slurm;
};

/// The frames a run writes and its checkpoint interval, by setup kind.
cp::Task task_of(const sim::RunSpec& r) {
  cp::Task t;
  t.id = r.id;
  t.case_name = r.case_name;
  t.setup_toml = r.setup_toml;
  t.factors = r.factors;
  t.seed = r.seed;
  t.kpis = r.kpis;
  t.frame_interval = r.kind == sim::SetupKind::Drum ? 0.05 : 0.1;
  return t;
}

/// FILE; an adaptive design with the points DIR holds so far.
sim::Campaign campaign_of(const CampaignArgs& a) {
  const sim::Campaign c = sim::read_campaign_file(a.file);
  return c.design.kind == sim::DesignKind::Adaptive ? cp::with_prepared_points(c, a.dir) : c;
}

/// Expand the campaign and prepare DIR (tasks, ids.txt, FILE's copy); returns the run count.
std::size_t prepare(const CampaignArgs& a, const sim::Campaign& c) {
  std::vector<cp::Task> tasks;
  for (const auto& r : sim::expand(c)) tasks.push_back(task_of(r));
  if (tasks.empty()) throw InputError(a.file, 0, "", "the campaign has no runs");
  cp::prepare(a.dir, tasks);
  cp::write_text_atomic(fs::path(a.dir) / "campaign.toml", sim::read_text_file(a.file));
  return tasks.size();
}

std::size_t prepare(const CampaignArgs& a) { return prepare(a, campaign_of(a)); }

/// Prepare and run the campaign's runs; 0 when every run is done.
int run_prepared(const CampaignArgs& a, const sim::Campaign& c) {
  const std::size_t n = prepare(a, c);
  cp::RunnerOptions o;
  o.workers = a.workers;
  o.retry_failed = a.retry_failed;
  fmt::print("flowlayer campaign: {} runs in {}\n", n, a.dir);
  std::fflush(stdout);
  const cp::RunnerResult r = cp::run_campaign(a.dir, o);
  fmt::print("campaign: {} done, {} failed, {} pending{}\n", r.done, r.failed, r.pending,
             r.interrupted ? " (stopped: continue with the same command)" : "");
  if (r.interrupted) return 143;
  return r.failed > 0 || r.pending > 0 ? 1 : 0;
}

/// One adaptive step from DIR's records: what the estimate is and what comes next.
cp::AdaptiveStep step_of(const CampaignArgs& a, const sim::Campaign& c) {
  const std::vector<cp::Record> records = cp::directory_records(a.dir);
  const cp::AdaptiveStep s = cp::adaptive_step(c, c.points, records, cp::adaptive_targets(c, a.dir, records));
  fmt::print("adaptive: {} points, intersection area {:.4g}", c.points.size(), s.intersection.area);
  if (const auto m = s.intersection.midpoint())
    fmt::print(", midpoint [{}, {}] = [{:.3f}, {:.3f}]", c.design.factors[0].name, c.design.factors[1].name, m->x(),
               m->y());
  for (const double v : s.iou) fmt::print(", IoU {:.3f}", v);
  fmt::print("\n");
  for (const auto& p : s.next)
    fmt::print("adaptive: next {} = {:.6g}, {} = {:.6g}\n", c.design.factors[0].name, p.at(c.design.factors[0].name),
               c.design.factors[1].name, p.at(c.design.factors[1].name));
  if (!s.stop.empty()) fmt::print("adaptive: stop ({})\n", s.stop);
  return s;
}

/// Run the points so far, propose the next from the records, repeat until a stop.
int run_adaptive(const CampaignArgs& a, sim::Campaign c) {
  while (true) {
    if (const int rc = run_prepared(a, c); rc != 0) return rc;
    const cp::AdaptiveStep s = step_of(a, c);
    if (s.next.empty()) return 0;
    c.points.insert(c.points.end(), s.next.begin(), s.next.end());
  }
}

int run(const CampaignArgs& a) {
  if (a.workers < 0) throw InputError("command line", 0, "--workers", "must be >= 0", std::to_string(a.workers));
  const sim::Campaign c = campaign_of(a);
  if (c.design.kind == sim::DesignKind::Adaptive) return run_adaptive(a, c);
  return run_prepared(a, c);
}

/// An adaptive campaign's next points from DIR's records, prepared in DIR (not run).
int propose(const CampaignArgs& a) {
  sim::Campaign c = campaign_of(a);
  if (c.design.kind != sim::DesignKind::Adaptive)
    throw InputError(a.file, c.design.line, "design.kind", "campaign propose needs an adaptive design",
                     std::string(sim::to_string(c.design.kind)));
  (void)prepare(a, c);
  const cp::Status st = cp::campaign_status(a.dir);
  if (st.done < st.total) {
    fmt::print("adaptive: {} of {} runs done: run them first (campaign run)\n", st.done, st.total);
    return 1;
  }
  const cp::AdaptiveStep s = step_of(a, c);
  c.points.insert(c.points.end(), s.next.begin(), s.next.end());
  if (!s.next.empty()) fmt::print("adaptive: {} runs prepared in {}\n", prepare(a, c), a.dir);
  return 0;
}

int exec(const CampaignArgs& a) {
  const fs::path rd = fs::path(a.dir) / "runs" / a.id;
  if (!fs::exists(rd / "task.json"))
    throw InputError(rd.string(), 0, "ID", "is not a prepared run of the campaign", a.id);
  const cp::ExecResult r = cp::execute(rd, "flowlayer campaign exec " + a.dir + " " + a.id);
  return r.exit_code;
}

int status(const CampaignArgs& a) {
  const cp::Status s = cp::campaign_status(a.dir);
  if (a.json) {
    const nlohmann::json j = {{"total", s.total},
                              {"done", s.done},
                              {"failed", s.failed},
                              {"resumable", s.resumable},
                              {"not_started", s.not_started}};
    fmt::print("{}\n", j.dump());
  } else {
    fmt::print("{}: {} runs: {} done, {} failed, {} with a checkpoint, {} not started\n", a.dir, s.total, s.done,
               s.failed, s.resumable, s.not_started);
  }
  return 0;
}

int slurm(const CampaignArgs& a) {
  cp::check_slurm_options(a.slurm);  // before DIR is prepared
  const std::size_t n = prepare(a);
  cp::write_text_atomic(a.out, cp::slurm_script(a.dir, n, fs::read_symlink("/proc/self/exe"), a.slurm));
  fmt::print("flowlayer campaign slurm: {} array tasks for {} in {} (submit: sbatch {})\n", n, a.dir, a.out, a.out);
  return 0;
}

/// `--formats png,svg,pdf`: each as `plot --format` names it, once; fl::InputError naming the option.
std::vector<kpi::ImageFormat> plot_formats(const std::string& list) {
  std::vector<kpi::ImageFormat> out;
  std::size_t at = 0;
  while (at <= list.size()) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    const kpi::ImageFormat f = kpi::parse_format(list.substr(at, comma - at), "--formats");
    if (std::find(out.begin(), out.end(), f) != out.end())
      throw InputError("command line", 0, "--formats", "names a format twice", list);
    out.push_back(f);
    at = comma + 1;
  }
  return out;
}

int report(const CampaignArgs& a) {
  cp::ReportOptions o;
  o.compare.assign(a.compare.begin(), a.compare.end());
  if (!a.reference.empty()) o.reference = a.reference;
  o.plots = !a.no_plots;
  o.formats = plot_formats(a.formats);
  const cp::ReportResult r = cp::write_report(a.dir, a.out, o);
  fmt::print("flowlayer campaign report: {} records ({} runs without one) -> {}\n", r.records, r.missing, a.out);
  for (const auto& f : r.files) fmt::print("  {}\n", fs::relative(f, a.out).string());
  if (!r.plots_note.empty()) fmt::print("{}\n", r.plots_note);
  if (r.calibration) fmt::print("{}", cp::calibration_markdown(*r.calibration));
  return 0;
}

void add_verb(CLI::App* parent, const char* name, const char* help, const std::shared_ptr<CampaignArgs>& a,
              int (*fn)(const CampaignArgs&), const std::function<void(CLI::App*)>& options) {
  CLI::App* c = parent->add_subcommand(name, help);
  options(c);
  c->callback([a, fn]() {
    const int rc = fn(*a);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

/// A KPI's unit as the help names it.
std::string unit_text(const std::string& unit) {
  if (unit == "px800") return "800-px units";
  if (unit == "-") return "1";
  if (unit == "d") return "mean diameters";
  return unit;
}

/// The report's CSV columns and their units, every KPI a case can record included.
std::string report_columns() {
  std::string kpis;
  for (const auto& o : diagnose::drum_observable_info()) kpis += fmt::format("{} [{}], ", o.name, unit_text(o.unit));
  return "runs.csv columns (units): run_id, case, status [text], one column per factor [the unit of its setup key, "
         "doc/setups.md], seed [integer], one column per KPI: " +
         kpis +
         "saor, psi1, psi2, psi3, psimax [deg]. summary.csv: case [text], one column per factor [its key's unit], n "
         "[runs], KPI_mean, KPI_ci95 [the KPI's unit]. main_effects.csv: case, kpi, factor [text], column [design "
         "column], assigned, significant [0|1], effect, se, threshold [the KPI's unit], n_plus, n_minus [runs], method "
         "[text], dof [degrees of freedom], t [1], p [probability]. doc/campaigns.md\n";
}

}  // namespace

void register_campaign_commands(CLI::App& app) {
  auto a = std::make_shared<CampaignArgs>();
  CLI::App* c = app.add_subcommand("campaign", "Designed experiments: run a campaign file's runs, record and tabulate");
  c->require_subcommand(1);
  const auto file_dir = [a](CLI::App* v) {
    v->add_option("file", a->file, "Campaign file (TOML, datasets/campaigns/*.toml)")->required();
    v->add_option("--dir", a->dir, "Campaign directory (one folder per run, records)")->required();
  };
  add_verb(c, "run", "Run every run without a record, one 1-thread worker per core; resumable", a, run,
           [&](CLI::App* v) {
             file_dir(v);
             v->add_option("--workers", a->workers, "Parallel 1-thread runs (0 = one per core)")
                 ->capture_default_str()
                 ->check(in_range(0, 4096, "a count of runs, 0 = one per core"));
             v->add_flag("--retry-failed", a->retry_failed, "Run the failed runs again");
           });
  add_verb(c, "propose",
           "Adaptive design: the next points from DIR's records, prepared in DIR (run them with campaign run, "
           "campaign slurm or campaign exec)",
           a, propose, [&](CLI::App* v) { file_dir(v); });
  add_verb(c, "exec", "Execute (or resume) one prepared run and write its record (what workers and Slurm run)", a, exec,
           [&](CLI::App* v) {
             v->add_option("dir", a->dir, "Campaign directory")->required();
             v->add_option("id", a->id, "Run id (a line of DIR/ids.txt)")->required();
           });
  add_verb(c, "status", "Runs done, failed, resumable and not started", a, status, [&](CLI::App* v) {
    v->add_option("dir", a->dir, "Campaign directory")->required();
    v->add_flag("--json", a->json, "One JSON object");
  });
  add_verb(c, "slurm", "Prepare DIR and write a Slurm job-array script running one run per array task", a, slurm,
           [&](CLI::App* v) {
             file_dir(v);
             v->add_option("--out", a->out, "The sbatch script to write")->required();
             v->add_option("--time", a->slurm.time_limit, "Time limit per array task")->capture_default_str();
             v->add_option("--partition", a->slurm.partition, "Slurm partition");
             v->add_option("--max-parallel", a->slurm.max_parallel, "Array tasks at once (0 = no limit)");
           });
  add_verb(c, "report",
           "Tables, main effects and plots of the records: REPORT_DIR/runs.csv, summary.csv (mean +- 95 % CI), "
           "report.md, plots/",
           a, report, [&](CLI::App* v) {
             v->add_option("dir", a->dir, "Campaign directory")->required();
             v->add_option("--out", a->out, "Report directory")->required();
             v->add_option("--compare", a->compare,
                           "Measured data (datasets/measured/*.toml): each KPI's CI region over the two factors, "
                           "their intersection and candidate sets (calibration.md, calibration.json)");
             v->add_option("--reference", a->reference,
                           "A measured file whose [x, y] parameter sets are marked on the intersection plot "
                           "(e.g. datasets/measured/reference_paper_simulations.toml)");
             v->add_flag("--no-plots", a->no_plots, "Write no plots (otherwise REPORT_DIR/plots, --formats)");
             v->add_option("--formats", a->formats,
                           "Image formats of every plot, comma-separated: png, svg, pdf (the choices of `plot "
                           "--format`)")
                 ->capture_default_str();
             v->footer(report_columns());
           });
}

}  // namespace fl::tools
