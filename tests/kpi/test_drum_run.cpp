// The drum KPIs of one run file (analysis/kpi/drum_run.hpp) on run files written here from
// synthetic beds with a known free surface: a flat surface whose height jitters by whole pixels
// from frame to frame (expected CoI: the population std of the jitter, in 800-px units, for the
// whole file and for each time window), a tilted surface (expected dAoR: the imposed angle, within
// the pixel quantisation), the setup's rpm, and the errors of empty windows and bad options.
#include "analysis/kpi/drum_run.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/runfile.hpp"
#include "synthetic_bed.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

namespace fl::kpi {
namespace {

namespace fs = std::filesystem;
using test::pop_std;

constexpr double kD = 0.084;                             // drum diameter [m]
constexpr double kPx = kD / 800.0;                       // one pixel of the default image [m]
constexpr double kDeg = std::numbers::pi / 180.0;        // [rad]
const double kAngleTol = std::atan(1.0 / 160.0) / kDeg;  // half a pixel at each end of D/5 (800 px)

class DrumRun : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          (std::string("flowlayer_drum_run_") + info->name() + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  /// A drum run file, frame k at t = 0.5 k s: a bed at angle `alpha_deg` whose surface lies
  /// (0.75 + jitter[k]) px above the axis (the first filled pixel centre 0.25 px below it).
  std::string run_file(const std::string& name, const std::vector<double>& jitter, double alpha_deg = 0.0,
                       const std::string& setup_text = "[protocol]\nrpm = 60.0\n", const std::string& kind = "drum") {
    const auto p = dir / name;
    analysis::SetupMeta m;
    m.kind = kind;
    m.drum_radius = 0.5 * kD;
    m.setup_text = setup_text;
    io::RunFileWriter w(p, m);
    for (std::size_t k = 0; k < jitter.size(); ++k) {
      test::BedSpec s;
      s.alpha = alpha_deg * kDeg;
      s.offset = (0.75 + jitter[k]) * kPx;
      auto f = test::bed_frame(s, 0.5 * static_cast<double>(k));
      f.setup = m;
      f.step = static_cast<std::int64_t>(k);
      w.append(f);
    }
    w.close();
    return p.string();
  }
};

const std::vector<double> kJitter = {0, 2, -2, 4, -4, 2};

TEST_F(DrumRun, WholeFileCoIIsTheJitterStdAndRpmComesFromTheSetup) {
  const auto f = run_file("a.h5", kJitter);
  const auto r = drum_run_kpis(f, {});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].run, f);
  ASSERT_TRUE(r[0].rpm);
  EXPECT_DOUBLE_EQ(*r[0].rpm, 60.0);
  EXPECT_NEAR(r[0].kpi.coi, pop_std(kJitter), 1e-6);
  EXPECT_NEAR(r[0].kpi.daor_deg, 0.0, kAngleTol);
  EXPECT_EQ(r[0].kpi.frames_seen, 6u);
  EXPECT_EQ(r[0].kpi.frames_used, 6u);
  EXPECT_DOUBLE_EQ(r[0].kpi.frame_times.front(), 0.0);
  EXPECT_DOUBLE_EQ(r[0].kpi.frame_times.back(), 2.5);
}

TEST_F(DrumRun, EachWindowIsOneRepetitionOfItsOwnFrames) {
  const auto f = run_file("a.h5", kJitter);
  DrumRunKpiOptions o;
  o.from = 0.0;
  o.to = 3.0;
  o.windows = 2;  // [0, 1.5): t = 0, 0.5, 1; [1.5, 3]: t = 1.5, 2, 2.5
  const auto r = drum_run_kpis(f, o);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].run, f + " [1/2]");
  EXPECT_EQ(r[1].run, f + " [2/2]");
  EXPECT_NEAR(r[0].kpi.coi, pop_std({0, 2, -2}), 1e-6);
  EXPECT_NEAR(r[1].kpi.coi, pop_std({4, -4, 2}), 1e-6);
  EXPECT_EQ(r[0].kpi.frames_used, 3u);
  EXPECT_DOUBLE_EQ(r[1].kpi.frame_times.front(), 1.5);
  // One range without windows: the frames at t = 1, 1.5, 2.
  o.from = 1.0;
  o.to = 2.0;
  o.windows = 1;
  const auto one = drum_run_kpis(f, o);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].run, f);
  EXPECT_NEAR(one[0].kpi.coi, pop_std({-2, 4, -4}), 1e-6);
}

