#include "sim/campaign/calibrate.hpp"

#include "analysis/io/error.hpp"
#include "analysis/kpi/measured.hpp"
#include "sim/setup_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <variant>

namespace fl::sim::campaign {

namespace fs = std::filesystem;
namespace cal = fl::calibration;

namespace {

const std::map<std::string, std::string> kMeasuredName = {
    {"coi", "CoI"}, {"daor", "dAoR"}, {"saor", "sAoR"}, {"psi1", "Psi1"}, {"psi3", "Psi3"}};

/// The measured entries' conditions of a case's setup: the drum's rpm, the incline's tilt rate.
std::pair<std::string, std::map<std::string, double>> conditions(const Setup& s) {
  return std::visit(
      [](const auto& p) -> std::pair<std::string, std::map<std::string, double>> {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, dem::DrumParams>) {
          return {"drum", {{"rpm", p.rpm}}};
        } else if constexpr (std::is_same_v<P, dem::LedgeParams>) {
          return {"ledge", {}};
        } else {
          return {"incline", {{"tilt_rate_deg_s", p.tilt_rate_deg}}};
        }
      },
      s.params);
}

std::vector<double> levels(const std::vector<const Record*>& rs, const std::string& f) {
  std::set<double> v;
  for (const Record* r : rs) v.insert(r->factors.at(f));
  return {v.begin(), v.end()};
}

CaseRegion region_of(const Target& t, const std::vector<Record>& records, const std::string& xf, const std::string& yf,
                     SurfaceFit fit) {
  const CaseSurface cs = case_surface(records, t.case_name, t.kpi, xf, yf, fit);
  CaseRegion out{t, cs.design.size(), cs.nodes_expected, {}, 0.0, std::string(cs.kind()), cs.runs, cs.loo_rms()};
  if (cs.surface) out.region = cal::extract_region(*cs.surface, t.lo, t.hi);
  if (cs.fitted) out.region = cal::extract_region(*cs.fitted, t.lo, t.hi);
  if (cs.process)
    out.region =
        cal::extract_region([&](double x, double y) { return cs.process->mean(x, y); }, cs.bounds(), t.lo, t.hi);
  out.area = boost::geometry::area(out.region);
  return out;
}

/// The quadratic through the samples; none when they do not determine one.
std::optional<cal::QuadraticSurface> fit_quadratic(const std::vector<cal::Sample>& samples) {
  if (samples.size() < static_cast<std::size_t>(cal::QuadraticSurface::kTerms)) return std::nullopt;
  try {
    return cal::QuadraticSurface(samples);
  } catch (const std::invalid_argument&) {  // rank-deficient: all points on one conic
    return std::nullopt;
  }
}

/// The Gaussian process over the runs (hyperparameters by maximum likelihood) over their box.
std::optional<cal::GaussianProcess> fit_process(const std::vector<cal::Sample>& samples, const cal::Bounds& box) {
  if (samples.empty() || !(box.x_min < box.x_max) || !(box.y_min < box.y_max)) return std::nullopt;
  return cal::fit_gaussian_process(samples, box);
}

/// Each run against the process refitted without it at the same hyperparameters; absent for
/// fewer than 3 runs.
std::optional<double> process_loo(const cal::GaussianProcess& gp) {
  const auto& all = gp.samples();
  if (all.size() < 3) return std::nullopt;
  double sum = 0.0;
  for (std::size_t k = 0; k < all.size(); ++k) {
    std::vector<cal::Sample> rest = all;
    rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(k));
    const cal::GaussianProcess without(rest, gp.box(), gp.hyperparameters());
    const double e = all[k].value - without.mean(all[k].x, all[k].y);
    sum += e * e;
  }
  return std::sqrt(sum / static_cast<double>(all.size()));
}

cal::Bounds box_of(const std::vector<cal::Sample>& samples) {
  cal::Bounds b{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const auto& p : samples) {
    b.x_min = std::min(b.x_min, p.x);
    b.x_max = std::max(b.x_max, p.x);
    b.y_min = std::min(b.y_min, p.y);
    b.y_max = std::max(b.y_max, p.y);
  }
  return b;
}

