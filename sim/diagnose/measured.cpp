// The measured side of a diagnosis: KPIs from a datasets/measured TOML or observables from frames.
#include "analysis/kpi/measured.hpp"
#include "analysis/diagnose/drum_observables.hpp"
#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/io/series.hpp"
#include "analysis/kpi/drum_run.hpp"
#include "analysis/time_window.hpp"
#include "sim/diagnose/study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>

namespace fl::sim::diagnose {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

Condition drum_condition(double rpm) { return {fmt::format("rpm{}", rpm), fmt::format("protocol.rpm = {}\n", rpm)}; }

/// The condition of a measured entry of `kind`, from its numeric conditions.
Condition condition_of(const kpi::MeasuredKpi& k, SetupKind kind, const fs::path& file) {
  if (kind == SetupKind::Ledge) return {"ledge", ""};
  const std::string key = kind == SetupKind::Drum ? "rpm" : "tilt_rate_deg_s";
  const auto it = k.conditions.find(key);
  if (it == k.conditions.end())
    throw InputError(file.string(), k.line, key, "the entry " + k.name + " gives no " + key + " to run it at");
  if (kind == SetupKind::Drum) return drum_condition(it->second);
  return {fmt::format("tilt{}", it->second), fmt::format("protocol.tilt_rate_deg = {}\n", it->second)};
}

void add_condition(MeasuredSet& m, const Condition& c) {
  if (std::none_of(m.conditions.begin(), m.conditions.end(), [&](const Condition& x) { return x.name == c.name; }))
    m.conditions.push_back(c);
}

/// Whether a series is of our run files (its first file), which carry their own setup.
bool run_files(const std::vector<std::string>& args) {
  return io::detect_format(io::series_files(args).front()) == io::Format::RunFile;
}

/// One repetition of measured frames: its series, how it is read, its drum speed, the frames used.
struct Repetition {
  std::vector<std::string> args;
  io::ReadOptions read;
  analysis::TimeWindow window;
  double rpm = 0.0;
  FramesRepetition info;
};

/// The repetition's speed and start-up from its first frame; the window its frames are used in.
Repetition prepare(const std::vector<std::string>& args, const FramesOptions& o) {
  Repetition r;
  r.args = args;
  r.read = o.read;
  const bool own_setup = run_files(args);
  if (own_setup) r.read.setup.reset();
  auto reader = io::open_series(args, r.read);
  r.info.name = io::series_name(args, *reader);
  analysis::Frame f;
  if (!reader->next(f)) throw InputError(r.info.name, 0, "frames", "holds no frame");
  const std::string where = reader->path().string();
  std::optional<double> rpm = o.rpm && r.read.setup ? o.rpm : kpi::rpm_from_setup(f.setup.setup_text, where);
  if (!rpm) rpm = o.rpm;
  if (!rpm) throw InputError(r.info.name, 0, "rpm", "the frames' setup gives no drum speed: give --rpm");
  r.rpm = *rpm;
  // As `kpi drum`: the start-up from our run files' stored protocol; other codes' files use every
  // frame (or --from).
  if (own_setup) r.info.steady_from = kpi::steady_from(f.setup.setup_text, where);
  r.info.start_up_skipped = !o.from && r.info.steady_from;
  r.window.from = r.info.start_up_skipped ? r.info.steady_from : o.from;
  r.window.validate();
  if (r.window.from && f.time_in_steps) throw InputError(r.info.name, 0, "--dt", analysis::needs_seconds("--from [s]"));
  return r;
}

/// Calls fn(frame, file) for each frame of the repetition in its window; sets frames_used/seen.
template <class Fn>
std::size_t each_used(Repetition& r, Fn&& fn) {
  auto reader = io::open_series(r.args, r.read);
  analysis::Frame f;
  std::size_t used = 0, seen = 0;
  while (reader->next(f)) {
    ++seen;
    if (!r.window.contains(f.time)) continue;
    fn(f, reader->path().string());
    ++used;
  }
  r.info.frames_used = used;
  r.info.frames_seen = seen;
  if (used == 0)
    throw InputError(r.info.name, 0, r.info.start_up_skipped ? "frames" : "--from",
                     r.info.start_up_skipped
                         ? fmt::format("none of the {} frames lies after the start-up (t >= {:.4g} s, doc/kpi.md); "
                                       "give --from to use earlier frames",
                                       seen, *r.window.from)
                         : fmt::format("none of the {} frames lies in the time window", seen));
  return used;
}

fl::diagnose::Observables observed(Repetition& r, std::optional<double> rpm) {
  fl::diagnose::DrumObservableOptions o;
  o.rpm = rpm;
  fl::diagnose::DrumObservables obs(o);
  each_used(r, [&](const analysis::Frame& f, const std::string& where) { obs.add(f, where); });
  return obs.finish(r.info.name);
}

/// The observables of each of `k` consecutive windows of a repetition's frames.
std::vector<fl::diagnose::Observables> windowed(Repetition& r, std::size_t k, std::optional<double> rpm) {
  const std::size_t total = each_used(r, [](const analysis::Frame&, const std::string&) {});
  if (total < k)
    throw InputError(r.info.name, 0, "frames",
                     fmt::format("has {} frames{}: fewer than {} windows", total,
                                 r.info.start_up_skipped ? " after the start-up" : "", k));
  fl::diagnose::DrumObservableOptions o;
  o.rpm = rpm;
  std::vector<fl::diagnose::DrumObservables> parts(k, fl::diagnose::DrumObservables(o));
  std::size_t i = 0;
  each_used(r, [&](const analysis::Frame& f, const std::string& where) { parts[i++ * k / total].add(f, where); });
  std::vector<fl::diagnose::Observables> out;
  for (std::size_t w = 0; w < k; ++w)
    out.push_back(parts[w].finish(fmt::format("{} [window {}/{}]", r.info.name, w + 1, k)));
  return out;
}

}  // namespace

