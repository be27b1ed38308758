// `flowlayer kpi incline`, run as the built executable on an incline run file written here with
// known surfaces: a heap on the plate at the tilt start (Psi_1) and a tent-shaped pile in the
// receiving bin at the end (Psi_3, its two-flank note and --profile-out).
#include "analysis/io/runfile.hpp"
#include "dem/setups/ledge.hpp"
#include "heap_frames.hpp"
#include "sim/run_meta.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `flowlayer kpi incline RUN --profile-out PROF` with its output in OUT: the exit status
/// (-1 if it did not exit normally) and the output.
std::pair<int, std::string> kpi_incline(const fs::path& run, const fs::path& prof, const fs::path& out) {
  const std::string cmd = std::string("'") + FLOWLAYER_EXE + "' kpi incline '" + run.string() + "' --profile-out '" +
                          prof.string() + "' >'" + out.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out)};
}

/// The plate at the tilt start: a plateau 60 mm high over the top bin, then a 30 deg slope.
fl::analysis::Frame plate_heap(const fl::dem::InclineParams& p) {
  return fl::test::column_heap(
      0, -p.bin_length, p.x_end(), fl::dem::kLedgeD50,
      [](double x) { return x < 0.0 ? 0.06 : std::max(0.06 - x * std::tan(30.0 * kDeg), 0.0); }, 0.0, 1);
}

TEST(InclineKpiCli, ProfileOutHoldsBothSurfacesAndATentIsReportedWithItsFlanks) {
  const fs::path dir = fs::temp_directory_path() / ("flowlayer_incline_kpi_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fl::dem::InclineParams p;  // the paper's geometry
  const std::string toml = fl::sim::to_toml(p);
  const fl::analysis::SetupMeta meta = fl::sim::incline_meta(p, toml);
  const double d = fl::dem::kLedgeD50;
  fl::analysis::Frame heap = plate_heap(p);  // at the tilt start
  heap.time = p.tilt_start();
  heap.step = 1;
  heap.setup = meta;
  // At the end: nothing on the plate; in the receiving bin a pile peaking at 35 % of its length,
  // rising at 20 deg from the upstream side and falling at 35 deg downstream.
  const double x0 = p.receiver_x0(), x1 = p.receiver_x1();
  const double xp = x0 + 0.35 * (x1 - x0), zp = -p.receiver_drop - 0.02;
  fl::analysis::Frame pile = fl::test::column_heap(
      0, x0, x1, d,
      [&](double x) { return x < xp ? zp - (xp - x) * std::tan(20.0 * kDeg) : zp - (x - xp) * std::tan(35.0 * kDeg); },
      0.0, 1, p.receiver_floor());
  pile.time = p.end_time();
  pile.step = 2;
  pile.setup = meta;
  const fs::path run = dir / "incline.h5";
  {
    fl::io::RunFileWriter w(run, meta);
    w.append(heap);
    w.append(pile);
    w.close();
  }
  const fs::path prof = dir / "profiles.csv";
  const auto [status, text] = kpi_incline(run, prof, dir / "out.txt");
  ASSERT_EQ(status, 0) << text;
  EXPECT_NE(text.find("peaks inside the Psi_3 window"), std::string::npos) << text;

  // The CSV: both surfaces; Psi_3's rows span the whole bin, in_fit marks the central 60 %.
  std::ifstream in(prof);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "run,kpi,time_s,s_m,top_m,in_fit,fit_m");
  int psi1_rows = 0, psi3_rows = 0, psi3_fit = 0;
  double s_fit_lo = 1e9, s_fit_hi = -1e9, s_lo = 1e9, s_hi = -1e9;
  std::vector<double> fit1_s, fit1_z, fit3_s, fit3_z;  // the bins flagged in_fit
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string runname, kpi, cell;
    std::getline(ss, runname, ',');
    std::getline(ss, kpi, ',');
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 5u) << line;
    if (kpi == "psi1") {
      ++psi1_rows;
      EXPECT_NEAR(v[0], p.tilt_start(), 1e-9);
      if (v[3] == 1.0) {
        fit1_s.push_back(v[1]);
        fit1_z.push_back(v[2]);
      }
    } else {
      ASSERT_EQ(kpi, "psi3");
      ++psi3_rows;
      EXPECT_NEAR(v[0], p.end_time(), 1e-9);
      s_lo = std::min(s_lo, v[1]);
      s_hi = std::max(s_hi, v[1]);
      if (v[3] == 1.0) {
        ++psi3_fit;
        fit3_s.push_back(v[1]);
        fit3_z.push_back(v[2]);
        s_fit_lo = std::min(s_fit_lo, v[1]);
        s_fit_hi = std::max(s_fit_hi, v[1]);
      }
    }
  }
  EXPECT_GT(psi1_rows, 40);  // 512 mm of surface in 3.04 mm bins, toe excluded
  const double L = x1 - x0, bin = 2.0 * d;
  EXPECT_GE(s_lo, x0);
  EXPECT_LT(s_lo, x0 + 1.5 * bin);  // a bin centre on the fit's grid
  EXPECT_LE(s_hi, x1);
  EXPECT_GT(s_hi, x1 - 1.5 * bin);
  EXPECT_GE(s_fit_lo, x0 + 0.2 * L - 1e-9);
  EXPECT_LE(s_fit_hi, x1 - 0.2 * L + 1e-9);
  EXPECT_NEAR(s_fit_lo, x0 + 0.2 * L, bin);
  EXPECT_NEAR(s_fit_hi, x1 - 0.2 * L, bin);
  EXPECT_GT(psi3_rows, psi3_fit);
  // Psi_1 is the plateau-to-toe slope; the rows flagged in_fit are the fits' own bins: a line
  // through them (least squares, computed here) gives the printed Psi_1 and Psi_3.
  EXPECT_NE(text.find("Psi_1 = 30."), std::string::npos) << text;
  auto angle = [](const std::vector<double>& xs, const std::vector<double>& zs) {
    double sx = 0, sz = 0, sxx = 0, sxz = 0;
    const auto n = static_cast<double>(xs.size());
    for (std::size_t k = 0; k < xs.size(); ++k) {
      sx += xs[k];
      sz += zs[k];
      sxx += xs[k] * xs[k];
      sxz += xs[k] * zs[k];
    }
    return std::atan(std::abs((n * sxz - sx * sz) / (n * sxx - sx * sx))) / kDeg;
  };
  const double psi1 = std::stod(text.substr(text.find("Psi_1 = ") + 8));
  const double psi3 = std::stod(text.substr(text.find("Psi_3 = ") + 8));
  EXPECT_NEAR(angle(fit1_s, fit1_z), psi1, 0.006);
  EXPECT_NEAR(angle(fit3_s, fit3_z), psi3, 0.006);
  const auto at = text.find("upstream ");
  ASSERT_NE(at, std::string::npos) << text;
  const double up = std::stod(text.substr(at + 9));
  const double down = std::stod(text.substr(text.find("downstream ") + 11));
  EXPECT_NEAR(up, 20.0, 1.5);
  EXPECT_NEAR(down, 35.0, 1.5) << text;
  // The falling flank from the window's highest bin, and where that bin lies in the receiving bin.
  const auto hi = text.find("highest at x = ");
  ASSERT_NE(hi, std::string::npos) << text;
  const double x_peak_mm = std::stod(text.substr(hi + 15));
  EXPECT_NEAR(x_peak_mm, 1e3 * xp, 1e3 * bin) << text;
  const double pct = std::stod(text.substr(text.find("mm (", hi) + 4));
  EXPECT_NEAR(pct, 35.0, 100.0 * bin / L) << text;
  const double falls = std::stod(text.substr(text.find("falls at ", hi) + 9));
  EXPECT_NEAR(falls, 35.0, 1.5) << text;
  fs::remove_all(dir);
}

