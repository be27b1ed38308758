// Statistics (analysis/kpi/stats.hpp): Student-t quantiles against printed tables, CI of
// repetitions, and the paper's relative-error and CI checks against its own Tables 11 and 12
// (values read through the measured-data loader).
#include "analysis/kpi/stats.hpp"

#include "analysis/kpi/compare.hpp"
#include "analysis/kpi/measured.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace fl::kpi {
namespace {

const std::string kDir = FLOWLAYER_MEASURED;

/// A percentage as the paper prints it (one decimal).
double printed(double fraction) { return std::round(1000.0 * fraction) / 10.0; }

TEST(StudentT, QuantilesMatchPrintedTables) {
  // Two-sided 95 % critical values from standard t tables.
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.303, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.776, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.262, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.995, 4), 4.604, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 1e7), 1.960, 5e-4);  // the normal limit
}

TEST(StudentT, QuantilesMatchSixDigitTables) {
  // t_{0.975, dof} as six-decimal t tables print it.
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706205, 5e-7);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.302653, 5e-7);
  EXPECT_NEAR(student_t_quantile(0.975, 3), 3.182446, 5e-7);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.776445, 5e-7);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.228139, 5e-7);
  // The 95 % CI of 1, 2, 3 (s = 1): 4.302653 / sqrt(3).
  const auto c = mean_ci(std::vector<double>{1.0, 2.0, 3.0});
  EXPECT_NEAR(*c.half_width, 4.302653 / std::sqrt(3.0), 5e-7);
}

TEST(StudentT, InvalidArgumentsThrow) {
  EXPECT_THROW(student_t_quantile(1.0, 3), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(0.975, 0), std::invalid_argument);
}

TEST(MeanCI, ThreeRepetitions) {
  const std::vector<double> v{1.0, 2.0, 3.0};  // mean 2, s = 1
  const auto c = mean_ci(v);
  EXPECT_DOUBLE_EQ(c.mean, 2.0);
  EXPECT_DOUBLE_EQ(c.sd, 1.0);
  ASSERT_TRUE(c.half_width.has_value());
  EXPECT_NEAR(*c.half_width, 4.303 / std::sqrt(3.0), 5e-4);
}

TEST(MeanCI, FiveRepetitions) {
  const std::vector<double> v{10.0, 12.0, 11.0, 13.0, 9.0};  // mean 11, s^2 = 10/4
  const auto c = mean_ci(v);
  EXPECT_DOUBLE_EQ(c.mean, 11.0);
  EXPECT_NEAR(*c.half_width, 2.776 * std::sqrt(2.5) / std::sqrt(5.0), 5e-4);
}

TEST(MeanCI, SingleValueHasNoInterval) {
  const std::vector<double> v{4.2};
  const auto c = mean_ci(v);
  EXPECT_DOUBLE_EQ(c.mean, 4.2);
  EXPECT_FALSE(c.half_width.has_value());
  EXPECT_THROW(mean_ci(std::vector<double>{}), std::invalid_argument);
}

TEST(RelativeError, Table12ErrorsAsPrintedInSection43) {
  const auto exp = load_measured(kDir + "/table2_inclined_surface.toml");
  const auto sim = load_measured(kDir + "/reference_paper_simulations.toml");
  const auto pair = [&](const char* name, double rate) {
    const std::map<std::string, double> w{{"tilt_rate_deg_s", rate}};
    return std::make_pair(exp.get(name, w), sim.get(name, w));
  };
  // §4.3: "relative errors of 2.9% for Psi_1 and 3.4% for Psi_3" (slow), "2.4% error" (fast Psi_1).
  auto [e1, s1] = pair("Psi1", 0.556);
  EXPECT_DOUBLE_EQ(printed(relative_error(s1.mean, e1.mean)), 2.9);
  auto [e3, s3] = pair("Psi3", 0.556);
  EXPECT_DOUBLE_EQ(printed(relative_error(s3.mean, e3.mean)), 3.4);
  EXPECT_TRUE(relative_error(s3.mean, e3.mean) < kValidationTolerance);
  auto [f1, g1] = pair("Psi1", 1.90);
  EXPECT_DOUBLE_EQ(printed(relative_error(g1.mean, f1.mean)), 2.4);
  // Fast Psi_3: not within 5 %; "Even when accounting for confidence intervals a relative error of
  // 9.1% remains."
  auto [f3, g3] = pair("Psi3", 1.90);
  EXPECT_GT(relative_error(g3.mean, f3.mean), kValidationTolerance);
  EXPECT_DOUBLE_EQ(printed(relative_error_ci(g3.mean, *g3.ci95, f3.mean, *f3.ci95)), 9.1);
  // Slow Psi_3: "the experimental confidence interval fully encompasses the simulation interval".
  EXPECT_TRUE(within_ci(s3.mean - *s3.ci95, e3.mean, *e3.ci95));
  EXPECT_TRUE(within_ci(s3.mean + *s3.ci95, e3.mean, *e3.ci95));
  EXPECT_DOUBLE_EQ(relative_error_ci(s3.mean, *s3.ci95, e3.mean, *e3.ci95), 0.0);
}

