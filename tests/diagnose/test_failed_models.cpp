// The diagnosis loop when a model gives no KPIs: the incline's heap does not form at zero wall
// friction, so the runs of that sensitivity value fail. The loop runs on a stand-in for the DEM
// (fake_incline.hpp: straight lines in the frictions, no heap below a wall friction of 0.05)
// through the campaign runner, so the test is about the loop, not the physics.
#include "fake_incline.hpp"

#include "sim/campaign/task.hpp"
#include "sim/diagnose/report.hpp"
#include "sim/diagnose/study.hpp"
#include "sim/setup_io.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace fs = std::filesystem;
namespace dg = fl::sim::diagnose;

namespace {

class FailedModels : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) / ("flowlayer_failed_models_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  /// Measured Ψ1, Ψ2, Ψ3 at the fast rate: the stand-in at wall friction `mu_w`, CI 0.5°.
  dg::MeasuredSet measured_at(double mu_w, double mu_p) const {
    const auto a = fake_incline::kpis(mu_w, mu_p, 1), b = fake_incline::kpis(mu_w, mu_p, 2);  // the lines
    const fs::path f = dir_ / "measured.toml";
    std::ofstream out(f);
    out << "[source]\ntitle = \"stand-in\"\nrepetitions = 5\n";
    for (const auto& [toml_name, key] : {std::pair{"Psi1", "psi1"}, {"Psi2", "psi2"}, {"Psi3", "psi3"}})
      out << fmt::format(
          "[[kpi]]\nsetup = \"incline\"\nname = \"{}\"\ncondition = \"1.90 deg/s\"\n"
          "tilt_rate_deg_s = 1.90\nmean = {}\nci95 = 0.5\nunit = \"deg\"\n",
          toml_name, 0.5 * (a.at(key) + b.at(key)));
    out.close();
    return dg::measured_from_toml(f, fl::sim::SetupKind::Incline);
  }

  dg::StudyOptions options() const {
    dg::StudyOptions o;
    o.dir = dir_ / "runs";
    o.causes = "wall-friction,particle-friction";
    o.repetitions = 2;
    o.fit_repetitions = 2;
    o.levels = 2;
    o.runner.exe = FAKE_INCLINE_EXE;
    o.runner.workers = 1;
    o.runner.quiet = true;
    return o;
  }

  fs::path dir_;
};

fl::sim::Setup base_model(double mu_w) {
  const fl::sim::Setup reduced = fl::sim::resolve_setup(fl::sim::SetupKind::Incline, "reduced");
  return fl::sim::read_setup(fmt::format("[interactions.particle_steel]\nmu_s = {}\n", mu_w), "base", reduced);
}

}  // namespace

TEST_F(FailedModels, AValueWithoutAHeapIsLeftOutAndTheCauseIsStillFoundAndFitted) {
  const double base_mu_w = 0.4, true_mu_w = 0.7;
  const fl::sim::Setup base = base_model(base_mu_w);
  const double mu_p = dg::setup_value(base, "interactions.particle_particle.mu_s");
  const dg::Diagnosis d = dg::diagnose(base, "base.toml", measured_at(true_mu_w, mu_p), options());
  // Wall friction is sampled at 0 (fails: no heap) and 1; particle friction at 0.05 and 1.
  ASSERT_EQ(d.failed.size(), 1u);
  EXPECT_EQ(d.failed[0].cause, "wall-friction");
  EXPECT_EQ(d.failed[0].value, 0.0);
  EXPECT_EQ(d.failed[0].failed, 2u);
  EXPECT_EQ(d.failed[0].runs, 2u);
  EXPECT_FALSE(d.failed[0].extension);
  EXPECT_EQ(d.failed[0].error, fake_incline::kNoHeap);
  ASSERT_FALSE(d.ranking.empty());
  EXPECT_EQ(d.ranking.front().cause, "wall-friction");
  ASSERT_TRUE(d.extended_value.has_value());
  // Ψ3 alone is 25° per unit friction against a 0.5° CI: the fit lands within a few 0.01.
  EXPECT_NEAR(*d.extended_value, true_mu_w, 0.03);
  EXPECT_GT(d.fit_gain.gain(), 0.9);
  const std::string md = dg::report_markdown(d);
  EXPECT_NE(md.find("## Models without KPIs"), std::string::npos) << md;
  EXPECT_NE(md.find("2 of 2"), std::string::npos) << md;
  const auto j = dg::report_json(d);
  ASSERT_EQ(j.at("failed_models").size(), 1u);
  EXPECT_EQ(j.at("failed_models")[0].at("value"), 0.0);
}

