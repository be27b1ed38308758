// Heap KPIs (analysis/heap.hpp) on synthetic surfaces whose angles and windows are known by
// construction.
#include "analysis/heap.hpp"
#include "heap_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace {

using fl::analysis::Frame;
using fl::test::column_heap;

constexpr double kPi = std::numbers::pi;

TEST(HeapLineFit, ExactLineIsRecovered) {
  const std::vector<double> s{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> z{1.0, 0.5, 0.0, -0.5};
  const auto l = fl::analysis::fit_heap_line(s, z);
  EXPECT_NEAR(l.slope, -0.5, 1e-14);
  EXPECT_NEAR(l.intercept, 1.0, 1e-14);
  EXPECT_NEAR(l.rmse, 0.0, 1e-14);
  EXPECT_NEAR(fl::analysis::slope_angle_deg(l), std::atan(0.5) * 180.0 / kPi, 1e-12);
}

TEST(HeapLineFit, RmseOfKnownResiduals) {
  // Points 0, 1, 0, 1 at s = 0..3: least squares z = 0.2 + 0.2 s (hand computation), residuals
  // -0.2, 0.6, -0.6, 0.2 -> rmse = sqrt(0.8 / 4).
  const std::vector<double> s{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> z{0.0, 1.0, 0.0, 1.0};
  const auto l = fl::analysis::fit_heap_line(s, z);
  EXPECT_NEAR(l.slope, 0.2, 1e-14);
  EXPECT_NEAR(l.intercept, 0.2, 1e-14);
  EXPECT_NEAR(l.rmse, std::sqrt(0.2), 1e-14);
}

TEST(HeapLineFit, RejectsDegenerateInput) {
  const std::vector<double> one{1.0};
  EXPECT_THROW(fl::analysis::fit_heap_line(one, one), std::invalid_argument);
  const std::vector<double> same{2.0, 2.0, 2.0}, z{0.0, 1.0, 2.0};
  EXPECT_THROW(fl::analysis::fit_heap_line(same, z), std::invalid_argument);
}

TEST(HeapAngle, RecoversTheAngleOfANoisySyntheticHeap) {
  // 35 deg along y over 120 mm with 0.3 mm noise on the top spheres; 1.5 mm spheres, bins of
  // one sphere. The slope's standard error is sd / sqrt(sum (s - mean)^2) ~ 0.05 deg here.
  for (double angle : {25.0, 35.0, 42.0}) {
    const double t = std::tan(angle * kPi / 180.0);
    const Frame f = column_heap(
        1, 0.0, 0.12, 1.5e-3, [&](double s) { return 0.12 - t * s; }, 0.3e-3, 7);
    fl::analysis::SurfaceOptions o;
    o.axis = 1;
    o.lo = 0.0;
    o.hi = 0.12;
    o.bin_width = 1.5e-3;
    const auto a = fl::analysis::heap_angle(f, o);
    EXPECT_NEAR(a.angle_deg, angle, 0.3) << angle;
    EXPECT_EQ(a.profile.size(), 80u);
    EXPECT_NEAR(a.line.rmse, 0.3e-3, 0.1e-3);
  }
}

TEST(HeapAngle, SurfaceIsTheHighestTopPerBin) {
  // Two particles in one bin: the surface is the higher top (z + d/2), not the mean.
  Frame f;
  f.resize(3, false);
  f.id = {0, 1, 2};
  f.position << 0.0, 0.001, 0.010, 0.0, 0.002, 0.020, 0.0, 0.006, 0.005;
  f.velocity.setZero();
  f.diameter << 0.002, 0.004, 0.002;
  f.mass.setConstant(1e-5);
  f.material = {0, 0, 0};
  fl::analysis::SurfaceOptions o;
  o.axis = 1;
  o.lo = 0.0;
  o.hi = 0.008;
  o.bin_width = 0.004;
  const auto p = fl::analysis::heap_surface(f, o);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p.s[0], 0.002);
  EXPECT_DOUBLE_EQ(p.z[0], 0.022);
  EXPECT_DOUBLE_EQ(p.s[1], 0.006);
  EXPECT_DOUBLE_EQ(p.z[1], 0.006);
}

TEST(Psi3Window, IsTheCentralSixtyPercentOfTheBin) {
  // Receiving bin from 0.402 to 0.522 m (120 mm): the window is 36 mm .. 84 mm into it.
  const auto w = fl::analysis::central_window(0.402, 0.522, 0.6);
  EXPECT_NEAR(w.first, 0.402 + 0.2 * 0.120, 1e-15);
  EXPECT_NEAR(w.second, 0.522 - 0.2 * 0.120, 1e-15);
  EXPECT_THROW(fl::analysis::central_window(0.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(fl::analysis::central_window(0.0, 1.0, 1.5), std::invalid_argument);
  EXPECT_THROW(fl::analysis::central_window(1.0, 0.0, 0.6), std::invalid_argument);
}

TEST(Psi3Window, MaterialOutsideTheWindowDoesNotChangeTheAngle) {
  // A 30 deg slope in the central 60 % of a 120 mm bin, a steep pile (60 deg) against the
  // upstream wall and a flat toe in the outer 20 % on each side: only the window's slope is fitted.
  const double x0 = 0.4, L = 0.12;
  const auto w = fl::analysis::central_window(x0, x0 + L, 0.6);
  const double t30 = std::tan(30.0 * kPi / 180.0), t60 = std::tan(60.0 * kPi / 180.0);
  auto top = [&](double x) {
    const double mid = 0.05 - t30 * (x - w.first);
    if (x < w.first) return mid + t60 * (w.first - x);
    if (x > w.second) return 0.05 - t30 * (w.second - w.first);
    return mid;
  };
  const Frame f = column_heap(0, x0, x0 + L, 1e-3, top, 0.0, 1);
  fl::analysis::SurfaceOptions o;
  o.axis = 0;
  o.lo = w.first;
  o.hi = w.second;
  o.bin_width = 1e-3;
  EXPECT_NEAR(fl::analysis::heap_angle(f, o).angle_deg, 30.0, 0.2);
  // The whole bin would give something else (the test is sensitive to the window).
  o.lo = x0;
  o.hi = x0 + L;
  EXPECT_GT(std::abs(fl::analysis::heap_angle(f, o).angle_deg - 30.0), 3.0);  // 34.9 deg by hand
}

TEST(FullHeapWindow, SpansPlateauEdgeToToe) {
  // Plateau at 50 mm up to s = 20 mm, slope down to the toe at s = 80 mm, flat base after.
  fl::analysis::SurfaceProfile p;
  for (int k = 0; k < 100; ++k) {
    const double s = (k + 0.5) * 1e-3;
    p.s.push_back(s);
    p.z.push_back(s < 0.02 ? 0.05 : (s < 0.08 ? 0.05 - (s - 0.02) * 0.05 / 0.06 : 0.0005));
  }
  const auto w = fl::analysis::full_heap_window(p, 0.0, 2e-3, 0.5e-3);
  EXPECT_NEAR(w.first, 0.0205, 0.6e-3);   // the last plateau bin (within 0.5 mm of the top)
  EXPECT_NEAR(w.second, 0.0775, 1.5e-3);  // the last bin above 2 mm
  // Mirrored (the heap falls toward small s): same window mirrored.
  fl::analysis::SurfaceProfile m = p;
  for (auto& s : m.s) s = 0.1 - s;
  const auto wm = fl::analysis::full_heap_window(m, 0.0, 2e-3, 0.5e-3);
  EXPECT_NEAR(wm.first, 0.1 - w.second, 1e-12);
  EXPECT_NEAR(wm.second, 0.1 - w.first, 1e-12);
}

TEST(InteriorPeak, ATentGivesBothFlanksWhileOneLineAveragesThem) {
  // A pile peaking at s = 6 mm: rising at 20 deg, falling at 35 deg (bins every 1 mm).
  fl::analysis::SurfaceProfile p;
  const double peak = 0.006, z0 = 0.02;
  for (int k = 0; k <= 20; ++k) {
    const double s = k * 1e-3;
    p.s.push_back(s);
    p.z.push_back(s <= peak ? z0 - (peak - s) * std::tan(20.0 * kPi / 180.0)
                            : z0 - (s - peak) * std::tan(35.0 * kPi / 180.0));
  }
  const auto f = fl::analysis::interior_peak(p, 1.5e-3);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->peak_s, peak, 1e-12);
  EXPECT_NEAR(f->peak_z, z0, 1e-12);
  EXPECT_NEAR(f->low_side_deg, 20.0, 1e-9);
  EXPECT_NEAR(f->high_side_deg, 35.0, 1e-9);
  // The single line through the tent is well below the steeper flank it mostly covers.
  const double one = fl::analysis::slope_angle_deg(fl::analysis::fit_heap_line(p.s, p.z));
  EXPECT_LT(one, 30.0);
}

TEST(InteriorPeak, NoneForAMonotonicSurfaceAPeakAtTheEdgeOrASmallBump) {
  fl::analysis::SurfaceProfile mono, edge, bump;
  for (int k = 0; k <= 20; ++k) {
    const double s = k * 1e-3;
    mono.s.push_back(s);
    mono.z.push_back(0.02 - 0.7 * s);
    edge.s.push_back(s);
    edge.z.push_back(k == 1 ? 0.03 : 0.02 - 0.7 * s);  // highest bin next to the end
    bump.s.push_back(s);
    bump.z.push_back(0.02 + (k == 10 ? 1e-3 : 0.0));  // 1 mm bump, drop threshold 1.5 mm
  }
  EXPECT_FALSE(fl::analysis::interior_peak(mono, 1.5e-3).has_value());
  EXPECT_FALSE(fl::analysis::interior_peak(edge, 1.5e-3).has_value());
  EXPECT_FALSE(fl::analysis::interior_peak(bump, 1.5e-3).has_value());
}

TEST(FallingFlank, FromTheHighestBinOnAndNoneWhenThereIsNoRise) {
  // Highest bin at s = 1 mm (one rising bin before it), then falling at 35 deg: the flank is the
  // 35 deg line over the 20 bins from s = 1 mm on, although the one line through all is lower.
  fl::analysis::SurfaceProfile p, mono, last;
  const double t35 = std::tan(35.0 * kPi / 180.0);
  for (int k = 0; k <= 20; ++k) {
    const double s = k * 1e-3;
    p.s.push_back(s);
    p.z.push_back(k == 0 ? 0.02 - 2e-3 : 0.02 - (s - 1e-3) * t35);
    mono.s.push_back(s);
    mono.z.push_back(0.02 - s * t35);
    last.s.push_back(s);
    last.z.push_back(k == 19 ? 0.05 : 0.02 - s * t35);  // highest bin next to the end
  }
  const auto f = fl::analysis::falling_flank(p);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->peak_s, 1e-3, 1e-12);
  EXPECT_EQ(f->bins, 20u);
  EXPECT_NEAR(f->angle_deg, 35.0, 1e-9);
  EXPECT_LT(fl::analysis::slope_angle_deg(fl::analysis::fit_heap_line(p.s, p.z)), 34.0);
  EXPECT_FALSE(fl::analysis::falling_flank(mono).has_value());  // highest bin first: no rise
  EXPECT_FALSE(fl::analysis::falling_flank(last).has_value());  // two bins left after the highest
}

TEST(DischargeAngles, FromAKnownHistory) {
  // Tilt from t = 4 s at 2 deg/s. Nothing passes until t = 10 s (12 deg), a trickle of 1 % per
  // second to t = 15 s (22 deg), then the collapse at 20 % per second.
  std::vector<double> t, m;
  for (int k = 0; k <= 200; ++k) {
    const double tt = 4.0 + 0.1 * k;
    t.push_back(tt);
    double mm = 0.0;
    if (tt > 10.0) mm += 0.01 * (std::min(tt, 15.0) - 10.0);
    if (tt > 15.0) mm += 0.2 * (tt - 15.0);
    m.push_back(std::min(mm, 1.0));
  }
  fl::analysis::DischargeOptions o;
  o.total_mass = 1.0;
  o.initiation_fraction = 0.005;
  o.collapse_rate_fraction = 0.5;
  const auto a = fl::analysis::discharge_angles(t, m, 4.0, 2.0, 30.0, o);
  ASSERT_TRUE(a.psi2_deg && a.psi_max_deg);
  // 0.5 % reached at t = 10.5 s -> 13 deg (first frame beyond: 10.6 s -> 13.2 deg).
  EXPECT_NEAR(*a.psi2_deg, 13.2, 0.21);
  // Rate 0.2/s first in the interval 15.0..15.1 s -> midpoint 15.05 s -> 22.1 deg.
  EXPECT_NEAR(*a.psi_max_deg, 22.1, 0.21);
  // No outflow at all: neither angle.
  const std::vector<double> zero(t.size(), 0.0);
  const auto none = fl::analysis::discharge_angles(t, zero, 4.0, 2.0, 30.0, o);
  EXPECT_FALSE(none.psi2_deg);
  EXPECT_FALSE(none.psi_max_deg);
}

}  // namespace
