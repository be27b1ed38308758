// flowlayer calibration — main effects of a two-level screening design (Plackett–Burman, 2^k) and
// their significance: the effect of a contrast column is the mean response of the observations
// at level +1 minus the mean at level -1 (over every run and repetition). With repetitions the
// runs' pooled within-run variance gives each effect a standard error and a two-sided Student t
// test; without, Lenth's pseudo standard error of the contrasts does (Lenth 1989, Technometrics
// 31(4), 469-473). Forms: doc/calibration.md.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace fl::calibration {

/// One column of the design: a sign (+1 or -1) per run. `assigned` is false for a column that
/// carries no factor (it still estimates the error for Lenth's method).
struct Contrast {
  std::string name;
  std::vector<int> signs;
  bool assigned = true;
};

enum class Significance {
  PooledT,  ///< repetitions: s_p^2 = sum of squares about the run means / sum (n_r - 1)
  Lenth     ///< no repetitions: Lenth's PSE, t with m / 3 degrees of freedom
};

struct Effect {
  std::string name;
  bool assigned = true;
  double effect = 0.0;      ///< mean at +1 minus mean at -1
  std::size_t n_plus = 0;   ///< observations at +1
  std::size_t n_minus = 0;  ///< observations at -1
  double se = 0.0;          ///< PooledT: s_p sqrt(1/n+ + 1/n-); Lenth: the PSE
  double t = 0.0;           ///< effect / se
  double p = 1.0;           ///< two-sided, Student t with `dof` degrees of freedom
  double threshold = 0.0;   ///< |effect| above it is significant: t_{1-alpha/2, dof} se
  bool significant = false;
};

/// Lenth (1989): s0 = 1.5 median |c|, PSE = 1.5 median {|c| : |c| < 2.5 s0}, d = m / 3,
/// ME = t_{1-alpha/2, d} PSE, SME = t_{gamma, d} PSE with gamma = (1 + (1 - alpha)^(1/m)) / 2.
struct LenthPse {
  double s0 = 0.0, pse = 0.0, dof = 0.0, me = 0.0, sme = 0.0;
};
/// Throws std::invalid_argument for fewer than two contrasts or a value that is not finite.
LenthPse lenth_pse(std::span<const double> contrasts, double alpha = 0.05);

struct MainEffects {
  std::vector<Effect> effects;  ///< in the order of the contrasts
  Significance method = Significance::Lenth;
  double dof = 0.0;  ///< PooledT: sum (n_r - 1); Lenth: m / 3
  double sd = 0.0;   ///< PooledT: s_p; Lenth: the PSE
  double sme = 0.0;  ///< Lenth: the simultaneous margin of error; PooledT: 0
  double alpha = 0.05;
  std::size_t observations = 0;
};

/// `responses[r]` are the observations of run r (possibly none: a run that failed). PooledT when
/// some run has two observations or more, else Lenth over every contrast (assigned or not).
/// Throws std::invalid_argument when a contrast's length is not the number of runs, a sign is
/// not +-1, a value is not finite, or a contrast has no observation at one of its levels.
MainEffects main_effects(std::span<const Contrast> contrasts, std::span<const std::vector<double>> responses,
                         double alpha = 0.05);

}  // namespace fl::calibration