TEST_F(DrumRun, TiltedSurfaceGivesItsAngleAndProfileRowsFollowIt) {
  const double alpha = 25.0;
  const auto f = run_file("t.h5", {0.0, 0.0}, alpha, "rpm = 12.5\n");
  const auto r = drum_run_kpis(f, {});
  ASSERT_EQ(r.size(), 1u);
  ASSERT_TRUE(r[0].rpm);
  EXPECT_DOUBLE_EQ(*r[0].rpm, 12.5);
  const auto& k = r[0].kpi;
  EXPECT_NEAR(k.daor_deg, alpha, kAngleTol);
  EXPECT_NEAR(k.line_angle_deg, alpha, kAngleTol);
  // Profile rows: one per column with a surface, "0,x,z,sigma,n,cubic,piecewise", the heights
  // within a pixel and a half of the imposed line z = 0.75 px - tan(alpha) x.
  const std::string rows = drum_profile_rows(0, k);
  std::istringstream in(rows);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line); ++n) {
    std::vector<std::string> c;
    std::stringstream ls(line);
    for (std::string v; std::getline(ls, v, ',');) c.push_back(v);
    ASSERT_EQ(c.size(), 7u) << line;
    EXPECT_EQ(c[0], "0");
    const double x = std::stod(c[1]), line_z = 0.75 * kPx - std::tan(alpha * kDeg) * x;
    EXPECT_NEAR(std::stod(c[2]), line_z, 1.5 * kPx) << line;
    EXPECT_EQ(c[4], "2");
    EXPECT_NEAR(std::stod(c[5]), line_z, 1.5 * kPx) << line;
    EXPECT_NEAR(std::stod(c[6]), line_z, 1.5 * kPx) << line;
  }
  EXPECT_EQ(n, k.x.size());
  EXPECT_GT(n, 600u);  // most of the 720 columns inside the crop circle (0.9 D)
  EXPECT_EQ(std::string(kDrumProfileHeader).substr(0, 12), "run,x_m,z_m,");
}

TEST_F(DrumRun, FilesWithoutDrumMetadataTakeTheReadersSetup) {
  const auto f = run_file("g.h5", kJitter, 0.0, "", "generic");
  EXPECT_THROW(drum_run_kpis(f, {}), InputError);
  DrumRunKpiOptions o;
  analysis::SetupMeta m;
  m.kind = "drum";
  m.drum_radius = 0.5 * kD;
  o.read.setup = m;
  const auto r = drum_run_kpis(f, o);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_FALSE(r[0].rpm);
  EXPECT_NEAR(r[0].kpi.coi, pop_std(kJitter), 1e-6);
}

TEST_F(DrumRun, EmptyWindowsAndBadOptionsAreErrors) {
  const auto f = run_file("a.h5", kJitter);
  DrumRunKpiOptions o;
  o.from = 5.0;
  o.to = 6.0;
  EXPECT_THROW(drum_run_kpis(f, o), InputError);
  o.from = 0.0;
  o.to = 2.5;
  o.windows = 20;  // windows of 0.125 s: most hold no frame
  EXPECT_THROW(drum_run_kpis(f, o), InputError);
  o.windows = 0;
  EXPECT_THROW(drum_run_kpis(f, o), std::invalid_argument);
  o.windows = 2;
  o.to.reset();
  EXPECT_THROW(drum_run_kpis(f, o), std::invalid_argument);
  o.windows = 1;
  o.kpi.crop = 1.5;
  EXPECT_THROW(drum_run_kpis(f, o), std::invalid_argument);
}

TEST(DrumRpm, FromTheProtocolTableOrTheTopLevel) {
  EXPECT_DOUBLE_EQ(*rpm_from_setup("[protocol]\nrpm = 30.0\n", "f"), 30.0);
  EXPECT_DOUBLE_EQ(*rpm_from_setup("rpm = 7.5\n", "f"), 7.5);
  EXPECT_FALSE(rpm_from_setup("", "f"));
  EXPECT_FALSE(rpm_from_setup("[protocol]\nsettle = 1.0\n", "f"));
  EXPECT_THROW(rpm_from_setup("[protocol]\nrpm = \"fast\"\n", "f"), InputError);
  EXPECT_THROW(rpm_from_setup("rpm = [\n", "f"), InputError);
}

}  // namespace
}  // namespace fl::kpi
