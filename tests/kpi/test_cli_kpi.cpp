// The `flowlayer kpi drum` and `flowlayer plot` verbs, run as the built executable on a run file
// written here with known surface jitter (expected CoI: the jitter's population std in 800-px
// units) and on malformed input (exit 2, message naming file and line).
#include "analysis/io/liggghts.hpp"
#include "analysis/io/runfile.hpp"
#include "analysis/kpi/plot.hpp"
#include "synthetic_bed.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fl::kpi {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class KpiCli : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          (std::string("flowlayer_kpi_cli_") + info->name() + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  struct Result {
    int rc = -1;
    std::string out, err;
  };
  Result run(const std::string& args) const {
    const auto o = dir / "stdout.txt", e = dir / "stderr.txt";
    const std::string cmd =
        std::string("'") + FLOWLAYER_EXE + "' " + args + " >'" + o.string() + "' 2>'" + e.string() + "'";
    const int status = std::system(cmd.c_str());
    return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), slurp(e)};
  }
  /// A drum run file (setup rpm = 60) whose frames' surfaces jitter by `jitter` (800-px units).
  fs::path run_file(const std::string& name, const std::vector<double>& jitter,
                    const std::string& setup_text = "[protocol]\nrpm = 60.0\n") const {
    const auto p = dir / name;
    analysis::SetupMeta m;
    m.kind = "drum";
    m.drum_radius = 0.042;
    m.setup_text = setup_text;
    io::RunFileWriter w(p, m);
    for (std::size_t k = 0; k < jitter.size(); ++k) {
      test::BedSpec s;
      s.offset = 0.75 * 0.084 / 800.0 + jitter[k] * 0.084 / 800.0;
      auto f = test::bed_frame(s, 0.5 * static_cast<double>(k));
      f.setup = m;
      f.step = static_cast<std::int64_t>(k);
      w.append(f);
    }
    w.close();
    return p;
  }
  /// The frames of run_file as another code writes them: one dump per frame, FOLDER/STEP.dump
  /// with TIMESTEP 500 k (t = 0.5 k s with --dt 1e-3), no setup; the paths in frame order.
  std::vector<std::string> dumps(const std::string& folder, const std::vector<double>& jitter) const {
    std::vector<std::string> out;
    fs::create_directories(dir / folder);
    for (std::size_t k = 0; k < jitter.size(); ++k) {
      test::BedSpec s;
      s.offset = 0.75 * 0.084 / 800.0 + jitter[k] * 0.084 / 800.0;
      auto f = test::bed_frame(s, 0.0);
      f.step = static_cast<std::int64_t>(500 * k);
      const auto p = dir / folder / (std::to_string(500 * k) + ".dump");
      io::DumpWriteOptions w;
      w.type_offset = 1;  // LIGGGHTS types start at 1
      io::write_liggghts_dump(p, f, w);
      out.push_back("'" + p.string() + "'");
    }
    return out;
  }
  /// The data row of a `kpi drum --out` CSV with one repetition.
  static std::vector<std::string> only_row(const std::string& csv) {
    std::vector<std::string> lines;
    std::stringstream in(csv);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    EXPECT_EQ(lines.size(), 2u) << csv;
    std::vector<std::string> f;
    if (lines.size() < 2) return f;
    std::stringstream ls(lines[1]);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    return f;
  }
};

