// Adaptive designs in campaign files: the schema (initial corners and centre by hand), the errors
// naming the file, line, field and value (a budget below the initial design, lo > hi, a KPI no
// case gives or without a measured CI, a missing measured file), and one step on hand-built
// records: a linear CoI whose band is a strip in mu_s gets its next points in that strip, the
// same points on every call, a stop at the budget and a stop when the estimate has settled.
#include "analysis/io/error.hpp"
#include "sim/campaign/adaptive_step.hpp"
#include "sim/campaign/campaign_file.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fl::sim::campaign {
namespace {

std::string adaptive_text() {
  return R"(
[campaign]
name = "adapt"

[design]
kind = "adaptive"
budget = 9
batch = 2
measured = "measured/table1_ledge_drum.toml"
kpis = ["coi"]

[[design.factor]]
name = "mu_s"
path = "interactions.particle_particle.mu_s"
lo = 0.1
hi = 0.9

[[design.factor]]
name = "mu_r"
path = "interactions.particle_particle.mu_r"
lo = 0.05
hi = 0.5

[[case]]
name = "drum60"
setup = "drum"
protocol = "quick"
kpis = ["coi", "daor"]

[case.overrides]
rpm = 60.0
)";
}

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

InputError error_of(const std::string& text) {
  try {
    (void)read_campaign(text, "adapt.toml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", 0, "", "");
}

TEST(AdaptiveCampaign, ReadsTheSettingsAndStartsAtTheCornersAndTheCentre) {
  const Campaign c = read_campaign(adaptive_text(), "adapt.toml");
  EXPECT_EQ(c.design.kind, DesignKind::Adaptive);
  EXPECT_EQ(to_string(c.design.kind), "adaptive");
  EXPECT_EQ(c.design.adaptive.budget, 9u);
  EXPECT_EQ(c.design.adaptive.batch, 2u);
  EXPECT_EQ(c.design.adaptive.kpis, std::vector<std::string>{"coi"});
  const std::vector<DesignPoint> expected = {{{"mu_s", 0.1}, {"mu_r", 0.05}},
                                             {{"mu_s", 0.1}, {"mu_r", 0.5}},
                                             {{"mu_s", 0.9}, {"mu_r", 0.05}},
                                             {{"mu_s", 0.9}, {"mu_r", 0.5}},
                                             {{"mu_s", 0.5}, {"mu_r", 0.275}}};
  EXPECT_EQ(c.points, expected);
  EXPECT_EQ(expand(c).size(), 5u);
  // The shipped adaptive campaign: its initial design on its one case.
  const Campaign shipped = read_campaign_file(campaigns_directory() / "adaptive_smoke.toml");
  EXPECT_EQ(shipped.design.adaptive.budget, 8u);
  EXPECT_EQ(expand(shipped).size(), 5u);
}

TEST(AdaptiveCampaign, ErrorsNameTheFileLineFieldAndValue) {
  InputError e = error_of(with(adaptive_text(), "budget = 9", "budget = 3"));
  EXPECT_EQ(e.file(), "adapt.toml");
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.field(), "design.budget");
  EXPECT_EQ(e.value(), "3");
  e = error_of(with(adaptive_text(), "lo = 0.1\nhi = 0.9", "lo = 0.9\nhi = 0.1"));
  EXPECT_EQ(e.line(), 12);  // the factor's table
  EXPECT_EQ(e.field(), "mu_s");
  EXPECT_EQ(e.value(), "lo = 0.9, hi = 0.1");
  e = error_of(with(adaptive_text(), "kpis = [\"coi\"]", "kpis = [\"coi\", \"saor\"]"));
  EXPECT_EQ(e.line(), 10);
  EXPECT_EQ(e.field(), "design.kpis");
  EXPECT_EQ(e.value(), "saor");  // a ledge KPI: no case gives it
  e = error_of(with(adaptive_text(), "kpis = [\"coi\"]", "kpis = [\"psimax\"]"));
  EXPECT_EQ(e.field(), "design.kpis");
  EXPECT_EQ(e.value(), "psimax");  // no measured CI
  e = error_of(with(adaptive_text(), "table1_ledge_drum", "no_such_table"));
  EXPECT_EQ(e.line(), 9);
  EXPECT_EQ(e.field(), "design.measured");
  EXPECT_EQ(e.value(), "measured/no_such_table.toml");
  e = error_of(with(adaptive_text(), "batch = 2", "batch = 0"));
  EXPECT_EQ(e.field(), "design.batch");
  e = error_of(with(adaptive_text(), "kind = \"adaptive\"", "kind = \"latin_hypercube\"\nsamples = 4\nseed = 1"));
  EXPECT_EQ(e.field(), "design.batch");  // an adaptive key in another design (the first by name)
}

