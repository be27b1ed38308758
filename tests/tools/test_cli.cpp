// The built `flowlayer` executable on small hand-written snapshots (tests/tools/data) and on bad
// files. Expected numbers: hand calculation of Algorithm 1 on the 5 particles of the data files
// (4 moving, 1 at rest; d = 2 mm, so bins of 1..5 d hold all of x' in one or two bins), see the
// comments at each test.
#include "analysis/io/reader.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string exe() {
  if (const char* e = std::getenv("FLOWLAYER_EXE")) return e;
  return FLOWLAYER_EXE;
}
std::string data(const std::string& name) { return std::string(FLOWLAYER_TEST_DATA) + "/" + name; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Result {
  int rc = -1;
  std::string out;
  std::string err;
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("flowlayer_cli_") + info->name() + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  Result run(const std::string& args) {
    const fs::path o = dir_ / "stdout.txt";
    const fs::path e = dir_ / "stderr.txt";
    const std::string cmd = "'" + exe() + "' " + args + " >'" + o.string() + "' 2>'" + e.string() + "'";
    const int status = std::system(cmd.c_str());
    Result r;
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(o);
    r.err = slurp(e);
    return r;
  }
  fs::path dir_;
};

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    rows.push_back(f);
  }
  return rows;
}

double num(const std::string& s) { return std::stod(s); }

constexpr const char* kLayerHeader = "time,vmin,vmax,n_flowing,d_mean,v_mean,theta_deg,h,I,regime";

}  // namespace

TEST_F(Cli, EveryVerbHasHelp) {
  for (const char* verb : {"layer", "quiver", "sweep", "regime", "inspect"}) {
    const Result r = run(std::string(verb) + " --help");
    EXPECT_EQ(r.rc, 0) << verb;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << verb;
  }
}

TEST_F(Cli, InspectFindsTheFastestParticlePerFrameAndEnforcesASpeedLimit) {
  // layer.liggghts: frame 0 has four particles at vx = 0.5 m/s (ids 1-4) and one at rest (mean
  // 0.4); frame 1 the same at half speed. No angular velocity column: the spin cells are empty.
  Result r = run("inspect '" + data("layer.liggghts") + "' --dt 1e-5");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 3u) << r.out;
  EXPECT_EQ(rows[0][5], "max_speed");
  EXPECT_DOUBLE_EQ(num(rows[1][2]), 0.01);
  EXPECT_EQ(rows[1][3], "5");
  EXPECT_DOUBLE_EQ(num(rows[1][4]), 0.4);
  EXPECT_DOUBLE_EQ(num(rows[1][5]), 0.5);
  EXPECT_EQ(rows[1][6], "1") << "the first of the fastest";
  EXPECT_EQ(rows[1][7], "");
  EXPECT_DOUBLE_EQ(num(rows[2][5]), 0.25);
  EXPECT_NE(r.err.find("fastest particle 0.5 m/s (id 1, t = 0.01 s"), std::string::npos) << r.err;
  r = run("inspect '" + data("layer.liggghts") + "' --dt 1e-5 --speed-limit 0.3");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("1 of 2 frames have a particle faster than --speed-limit 0.3"), std::string::npos) << r.err;
  r = run("inspect '" + data("layer.liggghts") + "' --speed-limit 0");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--speed-limit"), std::string::npos) << r.err;
}