std::string surface_text(const CaseRegion& r) {
  const std::string loo = r.loo_rms ? fmt::format("{:.3g}", *r.loo_rms) : std::string("undetermined");
  if (r.surface == "quadratic")
    return fmt::format("quadratic fit over {} runs at {} points, leave-one-out RMS {}", r.runs, r.nodes, loo);
  if (r.surface == "gaussian process")
    return fmt::format("Gaussian process over {} runs at {} points, leave-one-out RMS {}", r.runs, r.nodes, loo);
  if (r.nodes_expected == 0) return fmt::format("{} runs at {} points: no quadratic", r.runs, r.nodes);
  return fmt::format("grid, {} of {} nodes", r.nodes, r.nodes_expected);
}

}  // namespace

std::pair<std::string, std::string> two_factors(const std::vector<Record>& records) {
  std::set<std::string> factors;
  for (const auto& r : records)
    for (const auto& [f, v] : r.factors) factors.insert(f);
  if (factors.size() != 2)
    throw InputError("", 0, "factors",
                     fmt::format("a calibration needs a design of two factors, the records have {}", factors.size()));
  return {*factors.begin(), *factors.rbegin()};
}

SurfaceFit surface_fit_for(DesignKind kind) {
  if (kind == DesignKind::FullFactorial || kind == DesignKind::PlackettBurman) return SurfaceFit::Grid;
  return kind == DesignKind::Adaptive ? SurfaceFit::Gaussian : SurfaceFit::Quadratic;
}

double CaseSurface::operator()(double x, double y) const {
  if (surface) return (*surface)(x, y);
  return fitted ? (*fitted)(x, y) : process->mean(x, y);
}

cal::Bounds CaseSurface::bounds() const {
  if (surface) return surface->bounds();
  return fitted ? fitted->bounds() : process->box();
}

std::string_view CaseSurface::kind() const {
  if (surface) return "grid";
  if (fitted) return "quadratic";
  return process ? "gaussian process" : "none";
}

std::optional<double> CaseSurface::loo_rms() const {
  if (fitted) return fitted->loo_rms();
  return process ? process_loo_rms : std::nullopt;
}

CaseSurface case_surface(const std::vector<Record>& records, const std::string& case_name, const std::string& kpi,
                         const std::string& xf, const std::string& yf, SurfaceFit fit) {
  CaseSurface out{case_name, kpi, {}, 0, 0, std::nullopt, std::nullopt, std::nullopt, std::nullopt};
  std::vector<const Record*> rs;
  for (const auto& r : records)
    if (r.case_name == case_name && r.status == "done" && r.kpis.count(kpi) && std::isfinite(r.kpis.at(kpi)) &&
        r.factors.count(xf) && r.factors.count(yf))
      rs.push_back(&r);
  const auto xs = levels(rs, xf), ys = levels(rs, yf);
  std::vector<cal::Sample> samples;
  std::set<std::pair<double, double>> nodes;
  for (const Record* r : rs) {
    samples.push_back({r->factors.at(xf), r->factors.at(yf), r->kpis.at(kpi)});
    nodes.insert({r->factors.at(xf), r->factors.at(yf)});
  }
  for (const auto& [x, y] : nodes) out.design.emplace_back(x, y);
  out.runs = samples.size();
  if (fit == SurfaceFit::Quadratic) {
    out.fitted = fit_quadratic(samples);
    return out;
  }
  if (fit == SurfaceFit::Gaussian) {
    out.process = fit_process(samples, box_of(samples));
    if (out.process) out.process_loo_rms = process_loo(*out.process);
    return out;
  }
  out.nodes_expected = xs.size() * ys.size();
  if (xs.size() >= 2 && ys.size() >= 2 && nodes.size() == out.nodes_expected) out.surface.emplace(xs, ys, samples);
  return out;
}

std::vector<CaseSurface> case_surfaces(const std::vector<Record>& records, SurfaceFit fit) {
  const auto [xf, yf] = two_factors(records);
  std::map<std::string, std::set<std::string>> kpis;
  for (const auto& r : records)
    for (const auto& [k, v] : r.kpis) kpis[r.case_name].insert(k);
  std::vector<CaseSurface> out;
  for (const auto& [c, ks] : kpis)
    for (const auto& k : ks) out.push_back(case_surface(records, c, k, xf, yf, fit));
  return out;
}

