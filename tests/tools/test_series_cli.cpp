// The built `flowlayer` executable on series of hand-written LIGGGHTS dumps: several files and
// directories read as one run in time order, duplicate and overlapping times refused, --from /
// --to windows, times without --dt, another code's file without a setup, and the command-line
// conventions (no arguments: help, exit 0; a usage error: exit 2 with the "flowlayer:" prefix).
// Expected numbers: each frame has four particles moving at vx = V and one at rest (the frame
// of tests/tools/data/layer.liggghts), so the interval 0.1-1.0 holds the four and its v_mean
// is V: the V written into a frame tells which frame a row comes from.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// One dump frame at TIMESTEP `step`: particles 1-4 at vx = v, particle 5 at rest.
std::string dump_frame(long step, double v) {
  std::ostringstream s;
  s << "ITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ATOMS\n5\nITEM: BOX BOUNDS ff ff ff\n-0.01 0.01\n-0.01 0.01\n-0.01 0.01\n"
    << "ITEM: ATOMS id type x y z vx vy vz radius mass\n";
  const double xz[5][2] = {{0.0, 0.0}, {0.0005, 0.001}, {0.001, 0.003}, {0.0015, 0.002}, {0.0018, -0.004}};
  for (int i = 0; i < 5; ++i)
    s << i + 1 << " 1 " << xz[i][0] << " 0 " << xz[i][1] << " " << (i < 4 ? v : 0.0) << " 0 0 0.001 6.2831853e-06\n";
  return s.str();
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    rows.push_back(f);
  }
  return rows;
}

struct Result {
  int rc = -1;
  std::string out, err;
};

class SeriesCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("flowlayer_series_") + info->name() + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  Result run(const std::string& args) const {
    const fs::path o = dir_ / "stdout.txt", e = dir_ / "stderr.txt";
    const std::string cmd =
        std::string("'") + FLOWLAYER_EXE + "' " + args + " >'" + o.string() + "' 2>'" + e.string() + "'";
    const int status = std::system(cmd.c_str());
    return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(o), slurp(e)};
  }
  /// A dump file of the given (step, v) frames.
  std::string dump(const fs::path& p, const std::vector<std::pair<long, double>>& frames) const {
    fs::create_directories(p.parent_path());
    std::ofstream out(p);
    for (const auto& [step, v] : frames) out << dump_frame(step, v);
    return "'" + p.string() + "'";
  }
  fs::path dir_;
};

/// The (time, v_mean) of the rows of `layer --intervals 0.1-1.0`.
std::vector<std::pair<double, double>> time_and_speed(const std::string& layer_csv) {
  std::vector<std::pair<double, double>> out;
  const auto rows = csv_rows(layer_csv);
  for (std::size_t k = 1; k < rows.size(); ++k) out.emplace_back(std::stod(rows[k][0]), std::stod(rows[k][5]));
  return out;
}

constexpr const char* kLayer = " --setup generic --dt 1e-5 --intervals 0.1-1.0";

}  // namespace

TEST_F(SeriesCli, FilesGivenInAndOutOfOrderAreOneSeriesInTimeOrder) {
  // a..d hold steps 1000, 1500, 2000, 500 (a `dump*` glob's order): t = 0.01, 0.015, 0.02, 0.005 s
  const std::string a = dump(dir_ / "in" / "dump_a", {{1000, 0.1}});
  const std::string b = dump(dir_ / "in" / "dump_b", {{1500, 0.2}});
  const std::string c = dump(dir_ / "in" / "dump_c", {{2000, 0.3}});
  const std::string d = dump(dir_ / "in" / "dump_d", {{500, 0.4}});
  const Result glob = run("layer " + a + " " + b + " " + c + " " + d + kLayer);
  ASSERT_EQ(glob.rc, 0) << glob.err;
  const Result sorted = run("layer " + d + " " + a + " " + b + " " + c + kLayer);
  ASSERT_EQ(sorted.rc, 0) << sorted.err;
  EXPECT_EQ(glob.out, sorted.out);
  const std::vector<std::pair<double, double>> expect = {{0.005, 0.4}, {0.01, 0.1}, {0.015, 0.2}, {0.02, 0.3}};
  const auto got = time_and_speed(glob.out);
  ASSERT_EQ(got.size(), expect.size()) << glob.out;
  for (std::size_t k = 0; k < expect.size(); ++k) {
    EXPECT_NEAR(got[k].first, expect[k].first, 1e-12) << k;
    EXPECT_NEAR(got[k].second, expect[k].second, 1e-12) << k;
  }
  // inspect lists the frames in the same order, each with its own file
  const Result ins = run("inspect " + a + " " + b + " " + c + " " + d + " --dt 1e-5");
  ASSERT_EQ(ins.rc, 0) << ins.err;
  const auto rows = csv_rows(ins.out);
  ASSERT_EQ(rows.size(), 5u) << ins.out;
  EXPECT_NE(rows[1][0].find("dump_d"), std::string::npos) << ins.out;
  EXPECT_NE(rows[4][0].find("dump_c"), std::string::npos) << ins.out;
}

