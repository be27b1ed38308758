// flowlayer campaign — one step of an adaptive design (see adaptive_step.hpp).
#include "sim/campaign/adaptive_step.hpp"

#include "analysis/calibration/overlap.hpp"
#include "analysis/io/error.hpp"

#include <algorithm>
#include <cmath>

namespace fl::sim::campaign {

namespace cal = fl::calibration;

namespace {

/// The records of the first n points.
std::vector<Record> of_points(const std::vector<Record>& records, const std::vector<DesignPoint>& points,
                              std::size_t n) {
  std::vector<Record> out;
  std::copy_if(records.begin(), records.end(), std::back_inserter(out), [&](const Record& r) {
    return std::find(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(n), r.factors) !=
           points.begin() + static_cast<std::ptrdiff_t>(n);
  });
  return out;
}

cal::AdaptiveOptions options_of(const AdaptiveSettings& a) {
  cal::AdaptiveOptions o;
  o.candidates = a.candidates;
  o.batch = a.batch;
  return o;
}

cal::Intersection estimate(const CampaignDesign& d, const std::vector<Record>& records,
                           const std::vector<Target>& targets) {
  const auto obs = adaptive_observations(d, records, targets);
  return cal::estimated_intersection(cal::fit_models(obs, adaptive_box(d)), adaptive_box(d));
}

}  // namespace

cal::Bounds adaptive_box(const CampaignDesign& d) {
  return {d.factors.at(0).lo, d.factors.at(0).hi, d.factors.at(1).lo, d.factors.at(1).hi};
}

std::vector<cal::KpiObservations> adaptive_observations(const CampaignDesign& d, const std::vector<Record>& records,
                                                        const std::vector<Target>& targets) {
  const std::string& xf = d.factors.at(0).name;
  const std::string& yf = d.factors.at(1).name;
  std::vector<cal::KpiObservations> out;
  for (const Target& t : targets) {
    cal::KpiObservations o{{}, t.lo, t.hi};
    for (const Record& r : records) {
      const auto v = r.kpis.find(t.kpi);
      if (r.case_name != t.case_name || r.status != "done" || v == r.kpis.end() || !std::isfinite(v->second) ||
          !r.factors.count(xf) || !r.factors.count(yf))
        continue;
      o.samples.push_back({r.factors.at(xf), r.factors.at(yf), v->second});
    }
    if (o.samples.empty())
      throw InputError("", 0, "design.kpis", "no done run gives the KPI of case '" + t.case_name + "'", t.kpi);
    out.push_back(std::move(o));
  }
  if (out.empty()) throw InputError("", 0, "design.kpis", "no measured CI for the KPIs of the cases");
  return out;
}

std::vector<std::size_t> step_sizes(const AdaptiveSettings& a, std::size_t initial) {
  std::vector<std::size_t> out = {std::min(initial, a.budget)};
  while (out.back() < a.budget) out.push_back(std::min(out.back() + a.batch, a.budget));
  return out;
}

AdaptiveStep adaptive_step(const Campaign& c, const std::vector<DesignPoint>& points,
                           const std::vector<Record>& records, const std::vector<Target>& targets) {
  const CampaignDesign& d = c.design;
  const AdaptiveSettings& a = d.adaptive;
  AdaptiveStep s;
  s.intersection = estimate(d, records, targets);
  std::vector<std::size_t> sizes = step_sizes(a, adaptive_initial_points(d).size());
  sizes.erase(std::remove_if(sizes.begin(), sizes.end(), [&](std::size_t n) { return n > points.size(); }),
              sizes.end());
  if (sizes.size() > a.stable_steps) {
    cal::MultiPolygon before =
        estimate(d, of_points(records, points, sizes[sizes.size() - a.stable_steps - 1]), targets).region;
    for (std::size_t k = sizes.size() - a.stable_steps; k < sizes.size(); ++k) {
      cal::MultiPolygon now = estimate(d, of_points(records, points, sizes[k]), targets).region;
      s.iou.push_back(cal::intersection_over_union(before, now));
      before = std::move(now);
    }
  }
  if (points.size() >= a.budget) {
    s.stop = "budget";
  } else if (!s.intersection.empty && !s.iou.empty() &&
             std::all_of(s.iou.begin(), s.iou.end(), [&](double v) { return v >= a.stable_iou; })) {
    s.stop = "stable";
  } else {
    const auto obs = adaptive_observations(d, records, targets);
    for (const cal::Point& p : cal::propose(obs, adaptive_box(d), options_of(a))) {
      if (points.size() + s.next.size() >= a.budget) break;
      s.next.push_back({{d.factors[0].name, p.x()}, {d.factors[1].name, p.y()}});
    }
    if (s.next.empty()) s.stop = "candidates";
  }
  return s;
}

}  // namespace fl::sim::campaign
