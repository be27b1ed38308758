// The measured side of a diagnosis from other codes' snapshots: LIGGGHTS dumps of synthetic beds
// read with the base model's drum, their observables and CIs over the files; and from a TOML.
#include "analysis/io/error.hpp"
#include "analysis/io/liggghts.hpp"
#include "analysis/io/series.hpp"
#include "sim/diagnose/study.hpp"

#include "../kpi/synthetic_bed.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>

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
  FramesOptions o;
  o.rpm = 30.0;
  o.read = read;
  // Each dump its own repetition (--repetition A --repetition B).
  const MeasuredSet m = measured_from_frames({{files[0].string()}, {files[1].string()}}, o);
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
  FramesOptions o;
  o.read = read;
  EXPECT_THROW((void)measured_from_frames({{(dir / "bed.liggghts").string()}}, o), InputError);
  fs::remove_all(dir);
}

/// Frames of a drum bed whose surface angle changes from step to step (33 + k mod 3 deg), as another
/// code dumps them: TIMESTEP 1000 k for k = 1..n.
std::vector<analysis::Frame> dumped_steps(std::size_t n) {
  std::vector<analysis::Frame> out;
  for (std::size_t k = 1; k <= n; ++k) {
    kpi::test::BedSpec s;
    s.alpha = (33.0 + static_cast<double>(k % 3)) * std::numbers::pi / 180.0;
    analysis::Frame f = kpi::test::bed_frame(s);
    f.material.clear();
    f.step = static_cast<std::int64_t>(1000 * k);
    out.push_back(std::move(f));
  }
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

FramesOptions drum_of_the_dumps() {
  FramesOptions o;
  o.rpm = 30.0;
  o.windows = 4;
  o.read.setup = analysis::SetupMeta{};
  o.read.setup->kind = "drum";
  o.read.setup->drum_radius = 0.042;
  return o;
}

TEST(MeasuredFrames, ADumpSplitOneFilePerStepInShuffledOrderIsTheSingleFileDump) {
  const fs::path dir = fs::path(testing::TempDir()) / "measured-split";
  fs::remove_all(dir);
  fs::create_directories(dir / "steps");
  std::vector<std::string> steps;
  std::string whole;
  for (const analysis::Frame& f : dumped_steps(8)) {
    const fs::path p = dir / "steps" / fmt::format("dump{}.liggghts", f.step);
    io::write_liggghts_dump(p, f);
    whole += slurp(p);
    steps.push_back(p.string());
  }
  std::ofstream(dir / "whole.liggghts") << whole;
  // Given in shuffled order: the series orders the files by time.
  std::mt19937 rng(7);
  std::shuffle(steps.begin(), steps.end(), rng);
  const FramesOptions o = drum_of_the_dumps();
  const MeasuredSet one = measured_from_frames({{(dir / "whole.liggghts").string()}}, o);
  // The command line's rule: other codes' files given together are one repetition.
  const auto reps = io::group_repetitions(steps, {}, io::Format::Auto);
  ASSERT_EQ(reps.size(), 1U);
  const MeasuredSet split = measured_from_frames(reps, o);
  const MeasuredSet in_dir = measured_from_frames({{(dir / "steps").string()}}, o);
  ASSERT_EQ(one.estimates.size(), split.estimates.size());
  ASSERT_FALSE(one.estimates.empty());
  for (const auto& [name, e] : one.estimates) {
    for (const MeasuredSet* m : {&split, &in_dir}) {
      const kpi::MeanCI& s = m->estimates.at(name);
      EXPECT_EQ(s.mean, e.mean) << name;
      EXPECT_EQ(s.n, e.n) << name;
      EXPECT_EQ(s.half_width.has_value(), e.half_width.has_value()) << name;
      if (e.half_width && s.half_width) {
        EXPECT_EQ(*s.half_width, *e.half_width) << name;
      }
    }
  }
  // Four windows of two frames, angles (34, 35), (33, 34), (35, 33), (34, 35): a CI, not a constant.
  EXPECT_EQ(one.estimates.at("daor@rpm30").n, 4U);
  EXPECT_GT(*one.estimates.at("daor@rpm30").half_width, 0.3);
  ASSERT_EQ(split.repetitions.size(), 1U);
  EXPECT_EQ(split.repetitions[0].frames_used, 8U);
  EXPECT_FALSE(split.repetitions[0].start_up_skipped);  // other codes' files: every frame
  fs::remove_all(dir);
}

TEST(MeasuredFrames, AWindowInSecondsNeedsTheDumpsTimeStep) {
  const fs::path dir = fs::path(testing::TempDir()) / "measured-dt";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<std::string> steps;
  for (const analysis::Frame& f : dumped_steps(8)) {
    steps.push_back((dir / fmt::format("dump{}.liggghts", f.step)).string());
    io::write_liggghts_dump(steps.back(), f);
  }
  FramesOptions o = drum_of_the_dumps();
  o.from = 0.02;  // [s]
  try {
    (void)measured_from_frames({steps}, o);
    ADD_FAILURE() << "frames in step numbers with --from";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--dt") << e.what();
  }
  // With dt = 5e-6 s the steps 1000 k are at 5 k ms: from 20 ms on, steps 4000..8000 (5 frames).
  o.read.timestep = 5e-6;
  o.windows = 1;
  o.rpm = 30.0;
  const MeasuredSet m = measured_from_frames({steps}, o);
  ASSERT_EQ(m.repetitions.size(), 1U);
  EXPECT_EQ(m.repetitions[0].frames_used, 5U);
  EXPECT_EQ(m.repetitions[0].frames_seen, 8U);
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