TEST_F(SeriesCli, ADirectoryGivesTheSameAsItsSortedFileList) {
  const std::string a = dump(dir_ / "run" / "dump_a", {{1000, 0.1}});
  const std::string b = dump(dir_ / "run" / "dump_b", {{1500, 0.2}});
  const std::string c = dump(dir_ / "run" / "dump_c", {{500, 0.3}});
  { std::ofstream(dir_ / "run" / ".hidden") << "not a dump\n"; }
  { std::ofstream(dir_ / "run" / "old.h5.xdmf") << "<Xdmf/>\n"; }
  const Result list = run("layer " + c + " " + a + " " + b + kLayer);
  ASSERT_EQ(list.rc, 0) << list.err;
  const Result folder = run("layer '" + (dir_ / "run").string() + "'" + kLayer);
  ASSERT_EQ(folder.rc, 0) << folder.err;
  EXPECT_EQ(folder.out, list.out);
  EXPECT_EQ(time_and_speed(folder.out).size(), 3u);
  const Result sweep = run("sweep '" + (dir_ / "run").string() + "'" + kLayer);
  ASSERT_EQ(sweep.rc, 0) << sweep.err;
  EXPECT_EQ(csv_rows(sweep.out)[1][2], "3") << sweep.out;  // frames
  fs::create_directories(dir_ / "empty");
  const Result none = run("layer '" + (dir_ / "empty").string() + "'" + kLayer);
  EXPECT_EQ(none.rc, 2);
  EXPECT_NE(none.err.find("holds no snapshot files"), std::string::npos) << none.err;
}

TEST_F(SeriesCli, EqualOrOverlappingTimesAreRefusedNamingBothFiles) {
  const std::string a = dump(dir_ / "dump_first", {{1000, 0.1}});
  const std::string b = dump(dir_ / "dump_again", {{1000, 0.2}});
  Result r = run("layer " + a + " " + b + kLayer);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("dump_first"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dump_again"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("t = 0.01 s"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  // frames 1000 and 3000 in one file, 2000 in the other: the second file starts inside the first
  const std::string wide = dump(dir_ / "dump_wide", {{1000, 0.1}, {3000, 0.3}});
  const std::string mid = dump(dir_ / "dump_mid", {{2000, 0.2}});
  r = run("sweep " + mid + " " + wide + kLayer);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("dump_wide"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dump_mid"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("overlap"), std::string::npos) << r.err;
}

TEST_F(SeriesCli, FromAndToRestrictTheFrames) {
  // t = 0.01, 0.02, 0.03, 0.04 s with V = 0.1, 0.2, 0.3, 0.4
  const std::string f = dump(dir_ / "dump_four", {{1000, 0.1}, {2000, 0.2}, {3000, 0.3}, {4000, 0.4}});
  for (const char* w : {" --from 0.015 --to 0.035", " --from 0.02 --to 0.03"}) {  // both ends inclusive
    const Result r = run("layer " + f + kLayer + w);
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto got = time_and_speed(r.out);
    ASSERT_EQ(got.size(), 2u) << w << r.out;
    EXPECT_NEAR(got[0].first, 0.02, 1e-12);
    EXPECT_NEAR(got[0].second, 0.2, 1e-12);
    EXPECT_NEAR(got[1].first, 0.03, 1e-12);
    EXPECT_NEAR(got[1].second, 0.3, 1e-12);
  }
  Result r = run("sweep " + f + kLayer + " --from 0.025");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = csv_rows(r.out);
  EXPECT_EQ(rows[1][2], "2");                        // frames at 0.03 and 0.04 s
  EXPECT_NEAR(std::stod(rows[1][15]), 0.35, 1e-12);  // v_mean over them
  r = run("quiver " + f + " --setup generic --dt 1e-5 --interval 0.1-1.0 --from 0.025 --frame 0");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NEAR(std::stod(csv_rows(r.out)[1][3]), 0.3, 1e-12);  // the first frame of the window
  r = run("quiver " + f + " --setup generic --dt 1e-5 --interval 0.1-1.0 --to 0.025 --time 0.04");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NEAR(std::stod(csv_rows(r.out)[1][3]), 0.2, 1e-12);  // the nearest inside the window
  r = run("layer " + f + kLayer + " --from 0.05");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--from/--to"), std::string::npos) << r.err;
  r = run("layer " + f + kLayer + " --from 0.03 --to 0.02");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--to is before --from"), std::string::npos) << r.err;
}

TEST_F(SeriesCli, StepNumbersAreNoSeconds) {
  const std::string f = dump(dir_ / "dump_steps", {{1000, 0.1}, {2000, 0.2}});
  Result r = run("layer " + f + " --setup generic --intervals 0.1-1.0 --from 1500");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("field '--dt'"), std::string::npos) << r.err;
  r = run("quiver " + f + " --setup generic --time 1000");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("field '--dt'"), std::string::npos) << r.err;
  // without a window the rows come, their time column the step numbers, and stderr says so
  r = run("layer " + f + " --setup generic --intervals 0.1-1.0");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(std::stod(csv_rows(r.out)[2][0]), 2000.0);
  EXPECT_NE(r.err.find("step numbers, not seconds (give --dt S"), std::string::npos) << r.err;
  r = run("inspect " + f);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("step numbers, not seconds"), std::string::npos) << r.err;
  r = run("inspect " + f + " --dt 1e-5");
  EXPECT_EQ(r.err.find("step numbers"), std::string::npos) << r.err;
}

