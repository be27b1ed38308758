// Regions lo <= f <= hi by marching squares against closed forms: the band of f = x is the
// rectangle exactly; the half-plane x + y <= 1/2 is the exact triangle closed along the box edges;
// the disk x^2 + y^2 <= r^2 and the annulus r1^2 <= x^2 + y^2 <= r2^2 (one hole) converge to
// their areas within the discretisation bound 3 pi h^2 / 4 (doc/calibration.md); two blobs come
// out as two polygons; an empty band and a full band.
#include "analysis/calibration/region.hpp"

#include <boost/geometry.hpp>  // the algorithms with their default strategies

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace {

namespace bg = boost::geometry;
using fl::calibration::Bounds;
using fl::calibration::extract_region;
using fl::calibration::MultiPolygon;
using fl::calibration::Point;
using fl::calibration::RegionOptions;

constexpr double kInf = std::numeric_limits<double>::infinity();

template <typename Geometry>
Point centroid_of(const Geometry& g) {
  Point c{0.0, 0.0};
  bg::centroid(g, c);
  return c;
}

double radius2(double x, double y) { return x * x + y * y; }

/// |area - exact| bound for a circle boundary sampled with cell size h (doc/calibration.md):
/// crossings lie at most h^2 / (8 r) inside the circle and chords of length <= sqrt(2) h sag by at
/// most h^2 / (4 r), so the boundary is within 3 h^2 / (8 r) of the circle: area error <= 3 pi h^2 / 4.
double circle_area_bound(double h) { return 0.75 * std::numbers::pi * h * h; }

TEST(Region, BandOfALinearFunctionIsTheRectangleExactly) {
  const auto region =
      extract_region([](double x, double) { return x; }, Bounds{0.0, 1.0, 0.0, 2.0}, 0.23, 0.71, RegionOptions{37, 23});
  std::string why;
  EXPECT_TRUE(bg::is_valid(region, why)) << why;
  ASSERT_EQ(region.size(), 1u);
  EXPECT_TRUE(region[0].inners().empty());
  EXPECT_NEAR(bg::area(region), 0.48 * 2.0, 1e-12);
  bg::model::box<Point> env;
  bg::envelope(region, env);
  EXPECT_NEAR(env.min_corner().x(), 0.23, 1e-14);
  EXPECT_NEAR(env.max_corner().x(), 0.71, 1e-14);
  EXPECT_EQ(env.min_corner().y(), 0.0);
  EXPECT_EQ(env.max_corner().y(), 2.0);
  EXPECT_EQ(region[0].outer().size(), 5u);  // four corners and the closing point: collinear runs merged
  EXPECT_GT(bg::area(region[0]), 0.0);      // clockwise outer ring: positive area in Boost's default
}

TEST(Region, HalfPlaneIsClosedAlongTheBoxEdges) {
  // x + y <= 1/2 in the unit square: the triangle (0,0), (0,1/2), (1/2,0), area 1/8, centroid (1/6, 1/6).
  const auto region = extract_region([](double x, double y) { return x + y; }, Bounds{0.0, 1.0, 0.0, 1.0}, -kInf, 0.5,
                                     RegionOptions{13, 9});
  std::string why;
  EXPECT_TRUE(bg::is_valid(region, why)) << why;
  ASSERT_EQ(region.size(), 1u);
  EXPECT_NEAR(bg::area(region), 0.125, 1e-12);
  const Point c = centroid_of(region);
  EXPECT_NEAR(c.x(), 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(c.y(), 1.0 / 6.0, 1e-12);
}

TEST(Region, DiskAreaConvergesWithinTheDiscretisationBound) {
  const double r = 0.8;
  const double exact = std::numbers::pi * r * r;
  double previous_error = kInf;
  for (std::size_t n : {25u, 50u, 100u, 200u}) {
    const auto region = extract_region(radius2, Bounds{-1.0, 1.0, -1.0, 1.0}, -kInf, r * r, RegionOptions{n, n});
    std::string why;
    EXPECT_TRUE(bg::is_valid(region, why)) << why;
    ASSERT_EQ(region.size(), 1u);
    EXPECT_TRUE(region[0].inners().empty());
    const double a = bg::area(region);
    const double h = 2.0 / static_cast<double>(n);
    // The polygon's vertices lie inside the circle (the linear interpolant of a convex f
    // overestimates it), so the polygon is inside the disk.
    EXPECT_LT(a, exact) << n;
    EXPECT_LE(exact - a, circle_area_bound(h)) << n;
    EXPECT_LT(exact - a, previous_error);
    previous_error = exact - a;
    const Point c = centroid_of(region);
    EXPECT_NEAR(c.x(), 0.0, 1e-12);
    EXPECT_NEAR(c.y(), 0.0, 1e-12);
  }
}

TEST(Region, AnnulusHasOneHole) {
  const double r1 = 0.3, r2 = 0.8;
  const std::size_t n = 100;
  const double h = 2.0 / static_cast<double>(n);
  const auto region = extract_region(radius2, Bounds{-1.0, 1.0, -1.0, 1.0}, r1 * r1, r2 * r2, RegionOptions{n, n});
  std::string why;
  EXPECT_TRUE(bg::is_valid(region, why)) << why;
  ASSERT_EQ(region.size(), 1u);
  ASSERT_EQ(region[0].inners().size(), 1u);
  // Outer polygon inside the outer circle, hole polygon inside the inner circle: the two errors
  // have opposite signs, each at most 3 pi h^2 / 4.
  EXPECT_NEAR(bg::area(region), std::numbers::pi * (r2 * r2 - r1 * r1), circle_area_bound(h));
  EXPECT_FALSE(bg::covered_by(Point{0.0, 0.0}, region));
  EXPECT_TRUE(bg::covered_by(Point{0.5, 0.1}, region));
  EXPECT_FALSE(bg::covered_by(Point{0.9, 0.0}, region));
}

TEST(Region, TwoSeparateBlobsAreTwoPolygons) {
  // (x^2 - 1/4)^2 + y^2 <= 0.01: two blobs around (+-1/2, 0), mirror images of each other.
  const auto f = [](double x, double y) { return (x * x - 0.25) * (x * x - 0.25) + y * y; };
  const auto region = extract_region(f, Bounds{-1.0, 1.0, -0.5, 0.5}, -kInf, 0.01, RegionOptions{160, 80});
  std::string why;
  EXPECT_TRUE(bg::is_valid(region, why)) << why;
  ASSERT_EQ(region.size(), 2u);
  const Point c0 = centroid_of(region[0]);
  const Point c1 = centroid_of(region[1]);
  EXPECT_NEAR(c0.x(), -c1.x(), 1e-12);
  EXPECT_NEAR(std::abs(c0.x()), 0.5, 0.02);
  EXPECT_NEAR(bg::area(region[0]), bg::area(region[1]), 1e-12);
}

TEST(Region, EmptyAndFullBands) {
  const Bounds box{0.0, 2.0, 0.0, 3.0};
  const auto none = extract_region(radius2, box, 20.0, 30.0, RegionOptions{10, 10});
  EXPECT_TRUE(none.empty());
  const auto all = extract_region(radius2, box, -1.0, kInf, RegionOptions{10, 10});
  ASSERT_EQ(all.size(), 1u);
  EXPECT_DOUBLE_EQ(bg::area(all), 6.0);
}

TEST(Region, GridSurfaceBandAndBadArguments) {
  // f = x on a 2 x 2 grid over [0, 2] x [0, 1]: the band 0.5 <= f <= 1.5 is [0.5, 1.5] x [0, 1].
  const std::vector<fl::calibration::Sample> s{{0.0, 0.0, 0.0}, {2.0, 0.0, 2.0}, {0.0, 1.0, 0.0}, {2.0, 1.0, 2.0}};
  const fl::calibration::GridSurface g({0.0, 2.0}, {0.0, 1.0}, s);
  EXPECT_NEAR(bg::area(extract_region(g, 0.5, 1.5, RegionOptions{7, 5})), 1.0, 1e-12);
  const auto f = [](double x, double) { return x; };
  EXPECT_THROW(extract_region(f, Bounds{0.0, 1.0, 0.0, 1.0}, 0.6, 0.4), std::invalid_argument);
  EXPECT_THROW(extract_region(f, Bounds{0.0, 0.0, 0.0, 1.0}, 0.1, 0.4), std::invalid_argument);
  EXPECT_THROW(extract_region(f, Bounds{0.0, 1.0, 0.0, 1.0}, 0.1, 0.4, RegionOptions{0, 3}), std::invalid_argument);
  EXPECT_THROW(extract_region([](double, double) { return std::nan(""); }, Bounds{0.0, 1.0, 0.0, 1.0}, 0.1, 0.4),
               std::invalid_argument);
}

}  // namespace
