// How many runs the adaptive design needs. Synthetic KPI surfaces shaped like the paper's (angles
// rising in mu_s and mu_r, a CoI with a valley in mu_s) get seeded Gaussian noise per run. The
// paper's method on a 5 x 5 full factorial (bilinear surfaces, the intersection of the CI
// regions) gives the reference; the adaptive design starts from the corners and the centre and
// adds one run per step. Counted: the runs from which the adaptive intersection's IoU with the
// reference (and with the exact intersection of the noise-free surfaces) is >= 0.8 up to 25
// runs. Surfaces, bands and noise are chosen here, not by the code under test; the printed lines
// are the table of doc/calibration.md ("Adaptive design: the measurement").
#include "analysis/calibration/adaptive.hpp"
#include "analysis/calibration/overlap.hpp"
#include "analysis/calibration/region.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

namespace {

using namespace fl::calibration;

constexpr Bounds kBox{0.05, 0.95, 0.001, 0.95};  // x: mu_s, y: mu_r (Tables 6, 8)
constexpr double kThreshold = 0.8;
constexpr std::size_t kInitial = 5;         // corners and centre
constexpr std::size_t kFullFactorial = 25;  // 5 x 5
constexpr std::size_t kBudget = 40;         // the adaptive design's runs at most
constexpr std::size_t kCells = 100;
constexpr std::uint64_t kSeeds = 5;

/// sAoR [deg]: rises with both frictions and saturates (Fig. 8's shape).
double saor(double s, double r) { return 22.0 + 16.0 * (1.0 - std::exp(-2.5 * s)) + 9.0 * (1.0 - std::exp(-2.5 * r)); }
/// CoI at 1 rpm: a valley along mu_s ~ 0.45, rising with mu_r (Fig. 9a's shape).
double coi(double s, double r) { return 9.0 + 14.0 * (s - 0.45) * (s - 0.45) + 8.0 * r * r; }
/// A dynamic angle [deg] rising in both, nearly linear in mu_r.
double daor(double s, double r) { return 28.0 + 10.0 * (1.0 - std::exp(-2.0 * s)) + 12.0 * r; }

struct Kpi {
  double (*f)(double, double);
  double lo, hi, noise_sd;  ///< the band; one run's standard deviation
};
/// The paper's pair: Table 1's sAoR 34.93 +- 0.31 and CoI at 1 rpm 12.13 +- 1.3.
const std::vector<Kpi> kPaperPair = {{saor, 34.93 - 0.31, 34.93 + 0.31, 0.3}, {coi, 12.13 - 1.3, 12.13 + 1.3, 0.4}};
/// A pair with wider bands (the angle's is hypothetical: 38 +- 1.5 deg) that a 5 x 5 grid resolves.
const std::vector<Kpi> kWidePair = {{daor, 38.0 - 1.5, 38.0 + 1.5, 0.3}, {coi, 12.13 - 1.3, 12.13 + 1.3, 0.4}};

/// A standard normal draw, by Box-Muller on mt19937_64 (portable).
double normal(std::uint64_t seed, std::uint64_t run, std::size_t kpi) {
  std::mt19937_64 g(seed * 1000003ULL + run * 101ULL + kpi);
  const double u1 = (static_cast<double>(g() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(g() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

/// The simulations: run `run` of `seed` is the surface plus noise_scale times the KPI's noise.
struct Oracle {
  const std::vector<Kpi>* kpis = nullptr;
  std::uint64_t seed = 1;
  double noise_scale = 1.0;
  [[nodiscard]] double operator()(std::size_t k, double s, double r, std::uint64_t run) const {
    return (*kpis)[k].f(s, r) + noise_scale * (*kpis)[k].noise_sd * normal(seed, run, k);
  }
};

MultiPolygon exact(const std::vector<Kpi>& kpis) {
  std::vector<MultiPolygon> regions;
  for (const Kpi& k : kpis) regions.push_back(extract_region(k.f, kBox, k.lo, k.hi, {kCells, kCells}));
  return intersect_regions(regions).region;
}

/// The paper's method on a 5 x 5 full factorial: runs 0..24.
MultiPolygon full_factorial(const Oracle& observe) {
  std::vector<double> xs, ys;
  for (int i = 0; i < 5; ++i) {
    xs.push_back(kBox.x_min + (kBox.x_max - kBox.x_min) * i / 4.0);
    ys.push_back(kBox.y_min + (kBox.y_max - kBox.y_min) * i / 4.0);
  }
  std::vector<MultiPolygon> regions;
  for (std::size_t k = 0; k < observe.kpis->size(); ++k) {
    std::vector<Sample> s;
    std::uint64_t run = 0;
    for (const double x : xs)
      for (const double y : ys) s.push_back({x, y, observe(k, x, y, run++)});
    const Kpi& kpi = (*observe.kpis)[k];
    regions.push_back(extract_region(GridSurface(xs, ys, s), kpi.lo, kpi.hi, {kCells, kCells}));
  }
  return intersect_regions(regions).region;
}

/// IoU after n runs at index n - kInitial.
struct Trace {
  std::vector<double> reference, exact;
};

/// The adaptive design from corners and centre to kBudget runs: runs 1000 and on (other runs
/// than the full factorial's, so other noise).
Trace adaptive(const Oracle& observe, const MultiPolygon& reference, const MultiPolygon& truth) {
  const std::vector<Kpi>& kpis = *observe.kpis;
  std::vector<KpiObservations> obs;
  for (const Kpi& k : kpis) obs.push_back({{}, k.lo, k.hi});
  std::uint64_t run = 1000;
  const auto add = [&](const Point& p) {
    for (std::size_t k = 0; k < kpis.size(); ++k)
      obs[k].samples.push_back({p.x(), p.y(), observe(k, p.x(), p.y(), run)});
    ++run;
  };
  for (const Point& p : corners_and_centre(kBox)) add(p);
  Trace t;
  while (true) {
    const MultiPolygon est = estimated_intersection(fit_models(obs, kBox), kBox, kCells).region;
    t.reference.push_back(intersection_over_union(est, reference));
    t.exact.push_back(intersection_over_union(est, truth));
    if (obs[0].samples.size() >= kBudget) return t;
    for (const Point& p : propose(obs, kBox)) add(p);
  }
}

/// The run count from which the IoU stays >= threshold up to the budget; 0 when it ends below.
std::size_t runs_needed(const std::vector<double>& iou, double threshold) {
  std::size_t n = 0;
  for (std::size_t i = iou.size(); i-- > 0 && iou[i] >= threshold;) n = i + kInitial;
  return n;
}

struct Outcome {
  std::size_t to_reference = 0;       ///< runs to IoU >= 0.8 with the noise-free full factorial's intersection
  std::size_t to_exact = 0;           ///< runs to IoU >= 0.8 with the exact intersection
  double full_factorial_exact = 0.0;  ///< IoU(exact) of the full factorial's 25 (noisy) runs
  double exact_at_25 = 0.0;           ///< the adaptive design's IoU(exact) after 25 runs
};

Outcome measure(const char* pair, const Oracle& observe) {
  const MultiPolygon truth = exact(*observe.kpis);
  const MultiPolygon ref = full_factorial({observe.kpis, observe.seed, 0.0});
  const double ff = intersection_over_union(full_factorial(observe), truth);
  const Trace t = adaptive(observe, ref, truth);
  const Outcome o{runs_needed(t.reference, kThreshold), runs_needed(t.exact, kThreshold), ff,
                  t.exact[kFullFactorial - kInitial]};
  std::printf(
      "%s noise x%.2f seed %llu | runs to IoU >= %.1f: reference %2zu, exact %2zu | full factorial 25 runs: "
      "IoU(exact) %.2f (noise-free %.2f) | adaptive IoU(exact) at 10/15/20/25/30/40 runs: "
      "%.2f %.2f %.2f %.2f %.2f %.2f\n",
      pair, observe.noise_scale, static_cast<unsigned long long>(observe.seed), kThreshold, o.to_reference, o.to_exact,
      ff, intersection_over_union(ref, truth), t.exact[5], t.exact[10], t.exact[15], t.exact[20], t.exact[25],
      t.exact[35]);
  return o;
}

std::size_t median(std::vector<std::size_t> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Bands a 5 x 5 grid nearly resolves (the noise-free full factorial's IoU with the exact
// intersection is 0.81): the adaptive design comes within IoU 0.8 of the exact intersection on
// every seed within 40 runs, in at most 25 (the full factorial's count) on the median seed.
TEST(AdaptiveMeasurement, WideBandsReachIouPointEightOfTheExactIntersectionInAtMost25RunsOnTheMedian) {
  std::vector<std::size_t> runs;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Outcome o = measure("wide ", {&kWidePair, seed, 1.0});
    EXPECT_GT(o.to_exact, 0u) << "seed " << seed;
    runs.push_back(o.to_exact);
  }
  EXPECT_LE(median(runs), kFullFactorial);
}

// The paper's bands: sAoR's is 0.62 deg wide over a 23-45 deg range, narrower than a bilinear
// 5 x 5 interpolant resolves (the noise-free full factorial's IoU with the exact intersection is
// 0.22). With a third of the paper-size noise the adaptive design comes within IoU 0.8 of the
// exact intersection within 40 runs on every seed, in fewer than 25 on the median seed.
TEST(AdaptiveMeasurement, PaperBandsLowNoiseReachIouPointEightInFewerRunsThanTheFullFactorial) {
  std::vector<std::size_t> runs;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Outcome o = measure("paper", {&kPaperPair, seed, 1.0 / 3.0});
    EXPECT_GT(o.to_exact, 0u) << "seed " << seed;
    runs.push_back(o.to_exact);
  }
  EXPECT_LT(median(runs), kFullFactorial);
}

// The paper's bands at the paper-size noise: after the same 25 runs the adaptive design's
// intersection is closer to the exact one than the full factorial's, on every seed.
TEST(AdaptiveMeasurement, PaperBandsPaperNoiseAdaptiveIsCloserToTheExactIntersectionAtEqualRuns) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const Outcome o = measure("paper", {&kPaperPair, seed, 1.0});
    EXPECT_GT(o.exact_at_25, o.full_factorial_exact) << "seed " << seed;
  }
}

}  // namespace
