// The calibration step of campaign records: KPIs that are linear in the two factors on a 3 x 3
// full factorial give CI regions and an intersection computable by hand; an incomplete grid is
// reported, not interpolated; targets come from measured files by case, setup kind and rpm.
#include "analysis/io/error.hpp"
#include "sim/campaign/calibrate.hpp"
#include "sim/campaign/record.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Dense>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fl::sim::campaign {
namespace {

namespace fs = std::filesystem;

std::vector<Record> grid_records() {
  std::vector<Record> out;
  int k = 0;
  for (const double x : {0.0, 0.5, 1.0})
    for (const double y : {0.0, 0.5, 1.0}) {
      Record r;
      r.run_id = "run" + std::to_string(k++);
      r.case_name = "a";
      r.status = "done";
      r.factors = {{"mu_r", y}, {"mu_s", x}};
      r.kpis = {{"coi", 10.0 * x}, {"daor", 30.0 + 20.0 * y}};
      out.push_back(r);
    }
  return out;
}

// coi = 10 mu_s inside [2, 6] -> 0.2 <= mu_s <= 0.6; daor = 30 + 20 mu_r inside [36, 40] ->
// 0.3 <= mu_r <= 0.5: the intersection is the rectangle [0.2, 0.6] x [0.3, 0.5], area 0.08,
// centroid (0.4, 0.4).
TEST(Calibrate, LinearKpisGiveTheHandComputedRectangleAndItsCentroid) {
  // The band edges fall on sampling nodes, which the region extraction moves 1e-9 of the value
  // range into the band (doc/calibration.md): each edge shifts by at most 1e-9, hence 1e-8.
  constexpr double tol = 1e-8;
  const std::vector<Target> t = {{"a", "coi", 2.0, 6.0, "test"}, {"a", "daor", 36.0, 40.0, "test"}};
  const Calibration c = calibrate(grid_records(), t);
  EXPECT_EQ(c.x_factor, "mu_r");
  EXPECT_EQ(c.y_factor, "mu_s");
  ASSERT_EQ(c.regions.size(), 2u);
  EXPECT_EQ(c.regions[0].nodes, 9u);
  EXPECT_NEAR(c.regions[0].area, 0.4, tol);  // 0.4 wide in mu_s, 1 in mu_r
  EXPECT_NEAR(c.regions[1].area, 0.2, tol);
  ASSERT_FALSE(c.intersection.empty);
  EXPECT_NEAR(c.intersection.area, 0.08, tol);
  ASSERT_EQ(c.intersection.candidates.size(), 1u);
  EXPECT_NEAR(c.intersection.candidates[0].centroid.x(), 0.4, tol);  // mu_r
  EXPECT_NEAR(c.intersection.candidates[0].centroid.y(), 0.4, tol);  // mu_s
  EXPECT_NE(calibration_markdown(c).find("[mu_r, mu_s] = [0.400, 0.400]"), std::string::npos);
}

TEST(Calibrate, AnIncompleteGridIsReportedAndLeftOutOfTheIntersection) {
  auto r = grid_records();
  r.pop_back();
  const Calibration c = calibrate(r, {{"a", "coi", 2.0, 6.0, "test"}});
  EXPECT_EQ(c.regions[0].nodes, 8u);
  EXPECT_EQ(c.regions[0].nodes_expected, 9u);
  EXPECT_TRUE(c.intersection.empty);
  EXPECT_NE(calibration_markdown(c).find("grid incomplete"), std::string::npos);
  r.front().factors["third"] = 1.0;
  EXPECT_THROW((void)calibrate(r, {}), InputError);
}

/// A scattered design over [0, 1]^2 (the corners and eight points of a 2-D Halton sequence,
/// bases 2 and 3), KPIs linear in the factors: coi = 10 mu_s (+ `noise`, alternating in sign),
/// daor = 30 + 20 mu_r.
std::vector<Record> scattered_records(double noise) {
  std::vector<std::pair<double, double>> pts = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  const double halton2[] = {0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875, 0.0625};
  const double halton3[] = {1.0 / 3, 2.0 / 3, 1.0 / 9, 4.0 / 9, 7.0 / 9, 2.0 / 9, 5.0 / 9, 8.0 / 9};
  for (int k = 0; k < 8; ++k) pts.emplace_back(halton2[k], halton3[k]);
  std::vector<Record> out;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    Record r;
    r.run_id = "lhs" + std::to_string(k);
    r.case_name = "a";
    r.status = "done";
    const auto [x, y] = pts[k];
    r.factors = {{"mu_r", y}, {"mu_s", x}};
    r.kpis = {{"coi", 10.0 * x + (k % 2 == 0 ? noise : -noise)}, {"daor", 30.0 + 20.0 * y}};
    out.push_back(r);
  }
  return out;
}

