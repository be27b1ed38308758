// The measured side of a diagnosis: KPIs from a datasets/measured TOML or observables from frames.
#include "analysis/kpi/measured.hpp"
#include "analysis/diagnose/drum_observables.hpp"
#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/kpi/drum_run.hpp"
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

/// `read` for one file: a run file keeps its own setup.
io::ReadOptions options_for(const fs::path& file, const io::ReadOptions& read) {
  io::ReadOptions r = read;
  if (io::detect_format(file) == io::Format::RunFile) r.setup.reset();
  return r;
}

/// The observables of each of `k` consecutive windows of a file's frames.
std::vector<fl::diagnose::Observables> windowed(const fs::path& file, std::size_t k, std::optional<double> rpm,
                                                const io::ReadOptions& read) {
  std::size_t total = 0;
  {
    auto reader = io::open_frames(file, read);
    analysis::Frame f;
    while (reader->next(f)) ++total;
  }
  if (total < k)
    throw InputError(file.string(), 0, "frames", fmt::format("has {} frames: fewer than {} windows", total, k));
  fl::diagnose::DrumObservableOptions o;
  o.rpm = rpm;
  std::vector<fl::diagnose::DrumObservables> parts(k, fl::diagnose::DrumObservables(o));
  auto reader = io::open_frames(file, read);
  analysis::Frame f;
  for (std::size_t i = 0; reader->next(f); ++i) parts[i * k / total].add(f, file.string());
  std::vector<fl::diagnose::Observables> out;
  for (std::size_t w = 0; w < k; ++w)
    out.push_back(parts[w].finish(fmt::format("{} [window {}/{}]", file.string(), w + 1, k)));
  return out;
}

std::optional<double> rpm_of(const fs::path& file, std::optional<double> rpm, const io::ReadOptions& read) {
  if (rpm && read.setup) return rpm;  // another code's snapshot: the speed given
  auto reader = io::open_frames(file, read);
  analysis::Frame f;
  if (!reader->next(f)) throw InputError(file.string(), 0, "frames", "holds no frame");
  if (const auto r = kpi::rpm_from_setup(f.setup.setup_text, file.string())) return r;
  return rpm;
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

MeasuredSet measured_from_frames(const std::vector<fs::path>& files, std::optional<double> rpm, std::size_t windows,
                                 const io::ReadOptions& read) {
  if (files.empty()) throw InputError("", 0, "--frames", "names no file");
  std::map<std::string, std::vector<fs::path>> by_condition;
  MeasuredSet m;
  for (const fs::path& file : files) {
    const auto r = rpm_of(file, rpm, options_for(file, read));
    if (!r) throw InputError(file.string(), 0, "rpm", "the frames' setup gives no drum speed: give --rpm");
    const Condition c = drum_condition(*r);
    add_condition(m, c);
    by_condition[c.name].push_back(file);
    m.sources.push_back(file.string());
  }
  for (const auto& [name, group] : by_condition) {
    std::vector<fl::diagnose::Observables> reps;
    if (group.size() == 1) {
      reps = windowed(group.front(), windows, rpm, options_for(group.front(), read));
    } else {
      fl::diagnose::DrumObservableOptions o;
      o.rpm = rpm;
      for (const fs::path& f : group)
        reps.push_back(fl::diagnose::drum_observables(f.string(), o, options_for(f, read)));
    }
    for (const auto& [obs, e] : fl::diagnose::estimates(reps)) m.estimates[obs + "@" + name] = e;
  }
  return m;
}

}  // namespace fl::sim::diagnose