MeasuredSet measured_from_toml(const fs::path& file, SetupKind kind) {
  const kpi::MeasuredData data = kpi::load_measured(file);
  MeasuredSet m;
  m.sources.push_back(file.string());
  for (const kpi::MeasuredKpi& k : data.kpis) {
    if (k.setup != to_string(kind) || !k.ci95) continue;
    const Condition c = condition_of(k, kind, file);
    add_condition(m, c);
    kpi::MeanCI e;
    e.mean = k.mean;
    e.half_width = *k.ci95;
    m.estimates[lower(k.name) + "@" + c.name] = e;
  }
  if (m.estimates.empty())
    throw InputError(file.string(), 0, "kpi", "has no entry of the " + std::string(to_string(kind)) + " with a CI");
  return m;
}

MeasuredSet measured_from_frames(const std::vector<std::vector<std::string>>& repetitions, const FramesOptions& o) {
  if (repetitions.empty()) throw InputError("command line", 0, "--frames", "names no file");
  std::map<std::string, std::vector<Repetition>> by_condition;
  MeasuredSet m;
  for (const auto& args : repetitions) {
    Repetition r = prepare(args, o);
    const Condition c = drum_condition(r.rpm);
    add_condition(m, c);
    r.info.condition = c.name;
    m.sources.push_back(r.info.name);
    by_condition[c.name].push_back(std::move(r));
  }
  for (auto& [name, group] : by_condition) {
    std::vector<fl::diagnose::Observables> reps;
    if (group.size() == 1) {
      reps = windowed(group.front(), o.windows, o.rpm);
    } else {
      for (Repetition& r : group) reps.push_back(observed(r, o.rpm));
    }
    for (const Repetition& r : group) m.repetitions.push_back(r.info);
    for (const auto& [obs, e] : fl::diagnose::estimates(reps)) m.estimates[obs + "@" + name] = e;
  }
  return m;
}

}  // namespace fl::sim::diagnose
