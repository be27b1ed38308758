// The calibration step of campaign records: KPIs that are linear in the two factors on a 3 x 3
// full factorial give CI regions and an intersection computable by hand; an incomplete grid is
// reported, not interpolated; targets come from measured files by case, setup kind and rpm.
#include "analysis/io/error.hpp"
#include "sim/campaign/calibrate.hpp"
#include "sim/campaign/record.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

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