TEST(Calibrate, AScatteredDesignIsFittedByAQuadraticAndGivesTheSameRectangle) {
  EXPECT_EQ(surface_fit_for(DesignKind::LatinHypercube), SurfaceFit::Quadratic);
  EXPECT_EQ(surface_fit_for(DesignKind::Explicit), SurfaceFit::Quadratic);
  EXPECT_EQ(surface_fit_for(DesignKind::FullFactorial), SurfaceFit::Grid);
  const std::vector<Target> t = {{"a", "coi", 2.0, 6.0, "test"}, {"a", "daor", 36.0, 40.0, "test"}};
  // On a grid these points are no full factorial: no surface, no region.
  EXPECT_FALSE(calibrate(scattered_records(0.0), t).regions[0].has_surface());
  const Calibration c = calibrate(scattered_records(0.0), t, SurfaceFit::Quadratic);
  ASSERT_EQ(c.regions.size(), 2u);
  for (const auto& r : c.regions) {
    EXPECT_EQ(r.surface, "quadratic");
    EXPECT_EQ(r.runs, 12u);
    ASSERT_TRUE(r.loo_rms.has_value());
    EXPECT_LT(*r.loo_rms, 1e-9);  // a linear KPI is a quadratic: every left-out point predicted exactly
  }
  // The same rectangle as the grid's [0.2, 0.6] x [0.3, 0.5]: edges linear inside the sampling
  // cells, moved 1e-9 of the value range into the band where they fall on nodes (as on the grid).
  constexpr double tol = 1e-8;
  EXPECT_NEAR(c.regions[0].area, 0.4, tol);
  EXPECT_NEAR(c.regions[1].area, 0.2, tol);
  ASSERT_FALSE(c.intersection.empty);
  EXPECT_NEAR(c.intersection.area, 0.08, tol);
  ASSERT_EQ(c.intersection.candidates.size(), 1u);
  EXPECT_NEAR(c.intersection.candidates[0].centroid.x(), 0.4, tol);
  EXPECT_NEAR(c.intersection.candidates[0].centroid.y(), 0.4, tol);
  const std::string md = calibration_markdown(c);
  EXPECT_NE(md.find("quadratic fit over 12 runs at 12 points, leave-one-out RMS"), std::string::npos) << md;
}

TEST(Calibrate, AFittedSurfacesLeaveOneOutErrorIsTheOneComputedByRefittingWithoutEachRun) {
  const auto records = scattered_records(0.1);
  const CaseSurface cs = case_surface(records, "a", "coi", "mu_r", "mu_s", SurfaceFit::Quadratic);
  ASSERT_TRUE(cs.fitted.has_value());
  // Independent: refit without each run through the plain normal equations, predict it.
  double sum = 0.0;
  for (std::size_t k = 0; k < records.size(); ++k) {
    Eigen::MatrixXd X(records.size() - 1, 6);
    Eigen::VectorXd y(records.size() - 1);
    Eigen::Index row = 0;
    for (std::size_t i = 0; i < records.size(); ++i) {
      if (i == k) continue;
      const double u = records[i].factors.at("mu_r"), v = records[i].factors.at("mu_s");
      X.row(row) << 1.0, u, v, u * u, u * v, v * v;
      y(row++) = records[i].kpis.at("coi");
    }
    const Eigen::VectorXd beta = (X.transpose() * X).ldlt().solve(X.transpose() * y);
    const double u = records[k].factors.at("mu_r"), v = records[k].factors.at("mu_s");
    Eigen::VectorXd phi(6);
    phi << 1.0, u, v, u * u, u * v, v * v;
    const double e = records[k].kpis.at("coi") - phi.dot(beta);
    sum += e * e;
  }
  const double expected = std::sqrt(sum / static_cast<double>(records.size()));
  ASSERT_TRUE(cs.loo_rms().has_value());
  EXPECT_NEAR(*cs.loo_rms(), expected, 1e-9 * expected);
  EXPECT_GT(expected, 0.1);  // the noise shows
}

