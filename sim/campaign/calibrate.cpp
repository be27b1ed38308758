#include "sim/campaign/calibrate.hpp"

#include "analysis/io/error.hpp"
#include "analysis/kpi/measured.hpp"
#include "sim/setup_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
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

CaseRegion region_of(const Target& t, const std::vector<Record>& records, const std::string& xf,
                     const std::string& yf) {
  const CaseSurface cs = case_surface(records, t.case_name, t.kpi, xf, yf);
  CaseRegion out{t, cs.design.size(), cs.nodes_expected, {}, 0.0};
  if (!cs.surface) return out;
  out.region = cal::extract_region(*cs.surface, t.lo, t.hi);
  out.area = boost::geometry::area(out.region);
  return out;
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

CaseSurface case_surface(const std::vector<Record>& records, const std::string& case_name, const std::string& kpi,
                         const std::string& xf, const std::string& yf) {
  CaseSurface out{case_name, kpi, {}, 0, std::nullopt};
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
  out.nodes_expected = xs.size() * ys.size();
  if (xs.size() >= 2 && ys.size() >= 2 && nodes.size() == out.nodes_expected) out.surface.emplace(xs, ys, samples);
  return out;
}

std::vector<CaseSurface> case_surfaces(const std::vector<Record>& records) {
  const auto [xf, yf] = two_factors(records);
  std::map<std::string, std::set<std::string>> kpis;
  for (const auto& r : records)
    for (const auto& [k, v] : r.kpis) kpis[r.case_name].insert(k);
  std::vector<CaseSurface> out;
  for (const auto& [c, ks] : kpis)
    for (const auto& k : ks) out.push_back(case_surface(records, c, k, xf, yf));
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

Calibration calibrate(const std::vector<Record>& records, const std::vector<Target>& targets) {
  Calibration c;
  std::tie(c.x_factor, c.y_factor) = two_factors(records);
  std::vector<cal::MultiPolygon> complete;
  for (const auto& t : targets) {
    c.regions.push_back(region_of(t, records, c.x_factor, c.y_factor));
    if (c.regions.back().nodes_expected > 0 && c.regions.back().nodes == c.regions.back().nodes_expected)
      complete.push_back(c.regions.back().region);
  }
  if (!complete.empty()) c.intersection = cal::intersect_regions(complete);
  return c;
}

std::string calibration_markdown(const Calibration& c) {
  std::string s = fmt::format("# Calibration over [{}, {}]\n\n", c.x_factor, c.y_factor);
  s += "| case | KPI | measured band | grid nodes | region area |\n|---|---|---|---|---|\n";
  for (const auto& r : c.regions)
    s += fmt::format("| {} | {} | {:.4g} .. {:.4g} ({}) | {} of {} | {} |\n", r.target.case_name, r.target.kpi,
                     r.target.lo, r.target.hi, r.target.source, r.nodes, r.nodes_expected,
                     r.nodes == r.nodes_expected && r.nodes_expected > 0 ? fmt::format("{:.4g}", r.area)
                                                                         : std::string("grid incomplete"));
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
                            {"area", r.area}});
  j["intersection"] = {
      {"empty", c.intersection.empty}, {"area", c.intersection.area}, {"candidates", nlohmann::json::array()}};
  for (const auto& k : c.intersection.candidates)
    j["intersection"]["candidates"].push_back({{"x", k.centroid.x()}, {"y", k.centroid.y()}, {"area", k.area}});
  return j.dump(2) + "\n";
}

}  // namespace fl::sim::campaign
