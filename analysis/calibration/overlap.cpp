// flowlayer — intersection over union of two regions (see overlap.hpp).
#include "analysis/calibration/overlap.hpp"

#include <boost/geometry.hpp>  // the algorithms with their default strategies

#include <stdexcept>
#include <string>

namespace fl::calibration {

double intersection_over_union(const MultiPolygon& a, const MultiPolygon& b) {
  std::string why;
  if (!boost::geometry::is_valid(a, why) || !boost::geometry::is_valid(b, why))
    throw std::invalid_argument("intersection_over_union: invalid region: " + why);
  const double area_a = boost::geometry::area(a), area_b = boost::geometry::area(b);
  if (!(area_a > 0.0) && !(area_b > 0.0)) return 1.0;
  if (!(area_a > 0.0) || !(area_b > 0.0)) return 0.0;
  MultiPolygon common;
  boost::geometry::intersection(a, b, common);
  const double both = boost::geometry::area(common);
  return both / (area_a + area_b - both);
}

}  // namespace fl::calibration
