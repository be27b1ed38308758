#include "sim/campaign/exec.hpp"

#include "analysis/diagnose/drum_observables.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/kpi/drum.hpp"
#include "analysis/kpi/heap.hpp"
#include "analysis/kpi/heap_run.hpp"
#include "sim/campaign/json_file.hpp"
#include "sim/campaign/record.hpp"
#include "sim/checkpoint.hpp"
#include "sim/provenance.hpp"
#include "sim/setup_io.hpp"
#include "sim/setup_runs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <type_traits>
#include <variant>

namespace fl::sim::campaign {

namespace fs = std::filesystem;

namespace {

/// One line per execution of the run in runs/ID/executions.log: "WALL_S RESUMED_FROM_S".
void log_execution(const fs::path& run_dir, double wall_s, double resumed_from) {
  std::ofstream(run_dir / "executions.log", std::ios::app) << fmt::format("{:.3f} {:.6g}\n", wall_s, resumed_from);
}

void count_executions(const fs::path& run_dir, Record& r) {
  std::ifstream in(run_dir / "executions.log");
  double wall = 0.0, from = 0.0;
  r.executions = 0;
  r.wall_s = 0.0;
  while (in >> wall >> from) {
    ++r.executions;
    r.wall_s += wall;
  }
}

Setup one_thread(Setup s) {
  std::visit([](auto& p) { p.threads = 1; }, s.params);
  return s;
}

void remove_run_file(const fs::path& out) {
  std::error_code ec;
  fs::remove(out, ec);
  fs::remove(fs::path(out.string() + ".xdmf"), ec);
}

}  // namespace

std::map<std::string, double> run_kpis(const fs::path& run_file, const std::string& kind,
                                       const std::vector<std::string>& names) {
  std::map<std::string, double> all;
  const std::string file = run_file.string();
  const bool fields =
      std::any_of(names.begin(), names.end(), [](const std::string& n) { return n != "coi" && n != "daor"; });
  if (kind == "drum" && fields) {
    all = diagnose::drum_observables(file);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const auto& n : names) all.try_emplace(n, nan);  // undefined in this run: null in the record
  } else if (kind == "drum") {
    kpi::DrumKpiAnalysis a{kpi::DrumKpiOptions{}};
    auto reader = io::open_frames(run_file);
    analysis::Frame f;
    while (reader->next(f)) a.add(f, file);
    const kpi::DrumKpiResult r = a.finish(file);
    all = {{"coi", r.coi}, {"daor", r.daor_deg}};
  } else if (kind == "ledge") {
    all = {{"saor", kpi::ledge_kpi(file, kpi::LedgeKpiOptions{}).saor_deg()}};
  } else {
    const kpi::InclineKpi k = kpi::incline_kpi(file, kpi::InclineKpiOptions{});
    const double nan = std::numeric_limits<double>::quiet_NaN();
    all = {{"psi1", k.psi1},
           {"psi3", k.psi3},
           {"psi2", k.discharge.psi2_deg.value_or(nan)},
           {"psimax", k.discharge.psi_max_deg.value_or(nan)}};
  }
  std::map<std::string, double> out;
  for (const auto& n : names) out[n] = all.at(n);
  return out;
}

ExecResult execute(const fs::path& run_dir, const std::string& command) {
  if (const auto done = read_record(run_dir); done && done->status == "done") return {ExecResult::End::AlreadyDone, 0};
  const Task task = read_task(run_dir);
  Record rec = record_for(task);
  rec.provenance.command = command;
  rec.provenance.host = host_name();
  rec.provenance.date_utc = utc_now_iso8601();
  const auto t0 = std::chrono::steady_clock::now();
  const auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  bool logged = false;  // one line per execution, also when the KPIs fail after the run
  try {
    const Setup setup = one_thread(read_setup(task.setup_toml, (run_dir / "setup.toml").string()));
    check_kpis(setup.kind(), task.kpis, (run_dir / "task.json").string());
    auto run = make_setup_run(setup);
    DriverOptions d;
    d.out = run_dir / "run.h5";
    d.setup_toml = to_toml(setup);
    d.meta = setup_meta(setup, d.setup_toml);
    d.frame_interval = task.frame_interval;
    d.first_frame = first_frame_time(setup, task.skip);
    d.checkpoint_every = task.checkpoint_every;
    d.overwrite = true;  // the runner owns the directory: an unfinished run without checkpoint starts anew
    d.verb = std::string(to_string(setup.kind()));
    d.command = command;
    const fs::path ckpt = checkpoint_path(d.out);
    double resumed_from = 0.0;
    DriverResult r;
    if (fs::exists(ckpt)) {
      const Checkpoint c = load_checkpoint(ckpt, "checkpoint");
      restore_checkpoint(*run, c, d.out);
      resumed_from = run->system().time();
      r = run_resumed(*run, c, d, true);
    } else {
      r = run_fresh(*run, d);
    }
    log_execution(run_dir, wall(), resumed_from);
    logged = true;
    rec.provenance = r.provenance;
    if (r.end != DriverResult::End::Complete) return {ExecResult::End::Interrupted, r.exit_code()};
    rec.kpis = run_kpis(d.out, d.verb, task.kpis);
    rec.simulated_s = run->system().time();
    rec.status = "done";
    if (!task.keep_run_file) remove_run_file(d.out);
  } catch (const std::exception& e) {
    if (!logged) log_execution(run_dir, wall(), 0.0);
    rec.status = "failed";
    rec.error = e.what();
  }
  count_executions(run_dir, rec);
  rec.finished_utc = utc_now_iso8601();
  write_record(run_dir, rec);
  return rec.status == "done" ? ExecResult{ExecResult::End::Done, 0} : ExecResult{ExecResult::End::Failed, 1};
}

}  // namespace fl::sim::campaign
