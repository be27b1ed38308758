// The measured side of a diagnosis from other codes' snapshots: LIGGGHTS dumps of synthetic beds
// read with the base model's drum, their observables and CIs over the files; and from a TOML.
#include "analysis/io/error.hpp"
#include "analysis/io/liggghts.hpp"
#include "sim/diagnose/study.hpp"

#include "../kpi/synthetic_bed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

namespace fl::sim::diagnose {
namespace {

namespace fs = std::filesystem;

TEST(MeasuredFrames, DumpsOfAnotherCodeAreReadWithTheBaseModelsDrum) {
  const fs::path dir = fs::path(testing::TempDir()) / "measured-dumps";
  fs::create_directories(dir);
  std::vector<fs::path> files;
  for (const double deg : {33.0, 35.0}) {
    kpi::test::BedSpec s;
    s.alpha = deg * std::numbers::pi / 180.0;
    analysis::Frame f = kpi::test::bed_frame(s);
    f.material.clear();
    files.push_back(dir / ("bed" + std::to_string(static_cast<int>(deg)) + ".liggghts"));
    io::write_liggghts_dump(files.back(), f);
  }
  io::ReadOptions read;
  read.setup = analysis::SetupMeta{};
  read.setup->kind = "drum";
  read.setup->drum_radius = 0.042;  // the drum the dumps were made in
  const MeasuredSet m = measured_from_frames(files, 30.0, 4, read);
  ASSERT_EQ(m.conditions.size(), 1U);
  EXPECT_EQ(m.conditions[0].name, "rpm30");
  EXPECT_EQ(m.conditions[0].overlay, "protocol.rpm = 30\n");
  const kpi::MeanCI& daor = m.estimates.at("daor@rpm30");
  EXPECT_NEAR(daor.mean, 34.0, 0.4);  // the two beds' angles, to the instrument's pixel
  EXPECT_EQ(daor.n, 2U);
  // t(0.975, 1) = 12.706 (tables); sd of {33, 35} = sqrt(2)
  EXPECT_NEAR(*daor.half_width, 12.706 * std::sqrt(2.0) / std::sqrt(2.0), 0.4 * 12.706);
  EXPECT_DOUBLE_EQ(m.estimates.at("shell_ratio@rpm30").mean, 0.0);  // beds at rest in a turning drum
  fs::remove_all(dir);
}

TEST(MeasuredFrames, WithoutADrumSpeedTheFramesAreRefused) {
  const fs::path dir = fs::path(testing::TempDir()) / "measured-no-rpm";
  fs::create_directories(dir);
  analysis::Frame f = kpi::test::bed_frame(kpi::test::BedSpec{});
  f.material.clear();
  io::write_liggghts_dump(dir / "bed.liggghts", f);
  io::ReadOptions read;
  read.setup = f.setup;  // a drum, but no speed anywhere
  EXPECT_THROW((void)measured_from_frames({dir / "bed.liggghts"}, std::nullopt, 4, read), InputError);
  fs::remove_all(dir);
}

TEST(MeasuredToml, TheDrumsEntriesOfTableOneAreOneConditionPerSpeed) {
  const MeasuredSet m = measured_from_toml(FLOWLAYER_MEASURED "/table1_ledge_drum.toml", SetupKind::Drum);
  ASSERT_EQ(m.conditions.size(), 3U);  // 1, 10, 60 rpm
  // Table 1 of the paper: CoI 8.70 +- 0.25 at 10 rpm.
  EXPECT_DOUBLE_EQ(m.estimates.at("coi@rpm10").mean, 8.70);
  EXPECT_DOUBLE_EQ(*m.estimates.at("coi@rpm10").half_width, 0.25);
  const MeasuredSet ledge = measured_from_toml(FLOWLAYER_MEASURED "/table1_ledge_drum.toml", SetupKind::Ledge);
  EXPECT_DOUBLE_EQ(ledge.estimates.at("saor@ledge").mean, 34.93);
}

}  // namespace
}  // namespace fl::sim::diagnose
