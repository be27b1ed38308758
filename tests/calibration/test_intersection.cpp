// Intersections of hand-built shapes, areas and centroids by hand: two overlapping rectangles;
// a band against two rectangles (two parts, listed by area); disjoint and edge-touching
// rectangles (empty, flagged); and three regions extracted from linear surfaces (a trapezoid).
#include "analysis/calibration/intersection.hpp"

#include <boost/geometry.hpp>  // the algorithms with their default strategies

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

namespace {

using fl::calibration::Bounds;
using fl::calibration::extract_region;
using fl::calibration::intersect_regions;
using fl::calibration::MultiPolygon;
using fl::calibration::Point;
using fl::calibration::Polygon;
using fl::calibration::RegionOptions;

/// The rectangle [x0, x1] x [y0, y1], clockwise and closed.
Polygon rect(double x0, double y0, double x1, double y1) {
  Polygon p;
  p.outer() = {{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}, {x0, y0}};
  return p;
}

TEST(Intersection, OverlappingRectanglesGiveTheirCommonRectangle) {
  // [0, 2] x [0, 1] and [1, 3] x [0.5, 2]: [1, 2] x [0.5, 1], area 0.5, centroid (1.5, 0.75).
  const std::vector<MultiPolygon> regions{{rect(0, 0, 2, 1)}, {rect(1, 0.5, 3, 2)}};
  const auto r = intersect_regions(regions);
  EXPECT_FALSE(r.empty);
  ASSERT_EQ(r.candidates.size(), 1u);
  EXPECT_DOUBLE_EQ(r.area, 0.5);
  EXPECT_DOUBLE_EQ(r.candidates[0].area, 0.5);
  EXPECT_DOUBLE_EQ(r.candidates[0].centroid.x(), 1.5);
  EXPECT_DOUBLE_EQ(r.candidates[0].centroid.y(), 0.75);
  ASSERT_TRUE(r.midpoint().has_value());
  EXPECT_DOUBLE_EQ(r.midpoint()->x(), 1.5);
  EXPECT_DOUBLE_EQ(r.midpoint()->y(), 0.75);
  std::string why;
  EXPECT_TRUE(boost::geometry::is_valid(r.region, why)) << why;
}

TEST(Intersection, TwoDisjointPartsAreTwoCandidatesByArea) {
  // The band [0, 5] x [0, 1] against [3, 4.5] x [0.5, 3] and [1, 2] x [-1, 2]:
  // [1, 2] x [0, 1] (area 1, centroid (1.5, 0.5)) and [3, 4.5] x [0.5, 1] (area 0.75,
  // centroid (3.75, 0.75)); the midpoint is the larger part's centroid.
  const std::vector<MultiPolygon> regions{{rect(0, 0, 5, 1)}, {rect(3, 0.5, 4.5, 3), rect(1, -1, 2, 2)}};
  const auto r = intersect_regions(regions);
  EXPECT_FALSE(r.empty);
  ASSERT_EQ(r.candidates.size(), 2u);
  EXPECT_DOUBLE_EQ(r.area, 1.75);
  EXPECT_DOUBLE_EQ(r.candidates[0].area, 1.0);
  EXPECT_DOUBLE_EQ(r.candidates[0].centroid.x(), 1.5);
  EXPECT_DOUBLE_EQ(r.candidates[0].centroid.y(), 0.5);
  EXPECT_DOUBLE_EQ(r.candidates[1].area, 0.75);
  EXPECT_DOUBLE_EQ(r.candidates[1].centroid.x(), 3.75);
  EXPECT_DOUBLE_EQ(r.candidates[1].centroid.y(), 0.75);
  EXPECT_DOUBLE_EQ(r.midpoint()->x(), 1.5);
  EXPECT_DOUBLE_EQ(r.midpoint()->y(), 0.5);
  EXPECT_EQ(r.region.size(), 2u);
}

TEST(Intersection, DisjointOrTouchingRegionsAreReportedEmpty) {
  for (const auto& second : {rect(2, 0, 3, 1), rect(1, 0, 2, 1), rect(1, 1, 2, 2)}) {  // apart, edge, corner
    const std::vector<MultiPolygon> regions{{rect(0, 0, 1, 1)}, {second}};
    const auto r = intersect_regions(regions);
    EXPECT_TRUE(r.empty);
    EXPECT_TRUE(r.candidates.empty());
    EXPECT_TRUE(r.region.empty());
    EXPECT_EQ(r.area, 0.0);
    EXPECT_FALSE(r.midpoint().has_value());
  }
  const std::vector<MultiPolygon> with_empty{{rect(0, 0, 1, 1)}, MultiPolygon{}};
  EXPECT_TRUE(intersect_regions(with_empty).empty);
  EXPECT_THROW(intersect_regions({}), std::invalid_argument);
}

TEST(Intersection, RegionsOfThreeLinearSurfacesGiveTheHandComputedTrapezoid) {
  // 0.2 <= x <= 0.6, 0.3 <= y <= 0.9 and x + y <= 1 in the unit square: the trapezoid
  // (0.2, 0.3), (0.2, 0.8), (0.6, 0.4), (0.6, 0.3) = rectangle [0.2, 0.6] x [0.3, 0.4]
  // (area 0.04, centroid (0.4, 0.35)) + triangle (0.2, 0.4), (0.2, 0.8), (0.6, 0.4)
  // (area 0.08, centroid (1/3, 1.6/3)). On 40 x 40 cells the lines x = 0.2, y = 0.3, y = 0.9 and
  // x + y = 1 run through nodes (ties), which move 1e-9 of the value range into the band
  // (doc/calibration.md): each edge moves by at most 2e-9, so area and centroid agree to 1e-8.
  const Bounds box{0.0, 1.0, 0.0, 1.0};
  const RegionOptions opt{40, 40};
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<MultiPolygon> regions{
      extract_region([](double x, double) { return x; }, box, 0.2, 0.6, opt),
      extract_region([](double, double y) { return y; }, box, 0.3, 0.9, opt),
      extract_region([](double x, double y) { return x + y; }, box, -inf, 1.0, opt)};
  const auto r = intersect_regions(regions);
  ASSERT_EQ(r.candidates.size(), 1u);
  const double area = 0.04 + 0.08;
  EXPECT_NEAR(r.area, area, 1e-8);
  EXPECT_NEAR(r.candidates[0].centroid.x(), (0.04 * 0.4 + 0.08 / 3.0) / area, 1e-8);
  EXPECT_NEAR(r.candidates[0].centroid.y(), (0.04 * 0.35 + 0.08 * 1.6 / 3.0) / area, 1e-8);
}

}  // namespace