TEST_F(Cli, LayerOnAHandWrittenLiggghtsDump) {
  // frame 1 (step 1000, dt 1e-5 -> t = 0.01 s): 4 particles at vx = 0.5, one at rest; theta = 0.
  //  0.1-1.0: n = 4, V = 0.5, z from 0 to 3 mm in one bin: h = 3 mm,
  //           I = 2.5 * 0.5 * 0.002 / (0.003 sqrt(9.81 * 0.003)) = 4.8576209
  //  0-1.0:   n = 5, V = 0.4, h = 7 mm, I = 2.5 * 0.4 * 0.002 / (0.007 sqrt(9.81 * 0.007)) = 1.0903061
  // frame 2 (t = 0.02 s): speeds halved, I halved.
  const fs::path out = dir_ / "layer.csv";
  const Result r = run("layer '" + data("layer.liggghts") +
                       "' --setup generic --dt 1e-5 --intervals 0.1-1.0,0-1.0 --out '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = parse_csv(slurp(out));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(slurp(out).substr(0, slurp(out).find('\n')), kLayerHeader);
  const double expect_t[] = {0.01, 0.01, 0.02, 0.02};
  const double expect_n[] = {4, 5, 4, 5};
  const double expect_v[] = {0.5, 0.4, 0.25, 0.2};
  const double expect_h[] = {0.003, 0.007, 0.003, 0.007};
  const double expect_i[] = {4.857620949879645, 1.0903060751131475, 2.4288104749398225, 0.5451530375565737};
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& f = rows[k + 1];
    ASSERT_EQ(f.size(), 10u);
    EXPECT_NEAR(num(f[0]), expect_t[k], 1e-12);
    EXPECT_EQ(num(f[3]), expect_n[k]);
    EXPECT_NEAR(num(f[4]), 0.002, 1e-12);
    EXPECT_NEAR(num(f[5]), expect_v[k], 1e-9);
    EXPECT_NEAR(num(f[6]), 0.0, 1e-9);
    EXPECT_NEAR(num(f[7]), expect_h[k], 1e-9);
    EXPECT_NEAR(num(f[8]), expect_i[k], 1e-7 * expect_i[k]);
    EXPECT_EQ(f[9], "gaseous");
  }
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

TEST_F(Cli, LayerOnAHandWrittenEdemCsv) {
  // velocities (0.3, -0.4) (speed 0.5, theta = atan2(-0.4, 0.3) = -53.130102 deg), one at rest.
  // x' = 0.6 x - 0.8 z, z' = 0.8 x + 0.6 z. 0.1-1.0: one bin, z' in {0, 1, 2.6, 2.4} mm: h = 2.6 mm,
  //   I = 2.5 * 0.5 * 0.002 / (0.0026 sqrt(9.81 * 0.0026 * 0.6)) = 7.7726633
  // 0-1.0: the resting particle lies 6.08 mm downstream: for widths 2, 4, 6 mm it has a bin of its
  //   own (t = 0), so h_b = 1.3 mm; for 8 and 10 mm one bin (3.56 mm): median 1.3 mm; V = 0.4,
  //   I = 2.5 * 0.4 * 0.002 / (0.0013 sqrt(9.81 * 0.0013 * 0.6)) = 17.587529
  const Result r = run("layer '" + data("layer_edem.csv") + "' --setup generic --intervals 0.1-1.0,0-1.0");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')), kLayerHeader);
  EXPECT_NEAR(num(rows[1][0]), 0.5, 1e-12);
  EXPECT_NEAR(num(rows[3][0]), 1.0, 1e-12);
  EXPECT_NEAR(num(rows[1][6]), -53.13010235415599, 1e-6);
  EXPECT_NEAR(num(rows[1][7]), 0.0026, 1e-9);
  EXPECT_NEAR(num(rows[1][8]), 7.772663348325068, 1e-6);
  EXPECT_NEAR(num(rows[2][7]), 0.0013, 1e-9);
  EXPECT_NEAR(num(rows[2][8]), 17.58752947673853, 1e-5);
  EXPECT_NEAR(num(rows[3][8]), 3.886331674162534, 1e-6);
  EXPECT_NEAR(num(rows[4][8]), 8.793764738369266, 1e-5);
}

TEST_F(Cli, DensityForDumpsWithoutMassAndUndefinedRowsWithReason) {
  Result r = run("layer '" + data("nomass.liggghts") + "' --intervals 0.1-1.0");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("mass"), std::string::npos) << r.err;
  // with a density it reads; the narrow interval 0.9-0.95 holds nobody: undefined with a reason
  r = run("layer '" + data("nomass.liggghts") +
          "' --setup generic --density 1500 --intervals 0.1-1.0,0.9-0.95 --reason");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].back(), "reason");
  EXPECT_EQ(rows[1][9], "gaseous");
  EXPECT_EQ(rows[2][3], "0");
  EXPECT_EQ(rows[2][9], "undefined");
  EXPECT_EQ(rows[2][10], "fewer than 2 flowing particles");
  EXPECT_EQ(rows[2][7], "");  // no h: an empty field, never NaN
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
  EXPECT_NE(r.err.find("undefined"), std::string::npos);
}

