// Sweep summary (Fig. 13) and the hidden-effect tests: layers generated from a seed whose
// parameters the assertions do not see; the sweep must find the effect.
#include "analysis/layer.hpp"
#include "analysis/synthetic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace fa = fl::analysis;
namespace syn = fl::analysis::synthetic;

namespace {
fa::LayerResult make(fa::Interval iv, std::optional<double> h, std::optional<double> inertial, fa::Regime g) {
  fa::LayerResult r;
  r.interval = iv;
  r.n_flowing = 10;
  r.h = h;
  r.inertial = inertial;
  r.regime = g;
  if (g == fa::Regime::Undefined) r.reason = fa::Undefined::ZeroThickness;
  return r;
}

std::vector<fa::SweepRow> sweep(const std::vector<fa::Frame>& frames, const std::vector<fa::Interval>& ivs) {
  fa::LayerAnalysis an;
  fa::SweepAccumulator acc(ivs);
  for (const auto& f : frames) acc.add(an.compute(f, ivs));
  return acc.rows();
}
}  // namespace

TEST(Sweep, MeansExtremesAndRegimeFractionsByHand) {
  const std::vector<fa::Interval> ivs = {{0.1, 1.0}, {0.8, 0.9}};
  fa::SweepAccumulator acc(ivs);
  acc.add(std::vector<fa::LayerResult>{make(ivs[0], 0.01, 0.01, fa::Regime::Dense),
                                       make(ivs[1], 0.002, 0.5, fa::Regime::Gaseous)});
  acc.add(std::vector<fa::LayerResult>{make(ivs[0], 0.02, 0.0005, fa::Regime::QuasiStatic),
                                       make(ivs[1], 0.0, std::nullopt, fa::Regime::Undefined)});
  acc.add(std::vector<fa::LayerResult>{make(ivs[0], 0.03, 0.02, fa::Regime::Dense),
                                       make(ivs[1], 0.004, 0.7, fa::Regime::Gaseous)});
  ASSERT_EQ(acc.frames(), 3u);
  const auto rows = acc.rows();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].defined, 3u);
  EXPECT_NEAR(*rows[0].h_mean, 0.02, 1e-15);
  EXPECT_EQ(*rows[0].h_min, 0.01);
  EXPECT_EQ(*rows[0].h_max, 0.03);
  EXPECT_NEAR(*rows[0].i_mean, (0.01 + 0.0005 + 0.02) / 3, 1e-15);
  EXPECT_EQ(*rows[0].i_min, 0.0005);
  EXPECT_NEAR(rows[0].frac_dense, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(rows[0].frac_quasi_static, 1.0 / 3.0, 1e-15);
  EXPECT_EQ(rows[1].defined, 2u);
  EXPECT_NEAR(*rows[1].h_mean, 0.003, 1e-15);  // h = 0 is not averaged in
  EXPECT_NEAR(rows[1].frac_undefined, 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(rows[1].frac_gaseous, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(*rows[1].i_max, 0.7, 1e-15);
  EXPECT_THROW(acc.add(std::vector<fa::LayerResult>{make(ivs[0], 0.01, 0.01, fa::Regime::Dense)}),
               std::invalid_argument);
}

TEST(Sweep, NoDefinedFrameLeavesTheStatisticsUnset) {
  const std::vector<fa::Interval> ivs = {{0.5, 0.6}};
  fa::SweepAccumulator acc(ivs);
  acc.add(std::vector<fa::LayerResult>{make(ivs[0], std::nullopt, std::nullopt, fa::Regime::Undefined)});
  const auto rows = acc.rows();
  EXPECT_FALSE(rows[0].h_mean || rows[0].i_mean || rows[0].i_min);
  EXPECT_EQ(rows[0].frac_undefined, 1.0);
}

// ---------------------------------------------------------------------------------------------
// Hidden effects. Decision rules (stated tolerances), applied to the sweep output only:
//  stratified: some narrow (width <= 0.3) high-speed (vmin >= 0.5) interval is gaseous in
//              >= 75 % of the frames while the broad 0.1-1.0 interval is dense in >= 75 %.
//  taper:      |time-mean dh/dx'| of the 0.1-1.0 interval > 0.02; when present, it must equal
//              the generator's slope times the band fraction 0.9^{2/3} within 15 %.
// The truth is read only after the decision.

namespace {
bool detect_stratified(const std::vector<fa::SweepRow>& rows) {
  bool fast_gas = false;
  bool broad_dense = false;
  for (const auto& r : rows) {
    if (r.interval.vmin >= 0.5 && r.interval.vmax - r.interval.vmin <= 0.3 + 1e-12 && r.frac_gaseous >= 0.75) {
      fast_gas = true;
    }
    if (r.interval == fa::Interval{0.1, 1.0} && r.frac_dense >= 0.75) broad_dense = true;
  }
  return fast_gas && broad_dense;
}
}  // namespace

TEST(HiddenEffect, StratifiedLayerShowsGaseousFastBandsOverADenseBroadBand) {
  const auto ivs = fa::grid_intervals(10);
  int present = 0, absent = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const syn::HiddenCase c = syn::hidden_case(syn::HiddenEffect::Stratified, seed, 3);
    const auto rows = sweep(c.frames, ivs);
    const bool detected = detect_stratified(rows);
    // the broad band is dense in every case: the bulk dominates it
    for (const auto& r : rows) {
      if (r.interval == fa::Interval{0.1, 1.0}) {
        EXPECT_GE(r.frac_dense, 0.75) << "seed " << seed;
      }
    }
    EXPECT_EQ(detected, c.truth.present) << "seed " << seed;
    (c.truth.present ? present : absent)++;
  }
  EXPECT_GE(present, 2);  // the seeds cover both kinds of case
  EXPECT_GE(absent, 2);
}

TEST(HiddenEffect, ThicknessChangingAlongTheFlowIsFound) {
  const std::vector<fa::Interval> ivs = {{0.1, 1.0}, {0.3, 0.7}};
  int present = 0, absent = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const syn::HiddenCase c = syn::hidden_case(syn::HiddenEffect::Taper, seed, 3);
    const auto rows = sweep(c.frames, ivs);
    ASSERT_TRUE(rows[0].slope_mean) << "seed " << seed;
    const double slope = *rows[0].slope_mean;
    const bool detected = std::abs(slope) > 0.02;
    EXPECT_EQ(detected, c.truth.present) << "seed " << seed << " slope " << slope;
    if (c.truth.present) {
      const double band = std::pow(0.9, 2.0 / 3.0);  // 1 - s(0.1) of the Bagnold profile
      EXPECT_NEAR(slope, band * c.truth.layer_slope, 0.15 * std::abs(band * c.truth.layer_slope)) << "seed " << seed;
      EXPECT_GT(*rows[0].slope_min * slope, 0.0);  // same sign in every frame
      ++present;
    } else {
      ++absent;
    }
  }
  EXPECT_GE(present, 2);
  EXPECT_GE(absent, 2);
}
