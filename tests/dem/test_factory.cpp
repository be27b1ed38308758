// The dynamic particle factory: Table 4 mass fractions, total mass, no overlaps.
#include "dem/factory.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace fl::dem;

namespace {
// Table 4 of the paper (scale factor, mass fraction %), typed from the paper, not the code.
constexpr double kScale[6] = {0.459, 0.644, 0.913, 1.289, 1.598, 1.920};
constexpr double kFraction[6] = {3.061, 13.134, 52.559, 26.184, 3.433, 1.629};
}  // namespace

TEST(Psd, PaperPsdIsTable4) {
  const Psd p = Psd::paper_nabh4();
  ASSERT_EQ(p.classes.size(), 6u);
  EXPECT_DOUBLE_EQ(p.base_diameter, 1.862e-3);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_DOUBLE_EQ(p.classes[k].scale, kScale[k]);
    EXPECT_DOUBLE_EQ(p.classes[k].mass_fraction, kFraction[k]);
  }
}

TEST(Factory, InsertsTable4FractionsAndTheTotalMassWithoutOverlaps) {
  SystemConfig cfg;
  cfg.domain.lo = Vec3(-0.05, -0.015, -5.0);
  cfg.domain.hi = Vec3(0.05, 0.015, 0.05);
  cfg.gravity = Vec3::Zero();
  System s(cfg);
  const int m = s.add_material(Material{"NaBH4", 1047.0, 33e6, 0.227});
  s.set_timestep(0.05);
  FactoryConfig fc;
  fc.psd = Psd::paper_nabh4();
  fc.total_mass = 0.0275;
  fc.mass_rate = 0.0275;
  fc.region.lo = Vec3(-0.04, -0.01, -0.04);
  fc.region.hi = Vec3(0.04, 0.01, 0.04);
  fc.interval = 0.05;  // 1.4 g per event in 128 cm^3
  fc.material = m;
  Factory f(fc);
  std::size_t checked = 0;
  while (!f.done() && s.time() < 2.0) {
    f.insert_due(s);
    const auto& p = s.particles();
    // The new particles lie inside the region and overlap nothing.
    for (std::size_t i = checked; i < p.size(); ++i) {
      EXPECT_TRUE(fc.region.contains(p.position[i], p.radius[i]));
      for (std::size_t j = 0; j < i; ++j)
        ASSERT_GE((p.position[i] - p.position[j]).norm(), p.radius[i] + p.radius[j]) << i << " " << j;
    }
    checked = p.size();
    // Move the inserted particles out of the way (the factory alone is under test here).
    for (auto& x : s.particles_mutable().position) x.z() -= 0.1;
    s.set_timestep(0.05);
    s.run_until(s.time() + 0.05);
  }
  ASSERT_TRUE(f.done());
  const auto& p = s.particles();
  // Expected count from Table 4 independently: N = sum_k M f_k / (rho pi d_k^3 / 6).
  double n_expected = 0.0, fsum = 0.0;
  for (double fr : kFraction) fsum += fr;
  for (std::size_t k = 0; k < 6; ++k) {
    const double d = kScale[k] * 1.862e-3;
    n_expected += 0.0275 * kFraction[k] / fsum / (1047.0 * M_PI / 6.0 * d * d * d);
  }
  EXPECT_NEAR(static_cast<double>(p.size()), n_expected, 0.01 * n_expected);
  double total = 0.0;
  for (double mm : p.mass) total += mm;
  const double m_big = 1047.0 * M_PI / 6.0 * std::pow(1.920 * 1.862e-3, 3);
  EXPECT_NEAR(total, 0.0275, m_big);
  for (std::size_t k = 0; k < 6; ++k) {
    const double d = kScale[k] * 1.862e-3;
    const double mk = 1047.0 * M_PI / 6.0 * d * d * d;
    double class_mass = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::abs(2.0 * p.radius[i] - d) < 1e-12) class_mass += p.mass[i];
    EXPECT_NEAR(class_mass / total, kFraction[k] / fsum, 1.5 * mk / total) << "class " << k;
  }
}

TEST(Factory, InsertsAtTheMassRate) {
  SystemConfig cfg;
  cfg.domain.lo = Vec3::Constant(-0.1);
  cfg.domain.hi = Vec3::Constant(0.1);
  cfg.gravity = Vec3::Zero();
  System s(cfg);
  const int m = s.add_material(Material{"NaBH4", 1047.0, 33e6, 0.227});
  s.set_timestep(1e-2);
  FactoryConfig fc;
  fc.psd = Psd::paper_nabh4();
  fc.total_mass = 0.01;
  fc.mass_rate = 0.02;
  fc.region.lo = Vec3::Constant(-0.05);
  fc.region.hi = Vec3::Constant(0.05);
  fc.interval = 0.01;
  fc.material = m;
  Factory f(fc);
  // Particles fall out of the way only if stepped; the region is large, so just insert.
  while (s.time() < 0.55 - 1e-9) {
    f.insert_due(s);
    if (std::abs(s.time() - 0.2) < 1e-9) {
      // Events at 0, 0.01, ..., 0.2 s each top the inserted mass up to rate * (t + interval).
      EXPECT_NEAR(f.inserted_mass(), 0.02 * 0.21, 2e-4);
    }
    s.set_timestep(1e-2);
    s.run_until(s.time() + 1e-2);
  }
  EXPECT_TRUE(f.done());
  EXPECT_NEAR(f.end_time(), 0.5, 1e-12);
}

TEST(Factory, ImpossibleConfigurationIsNamed) {
  FactoryConfig fc;
  fc.psd = Psd::paper_nabh4();
  fc.total_mass = 0.01;
  fc.mass_rate = -1.0;
  fc.region.hi = Vec3::Constant(0.01);
  try {
    Factory f(fc);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass_rate"), std::string::npos);
  }
}

TEST(Factory, NoOverlapThroughPeriodicBoundaries) {
  // A region spanning the whole periodic width: a particle near one face must not be placed
  // overlapping another one's image through the opposite face (minimum-image distance).
  SystemConfig cfg;
  cfg.domain.lo = Vec3(0.0, 0.0, 0.0);
  cfg.domain.hi = Vec3(0.02, 0.01, 0.05);
  cfg.domain.periodic = {true, true, false};
  cfg.gravity = Vec3::Zero();
  System s(cfg);
  const int m = s.add_material(Material{"NaBH4", 1047.0, 33e6, 0.227});
  s.set_timestep(1e-3);
  FactoryConfig fc;
  fc.psd = Psd::paper_nabh4();
  fc.total_mass = 0.004;  // dense enough that face-adjacent placements happen often
  fc.mass_rate = 1.0;
  fc.region.lo = Vec3(0.0, 0.0, 0.0);
  fc.region.hi = Vec3(0.02, 0.01, 0.05);
  fc.interval = 1.0;
  fc.material = m;
  Factory f(fc);
  f.insert_due(s);
  const auto& p = s.particles();
  ASSERT_GT(p.size(), 500u);
  std::size_t straddling = 0;  // spheres cut by a periodic face: their images are neighbours
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const double r = p.radius[i];
    if (x.x() - r < 0.0 || x.x() + r > 0.02 || x.y() - r < 0.0 || x.y() + r > 0.01) ++straddling;
    for (std::size_t j = i + 1; j < p.size(); ++j)
      ASSERT_GE(cfg.domain.delta(p.position[i], p.position[j]).norm(), p.radius[i] + p.radius[j]) << i << " " << j;
  }
  EXPECT_GT(straddling, 50u);
}
