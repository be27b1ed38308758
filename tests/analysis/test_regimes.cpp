// Regime numbers: eq. 14 bands, eqs. 15-18 and Mellmann's ranges. Expected values come from the
// paper's §5.2 text (eq. 16, 0.56 rad/s, 5 and 6.25 rpm, rolling/transitional/cascading),
// notes/physics-facts.md §6 (Mellmann Fr for the 84 mm drum) and hand calculation.
#include "analysis/regimes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace fa = fl::analysis;

TEST(InertialNumber, MatchesHandCalculation) {
  // 2.5 * 0.5 * 0.002 / (0.01 * sqrt(9.81 * 0.01 * cos 30 deg)) = 0.857709438...
  const double theta = -30.0 * M_PI / 180.0;
  EXPECT_NEAR(fa::inertial_number(0.5, 0.002, 0.01, theta), 0.8577094383407409, 1e-12);
}

TEST(InertialNumber, CosineIsEvenAndSignOfDirectionIrrelevant) {
  const double a = fa::inertial_number(0.3, 0.001, 0.02, 0.4);
  EXPECT_DOUBLE_EQ(fa::inertial_number(0.3, 0.001, 0.02, -0.4), a);
  EXPECT_DOUBLE_EQ(fa::inertial_number(0.3, 0.001, 0.02, M_PI - 0.4), a);  // flow along -x
}

TEST(InertialNumber, DegenerateInputsGiveNaNNotInfinity) {
  EXPECT_TRUE(std::isnan(fa::inertial_number(0.3, 0.001, 0.0, 0.1)));
  EXPECT_TRUE(std::isnan(fa::inertial_number(0.3, 0.0, 0.01, 0.1)));
  EXPECT_TRUE(std::isnan(fa::inertial_number(-1.0, 0.001, 0.01, 0.1)));
}

TEST(InertialRegime, DefaultBandsOfSection51) {
  EXPECT_EQ(fa::classify_inertial(9.9e-4), fa::Regime::QuasiStatic);
  EXPECT_EQ(fa::classify_inertial(1e-3), fa::Regime::Dense);
  EXPECT_EQ(fa::classify_inertial(0.3), fa::Regime::Dense);
  EXPECT_EQ(fa::classify_inertial(0.300001), fa::Regime::Gaseous);
  EXPECT_EQ(fa::classify_inertial(std::numeric_limits<double>::quiet_NaN()), fa::Regime::Undefined);
  EXPECT_EQ(fa::to_string(fa::Regime::QuasiStatic), "quasi-static");
  EXPECT_EQ(fa::to_string(fa::Regime::Undefined), "undefined");
}

TEST(InertialRegime, BoundsAreConfigurableAndValidated) {
  const fa::InertialBounds b{1e-2, 0.1};
  EXPECT_EQ(fa::classify_inertial(5e-3, b), fa::Regime::QuasiStatic);
  EXPECT_EQ(fa::classify_inertial(0.2, b), fa::Regime::Gaseous);
  EXPECT_THROW((fa::InertialBounds{0.5, 0.1}.validate()), std::invalid_argument);
  EXPECT_THROW((fa::InertialBounds{0.0, 0.1}.validate()), std::invalid_argument);
}

TEST(Froude, PaperRangeOfEq16For84mmDrum) {
  // eq. 16: 6.9e-3 <= Fr <= 4.1e-1 over 1..60 rpm
  EXPECT_NEAR(fa::froude(fa::rpm_to_rad_s(1.0), 0.084), 6.9e-3, 0.05e-3);
  EXPECT_NEAR(fa::froude(fa::rpm_to_rad_s(60.0), 0.084), 4.1e-1, 0.05e-1);
}

TEST(Froude, MellmannConventionIsTheSquareAndMatchesNotesTable) {
  // notes/physics-facts.md §6: R = 42 mm: 10 rpm -> 4.70e-3, 60 rpm -> 0.169, 2 rpm -> 1.88e-4
  EXPECT_NEAR(fa::froude_mellmann(fa::rpm_to_rad_s(10.0), 0.084), 4.70e-3, 0.01e-3);
  EXPECT_NEAR(fa::froude_mellmann(fa::rpm_to_rad_s(60.0), 0.084), 0.169, 0.001);
  EXPECT_NEAR(fa::froude_mellmann(fa::rpm_to_rad_s(2.0), 0.084), 1.88e-4, 0.01e-4);
  const double fr = fa::froude(1.7, 0.084);
  EXPECT_NEAR(fa::froude_mellmann(1.7, 0.084), fr * fr, 1e-15);
}

TEST(CriticalSpeed, PaperValuesForSphericity085And1) {
  // §5.2: d_v = 1.8 mm, D = 84 mm: phi = 0.85 -> ~0.56 rad/s (~5 rpm); phi = 1 -> 6.25 rpm
  const double w085 = fa::critical_omega(0.0018, 0.85, 0.084);
  EXPECT_NEAR(w085, 0.56, 0.005);
  EXPECT_NEAR(fa::rad_s_to_rpm(w085), 5.3, 0.35);
  EXPECT_NEAR(fa::rad_s_to_rpm(fa::critical_omega(0.0018, 1.0, 0.084)), 6.25, 0.01);
  // eq. 17 and eq. 18 agree through eq. 15
  EXPECT_NEAR(fa::froude(w085, 0.084), fa::critical_froude(0.0018, 0.85, 0.084), 1e-12);
  EXPECT_NEAR(fa::critical_froude(0.0018, 0.85, 0.084), 2.0 * 0.0018 * 0.85 / 0.084, 1e-15);
}

