// flowlayer — intersection of CI regions and its candidate sets (see intersection.hpp).
#include "analysis/calibration/intersection.hpp"

#include <boost/geometry.hpp>  // the algorithms with their default strategies

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace fl::calibration {

std::optional<Point> Intersection::midpoint() const {
  if (candidates.empty()) return std::nullopt;
  return candidates.front().centroid;
}

Intersection intersect_regions(std::span<const MultiPolygon> regions) {
  if (regions.empty()) throw std::invalid_argument("intersect_regions: no regions");
  for (std::size_t k = 0; k < regions.size(); ++k) {
    std::string why;
    if (!boost::geometry::is_valid(regions[k], why)) {
      throw std::invalid_argument("intersect_regions: region " + std::to_string(k) + " is invalid: " + why);
    }
  }
  MultiPolygon acc = regions.front();
  for (std::size_t k = 1; k < regions.size() && !acc.empty(); ++k) {
    MultiPolygon next;
    boost::geometry::intersection(acc, regions[k], next);
    acc = std::move(next);
  }

  Intersection result;
  for (Polygon& p : acc) {
    boost::geometry::correct(p);
    const double a = boost::geometry::area(p);
    if (!(a > 0.0)) continue;
    Candidate c;
    c.area = a;
    boost::geometry::centroid(p, c.centroid);
    c.part = std::move(p);
    result.candidates.push_back(std::move(c));
  }
  std::sort(result.candidates.begin(), result.candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.area != b.area) return a.area > b.area;
    if (a.centroid.x() != b.centroid.x()) return a.centroid.x() < b.centroid.x();
    return a.centroid.y() < b.centroid.y();
  });
  for (const Candidate& c : result.candidates) {
    result.region.push_back(c.part);
    result.area += c.area;
  }
  result.empty = result.candidates.empty();
  return result;
}

}  // namespace fl::calibration
