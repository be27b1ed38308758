// Heap KPIs as a library (analysis/kpi/heap.hpp): the mass-median diameter of hand-computed PSDs,
// the ledge's sAoR and the incline's Psi_1, Psi_3, gate and discharge history on hand-built
// frames with surfaces at known slopes. Expected angles are the construction's; tolerances are
// stated with the geometry that bounds them.
#include "analysis/kpi/heap.hpp"
#include "analysis/kpi/heap_run.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/runfile.hpp"
#include "sim/run_meta.hpp"
#include "sim/setup_io.hpp"
#include "tests/heap/heap_frames.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace fl::kpi {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(MassMedianDiameter, HandComputedPsd) {
  // 1, 2, 3 mm with 20, 40, 40 % by mass: the cumulative is 20 % at 1 mm and 60 % at 2 mm, so
  // 50 % lies 30/40 of the way from 1 to 2 mm: 1.75 mm.
  const std::vector<double> d{1e-3, 2e-3, 3e-3}, w{20.0, 40.0, 40.0};
  EXPECT_NEAR(mass_median_diameter(d, w), 1.75e-3, 1e-15);
  // Order and normalisation do not matter.
  const std::vector<double> d2{3e-3, 1e-3, 2e-3}, w2{0.4, 0.2, 0.4};
  EXPECT_NEAR(mass_median_diameter(d2, w2), 1.75e-3, 1e-15);
  // A first class holding half the mass or more is the median; a monodisperse PSD is its size.
  EXPECT_DOUBLE_EQ(mass_median_diameter(std::vector<double>{1e-3, 2e-3}, std::vector<double>{60.0, 40.0}), 1e-3);
  EXPECT_DOUBLE_EQ(mass_median_diameter(std::vector<double>{2e-3}, std::vector<double>{1.0}), 2e-3);
  // Empty classes are skipped: 1 and 3 mm at 25/75 %, nothing at 2 mm -> 1 + 25/75 * 2 mm.
  EXPECT_NEAR(mass_median_diameter(std::vector<double>{1e-3, 2e-3, 3e-3}, std::vector<double>{25.0, 0.0, 75.0}),
              1e-3 + 25.0 / 75.0 * 2e-3, 1e-15);
  EXPECT_THROW(mass_median_diameter(std::vector<double>{}, std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(mass_median_diameter(std::vector<double>{1e-3}, std::vector<double>{0.0}), std::invalid_argument);
  EXPECT_THROW(mass_median_diameter(std::vector<double>{-1e-3}, std::vector<double>{1.0}), std::invalid_argument);
}

TEST(MassMedianDiameter, PaperTable4IsThePapersD50) {
  // Table 4 (datasets/measured/table4_psd.csv), by hand: the cumulative is 16.195 % at
  // 0.644 x 1.862 mm and 68.754 % at 0.913 x 1.862 mm, so
  // D50 = 1.862 (0.644 + 0.269 (50 - 16.195) / 52.559) = 1.52128 mm; the paper's "1.52 mm".
  const double hand = 1.862e-3 * (0.644 + 0.269 * (50.0 - 16.195) / 52.559);
  const Psd file = load_psd(std::string(FLOWLAYER_MEASURED) + "/table4_psd.csv");
  EXPECT_NEAR(mass_median_diameter(file), hand, 1e-9);
  EXPECT_NEAR(mass_median_diameter(dem::Psd::paper_nabh4()), hand, 1e-9);
  EXPECT_NEAR(mass_median_diameter(file), 1.52e-3, 0.005e-3);
}

/// A ledge heap: columns of spheres of diameter d along y from the back plate to the ledge,
/// the top descending toward the hatch at `deg` from 2 cm above the ledge's top.
analysis::Frame ledge_heap(const dem::LedgeParams& p, double d, double deg) {
  const double yl = p.ledge_position();
  return test::column_heap(
      1, 0.0, yl, d, [&](double y) { return p.ledge_height + 0.02 + (yl - y) * std::tan(deg * kDeg); }, 0.0, 1);
}

TEST(LedgeKpi, SaorOfAHeapBuiltAtKnownSlopes) {
  const dem::LedgeParams p;  // the paper's box: ledge at y = 183 mm
  for (double deg : {25.0, 34.93, 42.0}) {
    // Spheres of 1 mm in 2 D50 bins: each bin's top is its column nearest the back plate, which
    // lies less than d from the bin's start, so each surface point is off a line parallel to
    // the heap by less than e = d tan(deg). Over the window L = 0.8 x 183 mm, a least-squares
    // slope moves by at most 3 e / L; in angle, times cos^2(deg).
    const double d = 1e-3;
    const LedgeKpi k = ledge_kpi(ledge_heap(p, d, deg), p, LedgeKpiOptions{});
    const double L = 0.8 * p.ledge_position();
    const double tol = 3.0 * d * std::tan(deg * kDeg) / L * std::pow(std::cos(deg * kDeg), 2) / kDeg;
    EXPECT_NEAR(k.saor_deg(), deg, tol) << deg;
    EXPECT_NEAR(k.window.lo, 0.1 * p.ledge_position(), 1e-12);
    EXPECT_NEAR(k.window.hi, 0.9 * p.ledge_position(), 1e-12);
    EXPECT_NEAR(k.window.bin_width, 2.0 * k.d50, 1e-15);
    EXPECT_GT(k.fit.profile.size(), 40u);
  }
  // A narrower window and given bins: the same slope.
  LedgeKpiOptions o;
  o.window_lo = 0.3;
  o.window_hi = 0.7;
  o.bin_width = 5e-3;
  const LedgeKpi k = ledge_kpi(ledge_heap(p, 1e-3, 35.0), p, o);
  EXPECT_NEAR(k.saor_deg(), 35.0, 3.0 * 1e-3 * std::tan(35.0 * kDeg) / (0.4 * p.ledge_position()) / kDeg);
  EXPECT_NEAR(k.window.bin_width, 5e-3, 0.0);
}

TEST(HeapKpis, BinsScaleWithTheD50OfTheRunsPsd) {
  // The paper's PSD: D50 = 1.52128 mm (hand-computed above), bins of 2 D50.
  const dem::LedgeParams paper;
  const LedgeKpi a = ledge_kpi(ledge_heap(paper, 1e-3, 35.0), paper, LedgeKpiOptions{});
  EXPECT_NEAR(a.d50, 1.862e-3 * (0.644 + 0.269 * (50.0 - 16.195) / 52.559), 1e-9);
  EXPECT_NEAR(a.window.bin_width, 2.0 * a.d50, 1e-15);
  // A run with 2.5 mm spheres only: D50 = 2.5 mm, bins of 5 mm, the same angle.
  dem::LedgeParams mono;
  mono.psd.base_diameter = 2.5e-3;
  mono.psd.classes = {dem::PsdClass{1.0, 1.0}};
  const LedgeKpi b = ledge_kpi(ledge_heap(mono, 2.5e-3, 35.0), mono, LedgeKpiOptions{});
  EXPECT_DOUBLE_EQ(b.d50, 2.5e-3);
  EXPECT_DOUBLE_EQ(b.window.bin_width, 5e-3);
  EXPECT_NEAR(b.saor_deg(), 35.0, 3.0 * 2.5e-3 * std::tan(35.0 * kDeg) / (0.8 * mono.ledge_position()) / kDeg);
}

TEST(LedgeKpi, FromARunFileUsesItsLastFrameAndSetup) {
  const fs::path dir = fs::temp_directory_path() / ("flowlayer_ledge_kpi_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const dem::LedgeParams p;
  const std::string toml = sim::to_toml(p);
  const analysis::SetupMeta meta = fl::sim::ledge_meta(p, toml);
  analysis::Frame early = ledge_heap(p, 1.52e-3, 20.0), final = ledge_heap(p, 1.52e-3, 35.0);
  early.time = 1.0;
  early.setup = meta;
  final.time = 5.0;
  final.step = 1;
  final.setup = meta;
  const fs::path run = dir / "ledge.h5";
  {
    io::RunFileWriter w(run, meta);
    w.append(early);
    w.append(final);
    w.close();
  }
  const LedgeKpi k = ledge_kpi(run.string(), LedgeKpiOptions{});
  EXPECT_DOUBLE_EQ(k.time, 5.0);
  EXPECT_EQ(k.particles, final.size());
  EXPECT_NEAR(k.saor_deg(), 35.0, 3.0 * 1.52e-3 * std::tan(35.0 * kDeg) / (0.8 * p.ledge_position()) / kDeg);
  // The profile rows: one per fitted bin, on the fitted line.
  const std::string rows = ledge_profile_rows("r", k);
  EXPECT_EQ(static_cast<std::size_t>(std::count(rows.begin(), rows.end(), '\n')), k.fit.profile.size());
  EXPECT_EQ(rows.substr(0, 2), "r,");
  EXPECT_EQ(std::string(kLedgeProfileHeader), "run,s_m,top_m,fit_m\n");
  // Not a ledge run: an InputError naming the file.
  analysis::SetupMeta other = meta;
  other.kind = "drum";
  final.setup = other;
  const fs::path drum = dir / "drum.h5";
  {
    io::RunFileWriter w(drum, other);
    w.append(final);
    w.close();
  }
  try {
    (void)ledge_kpi(drum.string(), LedgeKpiOptions{});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("drum.h5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is not a ledge run"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

/// The incline's plate at the tilt start: a plateau 60 mm high over the top bin, then a slope
/// of `deg` that ends where its top is 3.5 mm above the plate (just above the toe's 2 D50).
constexpr double kToe = 3.5e-3;
analysis::Frame plate_heap(const dem::InclineParams& p, double d, double deg) {
  return test::column_heap(
      0, -p.bin_length, p.x_end(), d,
      [&](double x) {
        const double z = 0.06 - std::max(x, 0.0) * std::tan(deg * kDeg);
        return z >= kToe ? z : 0.0;
      },
      0.0, 1);
}

/// A surface-frame position in the lab at time t: the plate's tilt about the pivot
/// (x_end, 0, -pivot_depth), axis +y, raising the top bin (doc/heap.md).
dem::Vec3 tilted(const dem::InclineParams& p, const dem::Vec3& s, double t) {
  const double th = p.tilt_rate_deg * std::clamp(t - p.tilt_start(), 0.0, p.tilt_time()) * kDeg;
  const dem::Vec3 c(p.x_end(), 0.0, -p.pivot_depth);
  const dem::Vec3 r = s - c;
  return c +
         dem::Vec3(r.x() * std::cos(th) + r.z() * std::sin(th), r.y(), -r.x() * std::sin(th) + r.z() * std::cos(th));
}

/// The receiving bin at the end: a pile falling toward +x at `deg` over the whole bin.
analysis::Frame receiver_pile(const dem::InclineParams& p, double d, double deg) {
  const double x0 = p.receiver_x0(), top = -p.receiver_drop - 0.01;
  return test::column_heap(
      0, x0, p.receiver_x1(), d, [&](double x) { return top - (x - x0) * std::tan(deg * kDeg); }, 0.0, 1,
      p.receiver_floor());
}

TEST(InclineKpi, Psi1Psi3AndTheDischargeHistoryOfConstructedFrames) {
  const dem::InclineParams p;  // the paper's geometry, 1.90 deg/s
  const double d = 1.52e-3;
  const double ts = p.tilt_start(), rate = p.tilt_rate_deg;
  analysis::Frame heap = plate_heap(p, d, 30.0);
  heap.time = ts;
  const double m = 1e-5;  // every sphere's mass (column_heap)
  const double total = m * static_cast<double>(heap.size());
  InclineKpiAnalysis a(p, InclineKpiOptions{}, "constructed");
  analysis::Frame before = heap;
  before.time = ts - 0.5;  // a frame before the tilt start: not part of the history
  a.add(before);
  a.add(heap);
  // Frames 1 s apart from the tilt start: the heap tilting with the plate, a fraction of its
  // spheres moved into the receiving bin (beyond any gate on the plate). Passed fractions 0, 0, 1 %, 2 %, 5 %, 50 %, 90
  // %: Psi_2 (first above 0.5 %) at 2 s; the rate peaks at 45 %/s in 4..5 s, and first reaches half of it there:
  // Psi_max at 4.5 s.
  const std::vector<double> passed{0.0, 0.0, 0.01, 0.02, 0.05, 0.5, 0.9};
  for (std::size_t k = 1; k < passed.size(); ++k) {
    analysis::Frame f = heap;
    f.time = ts + static_cast<double>(k);
    const auto n = static_cast<std::size_t>(std::llround(passed[k] * static_cast<double>(f.size())));
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      if (i < n) {
        f.position.row(r) << p.receiver_x0() + 0.05, 0.0, p.receiver_floor() + 0.02;
        continue;
      }
      const dem::Vec3 s(f.position(r, 0), f.position(r, 1), f.position(r, 2));
      const dem::Vec3 w = tilted(p, s, f.time);
      ASSERT_LT((dem::to_surface_frame(p, w, f.time) - s).norm(), 1e-12);  // the tilt as the setup has it
      f.position.row(r) << w.x(), w.y(), w.z();
    }
    if (k + 1 == passed.size()) {
      f = receiver_pile(p, d, 28.0);
      f.time = ts + static_cast<double>(k);
      // Its spheres weigh the moved mass in all.
      f.mass.setConstant(passed[k] * total / static_cast<double>(f.size()));
    }
    a.add(f);
  }
  const InclineKpi k = a.finish();
  // Psi_1: the plateau-to-toe slope. Columns of d in bins of 2 D50 ~ 2 d: each bin's top is its
  // column nearest the plateau, within d of the bin's start (e <= d tan 30 deg); the window
  // spans the slope, (60 - 3.5) mm / tan 30 deg = 98 mm, so 3 e / L bounds the slope's error
  // (the plateau edge's bin, partly on the plateau, is allowed for by doubling it).
  const double L1 = (0.06 - kToe) / std::tan(30.0 * kDeg);
  EXPECT_NEAR(k.psi1, 30.0, 2.0 * 3.0 * d * std::tan(30.0 * kDeg) / L1 * std::pow(std::cos(30.0 * kDeg), 2) / kDeg);
  EXPECT_DOUBLE_EQ(k.psi1_time, ts);
  // The gate: two D50 past the last bin of the heap (the slope's end at x = L1), within a bin.
  EXPECT_NEAR(k.gate, L1 + 2.0 * k.d50, 2.0 * k.d50);
  EXPECT_NEAR(k.heap_mass, total, 1e-12);
  // Psi_3: the central 60 % of the receiving bin (72 mm) at 28 deg, bound as for Psi_1.
  const double L3 = 0.6 * p.receiver_length;
  EXPECT_NEAR(k.psi3, 28.0, 3.0 * d * std::tan(28.0 * kDeg) / L3 * std::pow(std::cos(28.0 * kDeg), 2) / kDeg);
  EXPECT_NEAR(k.psi3_window.lo, p.receiver_x0() + 0.2 * p.receiver_length, 1e-12);
  EXPECT_NEAR(k.psi3_window.hi, p.receiver_x1() - 0.2 * p.receiver_length, 1e-12);
  EXPECT_FALSE(k.psi3_peak);     // one flank: no tent
  EXPECT_FALSE(k.psi3_falling);  // highest at the window's first bin
  // History: from the tilt start, one entry per frame, the passed mass as constructed.
  ASSERT_EQ(k.history_time.size(), passed.size());
  for (std::size_t i = 0; i < passed.size(); ++i) {
    EXPECT_DOUBLE_EQ(k.history_time[i], ts + static_cast<double>(i));
    EXPECT_NEAR(k.history_mass[i], passed[i] * total, m * 1.0) << i;
  }
  ASSERT_TRUE(k.discharge.psi2_deg);
  EXPECT_NEAR(*k.discharge.psi2_deg, 2.0 * rate, 1e-9);
  ASSERT_TRUE(k.discharge.psi_max_deg);
  EXPECT_NEAR(*k.discharge.psi_max_deg, 4.5 * rate, 1e-9);
  EXPECT_DOUBLE_EQ(k.rate, rate);
  // Profile rows: both surfaces, labelled with the source.
  EXPECT_NE(k.profile_rows.find("constructed,psi1,"), std::string::npos);
  EXPECT_NE(k.profile_rows.find("constructed,psi3,"), std::string::npos);
}

TEST(InclineKpi, ErrorsNameTheSource) {
  const dem::InclineParams p;
  {
    InclineKpiAnalysis a(p, InclineKpiOptions{}, "empty.h5");
    EXPECT_THROW((void)a.finish(), InputError);
  }
  {
    // Only a frame after the tilt start: no Psi_1.
    InclineKpiAnalysis a(p, InclineKpiOptions{}, "late.h5");
    analysis::Frame f = plate_heap(p, 1.52e-3, 30.0);
    f.time = p.tilt_start() + 1.0;
    a.add(f);
    try {
      (void)a.finish();
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("late.h5"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("tilt start"), std::string::npos) << e.what();
    }
  }
  {
    // Nothing in the receiving bin at the end: Psi_3 cannot be fitted.
    InclineKpiAnalysis a(p, InclineKpiOptions{}, "early.h5");
    analysis::Frame f = plate_heap(p, 1.52e-3, 30.0);
    f.time = p.tilt_start();
    a.add(f);
    try {
      (void)a.finish();
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("early.h5"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("Psi_3"), std::string::npos) << e.what();
    }
  }
}

TEST(InclineKpi, BinsScaleWithTheD50OfTheRunsPsd) {
  // A run with 2.5 mm spheres only: D50 = 2.5 mm, bins of 5 mm; the toe where the top falls
  // below 2 D50 = 5 mm, at x_t = 55 mm / tan 30 deg, the gate 2 D50 past the last bin before it
  // (its centre within 1.5 bins of x_t); the angles as built.
  dem::InclineParams p;
  p.psd.base_diameter = 2.5e-3;
  p.psd.classes = {dem::PsdClass{1.0, 1.0}};
  const double d = 2.5e-3;
  InclineKpiAnalysis a(p, InclineKpiOptions{}, "mono");
  analysis::Frame heap = plate_heap(p, d, 30.0);
  heap.time = p.tilt_start();
  a.add(heap);
  analysis::Frame pile = receiver_pile(p, d, 28.0);
  pile.time = p.tilt_start() + 1.0;
  a.add(pile);
  const InclineKpi k = a.finish();
  EXPECT_DOUBLE_EQ(k.d50, 2.5e-3);
  EXPECT_DOUBLE_EQ(k.psi1_window.bin_width, 5e-3);
  EXPECT_DOUBLE_EQ(k.psi3_window.bin_width, 5e-3);
  const double L1 = (0.06 - 2.0 * d) / std::tan(30.0 * kDeg);
  EXPECT_NEAR(k.gate, L1 + 2.0 * d, 1.5 * 2.0 * d);
  EXPECT_NEAR(k.psi1, 30.0, 2.0 * 3.0 * d * std::tan(30.0 * kDeg) / L1 * std::pow(std::cos(30.0 * kDeg), 2) / kDeg);
  const double L3 = 0.6 * p.receiver_length;
  EXPECT_NEAR(k.psi3, 28.0, 3.0 * d * std::tan(28.0 * kDeg) / L3 * std::pow(std::cos(28.0 * kDeg), 2) / kDeg);
}

}  // namespace
}  // namespace fl::kpi