TEST_F(SeriesCli, AnotherCodesFileNeedsItsSetup) {
  const std::string f = dump(dir_ / "dump_drum", {{1000, 0.1}});
  for (const char* verb : {"layer", "sweep", "quiver"}) {
    Result r = run(std::string(verb) + " " + f + " --dt 1e-5");
    EXPECT_EQ(r.rc, 2) << verb;
    EXPECT_NE(r.err.find("field '--drum-radius'"), std::string::npos) << verb << ": " << r.err;
    EXPECT_NE(r.err.find("--setup incline|generic"), std::string::npos) << r.err;
    r = run(std::string(verb) + " " + f + " --dt 1e-5 --drum-radius 0.05");
    EXPECT_EQ(r.rc, 0) << verb << ": " << r.err;
  }
}

TEST_F(SeriesCli, NoArgumentsPrintTheHelpAndExitZero) {
  const Result r = run("");
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("layer"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST_F(SeriesCli, UsageErrorsExitTwoWithThePrefix) {
  const std::string f = dump(dir_ / "dump_one", {{1000, 0.1}});
  for (const std::string& args :
       {"layer " + f + " --no-such-option", std::string("no-such-verb"), std::string("kpi"), std::string("layer"),
        std::string("regime --rpm"), "layer " + f + " --bins 1 --bins-m 2"}) {
    const Result r = run(args);
    EXPECT_EQ(r.rc, 2) << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("flowlayer: error: ", 0), 0u) << args << ": " << r.err;
    EXPECT_EQ(r.out, "") << args;
  }
  const Result help = run("layer --help");
  EXPECT_EQ(help.rc, 0);
  EXPECT_NE(help.out.find("theta_deg [deg"), std::string::npos) << "the columns' units in --help";
}

TEST_F(SeriesCli, DiagnoseTakesItsFramesAsKpiDrumDoes) {
  const std::string base = std::string("'") + FLOWLAYER_SOURCE_DIR + "/tests/diagnose/data/tiny_drum.toml'";
  const std::string a = dump(dir_ / "split" / "dump_a", {{1000, 0.1}, {2000, 0.1}});
  const std::string b = dump(dir_ / "split" / "dump_b", {{3000, 0.1}, {4000, 0.1}});
  const std::string diagnose = "diagnose --setup-file " + base + " --out '" + (dir_ / "report").string() + "'";
  // Another code's files given together are one series (4 frames), not one repetition each.
  Result r = run(diagnose + " --frames " + b + " " + a + " --windows 5");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("(2 files)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("has 4 frames: fewer than 5 windows"), std::string::npos) << r.err;
  // A window in seconds of a dump without its time step.
  r = run(diagnose + " --frames " + a + " --from 0.01");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("field '--dt'"), std::string::npos) << r.err;
  // The measured drum's own geometry for other codes' files: a radius must be a length.
  r = run(diagnose + " --frames " + a + " --drum-radius -0.02");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("field '--drum-radius'"), std::string::npos) << r.err;
  r = run(diagnose + " --frames " + a + " --drum-center 0.1");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("field '--drum-center'"), std::string::npos) << r.err;
  // Our run file: the start-up its protocol implies is left out, and said. The tiny drum fills for
  // 0.06 s, settles 0.1 s and turns at 30 rpm: 1/6 revolution is 0.33 s, so the bed is in its
  // regime from 0.06 + 0.1 + max(0.5, 0.33) = 0.66 s.
  const fs::path run_file = dir_ / "measured.h5";
  r = run("simulate drum --setup-file " + base + " --settle 0.1 --rotate 0.8 --threads 1 --out '" + run_file.string() +
          "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  // An unknown cause stops the diagnosis after the measured side is read.
  r = run(diagnose + " --frames '" + run_file.string() + "' --windows 2 --causes no-such-cause");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("field '--causes'"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("of 17 frames; start-up left out: frames before t = 0.66 s"), std::string::npos) << r.out;
}
