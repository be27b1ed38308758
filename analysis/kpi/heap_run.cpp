// flowlayer — the heap KPIs of one run read from its files (see heap_run.hpp, doc/heap.md).
#include "analysis/kpi/heap_run.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/series.hpp"
#include "analysis/time_window.hpp"
#include "sim/setup_io.hpp"

namespace fl::kpi {

namespace {

/// The setup TOML of a run of `kind` and where it comes from: the frame's stored one (our run
/// files), else the one given (other codes' files carry none).
std::pair<std::string, std::string> setup_of(const HeapRun& run, const analysis::Frame& f, const std::string& name,
                                             const std::string& kind) {
  if (!f.setup.setup_text.empty()) {
    if (f.setup.kind != kind) throw InputError(name, 0, "/setup/kind", "is not a " + kind + " run", f.setup.kind);
    return {f.setup.setup_text, name + " (/setup/setup_toml)"};
  }
  if (!run.setup_toml.empty()) return {run.setup_toml, run.setup_source};
  throw InputError(name, 0, "--setup-file",
                   "the frames carry no " + kind + " setup (another code's files): give --setup-file with the " + kind +
                       "'s setup (geometry, PSD, protocol)");
}

}  // namespace

LedgeKpi ledge_kpi(const HeapRun& run, const LedgeKpiOptions& o) {
  auto reader = io::open_series(run.series, run.read);
  const std::string name = io::series_name(run.series, *reader);
  analysis::Frame f, last;
  bool any = false;
  while (reader->next(f)) {
    last = f;
    any = true;
  }
  if (!any) throw InputError(name, 0, "frames", "the run holds no frame");
  const auto [text, source] = setup_of(run, last, name, "ledge");
  const dem::LedgeParams p = sim::ledge_from_toml(text, source);
  try {
    LedgeKpi k = ledge_kpi(last, p, o);
    k.run = name;
    return k;
  } catch (const std::invalid_argument& e) {
    throw InputError(name, 0, "sAoR", e.what());
  }
}

InclineKpi incline_kpi(const HeapRun& run, const InclineKpiOptions& o) {
  auto reader = io::open_series(run.series, run.read);
  const std::string name = io::series_name(run.series, *reader);
  analysis::Frame f;
  if (!reader->next(f)) throw InputError(name, 0, "frames", "the run holds no frame");
  if (f.time_in_steps) throw InputError(name, 0, "--dt", analysis::needs_seconds("the tilt start [s]"));
  const auto [text, source] = setup_of(run, f, name, "incline");
  InclineKpiAnalysis a(sim::incline_from_toml(text, source), o, name);
  do {
    a.add(f);
  } while (reader->next(f));
  return a.finish();
}

LedgeKpi ledge_kpi(const std::string& run_file, const LedgeKpiOptions& o) {
  HeapRun r;
  r.series = {run_file};
  return ledge_kpi(r, o);
}

InclineKpi incline_kpi(const std::string& run_file, const InclineKpiOptions& o) {
  HeapRun r;
  r.series = {run_file};
  return incline_kpi(r, o);
}

}  // namespace fl::kpi
