// flowlayer campaign — one step of an adaptive design (doc/campaigns.md, "Adaptive designs"):
// from the records of the points so far and the measured CIs, a Gaussian process per case and
// KPI (analysis/calibration/adaptive.hpp), the estimated intersection, whether it has settled,
// and the next points where its boundary is least certain. A function of the records alone, so a
// resumed campaign proposes the same points.
#pragma once

#include "analysis/calibration/adaptive.hpp"
#include "sim/campaign/calibrate.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/record.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace fl::sim::campaign {

/// The design's two factors' box: x the first factor, y the second.
calibration::Bounds adaptive_box(const CampaignDesign& d);

/// Per target, the samples (x: first factor, y: second) of the target's case's done records with
/// the KPI defined, and the band.
std::vector<calibration::KpiObservations> adaptive_observations(const CampaignDesign& d,
                                                                const std::vector<Record>& records,
                                                                const std::vector<Target>& targets);

/// The point counts after each step: the initial count, then + batch up to the budget.
std::vector<std::size_t> step_sizes(const AdaptiveSettings& a, std::size_t initial);

struct AdaptiveStep {
  std::vector<DesignPoint> next;  ///< the points to run next (empty: stop)
  std::string stop;               ///< why it stops: "budget", "stable", "candidates" (none left); empty: it goes on
  std::vector<double> iou;        ///< IoU of the estimates of consecutive steps, oldest first
  calibration::Intersection intersection;  ///< the estimate from every point so far
};

/// The step after `points` (the design's points so far, in order, beginning with the initial
/// design; every run done): stop when the budget is spent, or when the estimate is not empty and
/// the estimated intersections of the last stable_steps + 1 step sizes (step_sizes from the
/// initial design's count) agree pairwise in a row to IoU >= stable_iou (each from the records
/// of that step's first points); else the proposals, at most the budget left. Throws
/// fl::InputError when a target has no sample.
AdaptiveStep adaptive_step(const Campaign& c, const std::vector<DesignPoint>& points,
                           const std::vector<Record>& records, const std::vector<Target>& targets);

}  // namespace fl::sim::campaign
