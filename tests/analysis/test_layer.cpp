// Algorithm 1: analytic layers (Bagnold profile on an incline, drum-like frame), exact small
// frames, degenerate cases, rotation invariance, and agreement with a plain re-implementation
// of Algorithm 1 (filter per interval, cos/sin of theta, std::map bins) on random frames.
#include "analysis/layer.hpp"
#include "analysis/synthetic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <vector>

namespace fa = fl::analysis;
namespace syn = fl::analysis::synthetic;

namespace {

constexpr double kDeg = M_PI / 180.0;

/// Plain re-implementation of Algorithm 1, written from the paper without any of the library's
/// shortcuts. Returns {n, d, V, theta, h, I} (NaN where undefined).
struct Ref {
  std::size_t n = 0;
  double d = NAN, v = NAN, theta = NAN, h = NAN, inertial = NAN;
};
Ref reference(const fa::Frame& f, fa::Interval iv, const fa::LayerOptions& o) {
  const int a1 = fa::flow_axis1(f.setup, o.plane);
  const int a2 = 2;
  const auto N = static_cast<Eigen::Index>(f.size());
  std::vector<double> sel(f.size()), msp(f.size());
  double vmax = 0.0;
  for (Eigen::Index i = 0; i < N; ++i) {
    const double vx = f.velocity(i, 0), vy = f.velocity(i, 1), vz = f.velocity(i, 2);
    const double s3 = std::sqrt(vx * vx + vy * vy + vz * vz);
    const double v1 = f.velocity(i, a1), v2 = f.velocity(i, a2);
    const double sp = std::sqrt(v1 * v1 + v2 * v2);
    sel[i] = o.normalise_by == fa::SpeedMeasure::Full3D ? s3 : sp;
    msp[i] = o.mean_speed == fa::SpeedMeasure::Full3D ? s3 : sp;
    vmax = std::max(vmax, sel[i]);
  }
  std::vector<Eigen::Index> F;
  for (Eigen::Index i = 0; i < N; ++i) {
    const double vn = sel[i] / vmax;
    if (!(iv.vmin <= vn && vn <= iv.vmax)) continue;
    if (f.setup.kind == "drum") {
      const double dx = f.position(i, 0) - f.setup.drum_center_x;
      const double dz = f.position(i, 2) - f.setup.drum_center_z;
      if (!(f.velocity(i, 0) >= 0 && f.velocity(i, 2) <= 0 &&
            std::sqrt(dx * dx + dz * dz) < 0.95 * f.setup.drum_radius))
        continue;
    } else if (f.setup.kind == "ledge") {
      if (!(f.setup.ledge_sign * (f.position(i, f.setup.ledge_axis) - f.setup.ledge_position) > 0)) continue;
    }
    F.push_back(i);
  }
  Ref r;
  r.n = F.size();
  if (F.size() < 2) return r;
  Eigen::Vector3d rv = Eigen::Vector3d::Zero();
  double dsum = 0, vsum = 0;
  for (auto i : F) {
    rv += f.velocity.row(i).transpose();
    dsum += f.diameter[i];
    vsum += msp[static_cast<std::size_t>(i)];
  }
  const double n = static_cast<double>(F.size());
  rv /= n;
  r.d = dsum / n;
  r.v = vsum / n;
  r.theta = std::atan2(rv[a2], rv[a1]);
  const double c = std::cos(r.theta), s = std::sin(r.theta);
  std::vector<double> xp, zp;
  for (auto i : F) {
    xp.push_back(c * f.position(i, a1) + s * f.position(i, a2));
    zp.push_back(-s * f.position(i, a1) + c * f.position(i, a2));
  }
  const double xmin = *std::min_element(xp.begin(), xp.end());
  const double xmax = *std::max_element(xp.begin(), xp.end());
  std::vector<double> hb;
  for (double w : o.bin_widths) {
    const double b = o.bins_in_diameters ? w * r.d : w;
    const long K = std::max(1L, static_cast<long>(std::ceil((xmax - xmin) / b)));
    std::map<long, std::pair<double, double>> bins;
    for (std::size_t k = 0; k < xp.size(); ++k) {
      const long j = std::min(K - 1, static_cast<long>(std::floor((xp[k] - xmin) / b)));
      auto it = bins.find(j);
      if (it == bins.end()) {
        bins[j] = {zp[k], zp[k]};
      } else {
        it->second.first = std::min(it->second.first, zp[k]);
        it->second.second = std::max(it->second.second, zp[k]);
      }
    }
    double sum = 0;
    for (const auto& [j, mm] : bins) sum += mm.second - mm.first;
    hb.push_back(sum / static_cast<double>(bins.size()));
  }
  std::sort(hb.begin(), hb.end());
  const std::size_t m = hb.size();
  r.h = m % 2 ? hb[m / 2] : 0.5 * (hb[m / 2 - 1] + hb[m / 2]);
  r.inertial = 2.5 * r.v * r.d / (r.h * std::sqrt(f.setup.gravity * r.h * std::abs(std::cos(r.theta))));
  return r;
}

/// A random frame: a blob of particles with random velocities biased along `dir` (in-plane).
fa::Frame random_frame(std::uint64_t seed, std::size_t n, double dir) {
  syn::Rng rng(seed);
  fa::Frame f;
  f.resize(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    f.id[i] = static_cast<std::int64_t>(i);
    for (int c = 0; c < 3; ++c) f.position(k, c) = rng.uniform(-0.04, 0.04);
    const double u = rng.uniform(0.0, 1.0);
    f.velocity(k, 0) = u * std::cos(dir) + rng.uniform(-0.3, 0.3);
    f.velocity(k, 1) = rng.uniform(-0.2, 0.2);
    f.velocity(k, 2) = u * std::sin(dir) + rng.uniform(-0.3, 0.3);
    f.diameter[k] = rng.uniform(0.0015, 0.0025);
    f.mass[k] = 1e-6;
    f.material[i] = 0;
  }
  return f;
}

void expect_matches_reference(const fa::Frame& f, const fa::LayerOptions& o, const std::string& what) {
  fa::LayerAnalysis an(o);
  const auto ivs = fa::grid_intervals(10);
  const auto& res = an.compute(f, ivs);
  ASSERT_EQ(res.size(), 55u);
  int defined = 0;
  for (std::size_t k = 0; k < ivs.size(); ++k) {
    const Ref ref = reference(f, ivs[k], o);
    const auto& r = res[k];
    SCOPED_TRACE(what + " interval " + std::to_string(ivs[k].vmin) + "-" + std::to_string(ivs[k].vmax));
    ASSERT_EQ(r.n_flowing, ref.n);
    if (ref.n < 2) {
      EXPECT_EQ(r.reason, fa::Undefined::TooFewFlowing);
      continue;
    }
    ASSERT_TRUE(r.h && r.d_mean && r.v_mean && r.theta);
    EXPECT_NEAR(*r.d_mean, ref.d, 1e-12 * ref.d);
    EXPECT_NEAR(*r.v_mean, ref.v, 1e-12 * ref.v + 1e-15);
    EXPECT_NEAR(*r.theta, ref.theta, 1e-9);
    EXPECT_NEAR(*r.h, ref.h, 1e-9 * ref.h + 1e-15);
    if (ref.h > 0) {
      ASSERT_TRUE(r.inertial);
      EXPECT_NEAR(*r.inertial, ref.inertial, 1e-8 * ref.inertial);
      ++defined;
    }
  }
  EXPECT_GT(defined, 30) << what;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Analytic: Bagnold layer on an incline

TEST(LayerBagnold, WholeFlowingLayerGivesBackTheInertialNumberOfTheProfile) {
  syn::InclineParams p;
  p.theta0 = 25.0 * kDeg;
  p.h0 = 0.02;
  p.d = 0.001;
  p.inertial = 0.02;
  p.n_layer = 60000;
  p.n_bed = 6000;
  const fa::Frame f = syn::incline_layer(p, 7);
  // the bed is at rest: any vmin > 0 excludes it; the layer bottom has u -> 0
  const auto r = fa::flowing_layer(f, {1e-9, 1.0});
  ASSERT_TRUE(r.defined()) << fa::describe(r.reason);
  EXPECT_EQ(r.n_flowing, p.n_layer);
  EXPECT_NEAR(*r.theta, -p.theta0, 1e-12);
  EXPECT_NEAR(*r.d_mean, p.d, 1e-15);
  const double us = (2.0 / 3.0) * (p.inertial / p.d) * std::sqrt(9.81 * std::pow(p.h0, 3) * std::cos(p.theta0));
  EXPECT_NEAR(*r.v_mean, 0.6 * us, 0.005 * 0.6 * us);  // depth average (3/5) u_s
  EXPECT_NEAR(*r.h, p.h0, 0.01 * p.h0);                // sampled range of ~300 particles per bin
  EXPECT_NEAR(*r.inertial, p.inertial, 0.02 * p.inertial);
  EXPECT_EQ(r.regime, fa::Regime::Dense);
}

TEST(LayerBagnold, SpeedBandSelectsTheAnalyticDepthBand) {
  syn::InclineParams p;
  p.theta0 = 20.0 * kDeg;
  p.h0 = 0.025;
  p.inertial = 0.05;
  p.n_layer = 80000;
  p.n_bed = 2000;
  const fa::Frame f = syn::incline_layer(p, 11);
  const double us = (2.0 / 3.0) * (p.inertial / p.d) * std::sqrt(9.81 * std::pow(p.h0, 3) * std::cos(p.theta0));
  for (auto [a, b] : {std::pair{0.3, 0.7}, std::pair{0.1, 0.9}, std::pair{0.5, 1.0}}) {
    // u/u_s = 1 - (1-s)^{3/2}  =>  s(v) = 1 - (1-v)^{2/3}; mean of f over s uniform in [sa, sb]
    const double sa = 1.0 - std::pow(1.0 - a, 2.0 / 3.0);
    const double sb = 1.0 - std::pow(1.0 - b, 2.0 / 3.0);
    auto F = [](double s) { return s + 0.4 * std::pow(1.0 - s, 2.5); };
    const double vbar = us * (F(sb) - F(sa)) / (sb - sa);
    const double h = (sb - sa) * p.h0;
    const double inertial = 2.5 * vbar * p.d / (h * std::sqrt(9.81 * h * std::cos(p.theta0)));
    const auto r = fa::flowing_layer(f, {a, b});
    ASSERT_TRUE(r.defined());
    EXPECT_NEAR(*r.v_mean, vbar, 0.01 * vbar) << a << "-" << b;  // ~0.25 % sampling sd
    EXPECT_NEAR(*r.h, h, 0.02 * h) << a << "-" << b;
    EXPECT_NEAR(*r.inertial, inertial, 0.035 * inertial) << a << "-" << b;
  }
}

TEST(LayerBagnold, NarrowerFastBandsHaveHigherInertialNumbers) {
  // the paper's observation (Fig. 13) follows from eq. 14 for a single Bagnold layer
  syn::InclineParams p;
  p.n_layer = 40000;
  const fa::Frame f = syn::incline_layer(p, 3);
  const auto broad = fa::flowing_layer(f, {0.1, 1.0});
  const auto narrow = fa::flowing_layer(f, {0.8, 0.9});
  ASSERT_TRUE(broad.defined() && narrow.defined());
  EXPECT_GT(*narrow.inertial, 10.0 * *broad.inertial);
  EXPECT_LT(*narrow.h, 0.25 * *broad.h);
}

TEST(LayerBagnold, ThicknessProfileFollowsAKnownTaper) {
  syn::InclineParams p;
  p.h0 = 0.02;
  p.length = 0.2;
  p.taper = 0.5;  // h from 0.75 h0 to 1.25 h0 along the flow: dh/da = 0.05
  p.n_layer = 60000;
  const fa::Frame f = syn::incline_layer(p, 5);
  fa::LayerOptions o;
  o.keep_profiles = true;
  const auto r = fa::flowing_layer(f, {1e-9, 1.0}, o);
  ASSERT_TRUE(r.thickness_slope);
  EXPECT_NEAR(*r.thickness_slope, 0.5 * p.h0 / p.length, 0.003);
  ASSERT_GT(r.profile.size(), 20u);
  // first and last bins: thin upstream, thick downstream; centres increase along x'
  EXPECT_LT(r.profile.front().thickness, 0.85 * p.h0);
  EXPECT_GT(r.profile[r.profile.size() - 2].thickness, 1.15 * p.h0);
  for (std::size_t k = 1; k < r.profile.size(); ++k) EXPECT_GT(r.profile[k].x_center, r.profile[k - 1].x_center);
  EXPECT_GT(r.profile_width, 0.0);
  // without a taper the slope is ~0
  p.taper = 0.0;
  const auto flat = fa::flowing_layer(syn::incline_layer(p, 5), {1e-9, 1.0}, o);
  EXPECT_NEAR(*flat.thickness_slope, 0.0, 0.003);
}

// ---------------------------------------------------------------------------------------------
// Drum-like frame

TEST(LayerDrum, FilterDropsTheSolidBodyBedAndTheWallZone) {
  syn::DrumParams p;
  p.omega = 0.5;  // bed speed <= 0.021 m/s, layer 0.27..0.3 m/s
  const fa::Frame f = syn::drum_frame(p, 21);
  // independent count: layer particles (index >= n_bed) inside 0.95 R
  std::size_t expected = 0;
  double vsum = 0.0;
  for (std::size_t i = p.n_bed; i < f.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (std::hypot(f.position(k, 0), f.position(k, 2)) < 0.95 * p.radius) {
      ++expected;
      vsum += std::hypot(f.velocity(k, 0), f.velocity(k, 2));
    }
  }
  const auto r = fa::flowing_layer(f, {0.0, 1.0});  // every speed: only the filter acts
  ASSERT_TRUE(r.defined()) << fa::describe(r.reason);
  EXPECT_EQ(r.n_flowing, expected);
  EXPECT_NEAR(*r.theta, -p.surface_angle, 1e-9);
  EXPECT_NEAR(*r.v_mean, vsum / static_cast<double>(expected), 1e-12);
  EXPECT_NEAR(*r.h, p.layer_thickness, 0.03 * p.layer_thickness);
  EXPECT_NEAR(*r.d_mean, p.d, 1e-15);
  const double inertial =
      2.5 * *r.v_mean * p.d / (p.layer_thickness * std::sqrt(9.81 * p.layer_thickness * std::cos(p.surface_angle)));
  EXPECT_NEAR(*r.inertial, inertial, 0.05 * inertial);
  // without the drum filter the bed joins the flowing set
  fa::Frame g = f;
  g.setup.kind = "generic";
  EXPECT_EQ(fa::flowing_layer(g, {0.0, 1.0}).n_flowing, f.size());
}

TEST(LayerDrum, SpeedsAreNormalisedByTheFastestParticleOfTheWholeFrame) {
  syn::DrumParams p;
  p.omega = 20.0;  // bed at the wall: 0.84 m/s, faster than the 0.3 m/s layer
  p.speed_spread = 0.0;
  const fa::Frame f = syn::drum_frame(p, 4);
  double vmax = 0.0;
  for (Eigen::Index i = 0; i < f.position.rows(); ++i) vmax = std::max(vmax, f.velocity.row(i).norm());
  const double vn_layer = p.layer_speed / vmax;  // every layer particle has this normalised speed
  EXPECT_EQ(fa::flowing_layer(f, {vn_layer * 1.01, 1.0}).n_flowing, 0u);  // bed is filtered out
  EXPECT_GT(fa::flowing_layer(f, {vn_layer * 0.99, vn_layer * 1.01}).n_flowing, 1000u);
}

TEST(LayerDrum, CentreAndRadiusComeFromTheSetup) {
  syn::DrumParams p;
  p.center_x = 0.3;
  p.center_z = -0.1;
  p.speed_spread = 0.9;  // layer speeds over 0.1..1 of the maximum
  const fa::Frame f = syn::drum_frame(p, 8);
  expect_matches_reference(f, fa::LayerOptions{}, "offset drum");
  fa::Frame g = f;
  g.setup.drum_radius = 0.0;
  EXPECT_THROW(fa::flowing_layer(g, {0.1, 1.0}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Agreement with the plain re-implementation

TEST(LayerReference, GenericFramesAllIntervalsBothSpeedMeasures) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const fa::Frame f = random_frame(seed, 3000, -0.5);
    fa::LayerOptions o;
    expect_matches_reference(f, o, "3d/inplane");
    o.normalise_by = fa::SpeedMeasure::InPlane;
    o.mean_speed = fa::SpeedMeasure::Full3D;
    expect_matches_reference(f, o, "inplane/3d");
  }
}

TEST(LayerReference, BinWidthsInMetresAndNotMultiplesOfEachOther) {
  const fa::Frame f = random_frame(9, 2000, 0.3);
  fa::LayerOptions o;
  o.bins_in_diameters = false;
  o.bin_widths = {0.002, 0.0035, 0.005, 0.0071};  // even count: median is the mean of the middle two
  expect_matches_reference(f, o, "metres");
  o.bin_widths = {0.002, 0.004, 0.006};
  expect_matches_reference(f, o, "metres multiples");
}

TEST(LayerReference, DrumAndLedgeSetups) {
  fa::Frame f = random_frame(4, 3000, -0.6);
  f.setup.kind = "drum";
  f.setup.drum_radius = 0.04;
  f.setup.drum_center_x = 0.005;
  expect_matches_reference(f, fa::LayerOptions{}, "drum");
  fa::Frame g = random_frame(5, 3000, -0.6);
  for (Eigen::Index i = 0; i < g.position.rows(); ++i) std::swap(g.velocity(i, 0), g.velocity(i, 1));
  g.setup.kind = "ledge";
  g.setup.ledge_axis = 1;
  g.setup.ledge_position = -0.01;
  g.setup.ledge_sign = 1;
  expect_matches_reference(g, fa::LayerOptions{}, "ledge +y");
  g.setup.ledge_sign = -1;
  g.setup.ledge_position = 0.02;
  expect_matches_reference(g, fa::LayerOptions{}, "ledge -y");
}

TEST(LayerReference, LedgeUsesTheYzPlane) {
  fa::Frame f;
  f.resize(3, false);
  f.setup.kind = "ledge";
  f.setup.ledge_position = 0.0;
  for (Eigen::Index i = 0; i < 3; ++i) {
    f.id[static_cast<std::size_t>(i)] = i;
    f.position.row(i) << 0.5, 0.01 * static_cast<double>(i + 1), 0.0;
    f.velocity.row(i) << 5.0, 1.0, -1.0;  // vx is out of plane for the ledge
    f.diameter[i] = 0.001;
    f.mass[i] = 1.0;
  }
  const auto r = fa::flowing_layer(f, {0.0, 1.0});
  ASSERT_TRUE(r.theta);
  EXPECT_NEAR(*r.theta, -M_PI / 4, 1e-12);
  EXPECT_NEAR(*r.v_mean, std::sqrt(2.0), 1e-12);  // in-plane (y, z) speed
  // a particle on the other side of the ledge edge is dropped
  f.position(0, 1) = -0.001;
  EXPECT_EQ(fa::flowing_layer(f, {0.0, 1.0}).n_flowing, 2u);
}

// ---------------------------------------------------------------------------------------------
// Exact small frames

namespace {
fa::Frame line_frame(const std::vector<std::pair<double, double>>& xz, double vx = 1.0) {
  fa::Frame f;
  f.resize(xz.size(), false);
  for (std::size_t i = 0; i < xz.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    f.id[i] = static_cast<std::int64_t>(i);
    f.position.row(k) << xz[i].first, 0.0, xz[i].second;
    f.velocity.row(k) << vx, 0.0, 0.0;
    f.diameter[k] = 0.001;
    f.mass[k] = 1.0;
  }
  return f;
}
}  // namespace

TEST(LayerThickness, EmptyBinsAreSkippedSingleParticleBinsCountZero) {
  // theta = 0: x' = x, z' = z. Width 1 mm from x = 0: bins 0 {z 0, 2 mm}, 1 empty, 2 {1 mm},
  // 3 empty, 4 {3 mm, 0}: t = 2, 0, 3 mm -> h_b = 5/3 mm
  const fa::Frame f = line_frame({{0.0, 0.0}, {0.0005, 0.002}, {0.0025, 0.001}, {0.0041, 0.003}, {0.0049, 0.0}});
  fa::LayerOptions o;
  o.bins_in_diameters = false;
  o.bin_widths = {0.001};
  const auto r = fa::flowing_layer(f, {0.0, 1.0}, o);
  ASSERT_TRUE(r.h);
  EXPECT_NEAR(*r.h, 0.005 / 3.0, 1e-15);
  EXPECT_NEAR(*r.theta, 0.0, 1e-15);
  // 2 mm: bins {0, 2 mm}, {1 mm}, {3 mm, 0}: 5/3 mm; 3 mm: {0, 2, 1 mm}, {3 mm, 0}: 2.5 mm;
  // 5 mm: one bin {0, 2, 1, 3, 0 mm}: 3 mm. Widths 1, 2, 3, 5 mm: median = (5/3 + 2.5) / 2 mm
  o.bin_widths = {0.001, 0.002, 0.003, 0.005};
  const auto r4 = fa::flowing_layer(f, {0.0, 1.0}, o);
  ASSERT_EQ(r4.h_per_width.size(), 4u);
  EXPECT_NEAR(r4.h_per_width[0], 0.005 / 3.0, 1e-15);
  EXPECT_NEAR(r4.h_per_width[1], 0.005 / 3.0, 1e-15);
  EXPECT_NEAR(r4.h_per_width[2], 0.0025, 1e-15);
  EXPECT_NEAR(r4.h_per_width[3], 0.003, 1e-15);
  EXPECT_NEAR(*r4.h, 0.5 * (0.005 / 3.0 + 0.0025), 1e-15);  // median of an even count
  EXPECT_NEAR(r4.bin_width_m[1], 0.002, 1e-18);
  o.bin_widths = {0.001, 0.002, 0.003};
  EXPECT_NEAR(*fa::flowing_layer(f, {0.0, 1.0}, o).h, 0.005 / 3.0, 1e-15);
}

TEST(LayerThickness, BinsInMeanDiametersScaleWithTheFlowingSet) {
  fa::Frame f = line_frame({{0.0, 0.0}, {0.0005, 0.002}, {0.0025, 0.001}, {0.0041, 0.003}, {0.0049, 0.0}});
  f.diameter.setConstant(0.0005);  // 1 mean diameter = 0.5 mm; 2 diameters = 1 mm
  fa::LayerOptions o;
  o.bin_widths = {2.0};
  const auto r = fa::flowing_layer(f, {0.0, 1.0}, o);
  EXPECT_NEAR(*r.h, 0.005 / 3.0, 1e-15);
  EXPECT_NEAR(r.bin_width_m[0], 0.001, 1e-18);
}

TEST(LayerThickness, SparseFallbackForFarMoreBinsThanParticles) {
  // 3 particles 1 m apart with 1 um bins: 2e6 bins for 3 particles
  const fa::Frame f = line_frame({{0.0, 0.0}, {0.0000004, 0.001}, {2.0, 0.0}});
  fa::LayerOptions o;
  o.bins_in_diameters = false;
  o.bin_widths = {1e-6};
  const auto r = fa::flowing_layer(f, {0.0, 1.0}, o);
  ASSERT_TRUE(r.h);
  EXPECT_NEAR(*r.h, 0.0005, 1e-15);  // bins {0, 1 mm} and {0}: (1 mm + 0) / 2
}

// ---------------------------------------------------------------------------------------------
// Degenerate cases: explicit "undefined" with the reason

TEST(LayerUndefined, EmptyFrame) {
  fa::Frame f;
  const auto r = fa::flowing_layer(f, {0.1, 1.0});
  EXPECT_EQ(r.reason, fa::Undefined::NoParticles);
  EXPECT_EQ(r.regime, fa::Regime::Undefined);
  EXPECT_FALSE(r.h || r.inertial || r.d_mean);
}

TEST(LayerUndefined, AllAtRest) {
  const fa::Frame f = line_frame({{0.0, 0.0}, {0.001, 0.001}}, 0.0);
  const auto r = fa::flowing_layer(f, {0.0, 1.0});
  EXPECT_EQ(r.reason, fa::Undefined::AtRest);
  EXPECT_FALSE(r.inertial);
  EXPECT_FALSE(fa::describe(r.reason).empty());
}

TEST(LayerUndefined, FewerThanTwoFlowingParticles) {
  fa::Frame f = line_frame({{0.0, 0.0}, {0.001, 0.001}, {0.002, 0.0}});
  f.velocity(0, 0) = 2.0;  // the only one with v/max > 0.6
  const auto r = fa::flowing_layer(f, {0.6, 1.0});
  EXPECT_EQ(r.reason, fa::Undefined::TooFewFlowing);
  EXPECT_EQ(r.n_flowing, 1u);
  ASSERT_TRUE(r.d_mean);  // what can be computed is reported
  EXPECT_FALSE(r.h);
  EXPECT_EQ(fa::flowing_layer(f, {0.9, 0.95}).n_flowing, 0u);
  EXPECT_EQ(fa::flowing_layer(f, {0.9, 0.95}).reason, fa::Undefined::TooFewFlowing);
}

TEST(LayerUndefined, ZeroThickness) {
  // two particles in different bins: each bin holds one particle
  const fa::Frame f = line_frame({{0.0, 0.0}, {0.01, 0.001}});
  const auto r = fa::flowing_layer(f, {0.0, 1.0});
  EXPECT_EQ(r.reason, fa::Undefined::ZeroThickness);
  ASSERT_TRUE(r.h);
  EXPECT_EQ(*r.h, 0.0);
  EXPECT_FALSE(r.inertial);
}

TEST(LayerUndefined, NoFlowDirectionAndVerticalFlow) {
  fa::Frame f = line_frame({{0.0, 0.0}, {0.0001, 0.001}});
  f.velocity(1, 0) = -1.0;  // mean velocity 0
  EXPECT_EQ(fa::flowing_layer(f, {0.0, 1.0}).reason, fa::Undefined::NoFlowDirection);
  fa::Frame g = line_frame({{0.0, 0.0}, {0.0001, 0.001}});
  g.velocity.col(0).setZero();
  g.velocity.col(2).setConstant(-1.0);  // free fall: theta = -90 deg, cos = 0
  const auto r = fa::flowing_layer(g, {0.0, 1.0});
  EXPECT_EQ(r.reason, fa::Undefined::VerticalFlow);
  EXPECT_NEAR(*r.theta, -M_PI / 2, 1e-15);
  EXPECT_FALSE(r.inertial);
}

TEST(LayerUndefined, BadOptionsAndIntervalsThrow) {
  const fa::Frame f = line_frame({{0.0, 0.0}, {0.001, 0.001}});
  EXPECT_THROW(fa::flowing_layer(f, {0.5, 0.4}), std::invalid_argument);
  EXPECT_THROW(fa::flowing_layer(f, {-0.1, 0.4}), std::invalid_argument);
  fa::LayerOptions o;
  o.bin_widths = {1.0, -2.0};
  EXPECT_THROW(fa::LayerAnalysis{o}, std::invalid_argument);
  fa::Frame g = f;
  g.setup.kind = "hopper";
  EXPECT_THROW(fa::flowing_layer(g, {0.1, 1.0}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Rotation invariance

TEST(LayerRotation, RotatingAboutYKeepsHAndVAndShiftsTheta) {
  syn::InclineParams p;
  p.n_layer = 20000;
  p.fluctuation = 0.05;
  const fa::Frame f = syn::incline_layer(p, 17);
  const auto ivs = fa::grid_intervals(10);
  fa::LayerAnalysis an;
  const auto base = an.compute(f, ivs);  // copy
  for (double alpha : {0.3, -0.2, 1.0, M_PI}) {
    fa::Frame g = f;
    syn::rotate_about_y(g, alpha, 0.05, -0.02);
    const auto& rot = an.compute(g, ivs);
    for (std::size_t k = 0; k < ivs.size(); ++k) {
      SCOPED_TRACE("alpha " + std::to_string(alpha) + " interval " + std::to_string(k));
      ASSERT_EQ(rot[k].n_flowing, base[k].n_flowing);
      if (!base[k].defined()) continue;
      EXPECT_NEAR(*rot[k].h, *base[k].h, 1e-9 * *base[k].h);
      EXPECT_NEAR(*rot[k].v_mean, *base[k].v_mean, 1e-12 * *base[k].v_mean);
      EXPECT_NEAR(*rot[k].d_mean, *base[k].d_mean, 1e-15);
      EXPECT_NEAR(std::remainder(*rot[k].theta - *base[k].theta - alpha, 2 * M_PI), 0.0, 1e-9);
      // eq. 14 holds cos(theta): I sqrt|cos theta| is the rotation invariant
      EXPECT_NEAR(*rot[k].inertial * std::sqrt(std::abs(std::cos(*rot[k].theta))),
                  *base[k].inertial * std::sqrt(std::abs(std::cos(*base[k].theta))), 1e-8 * *base[k].inertial);
      if (alpha == M_PI) {
        EXPECT_NEAR(*rot[k].inertial, *base[k].inertial, 1e-8 * *base[k].inertial);
      }
    }
  }
  // mirror rotation theta -> -theta (no fluctuation: theta = -theta0 in every interval):
  // |cos| unchanged, so I itself is unchanged
  p.fluctuation = 0.0;
  const fa::Frame f0 = syn::incline_layer(p, 18);
  const auto base0 = an.compute(f0, ivs);
  fa::Frame g = f0;
  syn::rotate_about_y(g, 2.0 * p.theta0);
  const auto& mir = an.compute(g, ivs);
  for (std::size_t k = 0; k < ivs.size(); ++k) {
    if (!base0[k].defined()) continue;
    EXPECT_NEAR(*mir[k].theta, -*base0[k].theta, 1e-9);
    EXPECT_NEAR(*mir[k].inertial, *base0[k].inertial, 1e-8 * *base0[k].inertial);
  }
}

TEST(LayerRotation, TranslationChangesNothing) {
  const fa::Frame f = random_frame(33, 2000, -0.4);
  fa::Frame g = f;
  g.position.col(0).array() += 1.7;
  g.position.col(2).array() -= 0.3;
  const auto ivs = fa::grid_intervals(10);
  fa::LayerAnalysis a, b;
  const auto& ra = a.compute(f, ivs);
  const auto& rb = b.compute(g, ivs);
  for (std::size_t k = 0; k < ivs.size(); ++k) {
    ASSERT_EQ(ra[k].reason, rb[k].reason);
    if (ra[k].h) {
      EXPECT_NEAR(*ra[k].h, *rb[k].h, 1e-9 * *ra[k].h + 1e-15);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Intervals, quiver view, workspace reuse

TEST(Intervals, AllIsThe55IntervalsOfTheTenthGrid) {
  const auto all = fa::parse_intervals("all");
  ASSERT_EQ(all.size(), 55u);
  EXPECT_EQ(all.front(), (fa::Interval{0.0, 0.1}));
  EXPECT_EQ(all.back(), (fa::Interval{0.9, 1.0}));
  for (const auto& iv : all) EXPECT_LT(iv.vmin, iv.vmax);
  // grid values equal the parsed decimals exactly
  EXPECT_EQ(all[3].vmax, 0.4);
  EXPECT_EQ(all[10].vmin, 0.1);
}

TEST(Intervals, CommaListAndErrors) {
  const auto l = fa::parse_intervals("0.1-1.0, 0.3-0.7,0-0.5");
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[1], (fa::Interval{0.3, 0.7}));
  EXPECT_EQ(l[2], (fa::Interval{0.0, 0.5}));
  EXPECT_EQ(fa::parse_intervals("1e-1-1")[0], (fa::Interval{0.1, 1.0}));
  for (const char* bad : {"", "0.5-0.2", "0.1", "a-b", "0.1-1.5", "0.2-0.2", "0.1-0.5,"}) {
    EXPECT_THROW(fa::parse_intervals(bad), std::invalid_argument) << bad;
  }
}

TEST(FlowingView, FlagsMatchTheLayerSelection) {
  syn::DrumParams p;
  const fa::Frame f = syn::drum_frame(p, 2);
  const auto v = fa::flowing_view(f, {0.3, 1.0});
  ASSERT_EQ(v.flowing.size(), f.size());
  std::size_t n = 0;
  for (auto x : v.flowing) n += x;
  EXPECT_EQ(n, fa::flowing_layer(f, {0.3, 1.0}).n_flowing);
  EXPECT_EQ(*std::max_element(v.v_norm.begin(), v.v_norm.end()), 1.0);
  EXPECT_EQ(v.axis1, 0);
  EXPECT_EQ(v.axis2, 2);
}

TEST(LayerAnalysis, WorkspaceReuseAcrossFramesOfDifferentSizes) {
  fa::LayerAnalysis an;
  const auto ivs = fa::grid_intervals(10);
  const fa::Frame big = random_frame(1, 4000, -0.3);
  const fa::Frame small = random_frame(2, 50, -0.3);
  const auto first = an.compute(small, ivs);
  an.compute(big, ivs);
  const auto& again = an.compute(small, ivs);
  for (std::size_t k = 0; k < ivs.size(); ++k) {
    EXPECT_EQ(first[k].n_flowing, again[k].n_flowing);
    EXPECT_EQ(first[k].h, again[k].h);
    EXPECT_EQ(first[k].reason, again[k].reason);
  }
}
