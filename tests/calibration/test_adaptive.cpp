// The adaptive design on hand-built cases: the band probability against the normal CDF's
// closed form, the membership of a product of bands, the next point where a known boundary is
// (a linear KPI whose band edge is the line x = 0.6), the batch spread along it, determinism, the
// estimated intersection of linear KPIs (a rectangle by hand) and the IoU of rectangles by hand.
#include "analysis/calibration/adaptive.hpp"
#include "analysis/calibration/overlap.hpp"

#include <gtest/gtest.h>

#include <boost/geometry.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace {

using namespace fl::calibration;

constexpr Bounds kUnit{0.0, 1.0, 0.0, 1.0};

std::vector<Sample> on_grid(int n, double (*f)(double, double)) {
  std::vector<Sample> s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) s.push_back({i / (n - 1.0), j / (n - 1.0), f(i / (n - 1.0), j / (n - 1.0))});
  return s;
}

double ramp_x(double x, double) { return 10.0 * x; }
double ramp_y(double, double y) { return 10.0 * y; }

MultiPolygon rectangle(double x0, double x1, double y0, double y1) {
  Polygon p;
  boost::geometry::append(p.outer(), Point(x0, y0));
  boost::geometry::append(p.outer(), Point(x0, y1));
  boost::geometry::append(p.outer(), Point(x1, y1));
  boost::geometry::append(p.outer(), Point(x1, y0));
  boost::geometry::append(p.outer(), Point(x0, y0));
  return {p};
}

TEST(Adaptive, BandProbabilityIsTheNormalMassInTheBand) {
  // N(0, 1) in [-1.96, 1.96]: 0.9500 (tables); in [0, inf): 1/2; N(5, 4) in [3, 7] is N(0, 1) in [-1, 1]: 0.6827.
  EXPECT_NEAR(band_probability(0.0, 1.0, -1.959964, 1.959964), 0.95, 1e-6);
  EXPECT_NEAR(band_probability(0.0, 1.0, 0.0, INFINITY), 0.5, 1e-15);
  EXPECT_NEAR(band_probability(5.0, 4.0, 3.0, 7.0), 0.682689, 1e-6);
  EXPECT_EQ(band_probability(5.0, 0.0, 3.0, 7.0), 1.0);
  EXPECT_EQ(band_probability(8.0, 0.0, 3.0, 7.0), 0.0);
}

TEST(Adaptive, MembershipIsTheProductAndTheAcquisitionItsBernoulliVariance) {
  // Noise-free samples of 10 x and 10 y on a 6 x 6 grid; at a sample the variance is ~0, so the
  // probability is the indicator: (0.6, 0.4) is inside x in [0.5, 0.7] and y in [0.3, 0.5].
  const std::vector<KpiObservations> kpis = {{on_grid(6, ramp_x), 5.0, 7.0}, {on_grid(6, ramp_y), 3.0, 5.0}};
  const std::vector<KpiModel> m = fit_models(kpis, kUnit);
  EXPECT_NEAR(membership_probability(m, 0.6, 0.4), 1.0, 1e-6);
  EXPECT_NEAR(membership_probability(m, 0.2, 0.4), 0.0, 1e-6);
  EXPECT_NEAR(acquisition(m, 0.6, 0.4), 0.0, 1e-6);
  const double p = membership_probability(m, 0.63, 0.47);
  EXPECT_NEAR(acquisition(m, 0.63, 0.47), p * (1.0 - p), 1e-15);
}

// One KPI 10 x sampled at the corners and the centre, band [6, 20]: the membership boundary is
// the line x = 0.6. The next point is the most uncertain candidate: on (or one grid step from)
// that line, never at a sample.
TEST(Adaptive, NextPointLandsOnTheKnownBoundary) {
  std::vector<Sample> s;
  for (const Point& p : corners_and_centre(kUnit)) s.push_back({p.x(), p.y(), ramp_x(p.x(), p.y())});
  const std::vector<KpiObservations> kpis = {{s, 6.0, 20.0}};
  const std::vector<Point> next = propose(kpis, kUnit);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_NEAR(next[0].x(), 0.6, 0.05 + 1e-12);  // the candidate grid's step is 0.05
}

