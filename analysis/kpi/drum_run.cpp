#include "analysis/kpi/drum_run.hpp"

#include "analysis/io/error.hpp"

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

std::optional<double> rpm_from_setup(const std::string& text, const std::string& file) {
  if (text.empty()) return std::nullopt;
  toml::table t;
  try {
    t = toml::parse(text, file + " (setup_toml)");
  } catch (const toml::parse_error& e) {
    throw InputError(file, static_cast<long>(e.source().begin.line), "setup_toml",
                     std::string("cannot parse the setup TOML: ") + std::string(e.description()));
  }
  for (const toml::node* n : {t.at_path("protocol.rpm").node(), t.at_path("rpm").node()}) {
    if (n == nullptr) continue;
    if (auto v = n->value<double>()) return *v;
    throw InputError(file, static_cast<long>(n->source().begin.line), "setup_toml: rpm", "is not a number");
  }
  return std::nullopt;
}

std::vector<DrumRunKpi> drum_run_kpis(const std::string& file, const DrumRunKpiOptions& o) {
  o.validate();
  const int nw = o.windows;
  const double lo = o.from.value_or(0.0), hi = o.to.value_or(0.0);
  const double width = nw > 1 ? (hi - lo) / nw : 0.0;
  std::vector<DrumKpiAnalysis> an(static_cast<std::size_t>(nw), DrumKpiAnalysis(o.kpi));
  auto reader = io::open_frames(file, o.read);
  analysis::Frame f;
  std::optional<double> rpm;
  bool first = true;
  long seen = 0;
  while (reader->next(f)) {
    ++seen;
    if (first) {
      rpm = rpm_from_setup(f.setup.setup_text, file);
      first = false;
    }
    if (o.from && f.time < *o.from - 1e-12) continue;
    if (o.to && f.time > *o.to + 1e-12) continue;
    const int k = nw > 1 ? std::clamp(static_cast<int>(std::floor((f.time - lo + 1e-12) / width)), 0, nw - 1) : 0;
    an[static_cast<std::size_t>(k)].add(f, file);
  }
  if (seen == 0) throw InputError(file, 0, "", "holds no frames");
  std::vector<DrumRunKpi> out;
  for (int k = 0; k < nw; ++k) {
    auto& w = an[static_cast<std::size_t>(k)];
    if (w.frames() == 0) {
      throw InputError(file, 0, nw > 1 ? "--windows" : "--from/--to",
                       nw > 1 ? fmt::format("window {} ({:.4g}..{:.4g} s) holds none of the {} frames", k + 1,
                                            lo + k * width, lo + (k + 1) * width, seen)
                              : fmt::format("none of the {} frames lies in the time window", seen));
    }
    DrumRunKpi r;
    r.run = nw > 1 ? fmt::format("{} [{}/{}]", file, k + 1, nw) : file;
    r.rpm = rpm;
    r.kpi = w.finish(file);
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