TEST_F(KpiCli, DrumCoIComparedWithTable1) {
  const std::vector<double> j = {0, 2, -2, 4, -4, 2};
  const auto rf = run_file("a.h5", j);
  const auto res = dir / "res.csv", prof = dir / "profile.csv";
  const auto r = run("kpi drum '" + rf.string() + "' --compare '" + FLOWLAYER_MEASURED +
                     "/table1_ledge_drum.toml' --profile-out '" + prof.string() + "' --out '" + res.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("CoI @ 60 rpm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8.77 ± 0.35"), std::string::npos) << r.out;  // the measured value, from the file
  // The per-file CSV: coi column equals the population std of the jitter.
  const std::string csv = slurp(res);
  const auto line2 = csv.substr(csv.find('\n') + 1);
  std::vector<std::string> f;
  std::stringstream ls(line2.substr(0, line2.find('\n')));
  for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
  ASSERT_GE(f.size(), 10u) << csv;
  EXPECT_NEAR(std::stod(f[8]), test::pop_std(j), 1e-6) << csv;
  EXPECT_EQ(f[1], "60");
  EXPECT_EQ(slurp(prof).substr(0, 12), "run,x_m,z_m,");
  EXPECT_FALSE(fs::exists(prof.string() + ".partial"));
  if (find_gnuplot()) {
    const auto png = dir / "surface.png";
    const auto p = run("plot surface '" + prof.string() + "' --out '" + png.string() + "'");
    EXPECT_EQ(p.rc, 0) << p.err;
    EXPECT_GT(fs::file_size(png), 1000u);
  }
}

TEST_F(KpiCli, RepetitionsGiveMeanAndStudentTInterval) {
  const auto a = run_file("a.h5", {0, 2, -2});
  const auto b = run_file("b.h5", {0, 4, -4});
  const auto r = run("kpi drum '" + a.string() + "' '" + b.string() + "' --frames 3");
  ASSERT_EQ(r.rc, 0) << r.err;
  // CoI a = std{0,2,-2} = 1.633, b = 3.266: mean 2.449, half-width t_{0.975,1} |a-b| / 2 = 10.37.
  EXPECT_NE(r.out.find("over 2 repetitions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CoI 2.449 ± 10"), std::string::npos) << r.out;
}

TEST_F(KpiCli, TimeWindowsOfOneRunAreRepetitions) {
  // Frames at t = 0, 0.5, ..., 2.5 s; windows [0, 1.25) and [1.25, 2.5] hold the jitters
  // {0, 2, -2} and {0, 4, -4}: the same two repetitions as in the test above.
  const auto a = run_file("a.h5", {0, 2, -2, 0, 4, -4});
  auto r = run("kpi drum '" + a.string() + "' --from 0 --to 2.5 --windows 2");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("[1/2]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("over 2 repetitions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CoI 2.449 ± 10"), std::string::npos) << r.out;
  r = run("kpi drum '" + a.string() + "' --windows 2");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--windows"), std::string::npos) << r.err;
  r = run("kpi drum '" + a.string() + "' --from 0 --to 2.5 --windows 20");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("holds none of the 6 frames"), std::string::npos) << r.err;
}

TEST_F(KpiCli, AnotherCodesRunDumpedOneFilePerStepIsOneRepetition) {
  // 4 dumps given out of time order: one run of 4 frames, its CoI the population std of the
  // jitter (not 4 repetitions with a CI); the folder of the dumps gives the same.
  const std::vector<double> j = {0, 2, -2, 4};
  const auto d = dumps("run", j);
  const auto res = dir / "res.csv";
  const std::string opts = " --drum-radius 0.042 --dt 1e-3 --out '" + res.string() + "'";
  auto r = run("kpi drum " + d[2] + " " + d[0] + " " + d[3] + " " + d[1] + opts);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.find("repetitions"), std::string::npos) << r.out;
  auto f = only_row(slurp(res));
  ASSERT_GE(f.size(), 11u);
  EXPECT_EQ(f[2], "4");  // frames_used
  EXPECT_NEAR(std::stod(f[4]), 0.0, 1e-12);
  EXPECT_NEAR(std::stod(f[5]), 1.5, 1e-12);
  EXPECT_NEAR(std::stod(f[8]), test::pop_std(j), 1e-6);
  r = run("kpi drum '" + (dir / "run").string() + "'" + opts);
  ASSERT_EQ(r.rc, 0) << r.err;
  f = only_row(slurp(res));
  ASSERT_GE(f.size(), 11u);
  EXPECT_NEAR(std::stod(f[8]), test::pop_std(j), 1e-6);
  // without the drum's geometry, and a window without --dt: refused, the flag named
  r = run("kpi drum " + d[0] + " --dt 1e-3");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("field '--drum-radius'"), std::string::npos) << r.err;
  r = run("kpi drum " + d[0] + " " + d[1] + " --drum-radius 0.042 --from 500");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("field '--dt'"), std::string::npos) << r.err;
  r = run("kpi drum " + d[0] + " " + d[1] + " --drum-radius 0.042");  // no window: the times are steps
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("t [steps]"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("t [s]"), std::string::npos) << r.out;
}