TEST(DrumClassification, PaperDrumIsRollingTransitionalCascadingAt1_10_60rpm) {
  for (double phi : {0.85, 1.0}) {
    fa::DrumInput in;
    in.diameter = 0.084;
    in.d_v = 0.0018;
    in.sphericity = phi;
    EXPECT_EQ(fa::classify_drum(fa::rpm_to_rad_s(1.0), in).transition, fa::DrumTransition::Rolling) << phi;
    EXPECT_EQ(fa::classify_drum(fa::rpm_to_rad_s(10.0), in).transition, fa::DrumTransition::Transitional) << phi;
    EXPECT_EQ(fa::classify_drum(fa::rpm_to_rad_s(60.0), in).transition, fa::DrumTransition::Cascading) << phi;
  }
}

TEST(DrumClassification, TransitionalBandIsConfigurable) {
  fa::DrumInput in;
  in.diameter = 0.084;
  in.d_v = 0.0018;
  in.sphericity = 0.85;
  in.band_lo = 0.9;
  in.band_hi = 1.1;  // 10 rpm = 1.05 rad/s is then well above 1.1 * 0.557 rad/s
  EXPECT_EQ(fa::classify_drum(fa::rpm_to_rad_s(10.0), in).transition, fa::DrumTransition::Cascading);
  const auto c = fa::classify_drum(fa::rpm_to_rad_s(10.0), in);
  EXPECT_NEAR(c.band_lo, 0.9 * c.omega_c, 1e-15);
  in.band_lo = 0.0;
  EXPECT_THROW(fa::classify_drum(1.0, in), std::invalid_argument);
}

TEST(DrumClassification, MellmannRangesOnTheSquaredFroudeNumber) {
  fa::DrumInput in;
  in.diameter = 0.084;
  in.d_v = 0.0018;
  in.sphericity = 0.85;
  // 1 rpm: Fr_M = 4.7e-5 lies in slipping [0,1e-4) and slumping [1e-5,1e-3)
  auto c1 = fa::classify_drum(fa::rpm_to_rad_s(1.0), in);
  EXPECT_EQ(c1.mellmann, fa::DrumRegime::Slumping);
  ASSERT_EQ(c1.mellmann_candidates.size(), 2u);
  EXPECT_EQ(c1.mellmann_candidates[0], fa::DrumRegime::Slipping);
  // 10 rpm: 4.7e-3 lies in rolling [1e-4,1e-2) and cascading [1e-3,1e-1); split at 10^-2.5
  auto c10 = fa::classify_drum(fa::rpm_to_rad_s(10.0), in);
  ASSERT_EQ(c10.mellmann_candidates.size(), 2u);
  EXPECT_EQ(c10.mellmann_candidates[0], fa::DrumRegime::Rolling);
  EXPECT_EQ(c10.mellmann_candidates[1], fa::DrumRegime::Cascading);
  EXPECT_EQ(c10.mellmann, fa::DrumRegime::Cascading);
  // 60 rpm: 0.169 is Mellmann's cataracting range [0.1, 1)
  EXPECT_EQ(fa::classify_drum(fa::rpm_to_rad_s(60.0), in).mellmann, fa::DrumRegime::Cataracting);
  // centrifuging from Fr_M = 1: omega = sqrt(g / R)
  const double w1 = std::sqrt(9.81 / 0.042);
  EXPECT_EQ(fa::classify_drum(w1 * 1.001, in).mellmann, fa::DrumRegime::Centrifuging);
  EXPECT_EQ(fa::classify_drum(w1 * 1.001, in).transition, fa::DrumTransition::Centrifuging);
  EXPECT_EQ(fa::classify_drum(w1 * 0.999, in).mellmann, fa::DrumRegime::Cataracting);
}

TEST(DrumClassification, MellmannPickSplitsOverlapsAtGeometricMeans) {
  EXPECT_EQ(fa::mellmann_regime(5e-6), fa::DrumRegime::Slipping);
  EXPECT_EQ(fa::mellmann_regime(3.0e-4), fa::DrumRegime::Slumping);
  EXPECT_EQ(fa::mellmann_regime(3.3e-4), fa::DrumRegime::Rolling);
  EXPECT_EQ(fa::mellmann_regime(3.0e-3), fa::DrumRegime::Rolling);
  EXPECT_EQ(fa::mellmann_regime(3.3e-3), fa::DrumRegime::Cascading);
  EXPECT_EQ(fa::mellmann_regime(5e-5, true), fa::DrumRegime::Slipping);
  EXPECT_EQ(fa::mellmann_candidates(2.0).size(), 1u);
}

TEST(DrumClassification, InvalidInputIsRejectedWithTheValue) {
  fa::DrumInput in;
  in.diameter = 0.084;
  in.d_v = 0.0018;
  in.sphericity = 1.2;
  try {
    fa::classify_drum(1.0, in);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sphericity"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("1.2"), std::string::npos);
  }
  in.sphericity = 1.0;
  EXPECT_THROW(fa::classify_drum(0.0, in), std::invalid_argument);
  EXPECT_THROW(fa::classify_drum(-1.0, in), std::invalid_argument);
}
