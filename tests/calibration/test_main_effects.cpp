// Main effects of two-level designs (analysis/calibration/main_effects.hpp): a response linear in
// the coded factors of a Plackett–Burman design gives effects of twice its coefficients and, with
// repetitions, the pooled standard error computed by hand; Lenth's PSE on the unreplicated 2^4
// filtration-rate experiment of Montgomery (Design and Analysis of Experiments, Example 6.2) by
// hand; bad inputs are refused.
#include "analysis/calibration/main_effects.hpp"

#include <gtest/gtest.h>
#include <boost/math/distributions/students_t.hpp>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace fl::calibration {
namespace {

// Plackett & Burman (1946), N = 8: rows are + + + - + - - shifted right, the last all -1.
const std::array<std::array<int, 7>, 8> kPb8 = {{{1, 1, 1, -1, 1, -1, -1},
                                                 {-1, 1, 1, 1, -1, 1, -1},
                                                 {-1, -1, 1, 1, 1, -1, 1},
                                                 {1, -1, -1, 1, 1, 1, -1},
                                                 {-1, 1, -1, -1, 1, 1, 1},
                                                 {1, -1, 1, -1, -1, 1, 1},
                                                 {1, 1, -1, 1, -1, -1, 1},
                                                 {-1, -1, -1, -1, -1, -1, -1}}};

std::vector<Contrast> pb_contrasts() {
  std::vector<Contrast> c;
  for (std::size_t j = 0; j < 7; ++j) {
    Contrast k{"x" + std::to_string(j), {}, j < 6};
    for (const auto& row : kPb8) k.signs.push_back(row[j]);
    c.push_back(k);
  }
  return c;
}

// y = 10 + 3 x0 - 2 x1 + 0.5 x2 + 0 x3 + 1.25 x4 - 0.75 x5 (coded +-1); column 6 carries nothing.
const std::array<double, 6> kCoef = {3.0, -2.0, 0.5, 0.0, 1.25, -0.75};
double linear(const std::array<int, 7>& row) {
  double y = 10.0;
  for (std::size_t k = 0; k < 6; ++k) y += kCoef[k] * row[k];
  return y;
}

TEST(MainEffects, LinearResponseOnPlackettBurmanGivesTwiceTheCoefficients) {
  std::vector<std::vector<double>> y;
  for (const auto& row : kPb8) y.push_back({linear(row)});
  const auto c = pb_contrasts();
  const MainEffects m = main_effects(c, y);
  EXPECT_EQ(m.method, Significance::Lenth);
  EXPECT_EQ(m.observations, 8u);
  ASSERT_EQ(m.effects.size(), 7u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(m.effects[k].effect, 2.0 * kCoef[k], 1e-12) << k;
    EXPECT_EQ(m.effects[k].n_plus, 4u);
    EXPECT_EQ(m.effects[k].n_minus, 4u);
  }
  EXPECT_NEAR(m.effects[6].effect, 0.0, 1e-12);
  EXPECT_FALSE(m.effects[6].assigned);
  // |c| = 6, 4, 1, 0, 2.5, 1.5, 0: median 1.5, s0 = 2.25, all below 2.5 s0 = 5.625 but 6:
  // median of 4, 1, 0, 2.5, 1.5, 0 = (1 + 1.5) / 2 = 1.25, PSE = 1.875, d = 7 / 3.
  EXPECT_NEAR(m.sd, 1.875, 1e-12);
  EXPECT_NEAR(m.dof, 7.0 / 3.0, 1e-12);
}

TEST(MainEffects, RepetitionsGiveThePooledTTestComputedByHand) {
  // Two repetitions per run at y +- delta: the run means are the linear response, each run adds
  // 2 delta^2 to the sum of squares and 1 degree of freedom: s_p = delta sqrt(2), and with 8
  // observations at each level se = s_p sqrt(1/8 + 1/8) = delta / sqrt(2).
  const double delta = 0.2;
  std::vector<std::vector<double>> y;
  for (const auto& row : kPb8) y.push_back({linear(row) + delta, linear(row) - delta});
  const MainEffects m = main_effects(pb_contrasts(), y);
  EXPECT_EQ(m.method, Significance::PooledT);
  EXPECT_DOUBLE_EQ(m.dof, 8.0);
  EXPECT_NEAR(m.sd, delta * std::sqrt(2.0), 1e-12);
  const double se = delta / std::sqrt(2.0);
  const double t975 = 2.306004135;  // t_{0.975, 8} (tables)
  for (std::size_t k = 0; k < 6; ++k) {
    const Effect& e = m.effects[k];
    EXPECT_NEAR(e.effect, 2.0 * kCoef[k], 1e-12);
    EXPECT_NEAR(e.se, se, 1e-12);
    EXPECT_NEAR(e.t, 2.0 * kCoef[k] / se, 1e-9);
    EXPECT_NEAR(e.threshold, t975 * se, 1e-8);
    EXPECT_EQ(e.significant, kCoef[k] != 0.0) << k;  // the smallest, 1 = 2 x 0.5, is 7 se
  }
  EXPECT_NEAR(m.effects[3].p, 1.0, 1e-12);
  EXPECT_LT(m.effects[0].p, 1e-9);
}

// Montgomery, Example 6.2: filtration rate of a 2^4 design in standard order (A fastest).
TEST(Lenth, FiltrationRateExampleByHand) {
  const std::vector<double> rate = {45, 71, 48, 65, 68, 60, 80, 65, 43, 100, 45, 104, 75, 86, 70, 96};
  std::vector<Contrast> c;
  const char* names[] = {"A", "B", "C", "D"};
  for (unsigned mask = 1; mask < 16; ++mask) {  // every interaction: the product of its factors' signs
    Contrast k;
    for (unsigned f = 0; f < 4; ++f)
      if (mask & (1u << f)) k.name += names[f];
    for (unsigned run = 0; run < 16; ++run) {
      int s = 1;
      for (unsigned f = 0; f < 4; ++f)
        if (mask & (1u << f)) s *= (run >> f) & 1u ? 1 : -1;
      k.signs.push_back(s);
    }
    c.push_back(k);
  }
  std::vector<std::vector<double>> y;
  for (const double v : rate) y.push_back({v});
  const MainEffects m = main_effects(c, y);
  ASSERT_EQ(m.method, Significance::Lenth);
  const auto effect = [&](const std::string& n) {
    for (const auto& e : m.effects)
      if (e.name == n) return e;
    throw std::logic_error(n);
  };
  // A: (71 + 65 + 60 + 65 + 100 + 104 + 86 + 96 - 45 - 48 - 68 - 80 - 43 - 45 - 75 - 70) / 8.
  EXPECT_DOUBLE_EQ(effect("A").effect, 21.625);
  EXPECT_DOUBLE_EQ(effect("C").effect, 9.875);
  EXPECT_DOUBLE_EQ(effect("D").effect, 14.625);
  EXPECT_DOUBLE_EQ(effect("AC").effect, -18.125);
  EXPECT_DOUBLE_EQ(effect("AD").effect, 16.625);
  EXPECT_DOUBLE_EQ(effect("ABCD").effect, 1.375);
  // |c| sorted: .125 .375 1.125 1.375 1.625 1.875 2.375 2.625 3.125 4.125 9.875 14.625 16.625
  // 18.125 21.625: median 2.625, s0 = 3.9375, 2.5 s0 = 9.84375 keeps the first ten, whose median
  // is (1.625 + 1.875) / 2 = 1.75: PSE = 2.625; d = 15 / 3 = 5, ME = t_{0.975, 5} PSE.
  std::vector<double> values;
  for (const auto& e : m.effects) values.push_back(e.effect);
  const LenthPse l = lenth_pse(values);
  EXPECT_DOUBLE_EQ(l.s0, 3.9375);
  EXPECT_DOUBLE_EQ(l.pse, 2.625);
  EXPECT_DOUBLE_EQ(l.dof, 5.0);
  EXPECT_NEAR(l.me, 2.570581836 * 2.625, 1e-8);  // t_{0.975, 5} (tables) = 2.5706: ME = 6.748
  const double gamma = (1.0 + std::pow(0.95, 1.0 / 15.0)) / 2.0;
  EXPECT_NEAR(l.sme, boost::math::quantile(boost::math::students_t(5.0), gamma) * 2.625, 1e-9);
  EXPECT_GT(l.sme, l.me);
  EXPECT_DOUBLE_EQ(m.sd, l.pse);
  // Montgomery's conclusion: A, C, D, AC and AD are the active effects.
  std::string active;
  for (const auto& e : m.effects)
    if (e.significant) active += e.name + " ";
  EXPECT_EQ(active, "A C AC D AD ");
}

TEST(MainEffects, RefusesBadDesignsAndResponses) {
  auto c = pb_contrasts();
  std::vector<std::vector<double>> y(8, std::vector<double>{1.0});
  EXPECT_THROW((void)main_effects(c, std::vector<std::vector<double>>(7, {1.0})), std::invalid_argument);
  c[0].signs[0] = 0;
  EXPECT_THROW((void)main_effects(c, y), std::invalid_argument);
  c = pb_contrasts();
  y[0] = {NAN};
  EXPECT_THROW((void)main_effects(c, y), std::invalid_argument);
  // Only the runs at level -1 of column 0 observed: its effect has no +1 mean.
  y.assign(8, {});
  for (std::size_t r = 0; r < 8; ++r)
    if (kPb8[r][0] < 0) y[r] = {1.0};
  EXPECT_THROW((void)main_effects(c, y), std::invalid_argument);
  EXPECT_THROW((void)lenth_pse(std::vector<double>{1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace fl::calibration