/// Done records of `points` with CoI = f(mu_s) (noise-free).
std::vector<Record> records_of(const std::vector<DesignPoint>& points, double (*f)(double)) {
  std::vector<Record> out;
  for (std::size_t k = 0; k < points.size(); ++k) {
    Record r;
    r.run_id = "r" + std::to_string(k);
    r.case_name = "drum60";
    r.status = "done";
    r.factors = points[k];
    r.kpis = {{"coi", f(points[k].at("mu_s"))}};
    out.push_back(r);
  }
  return out;
}

double linear(double mu_s) { return 5.0 + 10.0 * mu_s; }
double square(double mu_s) { return 4.0 + 12.0 * mu_s * mu_s; }
std::vector<Record> linear_records(const std::vector<DesignPoint>& points) { return records_of(points, linear); }

// CoI in [8.42, 9.12]: linear, mu_s in [0.342, 0.412]; square, mu_s in [0.607, 0.653].
const std::vector<Target> kTargets = {{"drum60", "coi", 8.42, 9.12, "test"}};

// From the corners and the centre (mu_s 0.1, 0.5, 0.9) the strip [0.607, 0.653] is bracketed by
// the centre and the far corners: the next points lie between mu_s 0.5 and 0.9 (the interpolant
// of 5 points cannot place the strip closer), the same points on every call.
TEST(AdaptiveCampaign, StepProposesPointsTowardTheBandsStripDeterministically) {
  const Campaign c = read_campaign(adaptive_text(), "adapt.toml");
  const AdaptiveStep a = adaptive_step(c, c.points, records_of(c.points, square), kTargets);
  const AdaptiveStep b = adaptive_step(c, c.points, records_of(c.points, square), kTargets);
  ASSERT_TRUE(a.stop.empty()) << a.stop;
  ASSERT_EQ(a.next.size(), 2u);
  EXPECT_EQ(a.next, b.next);
  for (const DesignPoint& p : a.next) {
    EXPECT_GT(p.at("mu_s"), 0.5);
    EXPECT_LT(p.at("mu_s"), 0.9);
  }
}

TEST(AdaptiveCampaign, StopsAtTheBudgetAndWhenTheEstimateHasSettled) {
  Campaign c = read_campaign(with(adaptive_text(), "budget = 9", "budget = 13"), "adapt.toml");
  std::vector<DesignPoint> points = c.points;
  // Steps of 5, 7, 9 points: the strip's estimate from noise-free linear data does not move.
  for (const double mu_s : {0.34, 0.42, 0.36, 0.40}) points.push_back({{"mu_s", mu_s}, {"mu_r", 0.2 + mu_s / 4}});
  c.points = points;  // as campaign run holds them: every point so far
  const AdaptiveStep s = adaptive_step(c, points, linear_records(points), kTargets);
  ASSERT_EQ(s.iou.size(), 2u);
  EXPECT_GT(s.iou[0], 0.95);
  EXPECT_EQ(s.stop, "stable");
  EXPECT_TRUE(s.next.empty());
  c = read_campaign(with(adaptive_text(), "budget = 9", "budget = 5"), "adapt.toml");
  EXPECT_EQ(adaptive_step(c, c.points, linear_records(c.points), kTargets).stop, "budget");
}

// A band no record comes near: the estimate is empty on every step, which is not a settled
// calibration: the design goes on proposing.
TEST(AdaptiveCampaign, AnEmptyEstimateIsNotStable) {
  Campaign c = read_campaign(with(adaptive_text(), "budget = 9", "budget = 13"), "adapt.toml");
  for (const double mu_s : {0.3, 0.7, 0.2, 0.8}) c.points.push_back({{"mu_s", mu_s}, {"mu_r", 0.3}});
  const std::vector<Target> far = {{"drum60", "coi", 100.0, 101.0, "test"}};
  const AdaptiveStep s = adaptive_step(c, c.points, linear_records(c.points), far);
  EXPECT_TRUE(s.intersection.empty);
  EXPECT_TRUE(s.stop.empty()) << s.stop;
  EXPECT_EQ(s.next.size(), 2u);
}

}  // namespace
}  // namespace fl::sim::campaign
