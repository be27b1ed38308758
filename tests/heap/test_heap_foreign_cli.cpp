// `flowlayer kpi ledge|incline` on another code's dumps: heaps built at known angles, written as
// LIGGGHTS dumps (one file per dumped step for the incline, given out of order) and, for the
// same frames, as our run file; the dumps need the setup (--setup-file) and, for the incline's
// tilt start in seconds, the time step (--dt).
#include "analysis/io/liggghts.hpp"
#include "analysis/io/runfile.hpp"
#include "heap_frames.hpp"
#include "sim/run_meta.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Result {
  int rc = -1;
  std::string out;
};

class HeapDumpsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("flowlayer_heap_dumps_") + info->name() + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  /// `flowlayer ARGS`, stdout and stderr together.
  [[nodiscard]] Result run(const std::string& args) const {
    const fs::path o = dir_ / "out.txt";
    const std::string cmd = std::string("'") + FLOWLAYER_EXE + "' " + args + " >'" + o.string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream in(o);
    std::stringstream ss;
    ss << in.rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
  }
  [[nodiscard]] std::string file(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }
  void write_text(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }
  /// `f` as another code dumps it (one atom type).
  void dump(const std::string& name, fl::analysis::Frame f) const {
    f.material.clear();
    fl::io::write_liggghts_dump(dir_ / name, f);
  }
  fs::path dir_;
};

/// The number printed after `key` in `text` (NaN when absent).
double number_after(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  return at == std::string::npos ? std::nan("") : std::stod(text.substr(at + key.size()));
}

TEST_F(HeapDumpsCli, LedgeDumpWithItsSetupGivesTheAngleItWasBuiltAt) {
  const fl::dem::LedgeParams p;  // the paper's box: back plate y = 0, ledge at y = 183 mm
  const double d = 1.52e-3, deg = 35.0, yl = p.ledge_position();
  fl::analysis::Frame heap = fl::test::column_heap(
      1, 0.0, yl, d, [&](double y) { return p.ledge_height + 0.02 + (yl - y) * std::tan(deg * kDeg); }, 0.0, 1);
  heap.step = 100000;
  dump("heap.liggghts", heap);
  const std::string toml = fl::sim::to_toml(p);
  write_text("ledge.toml", toml);
  {
    const fl::analysis::SetupMeta meta = fl::sim::ledge_meta(p, toml);
    heap.setup = meta;
    heap.time = 1.0;
    fl::io::RunFileWriter w(dir_ / "heap.h5", meta);
    w.append(heap);
    w.close();
  }
  // Without the setup the dump has no box: refused naming --setup-file.
  Result r = run("kpi ledge " + file("heap.liggghts"));
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("field '--setup-file'"), std::string::npos) << r.out;
  r = run("kpi ledge " + file("heap.liggghts") + " --setup-file " + file("ledge.toml"));
  ASSERT_EQ(r.rc, 0) << r.out;
  const double saor = number_after(r.out, "bins: sAoR = ");
  // Columns of one diameter: each bin's top lies on the line to within d tan(deg); over the
  // 80 % window of the box that tilts the fit by at most about 3 d tan(deg) / (0.8 yl).
  EXPECT_NEAR(saor, deg, 3.0 * d * std::tan(deg * kDeg) / (0.8 * yl) / kDeg) << r.out;
  // The same frame in our run file (its stored setup) gives the same printed angle.
  const Result own = run("kpi ledge " + file("heap.h5"));
  ASSERT_EQ(own.rc, 0) << own.out;
  EXPECT_EQ(number_after(own.out, "bins: sAoR = "), saor) << own.out;
}

/// The incline's plate at the tilt start: a plateau 60 mm high over the top bin, then 30 deg.
fl::analysis::Frame plate_heap(const fl::dem::InclineParams& p) {
  return fl::test::column_heap(
      0, -p.bin_length, p.x_end(), fl::dem::kLedgeD50,
      [](double x) { return x < 0.0 ? 0.06 : std::max(0.06 - x * std::tan(30.0 * kDeg), 0.0); }, 0.0, 1);
}

/// At the end, in the receiving bin: a pile falling at 25 deg along the flow.
fl::analysis::Frame receiver_pile(const fl::dem::InclineParams& p) {
  const double x0 = p.receiver_x0(), x1 = p.receiver_x1(), top = -p.receiver_drop - 0.01;
  return fl::test::column_heap(
      0, x0, x1, fl::dem::kLedgeD50, [&](double x) { return top - (x - x0) * std::tan(25.0 * kDeg); }, 0.0, 1,
      p.receiver_floor());
}

TEST_F(HeapDumpsCli, InclineDumpsOneFilePerStepAreOneRunNeedingTheTimeStepAndSetup) {
  const fl::dem::InclineParams p;
  const double dt = 1e-4;  // [s] the time step the dumps' TIMESTEP counts
  fl::analysis::Frame heap = plate_heap(p), pile = receiver_pile(p);
  heap.step = static_cast<std::int64_t>(std::ceil(p.tilt_start() / dt - 1e-9));
  pile.step = static_cast<std::int64_t>(std::ceil(p.end_time() / dt));
  dump("dump_a.liggghts", pile);  // names against the time order
  dump("dump_b.liggghts", heap);
  const std::string toml = fl::sim::to_toml(p);
  write_text("incline.toml", toml);
  {
    const fl::analysis::SetupMeta meta = fl::sim::incline_meta(p, toml);
    heap.setup = pile.setup = meta;
    heap.time = static_cast<double>(heap.step) * dt;
    pile.time = static_cast<double>(pile.step) * dt;
    fl::io::RunFileWriter w(dir_ / "incline.h5", meta);
    w.append(heap);
    w.append(pile);
    w.close();
  }
  const std::string dumps = file("dump_a.liggghts") + " " + file("dump_b.liggghts");
  Result r = run("kpi incline " + dumps + " --setup-file " + file("incline.toml"));
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("field '--dt'"), std::string::npos) << r.out;
  r = run("kpi incline " + dumps + " --dt 1e-4");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("field '--setup-file'"), std::string::npos) << r.out;
  r = run("kpi incline " + dumps + " --dt 1e-4 --setup-file " + file("incline.toml"));
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("(2 files)"), std::string::npos) << "one run, not two: " << r.out;
  const double psi1 = number_after(r.out, "Psi_1 = "), psi3 = number_after(r.out, "Psi_3 = ");
  // Bins of 2 D50 over columns of D50: tops on the lines to within D50 tan(angle); over the
  // fitted lengths (about 100 mm of the plate's slope, 60 % of the receiving bin) a few tenths of
  // a degree at most.
  EXPECT_NEAR(psi1, 30.0, 0.5) << r.out;
  EXPECT_NEAR(psi3, 25.0, 0.5) << r.out;
  // The same frames as our run file: the same KPIs.
  const Result own = run("kpi incline " + file("incline.h5"));
  ASSERT_EQ(own.rc, 0) << own.out;
  EXPECT_EQ(number_after(own.out, "Psi_1 = "), psi1) << own.out;
  EXPECT_EQ(number_after(own.out, "Psi_3 = "), psi3) << own.out;
}

}  // namespace
