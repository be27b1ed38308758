// flowlayer — the region of the parameter plane where a response surface lies inside an interval
// [lo, hi] (e.g. a KPI's measured 95 % CI), as Boost.Geometry polygons extracted by marching
// squares on a sampling grid. Conventions and tolerances: doc/calibration.md.
#pragma once

#include "analysis/calibration/surface.hpp"

#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <cstddef>
#include <functional>

namespace fl::calibration {

/// A point (x, y) of the parameter plane.
using Point = boost::geometry::model::d2::point_xy<double>;
/// Boost.Geometry's default polygon: clockwise outer ring, counter-clockwise holes, closed rings.
using Polygon = boost::geometry::model::polygon<Point>;
using MultiPolygon = boost::geometry::model::multi_polygon<Polygon>;

struct RegionOptions {
  std::size_t nx = 200;  ///< sampling cells along x over the box (at least 1)
  std::size_t ny = 200;  ///< sampling cells along y over the box (at least 1)
};

/// The region {(x, y) in box : lo <= f(x, y) <= hi}. f is sampled on the (nx + 1) x (ny + 1)
/// nodes of a uniform grid over box; along every grid edge f is taken as linear between its
/// nodes (crossing points by linear interpolation), and each cell contributes the convex polygon
/// of the in-band points on its boundary (a saddle cell joins its two in-band corners). The
/// cells' polygons are merged exactly (shared edges cancel), so the region is closed along the
/// box edges and holes come out as inner rings. lo may be -infinity and hi +infinity.
/// The result passed boost::geometry::correct and is_valid. Throws std::invalid_argument for
/// lo > hi, a NaN bound, an empty box, nx or ny = 0, or a non-finite sample of f;
/// std::logic_error if the polygons fail is_valid (the message says why).
MultiPolygon extract_region(const std::function<double(double, double)>& f, const Bounds& box, double lo, double hi,
                            const RegionOptions& options = {});

/// extract_region over the grid's bounds.
MultiPolygon extract_region(const GridSurface& surface, double lo, double hi, const RegionOptions& options = {});
/// extract_region over the bounding box of the fit's samples.
MultiPolygon extract_region(const QuadraticSurface& surface, double lo, double hi, const RegionOptions& options = {});

}  // namespace fl::calibration
