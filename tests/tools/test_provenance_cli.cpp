// The provenance `flowlayer simulate` stores: a tiny drum run stopped after its bed, then resumed
// with the AVX2 kernel switched off. Every file names the command that wrote it; the time step
// is checked against the frames' times and step counts, the date against the clock around the
// run, the host against gethostname(), the kernel against FLOWLAYER_SIMD, the version and the
// native flag against the build's CMake settings.
#include "analysis/io/provenance.hpp"
#include "analysis/io/reader.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

class ProvenanceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flowlayer_provenance_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  /// Runs `FLOWLAYER_EXE args` (the paths in args need no shell quoting); the exit status.
  int run(const std::string& args) const {
    const std::string cmd = std::string(FLOWLAYER_EXE) + " " + args + " >'" + (dir_ / "log.txt").string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  fs::path dir_;
};

/// Seconds since the epoch of an ISO 8601 UTC date "YYYY-MM-DDTHH:MM:SSZ" (-1 if malformed).
long long utc_seconds(const std::string& s) {
  if (!std::regex_match(s, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) return -1;
  std::tm tm{};
  tm.tm_year = std::stoi(s.substr(0, 4)) - 1900;
  tm.tm_mon = std::stoi(s.substr(5, 2)) - 1;
  tm.tm_mday = std::stoi(s.substr(8, 2));
  tm.tm_hour = std::stoi(s.substr(11, 2));
  tm.tm_min = std::stoi(s.substr(14, 2));
  tm.tm_sec = std::stoi(s.substr(17, 2));
  return static_cast<long long>(timegm(&tm));
}

std::string this_host() {
  std::array<char, 256> b{};
  return gethostname(b.data(), b.size() - 1) == 0 ? std::string(b.data()) : std::string("unknown");
}

/// dt from two frames: their time difference over their step difference.
double dt_of_frames(const fs::path& run_file) {
  auto r = fl::io::open_frames(run_file);
  fl::analysis::Frame a, b;
  EXPECT_TRUE(r->next(a) && r->next(b)) << run_file;
  return (b.time - a.time) / static_cast<double>(b.step - a.step);
}

void expect_build(const fl::io::Provenance& p) {
  EXPECT_EQ(p.version, FLOWLAYER_TEST_VERSION);
  EXPECT_FALSE(p.commit.empty());
  EXPECT_EQ(p.native_build, static_cast<bool>(FLOWLAYER_TEST_NATIVE));
  EXPECT_NE(p.compile_flags.find("-fno-math-errno"), std::string::npos) << p.compile_flags;
  EXPECT_EQ(p.native_build, p.compile_flags.find("-march=native") != std::string::npos) << p.compile_flags;
  EXPECT_EQ(p.host, this_host());
  EXPECT_EQ(p.compiler.rfind(FLOWLAYER_TEST_COMPILER_ID, 0), 0u) << p.compiler;
}

}  // namespace

TEST_F(ProvenanceCli, RunFileBedAndCheckpointNameTheirExecutionAndAResumeAddsItsOwn) {
  const std::string out = (dir_ / "run.h5").string(), bed = (dir_ / "bed.h5").string();
  const std::string first =
      "simulate drum --protocol quick --fill-mass 0.002 --fill-rate 0.1 --settle 0.1 --rotate 0.04 --seed 1 "
      "--frame-interval 0.01 --threads 1 --checkpoint-every 0 --save-bed " +
      bed + " --out " + out + " --stop-at 0.13";
  const long long t0 = static_cast<long long>(std::time(nullptr));
  ASSERT_EQ(run(first), 0);
  const fl::io::FileProvenance ckpt = fl::io::read_provenance(out + ".ckpt");
  ::setenv("FLOWLAYER_SIMD", "0", 1);
  const std::string second = "simulate drum --out " + out + " --resume --threads 1";
  const int rc = run(second);
  ::unsetenv("FLOWLAYER_SIMD");
  ASSERT_EQ(rc, 0);
  const long long t1 = static_cast<long long>(std::time(nullptr));

  const fl::io::FileProvenance p = fl::io::read_provenance(out);
  ASSERT_TRUE(p.run.has_value());
  const fl::io::Provenance& a = *p.run;
  expect_build(a);
  EXPECT_EQ(a.command, std::string(FLOWLAYER_EXE) + " " + first);
  EXPECT_EQ(a.threads, 1);
  EXPECT_TRUE((a.simd_kernel == "avx2" && a.simd_lanes == 4) || (a.simd_kernel == "scalar" && a.simd_lanes == 1))
      << a.simd_kernel << " " << a.simd_lanes;
  if (a.simd_kernel == "avx2") {
    EXPECT_NE(a.avx2_kernel_flags.find("-mno-fma"), std::string::npos) << a.avx2_kernel_flags;
  }
  const double dt = dt_of_frames(out);
  EXPECT_NEAR(a.dt, dt, 1e-9 * dt);
  const long long started = utc_seconds(a.date_utc);
  EXPECT_GE(started, t0 - 1) << a.date_utc;
  EXPECT_LE(started, t1 + 1) << a.date_utc;

  ASSERT_EQ(p.resumes.size(), 1u);
  const fl::io::Provenance& b = p.resumes[0];
  expect_build(b);
  EXPECT_EQ(b.command, std::string(FLOWLAYER_EXE) + " " + second);
  EXPECT_EQ(b.simd_kernel, "scalar") << "FLOWLAYER_SIMD=0";
  EXPECT_EQ(b.simd_lanes, 1);
  EXPECT_EQ(b.dt, a.dt);
  EXPECT_GE(utc_seconds(b.date_utc), started);

  for (const auto& [file, prov] : {std::pair{out + ".ckpt", ckpt}, std::pair{bed, fl::io::read_provenance(bed)}}) {
    ASSERT_TRUE(prov.run.has_value()) << file;
    EXPECT_EQ(prov.run->command, a.command) << file;
    EXPECT_EQ(prov.run->date_utc, a.date_utc) << file;
    EXPECT_EQ(prov.run->dt, a.dt) << file;
  }
}