std::vector<Target> targets_from(const fs::path& dir, const std::vector<Record>& records,
                                 const std::vector<fs::path>& measured) {
  std::vector<kpi::MeasuredData> data;
  for (const auto& m : measured) data.push_back(kpi::load_measured(m));
  std::map<std::string, const Record*> first;
  for (const auto& r : records) first.emplace(r.case_name, &r);
  std::vector<Target> out;
  for (const auto& [name, r] : first) {
    const fs::path setup = dir / "runs" / r->run_id / "setup.toml";
    const auto [kind, where] = conditions(read_setup(read_text_file(setup), setup.string()));
    for (const auto& [k, v] : r->kpis) {
      const auto it = kMeasuredName.find(k);
      if (it == kMeasuredName.end()) continue;
      for (const auto& d : data)
        for (const kpi::MeasuredKpi* m : d.find(it->second, where))
          if (m->setup == kind && m->ci95)
            out.push_back({name, k, m->mean - *m->ci95, m->mean + *m->ci95,
                           fmt::format("{} {} {} [{}]", d.path.filename().string(), it->second, m->condition,
                                       fmt::format("{} +- {}", m->mean, *m->ci95))});
    }
  }
  return out;
}

Calibration calibrate(const std::vector<Record>& records, const std::vector<Target>& targets, SurfaceFit fit) {
  Calibration c;
  std::tie(c.x_factor, c.y_factor) = two_factors(records);
  std::vector<cal::MultiPolygon> complete;
  for (const auto& t : targets) {
    c.regions.push_back(region_of(t, records, c.x_factor, c.y_factor, fit));
    if (c.regions.back().has_surface()) complete.push_back(c.regions.back().region);
  }
  if (!complete.empty()) c.intersection = cal::intersect_regions(complete);
  return c;
}

std::string calibration_markdown(const Calibration& c) {
  std::string s = fmt::format("# Calibration over [{}, {}]\n\n", c.x_factor, c.y_factor);
  s += "| case | KPI | measured band | surface | region area |\n|---|---|---|---|---|\n";
  for (const auto& r : c.regions)
    s += fmt::format("| {} | {} | {:.4g} .. {:.4g} ({}) | {} | {} |\n", r.target.case_name, r.target.kpi, r.target.lo,
                     r.target.hi, r.target.source, surface_text(r),
                     r.has_surface() ? fmt::format("{:.4g}", r.area)
                                     : std::string(r.nodes_expected > 0 ? "grid incomplete" : "no surface"));
  s += "\n";
  if (c.intersection.empty) {
    s += "Intersection: empty (no parameter set reproduces every complete KPI within its CI).\n";
  } else {
    s += fmt::format("Intersection: area {:.4g}, {} part(s); candidate sets (centroids, largest first):\n\n",
                     c.intersection.area, c.intersection.candidates.size());
    for (const auto& k : c.intersection.candidates)
      s += fmt::format("- [{}, {}] = [{:.3f}, {:.3f}] (area {:.4g})\n", c.x_factor, c.y_factor, k.centroid.x(),
                       k.centroid.y(), k.area);
  }
  return s;
}

std::string calibration_json(const Calibration& c) {
  nlohmann::json j = {{"x_factor", c.x_factor}, {"y_factor", c.y_factor}, {"regions", nlohmann::json::array()}};
  for (const auto& r : c.regions)
    j["regions"].push_back({{"case", r.target.case_name},
                            {"kpi", r.target.kpi},
                            {"lo", r.target.lo},
                            {"hi", r.target.hi},
                            {"source", r.target.source},
                            {"nodes", r.nodes},
                            {"nodes_expected", r.nodes_expected},
                            {"surface", r.surface},
                            {"runs", r.runs},
                            {"loo_rms", r.loo_rms ? nlohmann::json(*r.loo_rms) : nlohmann::json(nullptr)},
                            {"area", r.area}});
  j["intersection"] = {
      {"empty", c.intersection.empty}, {"area", c.intersection.area}, {"candidates", nlohmann::json::array()}};
  for (const auto& k : c.intersection.candidates)
    j["intersection"]["candidates"].push_back({{"x", k.centroid.x()}, {"y", k.centroid.y()}, {"area", k.area}});
  return j.dump(2) + "\n";
}

}  // namespace fl::sim::campaign
