// The `flowlayer kpi drum` and `flowlayer plot` verbs, run as the built executable on a run file
// written here with known surface jitter (expected CoI: the jitter's population std in 800-px
// units) and on malformed input (exit 2, message naming file and line).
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
  fs::path run_file(const std::string& name, const std::vector<double>& jitter) const {
    const auto p = dir / name;
    analysis::SetupMeta m;
    m.kind = "drum";
    m.drum_radius = 0.042;
    m.setup_text = "[protocol]\nrpm = 60.0\n";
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
