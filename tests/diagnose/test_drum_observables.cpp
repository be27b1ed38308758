// The drum observables on synthetic beds whose surfaces and velocities are known by construction.
#include "analysis/diagnose/drum_observables.hpp"

#include "../kpi/synthetic_bed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fl::diagnose {
namespace {

using kpi::test::bed_frame;
using kpi::test::BedSpec;

constexpr double kDeg = std::numbers::pi / 180.0;

/// Two beds in one frame: `plates` at y = -4 mm and +4 mm (next to the end plates of an 8 mm wide
/// bed), `middle` at y = 0.
analysis::Frame banded(const BedSpec& plates, const BedSpec& middle) {
  const analysis::Frame a = bed_frame(plates), b = bed_frame(middle);
  analysis::Frame f;
  const std::size_t n = 2 * a.size() + b.size();
  f.resize(n, false);
  std::size_t k = 0;
  const auto put = [&](const analysis::Frame& src, double y) {
    for (std::size_t i = 0; i < src.size(); ++i, ++k) {
      const auto s = static_cast<Eigen::Index>(i), d = static_cast<Eigen::Index>(k);
      f.id[k] = static_cast<std::int64_t>(k + 1);
      f.position.row(d) = src.position.row(s);
      f.position(d, 1) = y;
      f.velocity.row(d).setZero();
      f.diameter(d) = src.diameter(s);
      f.mass(d) = src.mass(s);
    }
  };
  put(a, -4e-3);
  put(a, 4e-3);
  put(b, 0.0);
  f.setup = a.setup;
  return f;
}

TEST(DrumObservables, TheAngleNextToThePlatesAndInTheMiddleAreMeasuredApart) {
  BedSpec plates, middle;
  plates.alpha = 40.0 * kDeg;
  middle.alpha = 30.0 * kDeg;
  DrumObservables o;
  o.add(banded(plates, middle), "synthetic");
  const Observables r = o.finish("synthetic");
  // The instrument's dynamic angle over +-D/10 of a straight surface is its angle, to a pixel's
  // slope error (0.105 mm over 16.8 mm: 0.4 deg).
  EXPECT_NEAR(r.at("daor_plates"), 40.0, 0.4);
  EXPECT_NEAR(r.at("daor_middle"), 30.0, 0.4);
  EXPECT_NEAR(r.at("daor_plate_excess"), 10.0, 0.8);
  EXPECT_EQ(r.count("shell_ratio"), 0U);  // no drum speed in the frames' setup
}

TEST(DrumObservables, FreeSurfaceHeightsFollowTheBedLine) {
  BedSpec s;
  s.alpha = 35.0 * kDeg;
  s.offset = 5e-3;
  DrumObservables o;
  o.add(bed_frame(s), "synthetic");
  const Observables r = o.finish("synthetic");
  const double half = 0.5 * s.radius;
  EXPECT_NEAR(r.at("surface_mid"), 5.0, 0.1);  // mm; pixel 0.105 mm
  EXPECT_NEAR(r.at("surface_rise"), 1e3 * (s.offset + std::tan(s.alpha) * half), 0.15);
  EXPECT_NEAR(r.at("surface_fall"), 1e3 * (s.offset - std::tan(s.alpha) * half), 0.15);
}

/// Every particle moving with the shell (rigid rotation) at `fraction` of its speed.
analysis::Frame rotating(double rpm, double fraction) {
  BedSpec s;
  s.alpha = 30.0 * kDeg;
  analysis::Frame f = bed_frame(s);
  const double omega = rpm * 2.0 * std::numbers::pi / 60.0 * fraction;
  for (Eigen::Index i = 0; i < f.position.rows(); ++i) {
    f.velocity(i, 0) = omega * f.position(i, 2);  // omega y x r, r = (x, 0, z) about the axis
    f.velocity(i, 2) = -omega * f.position(i, 0);
  }
  f.setup.setup_text = "[protocol]\nrpm = " + std::to_string(rpm) + "\n";
  return f;
}

TEST(DrumObservables, TheBedAtTheShellMovesWithItOrSlips) {
  for (const double fraction : {1.0, 0.5}) {
    DrumObservables o;
    o.add(rotating(30.0, fraction), "synthetic");
    EXPECT_NEAR(o.finish("synthetic").at("shell_ratio"), fraction, 1e-12) << fraction;
  }
}

TEST(DrumObservables, TheSurfaceSpeedIsThatOfTheSurfaceParticles) {
  BedSpec s;
  s.alpha = 30.0 * kDeg;
  analysis::Frame f = bed_frame(s);
  for (Eigen::Index i = 0; i < f.position.rows(); ++i) f.velocity.row(i) << 0.06, 0.0, -0.08;  // 0.1 m/s
  DrumObservables o;
  o.add(banded(s, s), "synthetic");  // at rest
  o.add(f, "synthetic");             // 0.1 m/s, in both bands? no: one band (y = 0): the middle
  const Observables r = o.finish("synthetic");
  EXPECT_NEAR(r.at("vsurf_middle"), 0.05, 1e-12);  // mean of 0 and 0.1 over the two frames
  EXPECT_NEAR(r.at("vsurf_plates"), 0.0, 1e-12);
  EXPECT_NEAR(r.at("vsurf_plate_ratio"), 0.0, 1e-12);  // the run's means: 0 over 0.05
}

TEST(DrumObservables, ObservableNamesAreStableAndTheKpisComeFirst) {
  const auto& info = drum_observable_info();
  ASSERT_GE(info.size(), 2U);
  EXPECT_EQ(info[0].name, "coi");
  EXPECT_EQ(info[1].name, "daor");
  EXPECT_TRUE(info[0].kpi && info[1].kpi);
  for (std::size_t k = 2; k < info.size(); ++k) EXPECT_FALSE(info[k].kpi) << info[k].name;
  EXPECT_NE(find_observable("shell_ratio"), nullptr);
  EXPECT_EQ(find_observable("nope"), nullptr);
}

}  // namespace
}  // namespace fl::diagnose