TEST(Agreement, Table11LedgeVerdicts) {
  // §4.2: only [0.643, 0.284] satisfies the verification criterion (CI overlap for the sAoR).
  const auto exp = load_measured(kDir + "/table1_ledge_drum.toml").get("sAoR");
  const auto sim = load_measured(kDir + "/reference_paper_simulations.toml");
  const auto& a = sim.get("sAoR", {{"mu_s", 0.429}});
  const auto& b = sim.get("sAoR", {{"mu_s", 0.643}});
  EXPECT_FALSE(agreement(a.mean, a.ci95, exp.mean, *exp.ci95).agrees);
  const auto ab = agreement(b.mean, b.ci95, exp.mean, *exp.ci95);
  EXPECT_TRUE(ab.agrees);
  EXPECT_TRUE(ab.used_overlap);
}

TEST(Agreement, WithinAndOverlapRules) {
  EXPECT_TRUE(within_ci(12.06, 12.13, 1.3));
  EXPECT_FALSE(within_ci(9.70, 8.77, 0.35));
  EXPECT_TRUE(ci_overlap(1.0, 0.5, 2.0, 0.5));  // touching ends count
  EXPECT_FALSE(ci_overlap(1.0, 0.4, 2.0, 0.5));
  const auto g = agreement(12.06, std::nullopt, 12.13, 1.3);
  EXPECT_TRUE(g.agrees);
  EXPECT_FALSE(g.used_overlap);
  EXPECT_THROW(relative_error(1.0, 0.0), std::invalid_argument);
}

TEST(ComparisonTable, RowsCarryThePapersCriteria) {
  MeasuredKpi m;  // the measured sAoR of Table 1: 34.93 +- 0.31 deg
  m.mean = 34.93;
  m.ci95 = 0.31;
  // 35.0 +- 0.5 overlaps [34.62, 35.24]; |35 - 34.93| / 34.93 = 0.2 %.
  MeanCI sim;
  sim.mean = 35.0;
  sim.half_width = 0.5;
  std::string row = comparison_row("sAoR", sim, m);
  EXPECT_NE(row.find("35 ± 0.5"), std::string::npos) << row;
  EXPECT_NE(row.find("34.93 ± 0.31"), std::string::npos) << row;
  EXPECT_NE(row.find("0.2 %"), std::string::npos) << row;
  EXPECT_NE(row.find("CI overlap; < 5 %"), std::string::npos) << row;
  // 40 without a CI lies outside it: 5.07 / 34.93 = 14.5 %; from the interval's end 35.24,
  // 4.76 / 35.24 = 13.5 %.
  sim.mean = 40.0;
  sim.half_width.reset();
  row = comparison_row("sAoR", sim, m);
  EXPECT_NE(row.find("14.5 %"), std::string::npos) << row;
  EXPECT_NE(row.find("13.5 %"), std::string::npos) << row;
  EXPECT_NE(row.find("outside CI"), std::string::npos) << row;
  EXPECT_EQ(row.find("< 5 %"), std::string::npos) << row;
  // No measured CI: said so.
  m.ci95.reset();
  EXPECT_NE(comparison_row("sAoR", sim, m).find("no measured CI"), std::string::npos);
  // An uncertain entry adds its note.
  m.uncertain = true;
  m.attributes["note"] = "garbled";
  EXPECT_NE(comparison_row("sAoR", sim, m).find("uncertain: garbled"), std::string::npos);
}

}  // namespace
}  // namespace fl::kpi