TEST_F(Cli, ProfileOptionWritesThicknessAlongTheFlow) {
  const fs::path prof = dir_ / "profile.csv";
  const Result r =
      run("layer '" + data("layer_edem.csv") + "' --setup generic --intervals 0-1.0 --profile '" + prof.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = parse_csv(slurp(prof));
  ASSERT_EQ(rows[0].size(), 7u);
  EXPECT_EQ(slurp(prof).substr(0, slurp(prof).find('\n')), "time,vmin,vmax,bin_width,x_center,n,thickness");
  // per frame: widths 1 d, 2 d, 3 d (2, 4, 6 mm) all give h_b = 1.3 mm, 4 d and 5 d 3.56 mm; the
  // median is the third, 3 d = 6 mm: bins {4 particles, t = 2.6 mm} and {1 particle, t = 0}
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_NEAR(num(rows[1][3]), 0.006, 1e-12);
  EXPECT_EQ(rows[1][5], "4");
  EXPECT_NEAR(num(rows[1][6]), 0.0026, 1e-9);
  EXPECT_EQ(rows[2][5], "1");
  EXPECT_NEAR(num(rows[2][6]), 0.0, 1e-15);
}

TEST_F(Cli, SweepSummarisesEveryIntervalWithRegimeFractions) {
  const Result r = run("sweep '" + data("layer.liggghts") + "' --setup generic --intervals all");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 56u);
  EXPECT_EQ(rows[0][0], "vmin");
  EXPECT_EQ(rows[0][10], "quasi_static");
  EXPECT_EQ(rows[0][11], "dense");
  EXPECT_EQ(rows[0][12], "gaseous");
  EXPECT_EQ(rows[0][13], "undefined");
  for (std::size_t k = 1; k < rows.size(); ++k) {
    double sum = 0;
    for (int c = 10; c <= 13; ++c) sum += num(rows[k][static_cast<std::size_t>(c)]);
    EXPECT_NEAR(sum, 1.0, 1e-9);
    EXPECT_EQ(rows[k][2], "2");  // frames
  }
  // 0-1.0 (row of a = 0, b = 1.0: the 10th): I = 1.0903 and 0.5452 -> mean 0.8177, all gaseous
  const auto& r01 = rows[10];
  EXPECT_EQ(num(r01[0]), 0.0);
  EXPECT_EQ(num(r01[1]), 1.0);
  EXPECT_NEAR(num(r01[7]), 0.5 * (1.0903060751131475 + 0.5451530375565737), 1e-6);
  EXPECT_NEAR(num(r01[8]), 0.5451530375565737, 1e-6);
  EXPECT_NEAR(num(r01[12]), 1.0, 1e-12);
  // 0.1-0.2 holds no particle in either frame: fully undefined, statistics empty
  const auto& r12 = rows[11];
  EXPECT_EQ(num(r12[0]), 0.1);
  EXPECT_EQ(num(r12[1]), 0.2);
  EXPECT_EQ(r12[4], "");
  EXPECT_NEAR(num(r12[13]), 1.0, 1e-12);
}

TEST_F(Cli, QuiverGivesPerParticleFlags) {
  Result r = run("quiver '" + data("layer.liggghts") + "' --setup generic --interval 0.1-1.0 --frame 1");
  ASSERT_EQ(r.rc, 0) << r.err;
  auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')), "id,x,z,vx,vz,v_norm,flowing");
  EXPECT_NEAR(num(rows[1][3]), 0.25, 1e-12);  // frame 1 is the second frame: speeds 0.25
  EXPECT_EQ(rows[1][6], "1");
  EXPECT_EQ(rows[5][6], "0");  // the particle at rest
  EXPECT_EQ(num(rows[5][5]), 0.0);
  r = run("quiver '" + data("layer.liggghts") + "' --setup generic --interval 0.1-1.0 --frame 5");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--frame"), std::string::npos) << r.err;
  r = run("quiver '" + data("layer_edem.csv") + "' --setup generic --time 0.9");  // nearest: t = 1.0
  ASSERT_EQ(r.rc, 0) << r.err;
  rows = parse_csv(r.out);
  EXPECT_NEAR(num(rows[1][3]), 0.15, 1e-12);
}