TEST(Adaptive, BatchSpreadsAlongTheBoundaryAndIsDeterministic) {
  std::vector<Sample> s;
  for (const Point& p : corners_and_centre(kUnit)) s.push_back({p.x(), p.y(), ramp_x(p.x(), p.y())});
  const std::vector<KpiObservations> kpis = {{s, 6.0, 20.0}};
  AdaptiveOptions o;
  o.batch = 4;
  const std::vector<Point> a = propose(kpis, kUnit, o), b = propose(kpis, kUnit, o);
  ASSERT_EQ(a.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x(), b[i].x());
    EXPECT_EQ(a[i].y(), b[i].y());
    EXPECT_NEAR(a[i].x(), 0.6, 0.1 + 1e-12);
    for (std::size_t j = 0; j < i; ++j)  // no two at one candidate
      EXPECT_GT(std::abs(a[i].x() - a[j].x()) + std::abs(a[i].y() - a[j].y()), 0.04);
  }
}

TEST(Adaptive, CandidatesRunOutAtTheGridsSize) {
  const std::vector<KpiObservations> kpis = {{on_grid(3, ramp_x), 2.0, 6.0}};
  AdaptiveOptions o;
  o.candidates = 3;  // every candidate is a sample
  o.batch = 2;
  EXPECT_TRUE(propose(kpis, kUnit, o).empty());
  o.candidates = 1;
  EXPECT_THROW((void)propose(kpis, kUnit, o), std::invalid_argument);
  const std::vector<KpiObservations> bad = {{on_grid(3, ramp_x), 6.0, 2.0}};
  EXPECT_THROW((void)fit_models(bad, kUnit), std::invalid_argument);
  EXPECT_THROW((void)fit_models({}, kUnit), std::invalid_argument);
}

// 10 x in [2, 6] and 10 y in [3, 5] from noise-free grids: the rectangle [0.2, 0.6] x [0.3, 0.5]
// (area 0.08), the posterior means being the planes up to the GP's residual.
TEST(Adaptive, EstimatedIntersectionOfLinearKpisIsTheRectangle) {
  const std::vector<KpiObservations> kpis = {{on_grid(5, ramp_x), 2.0, 6.0}, {on_grid(5, ramp_y), 3.0, 5.0}};
  const std::vector<KpiModel> m = fit_models(kpis, kUnit);
  const Intersection i = estimated_intersection(m, kUnit);
  ASSERT_FALSE(i.empty);
  EXPECT_NEAR(i.area, 0.08, 1e-4);
  EXPECT_NEAR(i.midpoint()->x(), 0.4, 1e-4);
  EXPECT_NEAR(i.midpoint()->y(), 0.4, 1e-4);
  EXPECT_NEAR(intersection_over_union(i.region, rectangle(0.2, 0.6, 0.3, 0.5)), 1.0, 1e-3);
  // Noise-free samples: the variance is ~0 near the data, so little area is in doubt.
  EXPECT_LT(expected_misclassified_area(m, kUnit), 1e-3);
}

TEST(Overlap, IntersectionOverUnionOfRectanglesByHand) {
  // [0, 2] x [0, 1] and [1, 3] x [0, 1]: common 1, union 3.
  EXPECT_NEAR(intersection_over_union(rectangle(0, 2, 0, 1), rectangle(1, 3, 0, 1)), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(intersection_over_union(rectangle(0, 1, 0, 1), rectangle(0, 1, 0, 1)), 1.0, 1e-12);
  EXPECT_EQ(intersection_over_union(rectangle(0, 1, 0, 1), rectangle(2, 3, 0, 1)), 0.0);
  EXPECT_EQ(intersection_over_union({}, {}), 1.0);
  EXPECT_EQ(intersection_over_union(rectangle(0, 1, 0, 1), {}), 0.0);
}

TEST(Adaptive, CornersAndCentre) {
  const std::vector<Point> p = corners_and_centre({1.0, 3.0, 10.0, 20.0});
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0].x(), 1.0);
  EXPECT_EQ(p[0].y(), 10.0);
  EXPECT_EQ(p[3].x(), 3.0);
  EXPECT_EQ(p[3].y(), 20.0);
  EXPECT_EQ(p[4].x(), 2.0);
  EXPECT_EQ(p[4].y(), 15.0);
}

}  // namespace