// A run that ended before the material reached the receiving bin: the error names the file,
// the KPI and the frame, the exit status is non-zero, and no --profile-out file is written.
TEST(InclineKpiCli, AnEmptyReceivingBinIsAnErrorNamingTheRunAndPsi3) {
  const fs::path dir = fs::temp_directory_path() / ("flowlayer_incline_empty_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fl::dem::InclineParams p;
  const std::string toml = fl::sim::to_toml(p);
  const fl::analysis::SetupMeta meta = fl::sim::incline_meta(p, toml);
  fl::analysis::Frame heap = plate_heap(p);
  heap.setup = meta;
  const fs::path run = dir / "stopped early.h5";
  {
    fl::io::RunFileWriter w(run, meta);
    heap.time = p.tilt_start();
    heap.step = 1;
    w.append(heap);
    heap.time = p.tilt_start() + 1.0;  // the last frame: everything still on the plate
    heap.step = 2;
    w.append(heap);
    w.close();
  }
  const fs::path prof = dir / "profiles.csv";
  const auto [status, text] = kpi_incline(run, prof, dir / "out.txt");
  EXPECT_NE(status, 0) << text;
  EXPECT_NE(text.find("stopped early.h5"), std::string::npos) << text;
  EXPECT_NE(text.find("Psi_3 (the receiving bin's central 60 %)"), std::string::npos) << text;
  std::ostringstream when;
  when << "t = " << std::setprecision(4) << p.tilt_start() + 1.0 << " s";
  EXPECT_NE(text.find(when.str()), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(prof));
  fs::remove_all(dir);
}

}  // namespace