TEST_F(Cli, RegimeForThePaperDrum) {
  // D = 84 mm, d_v = 1.8 mm: omega_c = sqrt(8 g / D^3) d_v phi; 1 rpm rolling, 10 transitional,
  // 60 cascading; Fr (eq. 15) 6.9e-3 .. 4.1e-1 and Mellmann's Fr^2 next to it
  for (const char* phi : {"0.85", "1.0"}) {
    const Result r = run(std::string("regime --drum-diameter 0.084 --rpm 1,10,60 --dv 0.0018 --sphericity ") + phi);
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto rows = parse_csv(r.out);
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0][2], "Fr");
    EXPECT_EQ(rows[0][3], "Fr_mellmann");
    EXPECT_EQ(rows[0][10], "regime");
    EXPECT_EQ(rows[1][10], "rolling");
    EXPECT_EQ(rows[2][10], "transitional");
    EXPECT_EQ(rows[3][10], "cascading");
    EXPECT_NEAR(num(rows[1][2]), 6.9e-3, 0.05e-3);
    EXPECT_NEAR(num(rows[3][2]), 4.1e-1, 0.05e-1);
    EXPECT_NEAR(num(rows[3][3]), num(rows[3][2]) * num(rows[3][2]), 1e-8);
    const double rpm_c = num(rows[1][7]);
    if (std::string(phi) == "1.0") {
      EXPECT_NEAR(rpm_c, 6.25, 0.01);
    } else {
      EXPECT_NEAR(num(rows[1][6]), 0.56, 0.005);
      EXPECT_NEAR(rpm_c, 5.3, 0.35);
    }
  }
  const Result bad = run("regime --drum-diameter 0.084 --rpm 1,x --dv 0.0018");
  EXPECT_NE(bad.rc, 0);
  EXPECT_NE(bad.err.find("--rpm"), std::string::npos) << bad.err;
}

// ---------------------------------------------------------------------------------------------
// Bad inputs: non-zero exit, a message naming file, line and field; no partial output

namespace {
struct BadCase {
  const char* file;
  int line;
  const char* field;
};
}  // namespace

