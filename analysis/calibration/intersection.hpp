// flowlayer — the intersection of several CI regions of the parameter plane, its connected parts
// and their centroids as the candidate calibrated parameter sets. Conventions: doc/calibration.md.
#pragma once

#include "analysis/calibration/region.hpp"

#include <optional>
#include <span>
#include <vector>

namespace fl::calibration {

/// One connected part of an intersection (one polygon of its multi_polygon).
struct Candidate {
  Polygon part;
  double area = 0.0;
  Point centroid{0.0, 0.0};  ///< boost::geometry::centroid of the part: the candidate parameter set
};

struct Intersection {
  MultiPolygon region;  ///< the parts with positive area
  double area = 0.0;
  bool empty = true;                  ///< no part with positive area
  std::vector<Candidate> candidates;  ///< every part, by decreasing area (ties: smaller centroid x, then y)

  /// Centroid of the largest part; absent when empty.
  [[nodiscard]] std::optional<Point> midpoint() const;
};

/// boost::geometry::intersection of all regions, folded left to right. Parts of zero area (regions
/// that only touch along an edge or at a point) are dropped, and an intersection with no part left
/// is reported with empty = true. Throws std::invalid_argument for no regions or an invalid region.
Intersection intersect_regions(std::span<const MultiPolygon> regions);

}  // namespace fl::calibration
