// flowlayer — how much two regions of the parameter plane agree: the area of their intersection
// over the area of their union (intersection over union, IoU), by Boost.Geometry.
#pragma once

#include "analysis/calibration/region.hpp"

namespace fl::calibration {

/// area(a ∩ b) / area(a ∪ b) in [0, 1]; 1 when both are empty (they agree), 0 when one is.
/// Throws std::invalid_argument for an invalid multi_polygon.
[[nodiscard]] double intersection_over_union(const MultiPolygon& a, const MultiPolygon& b);

}  // namespace fl::calibration
