// Residuals in units of the combined CI and the ranking of causes, on hand-built numbers.
#include "analysis/diagnose/attribution.hpp"
#include "analysis/diagnose/residuals.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fl::diagnose {
namespace {

kpi::MeanCI ci(double mean, double half) {
  kpi::MeanCI e;
  e.mean = mean;
  e.half_width = half;
  e.n = 3;
  return e;
}

TEST(Residuals, AreMeasuredMinusSimulatedInUnitsOfTheCombinedCi) {
  const Estimates measured = {{"a", ci(10.0, 3.0)}, {"b", ci(5.0, 0.0)}, {"c", ci(1.0, 0.0)}};
  const Estimates simulated = {{"a", ci(6.0, 4.0)}, {"b", ci(5.5, 1.0)}, {"c", ci(2.0, 0.0)}, {"d", ci(1.0, 1.0)}};
  std::vector<std::string> unscaled;
  const auto r = residuals(measured, simulated, {"a", "b", "c", "d"}, &unscaled);
  ASSERT_EQ(r.size(), 2U);
  EXPECT_EQ(r[0].name, "a");
  EXPECT_DOUBLE_EQ(r[0].residual, 4.0);
  EXPECT_DOUBLE_EQ(r[0].combined_ci, 5.0);  // sqrt(3^2 + 4^2)
  EXPECT_DOUBLE_EQ(r[0].z, 0.8);
  EXPECT_FALSE(r[0].flagged());
  EXPECT_DOUBLE_EQ(r[1].z, -0.5);
  ASSERT_EQ(unscaled, std::vector<std::string>{"c"});  // no CI on either side; d is not measured
  EXPECT_DOUBLE_EQ(chi2(r), 0.64 + 0.25);
  EXPECT_DOUBLE_EQ(chi2(r, {"b"}), 0.25);
}

TEST(Residuals, EstimatesOverRepetitionsLeaveOutObservablesDefinedOnce) {
  const auto e = estimates({{{"x", 1.0}, {"y", 2.0}}, {{"x", 3.0}}, {{"x", 5.0}, {"y", std::nan("")}}});
  ASSERT_EQ(e.count("x"), 1U);
  EXPECT_EQ(e.count("y"), 0U);
  EXPECT_DOUBLE_EQ(e.at("x").mean, 3.0);
  // sd 2, n 3: t(0.975, 2) = 4.302653 (tables) * 2 / sqrt(3)
  EXPECT_NEAR(*e.at("x").half_width, 4.302653 * 2.0 / std::sqrt(3.0), 1e-5);
}

TEST(Residuals, PooledSdWeighsEachModelsRunsByTheirDegreesOfFreedom) {
  // Model A: 3 runs of sd 2 (dof 2); model B: 5 runs of sd 1 (dof 4): s_p^2 = (2*4 + 4*1) / 6 = 2.
  kpi::MeanCI a, b;
  a.n = 3;
  a.sd = 2.0;
  b.n = 5;
  b.sd = 1.0;
  const Estimates ea = {{"x", a}}, eb = {{"x", b}};
  const PooledSd p = pooled_sd({&ea, &eb});
  EXPECT_DOUBLE_EQ(p.at("x").sd, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(p.at("x").dof, 6.0);
  // t(0.975, 6) = 2.446912 (tables)
  EXPECT_NEAR(*with_pooled_ci(ea, p).at("x").half_width, 2.446912 * std::sqrt(2.0) / std::sqrt(3.0), 1e-5);
}

/// A cause whose observables change linearly with its parameter: delta_k = slope_k (p - base).
CauseResponse linear(const std::string& name, double base, const std::vector<double>& values,
                     const std::map<std::string, double>& slope) {
  CauseResponse r{name, name + ".p", base, false, values, {}};
  for (double v : values) {
    Estimates e;
    for (const auto& [k, s] : slope) e[k] = ci(100.0 + s * (v - base), 0.1);
    r.at.push_back(e);
  }
  return r;
}

std::vector<Residual> observed(const std::map<std::string, double>& residual) {
  std::vector<Residual> out;
  for (const auto& [k, v] : residual) {
    Residual r{k, ci(100.0 + v, 0.6), ci(100.0, 0.8)};
    r.residual = v;
    r.combined_ci = 1.0;
    r.z = v;
    out.push_back(r);
  }
  return out;
}

TEST(Attribution, TheCauseWhosePatternMatchesWinsWithItsParameterRecovered) {
  // Observed: a hidden change of p_A by +0.3 with slopes (10, -5, 0).
  const auto base = observed({{"a", 3.0}, {"b", -1.5}, {"c", 0.0}});
  const auto a = linear("A", 0.5, {0.5, 0.0, 1.0}, {{"a", 10.0}, {"b", -5.0}, {"c", 0.0}});
  const auto b = linear("B", 0.2, {0.2, 0.6, 1.0}, {{"a", 0.0}, {"b", 0.0}, {"c", 4.0}});
  const auto c = linear("C", 0.0, {0.0, 1.0}, {{"a", 4.0}, {"b", 4.0}, {"c", 0.0}});  // a, b, same sign
  const auto ranked = attribute(base, {b, c, a});
  ASSERT_EQ(ranked.size(), 3U);
  EXPECT_EQ(ranked[0].cause, "A");
  EXPECT_NEAR(ranked[0].estimate, 0.8, 1.25e-3 + 1e-12);  // grid of 400 steps over [0, 1]
  EXPECT_NEAR(ranked[0].score, 1.0, 1e-3);
  EXPECT_EQ(ranked[0].explains, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(ranked[0].leaves.empty());
  // B cannot move a or b: nothing to gain (its best value leaves chi2 as it is).
  EXPECT_EQ(ranked.back().cause, "B");
  EXPECT_NEAR(ranked.back().score, 0.0, 1e-12);
  // C: best p minimises (3 - 4p)^2 + (-1.5 - 4p)^2 -> p = 0.1875: chi2 11.25 - 2 (0.75)^2... by hand:
  // (3 - 0.75)^2 + (-1.5 - 0.75)^2 = 5.0625 + 5.0625 = 10.125 of 11.25 -> score 0.1
  EXPECT_EQ(ranked[1].cause, "C");
  EXPECT_NEAR(ranked[1].estimate, 0.1875, 1.25e-3);
  EXPECT_NEAR(ranked[1].score, 0.1, 1e-3);
}

TEST(Attribution, OneResidualCannotTellCausesApartAPatternCan) {
  // One KPI 3 CIs off: A (slope 10) and C (slope 4) both reach it inside their ranges.
  const auto a = linear("A", 0.5, {0.5, 0.0, 1.0}, {{"a", 10.0}, {"b", -5.0}});
  const auto c = linear("C", 0.0, {0.0, 1.0}, {{"a", 4.0}, {"b", 4.0}});
  const auto b = linear("B", 0.2, {0.2, 1.0}, {{"a", 0.0}, {"b", 0.0}});  // moves nothing
  const auto one = attribute(observed({{"a", 3.0}}), {a, b, c});
  EXPECT_EQ(indistinguishable(one), (std::vector<std::string>{"A", "C"}));
  // Two residuals of A's pattern (10, -5) x 0.3: C (same sign on both) leaves chi2 10.125 of 11.25.
  const auto two = attribute(observed({{"a", 3.0}, {"b", -1.5}}), {a, b, c});
  EXPECT_EQ(indistinguishable(two), std::vector<std::string>{"A"});
  EXPECT_TRUE(indistinguishable(attribute(observed({{"a", 3.0}}), {b})).empty());
}

TEST(Attribution, TheFitEstimateUsesOnlyTheFitSet) {
  // Observable a says p = 0.8, observable b says p = 0.2 (slopes 10 on both around base 0.5).
  const auto base = observed({{"a", 3.0}, {"b", -3.0}});
  const auto r = linear("A", 0.5, {0.0, 0.5, 1.0}, {{"a", 10.0}, {"b", 10.0}});
  const auto ranked = attribute(base, {r}, {"a"});
  EXPECT_NEAR(ranked[0].fit_estimate, 0.8, 1.25e-3);
  EXPECT_NEAR(ranked[0].estimate, 0.5, 1.25e-3);  // both: they cancel
}

TEST(Attribution, ChangesAreInterpolatedBetweenSampledValuesAndNotBeyondThem) {
  CauseResponse r{
      "A", "p", 0.0, false, {0.0, 1.0, 2.0}, {{{"a", ci(5.0, 1.0)}}, {{"a", ci(7.0, 1.0)}}, {{"a", ci(6.0, 1.0)}}}};
  EXPECT_DOUBLE_EQ(*predicted_change(r, "a", 0.5), 1.0);
  EXPECT_DOUBLE_EQ(*predicted_change(r, "a", 1.5), 1.5);
  EXPECT_FALSE(predicted_change(r, "a", 2.5).has_value());
  EXPECT_FALSE(predicted_change(r, "b", 0.5).has_value());
  CauseResponse bad = r;
  bad.base_value = 0.3;
  EXPECT_THROW((void)attribute(observed({{"a", 1.0}}), {bad}), std::invalid_argument);
}

TEST(Attribution, ADiscreteCauseTakesOnlyItsSampledValues) {
  // Halfway between the two choices would explain everything; a discrete cause cannot go there.
  CauseResponse r{
      "M", "geometry.end_plates", 0.0, true, {0.0, 1.0}, {{{"a", ci(100.0, 0.1)}}, {{"a", ci(104.0, 0.1)}}}};
  const auto ranked = attribute(observed({{"a", 2.0}}), {r});
  EXPECT_TRUE(ranked[0].estimate == 0.0 || ranked[0].estimate == 1.0);
  EXPECT_DOUBLE_EQ(ranked[0].score, 0.0);  // 1: (2 - 4)^2 = 4, no better than 0: 2^2 = 4
  r.discrete = false;
  EXPECT_NEAR(attribute(observed({{"a", 2.0}}), {r})[0].estimate, 0.5, 1e-12);
}

}  // namespace
}  // namespace fl::diagnose
