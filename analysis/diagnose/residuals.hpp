// flowlayer diagnose — what the simulation gets wrong: per observable, the measured mean ± 95 % CI
// against the simulated mean ± 95 % CI, the residual (measured − simulated) and its size in units
// of the combined CI, sqrt(ci_measured² + ci_simulated²); a residual larger than the combined CI
// is flagged. Definitions: doc/diagnose.md.
#pragma once

#include "analysis/kpi/stats.hpp"

#include <map>
#include <string>
#include <vector>

namespace fl::diagnose {

/// Observable name -> mean ± 95 % CI.
using Estimates = std::map<std::string, kpi::MeanCI>;

struct Residual {
  std::string name;
  kpi::MeanCI measured, simulated;
  double residual = 0.0;     ///< measured − simulated
  double combined_ci = 0.0;  ///< sqrt(half_m² + half_s²)
  double z = 0.0;            ///< residual / combined_ci
  [[nodiscard]] bool flagged() const { return std::abs(z) > 1.0; }
};

/// The combined CI of two estimates (absent half-widths count as 0).
[[nodiscard]] double combined_ci(const kpi::MeanCI& a, const kpi::MeanCI& b);

/// One residual per observable present in both, in the order of `order` (names missing from
/// either side are skipped). An observable whose combined CI is 0 has no scale: it is skipped
/// and its name appended to `unscaled` when given.
[[nodiscard]] std::vector<Residual> residuals(const Estimates& measured, const Estimates& simulated,
                                              const std::vector<std::string>& order,
                                              std::vector<std::string>* unscaled = nullptr);

/// Sum of z² over the residuals whose names are in `names` (all when `names` is empty).
[[nodiscard]] double chi2(const std::vector<Residual>& r, const std::vector<std::string>& names = {});

/// Mean ± 95 % CI per observable over repetitions (one Observables map per repetition): an
/// observable defined in fewer than `min_n` repetitions is left out.
[[nodiscard]] Estimates estimates(const std::vector<std::map<std::string, double>>& repetitions, std::size_t min_n = 2);

/// The pooled run-to-run standard deviation of each observable over several models whose runs
/// scatter alike (the base model and its variants): s_p² = Σ (n_i − 1) s_i² / Σ (n_i − 1), with
/// Σ (n_i − 1) degrees of freedom.
struct Pooled {
  double sd = 0.0;
  double dof = 0.0;
};
using PooledSd = std::map<std::string, Pooled>;
[[nodiscard]] PooledSd pooled_sd(const std::vector<const Estimates*>& models);

/// `e` with each CI half-width from the pooled sd: t(0.975, dof_p) s_p / sqrt(n). A CI from a
/// few runs of one model is itself uncertain (three runs: t = 4.30, and s scatters widely); the
/// pooled one is steadier. Observables without a pooled sd keep their own CI.
[[nodiscard]] Estimates with_pooled_ci(const Estimates& e, const PooledSd& pooled);

}  // namespace fl::diagnose