TEST_F(KpiCli, EachRepetitionOptionIsOneSeries) {
  // the jitters of RepetitionsGiveMeanAndStudentTInterval: CoI 1.633 and 3.266, mean 2.449 ± 10.37
  const auto a = dumps("a", {0, 2, -2});
  dumps("b", {0, 4, -4});
  const auto r = run("kpi drum --repetition " + a[1] + " " + a[0] + " " + a[2] + " --repetition '" +
                     (dir / "b").string() + "' --drum-radius 0.042 --dt 1e-3");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("over 2 repetitions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("CoI 2.449 ± 10"), std::string::npos) << r.out;
}

TEST_F(KpiCli, TheStartUpOfTheStoredProtocolIsLeftOut) {
  // Rotation from 0.25 + 0.25 s at 60 rpm: in its regime from 0.5 + max(0.5 s, 1/6 s) = 1.0 s.
  // Frames at 0, 0.5, ..., 2.5 s: the last four (jitter 0, 2, -2, 0) are used.
  const std::string setup = "[protocol]\nfill_time = 0.25\nsettle_time = 0.25\nrpm = 60.0\n";
  const auto a = run_file("a.h5", {20, -20, 0, 2, -2, 0}, setup);
  const auto res = dir / "res.csv";
  auto r = run("kpi drum '" + a.string() + "' --out '" + res.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("start-up left out"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames before t = 1 s"), std::string::npos) << r.out;
  auto f = only_row(slurp(res));
  ASSERT_GE(f.size(), 11u);
  EXPECT_EQ(f[2], "4");
  EXPECT_NEAR(std::stod(f[4]), 1.0, 1e-12);  // t_first
  EXPECT_NEAR(std::stod(f[5]), 2.5, 1e-12);  // t_last
  EXPECT_NEAR(std::stod(f[8]), test::pop_std({0, 2, -2, 0}), 1e-6);
  // a window from 0 s holds the start-up: used, with a warning
  r = run("kpi drum '" + a.string() + "' --from 0");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("holds start-up frames"), std::string::npos) << r.err;
  // at 1 rpm the bed needs 1/6 revolution = 10 s: every frame of this run is start-up
  const auto slow = run_file("slow.h5", {0, 2, -2}, "[protocol]\nfill_time = 0.25\nsettle_time = 0.25\nrpm = 1\n");
  r = run("kpi drum '" + slow.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("after the start-up (t >= 10.5 s"), std::string::npos) << r.err;
}

TEST_F(KpiCli, BadInputsExitWithTwoAndSayWhere) {
  const auto bad = dir / "bad.csv";
  std::ofstream(bad)
      << "time,vmin,vmax,n_flowing,d_mean,v_mean,theta_deg,h,I,regime\n1,0.1,1,5,0.001,0.1,-30,x,0.1,dense\n";
  auto r = run("plot layer '" + bad.string() + "' --out '" + (dir / "x.png").string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find(bad.string() + ":2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  // A run file without drum metadata.
  const auto p = dir / "generic.h5";
  {
    analysis::SetupMeta m;  // kind "generic"
    io::RunFileWriter w(p, m);
    auto f = test::bed_frame(test::BedSpec{});
    f.setup = m;
    w.append(f);
    w.close();
  }
  r = run("kpi drum '" + p.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("drum"), std::string::npos) << r.err;
  // ... which --drum-radius fixes.
  r = run("kpi drum '" + p.string() + "' --drum-radius 0.042");
  EXPECT_EQ(r.rc, 0) << r.err;
  r = run("kpi drum '" + p.string() + "' --drum-radius 0.042 --crop 1.5");
  EXPECT_EQ(r.rc, 2);
}

}  // namespace
}  // namespace fl::kpi