TEST_F(Cli, BadFilesNameFileLineAndFieldAndExitNonZero) {
  // line numbers counted in the data files: frame 1's header is lines 1-9, its atoms lines 10-14
  const BadCase cases[] = {
      {"bad/truncated.liggghts", 12, "ATOMS"},          // 12 lines: 3 of 5 atoms, then EOF
      {"bad/missing_column.liggghts", 9, "vz"},         // the ITEM: ATOMS header lacks vz
      {"bad/nan.liggghts", 12, "x"},                    // 'nan' as x of atom 3
      {"bad/text_in_number.liggghts", 13, "vx"},        // 'fast' as vx of atom 4
      {"bad/text_in_number.csv", 3, "Position Y [m]"},  // 'abc'
      {"bad/nan.csv", 4, "Diameter [m]"},               // 'NaN'
  };
  for (const auto& c : cases) {
    const Result r = run("layer '" + data(c.file) + "' --setup generic --intervals 0.1-1.0");
    EXPECT_EQ(r.rc, 2) << c.file;
    EXPECT_NE(r.err.find(c.file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(":" + std::to_string(c.line) + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(std::string("field '") + c.field + "'"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("gaseous"), std::string::npos) << c.file;  // no rows from the bad frame
  }
}

TEST_F(Cli, InspectRefusesHostileFilesWithExitCodeTwoAndTheReadersMessage) {
  // tests/io/data/bad: a dump announcing 10^15 atoms, a dump with an id twice in a frame, an EDEM
  // header with a column twice, a dump whose TIMESTEP goes back (line numbers counted in the files).
  const BadCase cases[] = {
      {"dump_huge_count.liggghts", 4, "NUMBER OF ATOMS"},
      {"dump_duplicate_id.liggghts", 12, "id"},
      {"edem_duplicate_column.csv", 1, "Position X [m]"},
      {"dump_step_backward.liggghts", 14, "TIMESTEP"},
  };
  for (const auto& c : cases) {
    const std::string path = std::string(FLOWLAYER_SOURCE_DIR) + "/tests/io/data/bad/" + c.file;
    const Result r = run("inspect '" + path + "' --dt 1e-5");
    EXPECT_EQ(r.rc, 2) << c.file << ": " << r.err;
    EXPECT_NE(r.err.find(c.file + std::string(":") + std::to_string(c.line) + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(std::string("field '") + c.field + "'"), std::string::npos) << r.err;
  }
}

TEST_F(Cli, ZeroParticlesAndMissingFileFail) {
  Result r = run("layer '" + data("bad/zero_particles.liggghts") + "' --setup generic");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("zero_particles.liggghts"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no particles"), std::string::npos) << r.err;
  r = run("sweep '" + (dir_ / "no_such_file.dump").string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("no_such_file.dump"), std::string::npos) << r.err;
}

TEST_F(Cli, FailedRunLeavesAnExistingOutputUnchanged) {
  const fs::path out = dir_ / "result.csv";
  { std::ofstream(out) << "previous good result\n"; }
  // the good file first, then a bad one: the run fails after rows were produced
  Result r = run("layer '" + data("layer.liggghts") + "' '" + data("bad/nan.liggghts") + "' --setup generic --out '" +
                 out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(slurp(out), "previous good result\n");
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  r = run("sweep '" + data("bad/truncated.liggghts") + "' --setup generic --out '" + out.string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(slurp(out), "previous good result\n");
  // a good run replaces it
  r = run("sweep '" + data("layer.liggghts") + "' --setup generic --intervals 0.1-1.0 --out '" + out.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(slurp(out).rfind("vmin,vmax", 0), 0u);
}

TEST_F(Cli, DrumSetupNeedsARadiusAndBadOptionsAreNamed) {
  Result r = run("layer '" + data("layer.liggghts") + "' --setup drum");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--drum-radius"), std::string::npos) << r.err;
  r = run("layer '" + data("layer.liggghts") + "' --setup generic --intervals 0.7-0.2");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--intervals"), std::string::npos) << r.err;
  r = run("layer '" + data("layer.liggghts") + "' --setup generic --bins 1,2 --bins-m 0.002");
  EXPECT_NE(r.rc, 0);
  // a drum filter with the particles inside the drum: Vx >= 0 and Vz <= 0 hold, all kept
  r = run("layer '" + data("layer.liggghts") + "' --drum-radius 0.05 --intervals 0-1.0");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(parse_csv(r.out)[1][3], "5");
  // a drum of 4 mm radius: the particle at 4.4 mm from the axis is beyond 0.95 R
  r = run("layer '" + data("layer.liggghts") + "' --drum-radius 0.004 --intervals 0-1.0");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(parse_csv(r.out)[1][3], "4");
}

// ---------------------------------------------------------------- checkpoints and beds

namespace {
// Seed 1: at 60 % of the Rayleigh time this 2 g drum ejected particle 142 (see
// Cli.TheQuickProtocolResolvesTheContactsThatEjectedAParticleAt60Percent).
constexpr const char* kTinyBase =
    "simulate drum --protocol quick --fill-mass 0.002 --fill-rate 0.1 --settle 0.1 --seed 1 "
    "--frame-interval 0.01 --threads 1 --checkpoint-every 0.05";
const std::string kTinyDrum = std::string(kTinyBase) + " --rotate 0.04";

std::vector<fl::analysis::Frame> read_all(const fs::path& p) {
  std::vector<fl::analysis::Frame> out;
  auto r = fl::io::open_frames(p);
  fl::analysis::Frame f;
  while (r->next(f)) out.push_back(f);
  return out;
}
bool same_bits(const fl::analysis::RowMatX3& a, const fl::analysis::RowMatX3& b) {
  return a.rows() == b.rows() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}
}  // namespace

TEST_F(Cli, TheQuickProtocolResolvesTheContactsThatEjectedAParticleAt60Percent) {
  // At 60 % of the Rayleigh time (G = 3.3 MPa) a 0.855 mm particle of this 2 g drum is squeezed
  // on the wall past the explicit limit of its tangential-rotational mode and shot out at
  // 1286 m/s; the error names the particle and the stiffest contact. The quick protocol's
  // 45 % keeps every contact near the paper protocol's resolution and the run is clean.
  const fs::path a = dir_ / "a.h5", b = dir_ / "b.h5";
  Result r = run(std::string(kTinyDrum) + " --timestep-fraction 0.6 --out '" + a.string() + "'");
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("particle id 142 moves at"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stiffest contact so far: omega_n dt = "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(a)) << "a failed run leaves no run file";
  r = run(std::string(kTinyDrum) + " --out '" + b.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto at = r.out.find("stiffest contact omega_n dt = ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double omega_dt = std::stod(r.out.substr(at + std::string("stiffest contact omega_n dt = ").size()));
  EXPECT_GT(omega_dt, 0.3);
  EXPECT_LT(omega_dt, 1.0) << "the paper protocol's own peak on this bed is 0.97";
  // The line says plainly where the peak stands against model C's sustained-contact limit 0.65
  // (doc/dem.md, "Contact resolution") and the 1.5x = 0.975 tolerated for brief peaks.
  const std::string verdict = omega_dt <= 0.65    ? "within the stable range ("
                              : omega_dt <= 0.975 ? "past the stable limit 0.65 for a sustained contact, within the "
                                                    "1.5x (0.975) tolerated for brief peaks"
                                                  : "NOT within the stable range: past 1.5x (0.975)";
  EXPECT_NE(r.out.find(verdict, at), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stable limit 0.65 for a sustained contact", at), std::string::npos) << r.out;
  double fastest = 0.0;
  for (const auto& f : read_all(b))
    for (Eigen::Index k = 0; k < f.velocity.rows(); ++k) fastest = std::max(fastest, f.velocity.row(k).norm());
  EXPECT_LT(fastest, 2.0) << "no ejected particle in any frame";
}

TEST_F(Cli, StoppedAndResumedRunEqualsTheUninterruptedOneBitForBit) {
  const fs::path a = dir_ / "a.h5", b = dir_ / "b.h5";
  Result r = run(std::string(kTinyDrum) + " --out '" + a.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_FALSE(fs::exists(a.string() + ".ckpt")) << "a completed run removes its checkpoint";
  r = run(std::string(kTinyDrum) + " --out '" + b.string() + "' --stop-at 0.13");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << "tells how to continue: " << r.err;
  EXPECT_FALSE(fs::exists(b)) << "a stopped run does not pretend to be complete";
  EXPECT_TRUE(fs::exists(b.string() + ".ckpt"));
  EXPECT_TRUE(fs::exists(b.string() + ".partial"));
  r = run("simulate drum --out '" + b.string() + "' --resume --rpm 10");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--rpm"), std::string::npos) << r.err;
  r = run("simulate drum --out '" + b.string() + "' --resume --threads 1");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("resuming"), std::string::npos);
  EXPECT_FALSE(fs::exists(b.string() + ".ckpt"));
  const auto fa = read_all(a), fb = read_all(b);
  ASSERT_EQ(fa.size(), 4u + 1u) << "frames at 0.12, 0.13, ..., 0.16 s";
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t k = 0; k < fa.size(); ++k) {
    EXPECT_EQ(fa[k].time, fb[k].time);
    EXPECT_EQ(fa[k].id, fb[k].id);
    EXPECT_TRUE(same_bits(fa[k].position, fb[k].position)) << "frame " << k;
    EXPECT_TRUE(same_bits(fa[k].velocity, fb[k].velocity)) << "frame " << k;
  }
}

// Run A stops with a checkpoint. Run B with the same --out is refused (A's frames and checkpoint
// untouched) unless --overwrite; then A's checkpoint put back beside B's frames — what a run B
// that died before its first checkpoint left behind before checkpoints were bound to their run —
// is refused by --resume, naming both runs, and B's frames are kept.
TEST_F(Cli, ACheckpointResumesOnlyItsOwnRunAndANewRunDoesNotTakeOverAnUnfinishedOnesFrames) {
  const fs::path out = dir_ / "run.h5";
  const std::string ckpt = out.string() + ".ckpt", partial = out.string() + ".partial";
  Result r = run(std::string(kTinyDrum) + " --out '" + out.string() + "' --stop-at 0.13");
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string a_ckpt = slurp(ckpt), a_partial = slurp(partial);
  ASSERT_FALSE(a_ckpt.empty());
  const std::string b_args =
      "simulate drum --protocol quick --fill-mass 0.002 --fill-rate 0.1 --settle 0.1 --seed 1 --frame-interval 0.002 "
      "--threads 1 --checkpoint-every 0.05 --rotate 0.04 --rpm 5 --out '" +
      out.string() + "'";
  r = run(b_args + " --stop-at 0.125");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find(ckpt), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unfinished run (t = 0.13 s)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(ckpt), a_ckpt) << "the refused run changed the checkpoint";
  EXPECT_EQ(slurp(partial), a_partial) << "the refused run changed the unfinished run's frames";
  r = run(b_args + " --stop-at 0.125 --overwrite");
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string b_partial = slurp(partial);
  EXPECT_NE(b_partial, a_partial);
  std::ofstream(ckpt, std::ios::binary | std::ios::trunc) << a_ckpt;  // A's checkpoint beside B's frames
  r = run("simulate drum --out '" + out.string() + "' --resume");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("partial_id"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("belongs to another run"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(partial), b_partial) << "a refused resume changed the frames";
  EXPECT_FALSE(fs::exists(out));
  // --overwrite cannot be combined with --resume.
  r = run("simulate drum --out '" + out.string() + "' --resume --overwrite");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
}

// SIGTERM (a batch scheduler's time limit) and SIGHUP end a run with a checkpoint like Ctrl-C:
// exit 128 + the signal, the resume command printed, and the resumed run equals the
// uninterrupted one bit for bit.
TEST_F(Cli, SigtermAndSighupWriteACheckpointAndTheResumedRunEqualsTheUninterruptedOne) {
  const fs::path a = dir_ / "a.h5";
  const std::string args = std::string(kTinyBase) + " --rotate 0.3";
  Result r = run(args + " --out '" + a.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  for (const auto& [sig, name] : {std::pair{SIGTERM, "SIGTERM"}, std::pair{SIGHUP, "SIGHUP"}}) {
    SCOPED_TRACE(name);
    const fs::path b = dir_ / (std::string(name) + ".h5");
    const std::string cmd = "'" + exe() + "' " + args + " --out '" + b.string() + "' >'" + (dir_ / "o.txt").string() +
                            "' 2>'" + (dir_ / "e.txt").string() + "' & pid=$!; " + "while [ ! -e '" + b.string() +
                            ".partial' ]; do sleep 0.01; done; sleep 0.3; kill -" + std::string(name).substr(3) +
                            " $pid; wait $pid";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the run ended before the signal came";
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    const std::string err = slurp(dir_ / "e.txt");
    EXPECT_NE(err.find(std::string("interrupted by ") + name), std::string::npos) << err;
    EXPECT_NE(err.find("--resume"), std::string::npos) << err;
    ASSERT_TRUE(fs::exists(b.string() + ".ckpt"));
    r = run("simulate drum --out '" + b.string() + "' --resume");
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto fa = read_all(a), fb = read_all(b);
    ASSERT_EQ(fa.size(), fb.size());
    for (std::size_t k = 0; k < fa.size(); ++k) {
      EXPECT_EQ(fa[k].time, fb[k].time);
      EXPECT_TRUE(same_bits(fa[k].position, fb[k].position)) << "frame " << k;
      EXPECT_TRUE(same_bits(fa[k].velocity, fb[k].velocity)) << "frame " << k;
    }
  }
}

// Options that would make a run write nothing, or never end, are refused before any work, with
// the option and the value named, and no file is written.
TEST_F(Cli, OptionsThatWouldWriteNoFrameOrNeverEndAreRefusedBeforeTheRun) {
  const fs::path out = dir_ / "none.h5";
  fs::create_directories(dir_ / "adir");
  const std::pair<std::string, std::string> cases[] = {{" --frames-from nan", "--frames-from"},
                                                       {" --frames-from 100", "no frame would be written"},
                                                       {" --skip-rotation 100", "no frame would be written"},
                                                       {" --timestep-fraction 1e-300", "timestep_fraction"},
                                                       {" --stop-at nan", "--stop-at"}};
  for (const auto& [opt, says] : cases) {
    const Result r = run(std::string(kTinyDrum) + opt + " --out '" + out.string() + "'");
    EXPECT_EQ(r.rc, 2) << opt << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << opt << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << opt;
    EXPECT_FALSE(fs::exists(out.string() + ".partial")) << opt;
  }
  const Result r = run(std::string(kTinyDrum) + " --out '" + (dir_ / "adir").string() + "'");
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
}

TEST_F(Cli, ASavedBedStartsRunsWithoutFillingAndBadStateFilesAreNamed) {
  const fs::path bed = dir_ / "bed.h5", one = dir_ / "one.h5", two = dir_ / "two.h5";
  Result r = run(std::string(kTinyBase) + " --rotate 0 --save-bed '" + bed.string() + "' --out '" +
                 (dir_ / "make.h5").string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  ASSERT_TRUE(fs::exists(bed));
  const auto made = read_all(dir_ / "make.h5");
  ASSERT_EQ(made.size(), 1u);
  // Two runs from the bed at different speeds start from the very same particles.
  r = run("simulate drum --protocol quick --bed '" + bed.string() +
          "' --rotate 0.02 --rpm 10 --frame-interval 0.01 --threads 1 --out '" + one.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("starting from the bed"), std::string::npos);
  r = run("simulate drum --protocol quick --bed '" + bed.string() +
          "' --rotate 0.02 --rpm 60 --frame-interval 0.01 --threads 1 --out '" + two.string() + "'");
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto f1 = read_all(one), f2 = read_all(two);
  ASSERT_FALSE(f1.empty());
  ASSERT_FALSE(f2.empty());
  EXPECT_EQ(f1.front().time, made.front().time) << "the rotation starts at the bed's time";
  EXPECT_EQ(f1.front().id, made.front().id);
  EXPECT_EQ(f1.front().size(), made.front().size());
  EXPECT_NEAR(f1.back().time, made.front().time + 0.02, 2e-5) << "to within a step (1.6e-5 s)";
  EXPECT_FALSE(same_bits(f1.back().position, f2.back().position)) << "10 and 60 rpm differ after 0.02 s";
  // Contradictions and bad files.
  r = run("simulate drum --bed '" + bed.string() + "' --settle 0.5 --out '" + (dir_ / "x.h5").string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--settle"), std::string::npos) << r.err;
  fs::copy_file(bed, dir_ / "ckpt_as_bed.h5");
  r = run("simulate drum --resume --out '" + (dir_ / "nothing.h5").string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("nothing.h5.ckpt"), std::string::npos) << r.err;
  fs::copy_file(bed, dir_ / "bed_as_ckpt.h5.ckpt");
  r = run("simulate drum --resume --out '" + (dir_ / "bed_as_ckpt.h5").string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("is a bed file"), std::string::npos) << r.err;
  fs::resize_file(dir_ / "ckpt_as_bed.h5", fs::file_size(bed) / 3);
  r = run("simulate drum --bed '" + (dir_ / "ckpt_as_bed.h5").string() + "' --out '" + (dir_ / "y.h5").string() + "'");
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("ckpt_as_bed.h5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "y.h5"));
}

TEST_F(Cli, TheSetupFilesSeedHoldsUnlessSeedIsGiven) {
  // A run is a function of its setup: the setup file's seed, not the option's default, makes it.
  const fs::path setup = dir_ / "seed7.toml";
  std::ofstream(setup) << "[setup]\nkind = \"drum\"\n[protocol]\nseed = 7\n";
  const std::string base =
      "simulate drum --protocol quick --fill-mass 0.002 --fill-rate 0.1 --settle 0.02 --rotate 0.04 "
      "--frame-interval 0.01 --threads 1 --setup-file '" +
      setup.string() + "' ";
  for (const auto& [extra, seed] : {std::pair{std::string(), 7}, {std::string("--seed 3 "), 3}}) {
    const fs::path out = dir_ / ("s" + std::to_string(seed) + ".h5");
    const Result r = run(base + extra + "--out '" + out.string() + "'");
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto frames = read_all(out);
    ASSERT_FALSE(frames.empty());
    EXPECT_NE(frames.front().setup.setup_text.find("seed = " + std::to_string(seed) + "\n"), std::string::npos)
        << extra;
  }
}