TEST(Calibrate, AnAdaptiveDesignGetsTheGaussianProcessItsProposalsUse) {
  EXPECT_EQ(surface_fit_for(DesignKind::Adaptive), SurfaceFit::Gaussian);
  // Linear KPIs are the process's trend plane: the same rectangle, no leave-one-out error.
  const std::vector<Target> t = {{"a", "coi", 2.0, 6.0, "test"}, {"a", "daor", 36.0, 40.0, "test"}};
  const Calibration c = calibrate(scattered_records(0.0), t, SurfaceFit::Gaussian);
  for (const auto& r : c.regions) {
    EXPECT_EQ(r.surface, "gaussian process");
    ASSERT_TRUE(r.loo_rms.has_value());
    EXPECT_LT(*r.loo_rms, 1e-6);
  }
  ASSERT_FALSE(c.intersection.empty);
  EXPECT_NEAR(c.intersection.area, 0.08, 1e-6);
  EXPECT_NE(calibration_markdown(c).find("Gaussian process over 12 runs at 12 points"), std::string::npos);
  // A curved KPI, coi = 10 mu_s^2: inside [2, 6] for mu_s in [sqrt 0.2, sqrt 0.6], area 0.3274
  // over the unit square; the process interpolates 12 points of it (a few per cent of area at that
  // density), and its leave-one-out error shows.
  auto curved = scattered_records(0.0);
  for (auto& r : curved) r.kpis["coi"] = 10.0 * r.factors.at("mu_s") * r.factors.at("mu_s");
  const Calibration k = calibrate(curved, {t[0]}, SurfaceFit::Gaussian);
  const double exact = std::sqrt(0.6) - std::sqrt(0.2);
  EXPECT_NEAR(k.regions[0].area, exact, 0.05 * exact);
  ASSERT_TRUE(k.regions[0].loo_rms.has_value());
  EXPECT_GT(*k.regions[0].loo_rms, 1e-4);
}

TEST(Calibrate, TargetsComeFromTheMeasuredEntryOfTheCasesKindAndRpm) {
  const fs::path dir = fs::temp_directory_path() / ("flowlayer_calibrate_" + std::to_string(::getpid()));
  fs::create_directories(dir / "runs" / "run0");
  dem::DrumParams p;
  p.rpm = 10.0;
  std::ofstream(dir / "runs" / "run0" / "setup.toml") << to_toml(p);
  std::ofstream(dir / "m.toml") << "[[kpi]]\nsetup = \"drum\"\nname = \"CoI\"\ncondition = \"1 rpm\"\nrpm = 1.0\n"
                                   "mean = 12.0\nci95 = 1.0\nunit = \"px800\"\n\n"
                                   "[[kpi]]\nsetup = \"drum\"\nname = \"CoI\"\ncondition = \"10 rpm\"\nrpm = 10.0\n"
                                   "mean = 8.7\nci95 = 0.25\nunit = \"px800\"\n\n"
                                   "[[kpi]]\nsetup = \"ledge\"\nname = \"sAoR\"\ncondition = \"\"\nmean = 34.93\n"
                                   "ci95 = 0.31\nunit = \"deg\"\n";
  auto r = grid_records();
  const auto t = targets_from(dir, r, {dir / "m.toml"});
  ASSERT_EQ(t.size(), 1u) << "only CoI at 10 rpm: daor has no entry, the ledge is another setup";
  EXPECT_EQ(t[0].kpi, "coi");
  EXPECT_DOUBLE_EQ(t[0].lo, 8.45);
  EXPECT_DOUBLE_EQ(t[0].hi, 8.95);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fl::sim::campaign
