// flowlayer — the adaptive design's acquisition and proposals (see adaptive.hpp).
#include "analysis/calibration/adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>

namespace fl::calibration {

namespace {

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// The smallest distance, in box units along the larger axis difference, to a taken point.
double clearance(const Point& c, std::span<const Point> taken, const Bounds& box) {
  const double sx = box.x_max - box.x_min, sy = box.y_max - box.y_min;
  double d = std::numeric_limits<double>::infinity();
  for (const Point& t : taken) d = std::min(d, std::max(std::abs(t.x() - c.x()) / sx, std::abs(t.y() - c.y()) / sy));
  return d;
}

/// Every KPI's samples with (p, its posterior mean) added, same hyperparameters.
std::vector<KpiModel> believe(const std::vector<KpiModel>& models, const Point& p) {
  std::vector<KpiModel> out;
  out.reserve(models.size());
  for (const KpiModel& m : models) {
    std::vector<Sample> s = m.gp.samples();
    s.push_back({p.x(), p.y(), m.gp.mean(p.x(), p.y())});
    out.push_back({GaussianProcess(s, m.gp.box(), m.gp.hyperparameters()), m.lo, m.hi});
  }
  return out;
}

/// The free candidate (clearance above half a grid step) of largest acquisition; of those within
/// kTie of it, the one farthest from the taken points; none when every candidate is taken.
std::optional<Point> best_candidate(std::span<const KpiModel> models, std::span<const Point> grid,
                                    std::span<const Point> taken, const Bounds& box, std::size_t candidates) {
  constexpr double kTie = 1e-9;
  const double half = 0.5 / static_cast<double>(candidates - 1);
  std::optional<Point> best;
  double best_a = -1.0, best_d = 0.0;
  for (const Point& c : grid) {
    const double d = clearance(c, taken, box);
    if (!(d > half)) continue;
    const double a = acquisition(models, c.x(), c.y());
    if (a > best_a + kTie || (a > best_a - kTie && d > best_d)) {
      best_a = std::max(a, best_a);
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace

double band_probability(double mean, double variance, double lo, double hi) {
  if (!(variance > 0.0)) return mean >= lo && mean <= hi ? 1.0 : 0.0;
  const double sd = std::sqrt(variance);
  return std::max(0.0, normal_cdf((hi - mean) / sd) - normal_cdf((lo - mean) / sd));
}

std::vector<KpiModel> fit_models(std::span<const KpiObservations> kpis, const Bounds& box, const GpFitOptions& fit) {
  if (kpis.empty()) throw std::invalid_argument("fit_models: no KPIs");
  std::vector<KpiModel> out;
  for (const KpiObservations& k : kpis) {
    if (std::isnan(k.lo) || std::isnan(k.hi) || k.lo > k.hi) throw std::invalid_argument("fit_models: bad band");
    out.push_back({fit_gaussian_process(k.samples, box, fit), k.lo, k.hi});
  }
  return out;
}

double membership_probability(std::span<const KpiModel> models, double x, double y) {
  return std::accumulate(models.begin(), models.end(), 1.0, [&](double p, const KpiModel& m) {
    return p * band_probability(m.gp.mean(x, y), m.gp.variance(x, y), m.lo, m.hi);
  });
}

double acquisition(std::span<const KpiModel> models, double x, double y) {
  const double p = membership_probability(models, x, y);
  return p * (1.0 - p);
}

std::vector<Point> candidate_grid(const Bounds& box, std::size_t candidates) {
  if (candidates < 2) throw std::invalid_argument("candidate_grid: fewer than 2 candidates per axis");
  std::vector<Point> out;
  const auto step = static_cast<double>(candidates - 1);
  for (std::size_t i = 0; i < candidates; ++i)
    for (std::size_t j = 0; j < candidates; ++j)
      out.emplace_back(box.x_min + (box.x_max - box.x_min) * static_cast<double>(i) / step,
                       box.y_min + (box.y_max - box.y_min) * static_cast<double>(j) / step);
  return out;
}

std::vector<Point> propose(std::span<const KpiObservations> kpis, const Bounds& box, const AdaptiveOptions& o) {
  std::vector<KpiModel> models = fit_models(kpis, box, o.fit);
  const std::vector<Point> grid = candidate_grid(box, o.candidates);
  std::vector<Point> taken;
  for (const KpiObservations& k : kpis)
    std::transform(k.samples.begin(), k.samples.end(), std::back_inserter(taken),
                   [](const Sample& s) { return Point(s.x, s.y); });
  std::vector<Point> chosen;
  while (chosen.size() < o.batch) {
    const std::optional<Point> next = best_candidate(models, grid, taken, box, o.candidates);
    if (!next) break;
    chosen.push_back(*next);
    taken.push_back(*next);
    if (chosen.size() < o.batch) models = believe(models, *next);
  }
  return chosen;
}

Intersection estimated_intersection(std::span<const KpiModel> models, const Bounds& box, std::size_t region_cells) {
  std::vector<MultiPolygon> regions(models.size());
  std::transform(models.begin(), models.end(), regions.begin(), [&](const KpiModel& m) {
    return extract_region([&](double x, double y) { return m.gp.mean(x, y); }, box, m.lo, m.hi,
                          {region_cells, region_cells});
  });
  return intersect_regions(regions);
}

double expected_misclassified_area(std::span<const KpiModel> models, const Bounds& box, std::size_t cells) {
  if (cells == 0) throw std::invalid_argument("expected_misclassified_area: no cells");
  const double dx = (box.x_max - box.x_min) / static_cast<double>(cells);
  const double dy = (box.y_max - box.y_min) / static_cast<double>(cells);
  double sum = 0.0;
  for (std::size_t i = 0; i < cells; ++i)
    for (std::size_t j = 0; j < cells; ++j) {
      const double p = membership_probability(models, box.x_min + (static_cast<double>(i) + 0.5) * dx,
                                              box.y_min + (static_cast<double>(j) + 0.5) * dy);
      sum += std::min(p, 1.0 - p);
    }
  return sum * dx * dy;
}

std::vector<Point> corners_and_centre(const Bounds& box) {
  return {{box.x_min, box.y_min},
          {box.x_min, box.y_max},
          {box.x_max, box.y_min},
          {box.x_max, box.y_max},
          {0.5 * (box.x_min + box.x_max), 0.5 * (box.y_min + box.y_max)}};
}

}  // namespace fl::calibration