TEST_F(FailedModels, ABaseModelWithoutKpisStopsTheDiagnosisNamingItsRun) {
  const fl::sim::Setup base = base_model(0.02);  // below the heap's threshold
  try {
    (void)dg::diagnose(base, "base.toml", measured_at(0.7, 0.5), options());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run base-"), std::string::npos) << what;
    EXPECT_NE(what.find("fewer than two bins"), std::string::npos) << what;
  }
}

TEST_F(FailedModels, AValueTheSetupRefusesIsListedAndNotRun) {
  // incline.reduced.toml's slice is 7.6 mm; the scale's 0.5x (3.8 mm) is narrower than twice the
  // largest sphere (2 x 3.58 mm), which the incline refuses; its 2x (15.2 mm) runs.
  dg::StudyOptions o = options();
  o.causes = "wall-friction,scale";
  const fl::sim::Setup base = base_model(0.4);
  const dg::Diagnosis d = dg::diagnose(base, "base.toml", measured_at(0.7, 0.5), o);
  ASSERT_EQ(d.failed.size(), 2u);
  EXPECT_EQ(d.failed[0].cause, "scale");
  EXPECT_NEAR(d.failed[0].value, 0.0038, 1e-12);
  EXPECT_EQ(d.failed[0].failed, 2u);
  EXPECT_NE(d.failed[0].error.find("invalid setup"), std::string::npos) << d.failed[0].error;
  EXPECT_NE(d.failed[0].error.find("periodic_width"), std::string::npos) << d.failed[0].error;
  EXPECT_FALSE(fs::exists(o.dir / "runs" / "scale-1-tilt1.9-s1"));
  EXPECT_TRUE(fs::exists(o.dir / "runs" / "scale-2-tilt1.9-s1" / "record.json"));
  EXPECT_EQ(d.failed[1].cause, "wall-friction");
  EXPECT_EQ(d.ranking.front().cause, "wall-friction");
}

TEST_F(FailedModels, DrumRunsFramesStartWhenTheBedIsInItsRegime) {
  // At 10 rpm a sixth of a revolution takes 1 s (> 0.5 s): frames from 1 s after the rotation
  // starts (plus the spin-up), as `kpi drum` reads a run; at 60 rpm the 0.5 s minimum.
  const fs::path m = dir_ / "drum.toml";
  std::ofstream(m) << "[[kpi]]\nsetup = \"drum\"\nname = \"CoI\"\ncondition = \"10 rpm\"\nrpm = 10.0\nmean = 8.7\n"
                      "ci95 = 0.25\nunit = \"px800\"\n\n[[kpi]]\nsetup = \"drum\"\nname = \"CoI\"\ncondition = "
                      "\"60 rpm\"\nrpm = 60.0\nmean = 8.77\nci95 = 0.35\nunit = \"px800\"\n";
  const fl::sim::Setup base = fl::sim::Setup::defaults(fl::sim::SetupKind::Drum);
  const double spin_up = dg::setup_value(base, "protocol.spin_up_time");
  dg::StudyOptions o = options();
  o.causes = "wall-friction";
  // The stand-in knows only the incline: every drum run fails, the base first, after the runs are prepared.
  EXPECT_THROW((void)dg::diagnose(base, "drum.toml", dg::measured_from_toml(m, fl::sim::SetupKind::Drum), o),
               std::runtime_error);
  const auto skip_of = [&](const std::string& id) { return fl::sim::campaign::read_task(o.dir / "runs" / id).skip; };
  EXPECT_DOUBLE_EQ(skip_of("base-rpm10-s1"), spin_up + 1.0);
  EXPECT_DOUBLE_EQ(skip_of("base-rpm60-s1"), spin_up + 0.5);
  EXPECT_DOUBLE_EQ(skip_of("wall-friction-1-rpm10-s2"), spin_up + 1.0);
}

TEST_F(FailedModels, NoRunReportsFromTheRecordsAloneOrNamesTheRunsWithout) {
  const fl::sim::Setup base = base_model(0.4);
  dg::StudyOptions o = options();
  o.causes = "wall-friction";
  o.no_run = true;
  try {
    (void)dg::diagnose(base, "base.toml", measured_at(0.7, 0.5), o);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("6 of 6 runs have no record"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("base-tilt1.9-s1"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(o.dir)) << "--no-run writes nothing";
  o.no_run = false;
  const dg::Diagnosis made = dg::diagnose(base, "base.toml", measured_at(0.7, 0.5), o);
  o.no_run = true;
  const dg::Diagnosis again = dg::diagnose(base, "base.toml", measured_at(0.7, 0.5), o);
  EXPECT_EQ(dg::report_markdown(again), dg::report_markdown(made));
}
