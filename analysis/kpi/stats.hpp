// flowlayer — KPI statistics: mean +- 95 % confidence interval (Student t), relative error as the
// paper uses it (Table 12: |sim - exp| / |exp|, validated below 5 %), and the Table 11 agreement
// checks ("within" the experimental CI, or CI "overlap"). Conventions: doc/kpi.md.
#pragma once

#include <cstddef>
#include <optional>
#include <span>

namespace fl::kpi {

/// Two-sided quantile t_{p, dof} of Student's t distribution (Boost.Math), e.g.
/// student_t_quantile(0.975, 2) = 4.303. Throws std::invalid_argument for p outside (0, 1) or dof <= 0.
double student_t_quantile(double p, double dof);

/// A mean with the half-width of its confidence interval (absent for a single value).
struct MeanCI {
  double mean = 0.0;
  std::optional<double> half_width;  ///< t_{(1+level)/2, n-1} * s / sqrt(n); absent when n < 2
  double sd = 0.0;                   ///< sample standard deviation (n - 1 in the denominator); 0 when n < 2
  std::size_t n = 0;
  double level = 0.95;
  [[nodiscard]] double lo() const { return mean - half_width.value_or(0.0); }
  [[nodiscard]] double hi() const { return mean + half_width.value_or(0.0); }
};

/// Mean and Student-t CI of repetitions. Throws std::invalid_argument for an empty span, a
/// non-finite value or a level outside (0, 1).
MeanCI mean_ci(std::span<const double> values, double level = 0.95);

/// |simulated - reference| / |reference| (a fraction: 0.029 for 2.9 %). Throws
/// std::invalid_argument when reference is 0.
double relative_error(double simulated, double reference);

/// Relative error that "accounts for confidence intervals" (paper §4.3, Table 12, fast rate Psi_3:
/// 9.1 %): 0 when the intervals overlap, else the gap between the nearest interval ends divided by
/// the nearest end of the reference interval. Half-widths may be 0 (no CI).
double relative_error_ci(double sim_mean, double sim_half, double ref_mean, double ref_half);

/// The paper's validation threshold: relative error below 5 %.
inline constexpr double kValidationTolerance = 0.05;

/// value lies inside [ref_mean - ref_half, ref_mean + ref_half] (ends included).
bool within_ci(double value, double ref_mean, double ref_half);
/// The intervals [a -+ a_half] and [b -+ b_half] share at least one point.
bool ci_overlap(double a_mean, double a_half, double b_mean, double b_half);

/// The Table 11 criterion: a simulated value without a CI must fall within the experimental CI;
/// one with a CI must overlap it.
struct Agreement {
  bool agrees = false;
  bool used_overlap = false;  ///< true when the CI-overlap rule was applied
  double relative_error = 0.0;
  double relative_error_ci = 0.0;
};
Agreement agreement(double sim_mean, std::optional<double> sim_half, double ref_mean, double ref_half);

}  // namespace fl::kpi
