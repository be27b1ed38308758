#include "analysis/kpi/drum_run.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/series.hpp"
#include "analysis/time_window.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fl::kpi {

void DrumRunKpiOptions::validate() const {
  kpi.validate();
  if (windows < 1) throw std::invalid_argument("windows must be >= 1 (got " + std::to_string(windows) + ")");
  if (windows > 1 && !(from && to && *to > *from))
    throw std::invalid_argument("windows > 1 needs from and to (to > from): the range it splits");
}

namespace {

toml::table parse_setup(const std::string& text, const std::string& file) {
  try {
    return toml::parse(text, file + " (setup_toml)");
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<long>(e.source().begin.line), "setup_toml",
                     std::string("cannot parse the setup TOML: ") + std::string(e.description()));
  }
}

/// A number at `path` (an integer counts), nullopt when absent; InputError when not a number.
std::optional<double> number_at(const toml::table& t, const char* path, const std::string& file) {
  const toml::node* n = t.at_path(path).node();
  if (n == nullptr) return std::nullopt;
  if (auto v = n->value<double>()) return *v;
  throw InputError(file, static_cast<long>(n->source().begin.line), std::string("setup_toml: ") + path,
                   "is not a number");
}

}  // namespace

std::optional<double> rpm_from_setup(const std::string& text, const std::string& file) {
  if (text.empty()) return std::nullopt;
  const toml::table t = parse_setup(text, file);
  if (auto v = number_at(t, "protocol.rpm", file)) return v;
  return number_at(t, "rpm", file);
}

std::optional<double> steady_from(const std::string& text, const std::string& file) {
  if (text.empty()) return std::nullopt;
  const toml::table t = parse_setup(text, file);
  const auto fill = number_at(t, "protocol.fill_time", file);
  const auto settle = number_at(t, "protocol.settle_time", file);
  const auto rpm = number_at(t, "protocol.rpm", file);
  if (!fill || !settle || !rpm || !(*rpm > 0.0)) return std::nullopt;
  const double spin_up = number_at(t, "protocol.spin_up_time", file).value_or(0.0);
  const double turn = kStartUpRevolutions * 60.0 / *rpm;
  return *fill + *settle + spin_up + std::max(kStartUpMinSeconds, turn);
}

std::vector<DrumRunKpi> drum_run_kpis(const std::string& file, const DrumRunKpiOptions& o) {
  return drum_run_kpis(std::vector<std::string>{file}, o);
}

std::vector<DrumRunKpi> drum_run_kpis(const std::vector<std::string>& series, const DrumRunKpiOptions& o) {
  o.validate();
  auto reader = io::open_series(series, o.read);
  const std::string name = io::series_name(series, *reader);
  analysis::Frame f;
  if (!reader->next(f)) throw InputError(name, 0, "", "holds no frames");
  const std::optional<double> rpm = rpm_from_setup(f.setup.setup_text, reader->path().string());
  const std::optional<double> steady = steady_from(f.setup.setup_text, reader->path().string());
  analysis::TimeWindow win{o.from, o.to};
  const bool skip = o.skip_start_up && !o.from && steady;
  if (skip) win.from = *steady;
  win.validate();
  if (f.time_in_steps && (o.from || o.to || o.windows > 1))
    throw InputError(name, 0, "--dt", analysis::needs_seconds("--from/--to/--windows [s]"));
  const bool in_steps = f.time_in_steps;
  const int nw = o.windows;
  const double lo = o.from.value_or(0.0), hi = o.to.value_or(0.0);
  const double width = nw > 1 ? (hi - lo) / nw : 0.0;
  std::vector<DrumKpiAnalysis> an(static_cast<std::size_t>(nw), DrumKpiAnalysis(o.kpi));
  long seen = 0;
  do {
    ++seen;
    if (!win.contains(f.time)) continue;
    const int k = nw > 1 ? std::clamp(static_cast<int>(std::floor((f.time - lo + 1e-12) / width)), 0, nw - 1) : 0;
    an[static_cast<std::size_t>(k)].add(f, reader->path().string());
  } while (reader->next(f));
  std::vector<DrumRunKpi> out;
  for (int k = 0; k < nw; ++k) {
    auto& w = an[static_cast<std::size_t>(k)];
    if (w.frames() == 0) {
      throw InputError(name, 0, nw > 1 ? "--windows" : "--from/--to",
                       nw > 1 ? fmt::format("window {} ({:.4g}..{:.4g} s) holds none of the {} frames", k + 1,
                                            lo + k * width, lo + (k + 1) * width, seen)
                       : skip
                           ? fmt::format("none of the {} frames lies after the start-up (t >= {:.4g} s, doc/kpi.md); "
                                         "give --from to use earlier frames",
                                         seen, *steady)
                           : fmt::format("none of the {} frames lies in the time window", seen));
    }
    DrumRunKpi r;
    r.run = nw > 1 ? fmt::format("{} [{}/{}]", name, k + 1, nw) : name;
    r.rpm = rpm;
    r.steady_from = steady;
    r.start_up_skipped = skip;
    r.time_in_steps = in_steps;
    r.kpi = w.finish(name);
    out.push_back(std::move(r));
  }
  return out;
}

std::string drum_profile_rows(std::size_t run, const DrumKpiResult& r) {
  std::string s;
  for (std::size_t i = 0; i < r.x.size(); ++i) {
    const double xr = r.x[i] - r.geometry.center_x;
    s += fmt::format("{},{:.9g},{:.9g},", run, r.x[i], r.z[i]);
    if (std::isfinite(r.sigma[i])) s += fmt::format("{:.9g}", r.sigma[i]);
    s += fmt::format(",{},", r.n_frames[i]);
    if (!r.cubic.empty()) s += fmt::format("{:.9g}", eval_polynomial(r.cubic, xr));
    s += ',';
    if (r.piecewise) s += fmt::format("{:.9g}", (*r.piecewise)(xr));
    s += '\n';
  }
  return s;
}

}  // namespace fl::kpi
