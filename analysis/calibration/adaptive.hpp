// flowlayer — an adaptive design for the CI-region calibration: a Gaussian process per KPI over the
// runs so far, the probability that a point of the plane lies inside every measured CI, and the
// next run(s) where that membership is least certain (largest p (1 - p)). Also the estimate of
// the intersection from the posterior means and its expected misclassified area. Conventions:
// doc/calibration.md, "Adaptive design".
#pragma once

#include "analysis/calibration/gaussian_process.hpp"
#include "analysis/calibration/intersection.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace fl::calibration {

/// One KPI's runs so far and its measured band lo <= KPI <= hi (the mean +- its 95 % CI).
struct KpiObservations {
  std::vector<Sample> samples;
  double lo = 0.0, hi = 0.0;
};

/// One KPI's surface: the Gaussian process of its runs and the band.
struct KpiModel {
  GaussianProcess gp;
  double lo = 0.0, hi = 0.0;
};

struct AdaptiveOptions {
  std::size_t candidates = 21;     ///< candidate grid: candidates x candidates nodes over the box (2 at least)
  std::size_t batch = 1;           ///< points proposed per step
  std::size_t region_cells = 100;  ///< cells per axis of the regions (extract_region) and of the area integral
  GpFitOptions fit;
};

/// P(lo <= f <= hi) for f ~ N(mean, variance); variance 0 gives 1 inside the band, 0 outside.
[[nodiscard]] double band_probability(double mean, double variance, double lo, double hi);

/// A Gaussian process per KPI (fit_gaussian_process over the box). Throws std::invalid_argument
/// for no KPIs, lo > hi or a bound that is NaN, and as fit_gaussian_process.
[[nodiscard]] std::vector<KpiModel> fit_models(std::span<const KpiObservations> kpis, const Bounds& box,
                                               const GpFitOptions& fit = {});

/// Product over the KPIs of band_probability of the posterior (the KPIs taken as independent).
[[nodiscard]] double membership_probability(std::span<const KpiModel> models, double x, double y);
/// p (1 - p) of membership_probability: the variance of the point's membership, largest (1/4)
/// where inside and outside are equally likely.
[[nodiscard]] double acquisition(std::span<const KpiModel> models, double x, double y);

/// The candidates x candidates nodes of a uniform grid over the box, x slowest.
[[nodiscard]] std::vector<Point> candidate_grid(const Bounds& box, std::size_t candidates);

/// The next `batch` points: each the candidate of largest acquisition among those farther than
/// half a grid step (in box units, along either axis) from every sample and every point chosen
/// before (acquisitions within 1e-9 of the largest: the candidate farthest from those points, then
/// the first in grid order, so a flat acquisition gives a space-filling choice); after each choice the point joins
/// every KPI's samples with the posterior mean as its value and the same hyperparameters (kriging believer), so the
/// next choice sees its uncertainty removed. Fewer points when candidates run out. The hyperparameters are fitted once,
/// on the samples given. Deterministic: a function of the samples, box and options.
[[nodiscard]] std::vector<Point> propose(std::span<const KpiObservations> kpis, const Bounds& box,
                                         const AdaptiveOptions& options = {});

/// The intersection of the regions {lo <= posterior mean <= hi} (extract_region with
/// region_cells, intersect_regions): the calibration the runs so far give.
[[nodiscard]] Intersection estimated_intersection(std::span<const KpiModel> models, const Bounds& box,
                                                  std::size_t region_cells = 100);

/// The sum over the cells x cells of a uniform grid of min(p, 1 - p) at the cell's centre times
/// the cell's area: the area expected to be classified wrongly by taking the points with p >= 1/2.
[[nodiscard]] double expected_misclassified_area(std::span<const KpiModel> models, const Bounds& box,
                                                 std::size_t cells = 100);

/// The four corners of the box and its centre: the initial design (corners first, x slowest).
[[nodiscard]] std::vector<Point> corners_and_centre(const Bounds& box);

}  // namespace fl::calibration
