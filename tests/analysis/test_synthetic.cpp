// The synthetic generators themselves: determinism and the geometry they promise.
#include "analysis/synthetic.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fa = fl::analysis;
namespace syn = fl::analysis::synthetic;

TEST(Synthetic, SameSeedSameFrameOtherSeedOtherFrame) {
  syn::InclineParams p;
  p.n_layer = 500;
  p.n_bed = 100;
  const fa::Frame a = syn::incline_layer(p, 42);
  const fa::Frame b = syn::incline_layer(p, 42);
  const fa::Frame c = syn::incline_layer(p, 43);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_NE(a.position, c.position);
  EXPECT_NO_THROW(a.validate("synthetic"));
}

TEST(Synthetic, RngUniformIsInRangeWithTheRightMean) {
  syn::Rng r(1);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000.0, 0.5, 0.005);
}

TEST(Synthetic, InclineLayerLiesOnTheSlopeWithBagnoldSpeeds) {
  syn::InclineParams p;
  p.n_layer = 2000;
  p.n_bed = 500;
  const fa::Frame f = syn::incline_layer(p, 1);
  const double ct = std::cos(p.theta0), st = std::sin(p.theta0);
  const double us = syn::bagnold_surface_speed(p.inertial, p.d, p.h0, p.theta0);
  for (std::size_t i = 0; i < p.n_layer; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double nu = f.position(k, 0) * st + f.position(k, 2) * ct;  // depth coordinate
    ASSERT_GE(nu, -1e-15);
    ASSERT_LE(nu, p.h0 + 1e-15);
    const double u = f.velocity.row(k).norm();
    EXPECT_NEAR(u, us * (1.0 - std::pow(1.0 - nu / p.h0, 1.5)), 1e-9 * us);
    EXPECT_NEAR(f.velocity(k, 2) / f.velocity(k, 0), -std::tan(p.theta0), 1e-9);
  }
  for (std::size_t i = p.n_layer; i < f.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    EXPECT_LT(f.position(k, 0) * st + f.position(k, 2) * ct, 0.0);
    EXPECT_EQ(f.velocity.row(k).norm(), 0.0);
  }
  EXPECT_NEAR(syn::bagnold_shape(syn::bagnold_depth(0.37)), 0.37, 1e-14);
}

TEST(Synthetic, DrumFrameBedInSolidBodyRotationLayerDownTheSurface) {
  syn::DrumParams p;
  p.n_bed = 1000;
  p.n_layer = 300;
  const fa::Frame f = syn::drum_frame(p, 3);
  for (Eigen::Index k = 0; k < f.position.rows(); ++k) {
    ASSERT_LT(std::hypot(f.position(k, 0), f.position(k, 2)), p.radius);
  }
  for (std::size_t i = 0; i < p.n_bed; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    EXPECT_NEAR(f.velocity(k, 0), p.omega * f.position(k, 2), 1e-15);
    EXPECT_NEAR(f.velocity(k, 2), -p.omega * f.position(k, 0), 1e-15);
  }
  for (std::size_t i = p.n_bed; i < f.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    EXPECT_GE(f.velocity(k, 0), 0.0);
    EXPECT_LE(f.velocity(k, 2), 0.0);
  }
  EXPECT_EQ(f.setup.kind, "drum");
  EXPECT_EQ(f.setup.drum_radius, p.radius);
}

TEST(Synthetic, RotateAboutYTurnsXTowardsZ) {
  fa::Frame f;
  f.resize(1, false);
  f.position.row(0) << 1.0, 2.0, 0.0;
  f.velocity.row(0) << 1.0, 0.0, 0.0;
  syn::rotate_about_y(f, M_PI / 2);
  EXPECT_NEAR(f.position(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(f.position(0, 2), 1.0, 1e-15);
  EXPECT_EQ(f.position(0, 1), 2.0);
  EXPECT_NEAR(f.velocity(0, 2), 1.0, 1e-15);
}
