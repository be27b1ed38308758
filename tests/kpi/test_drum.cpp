// Drum KPIs (analysis/kpi/drum.hpp) on synthetic beds whose free surface is known exactly.
// Expected values are analytical: the imposed surface angle, the population standard deviation
// of the imposed jitter, the number of pixel columns inside the crop circle.
#include "analysis/kpi/drum.hpp"

#include "analysis/io/error.hpp"
#include "synthetic_bed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fl::kpi {
namespace {

using test::bed_frame;
using test::BedSpec;
using test::pop_std;

constexpr double kD = 0.084;  // drum diameter [m]
constexpr double kDeg = std::numbers::pi / 180.0;

/// A surface height that puts the first filled pixel centre 0.25 px below it (no ties), for P px.
double safe_offset(int px, int m = 0) { return (m + 0.75) * kD / px; }

DrumKpiResult kpis(const std::vector<analysis::Frame>& frames, DrumKpiOptions o = {}) {
  DrumKpiAnalysis a(o);
  for (const auto& f : frames) a.add(f, "synthetic");
  return a.finish("synthetic");
}

// --- image and interface ----------------------------------------------------------------------

TEST(DrumImage, DiscFillsPixelsWhoseCentresLieInside) {
  DrumImage img(100, DrumGeometry{0.0, 0.0, 0.05});  // 1 mm pixels
  img.fill_disc(0.0, 0.0, 0.0021);                   // centres at +-0.5, +-1.5 mm ... inside 2.1 mm
  int n = 0;
  for (int r = 0; r < 100; ++r)
    for (int c = 0; c < 100; ++c) n += img.filled(r, c) ? 1 : 0;
  // Pixel centres (i + 0.5, j + 0.5) mm with (i+0.5)^2 + (j+0.5)^2 <= 2.1^2: counted by hand, 12.
  EXPECT_EQ(n, 12);
}

TEST(DrumInterface, FlatSurfaceHeightIsTopEdgeOfFirstFilledPixel) {
  const int px = 800;
  BedSpec s;
  s.offset = safe_offset(px, 3);  // 3.75 px above the axis
  const auto f = bed_frame(s);
  const auto img = render_drum(f, drum_geometry(f.setup, "t"), px);
  const auto y = find_interface(img, 0.10);
  // The first filled pixel centre is at 3.5 px above the axis, its top edge at 4 px: v = 400 + 4.
  EXPECT_DOUBLE_EQ(y[400], 404.0);
  EXPECT_DOUBLE_EQ(y[100], 404.0);
}

TEST(DrumInterface, CropSetsPointsOutsideTheCropCircleToNaN) {
  const int px = 800;
  BedSpec s;
  s.offset = safe_offset(px, 0);  // interface w = v - px/2 = 1 px
  const auto f = bed_frame(s);
  const auto img = render_drum(f, drum_geometry(f.setup, "t"), px);
  for (double crop : {0.10, 0.25, 0.40}) {
    const auto y = find_interface(img, crop);
    int finite = 0;
    for (double v : y) finite += std::isfinite(v) ? 1 : 0;
    // Column centres u = +-0.5, +-1.5, ...: finite where u^2 + 1 <= Rc^2, Rc = (px/2)(1 - crop).
    const double rc = 0.5 * px * (1.0 - crop);
    const int expected = 2 * static_cast<int>(std::floor(std::sqrt(rc * rc - 1.0) + 0.5));
    EXPECT_EQ(finite, expected) << "crop " << crop;
  }
}

TEST(DrumInterface, EmptyColumnIsNaN) {
  DrumImage img(100, DrumGeometry{0.0, 0.0, 0.05});
  const auto y = find_interface(img, 0.1);
  for (double v : y) EXPECT_TRUE(std::isnan(v));
}

TEST(DrumGeometryTest, NonDrumSetupIsAnInputError) {
  analysis::SetupMeta m;
  EXPECT_THROW(drum_geometry(m, "x.h5"), InputError);
  m.kind = "drum";
  EXPECT_THROW(drum_geometry(m, "x.h5"), InputError);  // radius 0
}

// --- frame selection ----------------------------------------------------------------------------

TEST(SelectFrames, EvenlySpacedAsJenkinsImportImages) {
  // Jenkins: np.delete(np.linspace(0, L, N + 1), 0), index int(v) - 1.
  // L = 10, N = 5: linspace(0, 10, 6)[1:] = 2, 4, 6, 8, 10 -> 1, 3, 5, 7, 9.
  EXPECT_EQ(select_frames(10, 5), (std::vector<std::size_t>{1, 3, 5, 7, 9}));
  // L = 10, N = 3: 3.33, 6.67, 10 -> 2, 5, 9.
  EXPECT_EQ(select_frames(10, 3), (std::vector<std::size_t>{2, 5, 9}));
  EXPECT_EQ(select_frames(4, 0).size(), 4u);
  EXPECT_EQ(select_frames(4, 9).size(), 4u);
}

// --- dynamic angle of repose -------------------------------------------------------------------

class TiltedBed : public ::testing::TestWithParam<std::tuple<double, int>> {};

TEST_P(TiltedBed, DynamicAngleEqualsTheImposedSurfaceAngle) {
  const auto [alpha_deg, px] = GetParam();
  BedSpec s;
  s.alpha = alpha_deg * kDeg;
  const auto r = kpis({bed_frame(s)}, DrumKpiOptions{px, 0.10, 0, 4});
  // Each of the two heights carries at most half a pixel of quantisation error, over a chord of
  // D/5 = px/5 pixels: |error| <= atan(1 / (px/5)).
  const double tol = std::atan(1.0 / (0.2 * px)) / kDeg;
  EXPECT_NEAR(r.daor_deg, alpha_deg, tol);
  EXPECT_NEAR(r.mean_angle_deg, alpha_deg, tol);
  EXPECT_NEAR(r.line_angle_deg, alpha_deg, tol);
  // One frame: no fluctuation, CoI = 0 up to the rounding of the rotated interface (< 0.5 px / column).
  EXPECT_LT(r.coi, 0.5 * 800.0 / px);
}

INSTANTIATE_TEST_SUITE_P(Angles, TiltedBed,
                         ::testing::Values(std::make_tuple(0.0, 800), std::make_tuple(20.0, 800),
                                           std::make_tuple(34.93, 800), std::make_tuple(50.0, 800),
                                           std::make_tuple(30.0, 400)));

TEST(DrumKpi, DynamicAngleUsesTheChordOfDOver5AboutTheAxis) {
  // A surface whose slope changes outside |x| <= D/10 = 8.4 mm keeps the dAoR of the central
  // part: 30 deg inside |x - cx| < 10.5 mm and 10 deg outside.
  BedSpec s;
  s.alpha = 0.0;
  const double t30 = std::tan(30.0 * kDeg), t10 = std::tan(10.0 * kDeg), k = 0.0105;
  s.extra = [=](double x) {
    if (std::abs(x) <= k) return -t30 * x;
    const double sg = x > 0 ? 1.0 : -1.0;
    return -sg * (t30 * k + t10 * (std::abs(x) - k));
  };
  const auto r = kpis({bed_frame(s)});
  EXPECT_NEAR(r.daor_deg, 30.0, std::atan(1.0 / 160.0) / kDeg);
  // The straight-line fit over the whole surface sees mostly the 10 deg part.
  EXPECT_LT(r.line_angle_deg, 20.0);
}

// --- cohesive index ----------------------------------------------------------------------------

TEST(CohesiveIndex, FormulaOnGivenSigmas) {
  // sum sigma / (px (1 - crop)) * 800 / px: 720 columns of 2 px at px = 800, crop 0.1 -> 2.
  std::vector<double> sig(800, NAN);
  for (int i = 40; i < 760; ++i) sig[static_cast<std::size_t>(i)] = 2.0;
  EXPECT_DOUBLE_EQ(cohesive_index(sig, 800, 0.10), 2.0);
  // Only half of the columns fluctuate: half the index.
  std::fill(sig.begin() + 400, sig.end(), 0.0);
  EXPECT_DOUBLE_EQ(cohesive_index(sig, 800, 0.10), 1.0);
}

std::vector<analysis::Frame> jittered(const std::vector<double>& jitter_px800, int px, bool left_half_only = false) {
  std::vector<analysis::Frame> frames;
  for (std::size_t k = 0; k < jitter_px800.size(); ++k) {
    BedSpec s;
    const double d = jitter_px800[k] * kD / 800.0;
    if (left_half_only) {
      s.offset = safe_offset(px);
      s.extra = [d](double x) { return x < 0.0 ? d : 0.0; };
    } else {
      s.offset = safe_offset(px) + d;
    }
    frames.push_back(bed_frame(s, 0.1 * static_cast<double>(k)));
  }
  return frames;
}

TEST(CohesiveIndex, UniformJitterGivesItsPopulationStdIn800PxUnits) {
  // Surface heights jitter by whole pixels of the 400-px image (2 px of an 800-px image), so the
  // rendered interface shifts by exactly the jitter; the surface through the axis spans the whole
  // crop chord, so CoI = 800 * std(jitter [m]) / D = std(jitter in 800-px units).
  const std::vector<double> j = {0, 2, -2, 4, -4, 0, 2, -2, 6, -6};
  const double expected = pop_std(j);
  for (int px : {800, 400}) {
    const auto r = kpis(jittered(j, px), DrumKpiOptions{px, 0.10, 0, 4});
    EXPECT_NEAR(r.coi, expected, 1e-9) << "px " << px;
    EXPECT_EQ(r.frames_used, j.size());
  }
}

TEST(CohesiveIndex, CropDoesNotChangeTheIndexOfAFullChordJitter) {
  const std::vector<double> j = {0, 2, -2, 4};
  const double expected = pop_std(j);
  for (double crop : {0.0, 0.10, 0.30}) {
    const auto r = kpis(jittered(j, 800), DrumKpiOptions{800, crop, 0, 4});
    // With crop 0 the interface reaches the drum wall, where the bed's edge discs (inside R - r)
    // lower it: allow the few wall columns, 4 per side * 6 px / 800.
    EXPECT_NEAR(r.coi, expected, crop == 0.0 ? 8.0 * 6.0 / 800.0 : 1e-9) << "crop " << crop;
  }
}

TEST(CohesiveIndex, JitterOnHalfTheColumnsGivesHalfTheIndex) {
  const std::vector<double> j = {0, 2, -2, 4, -4};
  const auto r = kpis(jittered(j, 800, true));
  // Near x = 0 the skin discs (radius 0.2 mm = 1.9 px) of one half overlap up to 2 columns of the
  // other half: at most 2 * 3 columns * max|jitter| (4 px) / 720 columns deviate.
  EXPECT_NEAR(r.coi, 0.5 * pop_std(j), 6.0 * 4.0 / 720.0);
}

TEST(CohesiveIndex, FramesParameterSelectsEvenlySpacedFrames) {
  // Frame k jitters by +2 px (odd k) or -2 px (even k). N = 5 of 10 takes frames 1, 3, 5, 7, 9:
  // all +2, no fluctuation. N = 2 takes frames 4 and 9: -2 and +2, std 2. All frames: std 2.
  std::vector<double> j;
  for (int k = 0; k < 10; ++k) j.push_back(k % 2 ? 2.0 : -2.0);
  const auto frames = jittered(j, 800);
  EXPECT_NEAR(kpis(frames, DrumKpiOptions{800, 0.1, 5, 4}).coi, 0.0, 1e-9);
  EXPECT_NEAR(kpis(frames, DrumKpiOptions{800, 0.1, 2, 4}).coi, 2.0, 1e-9);
  const auto all = kpis(frames, DrumKpiOptions{800, 0.1, 0, 4});
  EXPECT_NEAR(all.coi, 2.0, 1e-9);
  std::vector<double> t5;
  for (int k : {1, 3, 5, 7, 9}) t5.push_back(0.1 * static_cast<double>(k));
  EXPECT_EQ(kpis(frames, DrumKpiOptions{800, 0.1, 5, 4}).frame_times, t5);
  EXPECT_EQ(all.frames_used, 10u);
}

TEST(CohesiveIndex, TiltedSurfaceJitterCountsOnlyTheColumnsOfItsChord) {
  // A 30-deg surface through the axis, shifted vertically by jitter d per frame: per-column
  // heights move by d, so sigma(x) = std(d) on every column of the surface chord. The chord
  // through the centre spans 2 Rc cos(alpha) columns of the divisor 2 Rc, so (Jenkins convention)
  // CoI = std(d) cos(alpha). Tolerance: the half-pixel jitter (1.5 px) shifts the quantisation
  // phase (adds at most 1/12 px^2 of variance, +0.011) and the rotated-column rounding biases
  // the averaged interface by up to 0.5 px (+0.032): 0.1.
  const std::vector<double> j = {0, 3, -3, 6, -6, 1.5};
  const double alpha = 30.0 * kDeg;
  std::vector<analysis::Frame> frames;
  for (std::size_t k = 0; k < j.size(); ++k) {
    BedSpec s;
    s.alpha = alpha;
    s.offset = j[k] * kD / 800.0;
    frames.push_back(bed_frame(s, static_cast<double>(k)));
  }
  const auto r = kpis(frames);
  EXPECT_NEAR(r.coi, pop_std(j) * std::cos(alpha), 0.1);
  EXPECT_NEAR(r.daor_deg, 30.0, std::atan(1.0 / 160.0) / kDeg);
}

// --- free-surface profile ----------------------------------------------------------------------

TEST(FreeSurface, ProfileIsTheImposedLineInMetres) {
  BedSpec s;
  s.alpha = 25.0 * kDeg;
  s.offset = 0.004;
  const auto r = kpis({bed_frame(s)});
  ASSERT_GT(r.x.size(), 600u);
  const double pxm = kD / 800.0;
  for (std::size_t i = 0; i < r.x.size(); i += 37) {
    EXPECT_NEAR(r.z[i], test::bed_surface(s, r.x[i]), pxm) << "x = " << r.x[i];
  }
  ASSERT_EQ(r.cubic.size(), 4u);
  EXPECT_NEAR(r.cubic[0], 0.004, pxm);
  EXPECT_NEAR(r.cubic[1], -std::tan(s.alpha), 0.01);
  ASSERT_TRUE(r.piecewise.has_value());
  for (std::size_t k = 0; k + 1 < r.piecewise->knot_x.size(); ++k) {
    EXPECT_NEAR(std::atan(-r.piecewise->slope(k)) / kDeg, 25.0, 0.5);
  }
}

TEST(DrumKpi, DifferentDrumGeometryBetweenFramesIsAnInputError) {
  BedSpec s;
  DrumKpiAnalysis a(DrumKpiOptions{});
  a.add(bed_frame(s), "a");
  s.radius = 0.05;
  EXPECT_THROW(a.add(bed_frame(s), "b"), InputError);
}

TEST(DrumKpi, NoFramesIsAnInputError) {
  DrumKpiAnalysis a(DrumKpiOptions{});
  EXPECT_THROW((void)a.finish("none"), InputError);
}

TEST(DrumKpi, InvalidOptionsAreRejected) {
  EXPECT_THROW(DrumKpiAnalysis(DrumKpiOptions{800, 1.0, 0, 4}), std::invalid_argument);
  EXPECT_THROW(DrumKpiAnalysis(DrumKpiOptions{10, 0.1, 0, 4}), std::invalid_argument);
  EXPECT_THROW(DrumKpiAnalysis(DrumKpiOptions{800, 0.1, -1, 4}), std::invalid_argument);
}

}  // namespace
}  // namespace fl::kpi
