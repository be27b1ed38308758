// SJKR cohesion (dem/cohesion.hpp, LIGGGHTS documentation "gran cohesion sjkr model"): the
// attractive normal force F = k A against the area of the circle where the surfaces intersect,
// computed here from the geometry; the Coulomb limit without the cohesive part; and a sphere
// resting on a plane under gravity, which settles where the Hertz force equals m g + k A(delta)
// (the equation solved here with Boost.Math's TOMS 748); and the pull-off: a sphere pulled off
// a plane by a body force stays below the largest net attraction max_delta [k A(delta) - F_hertz]
// (found here with Boost.Math's Brent minimiser) and leaves above it.
//
// Areas by hand: two spheres of radii R_i, R_j at centre distance d meet on a circle whose
// plane lies at x = (d^2 + R_i^2 - R_j^2)/(2 d) from centre i, radius a = sqrt(R_i^2 - x^2),
// A = pi a^2. A sphere of radius R with its centre at h = R - delta above a plane meets it on
// a circle of radius sqrt(R^2 - h^2).
#include <gtest/gtest.h>

#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

#include <cmath>
#include <cstdint>
#include <utility>

#include "dem/contact.hpp"
#include "dem/system.hpp"
#include "tests/dem/two_body.hpp"

namespace {

using fl::dem::ContactForces;
using fl::dem::ContactGeometry;
using fl::dem::ContactLaw;
using fl::dem::ContactState;
using fl::dem::hertz_mindlin;
using fl::dem::make_pair_constants;
using fl::dem::PairConstants;
using fl::dem::RestitutionMapping;
using fl::dem::Vec3;
using namespace fl::dem::testing;

const Material kGlass{6.0e10, 0.25, 2500.0};
const Material kSoft{1.0e7, 0.3, 1000.0};

/// The area of the intersection circle of two spheres overlapping by delta (centre distance
/// d = R_i + R_j - delta). In long double: R_i^2 - x^2 cancels (to 7e-9 in double for
/// R_i = 3 mm, delta = 0.4 nm).
double sphere_sphere_area(double Ri, double Rj, double delta) {
  const long double ri = Ri, rj = Rj, dl = ri + rj - static_cast<long double>(delta);
  const long double x = (dl * dl + ri * ri - rj * rj) / (2.0L * dl);
  return static_cast<double>(3.14159265358979323846264338327950288L * (ri * ri - x * x));
}

/// The area of the circle where a sphere of radius R overlapping a plane by delta meets it.
double sphere_plane_area(double R, double delta) {
  const long double r = R, h = r - static_cast<long double>(delta);
  return static_cast<double>(3.14159265358979323846264338327950288L * (r * r - h * h));
}

/// Hertz elastic force 4/3 E* sqrt(R* delta) delta (no damping at rest).
double hertz_force(double E_star, double R_star, double delta) {
  return 4.0 / 3.0 * E_star * std::sqrt(R_star * delta) * delta;
}

PairConstants constants(const Material& a, const Material& b, double k, double mu_s = 0.5) {
  return make_pair_constants(a.E, a.nu, b.E, b.nu, 0.5, mu_s, 0.0, RestitutionMapping::LogFormula, k);
}

/// The law for two spheres (arm_j > 0) or a sphere on a plane (Rj = 0: arm_j = 0), at rest
/// unless v_rel is given.
ContactForces evaluate(const PairConstants& pc, double Ri, double Rj, double delta, const Vec3& v_rel = Vec3::Zero()) {
  ContactGeometry g;
  g.n = Vec3::UnitZ();
  g.delta = delta;
  g.R_star = Rj > 0.0 ? Ri * Rj / (Ri + Rj) : Ri;
  g.m_star = 1e-6;
  g.I_r = 1e-12;
  g.arm_i = Ri - 0.5 * delta;
  g.arm_j = Rj > 0.0 ? Rj - 0.5 * delta : 0.0;
  ContactState state;
  return hertz_mindlin(ContactLaw{}, pc, g, v_rel, Vec3::Zero(), 1e-7, state);
}

TEST(Cohesion, PairForceIsHertzMinusEnergyDensityTimesIntersectionArea) {
  const double k = 3.0e5;  // J/m^3
  const double E_star = effective_E(kGlass, kGlass);
  const std::pair<double, double> radii[] = {{1e-3, 1e-3}, {0.5e-3, 2e-3}, {3e-3, 0.4e-3}};
  for (const auto& [Ri, Rj] : radii) {
    const double R_star = Ri * Rj / (Ri + Rj);
    for (const double rel : {1e-6, 1e-4, 1e-2, 0.1}) {
      const double delta = rel * std::min(Ri, Rj);
      const double A = sphere_sphere_area(Ri, Rj, delta);
      const ContactForces f = evaluate(constants(kGlass, kGlass, k), Ri, Rj, delta);
      const double expected = hertz_force(E_star, R_star, delta) - k * A;
      EXPECT_NEAR(f.fn, expected, 1e-9 * (hertz_force(E_star, R_star, delta) + k * A))
          << "R_i = " << Ri << ", R_j = " << Rj << ", delta = " << delta;
      // Along the normal only, attractive: the cohesive part alone is -k A (to the rounding of
      // the elastic force it is taken from).
      const ContactForces f0 = evaluate(constants(kGlass, kGlass, 0.0), Ri, Rj, delta);
      EXPECT_NEAR(f0.fn - f.fn, k * A, 1e-9 * k * A + 1e-15 * f0.fn);
      EXPECT_NEAR(f.force_i.z(), f.fn, 1e-15 * std::abs(f.fn));
      EXPECT_EQ(f.force_i.x(), 0.0);
      EXPECT_EQ(f.force_i.y(), 0.0);
    }
  }
}

TEST(Cohesion, WallForceUsesTheCircleWhereTheSphereMeetsThePlane) {
  const double k = 1.0e5, R = 1.5e-3;
  const double E_star = effective_E(kSoft, kGlass);
  for (const double delta : {1e-9, 1e-7, 1e-5, 1e-4}) {
    const double A = sphere_plane_area(R, delta);
    const ContactForces f = evaluate(constants(kSoft, kGlass, k), R, 0.0, delta);
    const double expected = hertz_force(E_star, R, delta) - k * A;
    EXPECT_NEAR(f.fn, expected, 1e-9 * (hertz_force(E_star, R, delta) + k * A)) << "delta = " << delta;
  }
}

TEST(Cohesion, ZeroEnergyDensityAddsNothing) {
  const PairConstants a = make_pair_constants(kGlass.E, kGlass.nu, kSoft.E, kSoft.nu, 0.5, 0.5, 0.0);
  const ContactForces f = evaluate(a, 1e-3, 2e-3, 1e-6, Vec3(1e-3, 2e-3, -3e-3));
  const ContactForces g = evaluate(constants(kGlass, kSoft, 0.0), 1e-3, 2e-3, 1e-6, Vec3(1e-3, 2e-3, -3e-3));
  EXPECT_EQ(a.cohesion, 0.0);
  EXPECT_EQ(f.fn, g.fn);
  EXPECT_EQ(f.force_i, g.force_i);
}

// The Coulomb cap is mu_s times the repulsive normal force, without the cohesive part (LIGGGHTS'
// default tangential_reduce = off): a contact sliding fast in x at rest in z.
TEST(Cohesion, CoulombLimitUsesTheRepulsiveNormalForce) {
  const double k = 1.0e6, Ri = 1e-3, Rj = 1e-3, delta = 1e-5, mu_s = 0.4;
  const double E_star = effective_E(kSoft, kSoft);
  const double F_hertz = hertz_force(E_star, 0.5e-3, delta);
  const double A = sphere_sphere_area(Ri, Rj, delta);
  ASSERT_GT(k * A, F_hertz);  // the net normal force attracts: a cap on it would be zero
  const ContactForces f = evaluate(constants(kSoft, kSoft, k, mu_s), Ri, Rj, delta, Vec3(1000.0, 0.0, 0.0));
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(f.ft, mu_s * F_hertz, 1e-9 * mu_s * F_hertz);
}

// ---------------------------------------------------------------------------------------------
// A sphere resting on a plane under gravity, simulated by the System until at rest.

struct Rest {
  double overlap = 0.0;  ///< R - z after damping out
  double speed = 0.0;
};

/// A sphere of radius R at overlap delta0 on a plane at z = 0, at rest, under a body force
/// g_z per mass along z (negative: pressed on, positive: pulled off), simulated until t_end.
Rest rest_on_plane(double k, double R, double t_end, double delta0 = 1e-12, double g_z = -9.81) {
  fl::dem::SystemConfig cfg;
  cfg.gravity = Vec3(0.0, 0.0, g_z);
  cfg.domain.lo = Vec3(-0.01, -0.01, -0.005);
  cfg.domain.hi = Vec3(0.01, 0.01, 0.01);
  fl::dem::System s(cfg);
  const int m = s.add_material(fl::dem::Material{"soft", kSoft.rho, kSoft.E / (2.0 * (1.0 + kSoft.nu)), kSoft.nu});
  const int wm =
      s.add_material(fl::dem::Material{"glass", kGlass.rho, kGlass.E / (2.0 * (1.0 + kGlass.nu)), kGlass.nu});
  s.set_interaction(m, wm, fl::dem::Interaction{0.5, 0.5, 0.0, k});
  s.add_wall(fl::dem::Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ(), wm));
  s.add_particle(Vec3(0.0, 0.0, R - delta0), Vec3::Zero(), R, m);
  s.set_timestep_fraction(0.05, R, m);
  s.run_until(t_end);
  return {R - s.particles().position[0].z(), s.particles().velocity[0].norm()};
}

/// The overlap where 4/3 E* sqrt(R) delta^(3/2) = m g + k pi (R^2 - (R - delta)^2).
double equilibrium_overlap(double k, double R) {
  const double E_star = effective_E(kSoft, kGlass);
  const double mg = sphere_mass(R, kSoft.rho) * 9.81;
  const auto f = [&](double delta) { return hertz_force(E_star, R, delta) - mg - k * sphere_plane_area(R, delta); };
  std::uintmax_t iterations = 200;
  const auto [lo, hi] =
      boost::math::tools::toms748_solve(f, 1e-15, 0.5 * R, boost::math::tools::eps_tolerance<double>(50), iterations);
  return 0.5 * (lo + hi);
}

TEST(Cohesion, SphereOnAPlaneSettlesWhereHertzBalancesWeightAndCohesion) {
  const double R = 1e-3;
  // At the Hertz-only overlap k A is 1.5 and 6 times the weight: the overlap grows 3.3 and 37 times.
  for (const double k : {0.0, 5.0e4, 2.0e5}) {
    const double expected = equilibrium_overlap(k, R);
    const Rest r = rest_on_plane(k, R, 0.03);
    EXPECT_LT(r.speed, 1e-9) << "k = " << k;
    EXPECT_NEAR(r.overlap, expected, 1e-6 * expected) << "k = " << k;
    if (k == 2.0e5) {
      EXPECT_GT(r.overlap, 20.0 * equilibrium_overlap(0.0, R));
    }
  }
}

/// The net attraction k A(delta) - F_hertz(delta) of a sphere on the plane.
double net_attraction(double k, double R, double delta) {
  return k * sphere_plane_area(R, delta) - hertz_force(effective_E(kSoft, kGlass), R, delta);
}

TEST(Cohesion, PullOffNeedsMoreThanTheLargestNetAttraction) {
  const double k = 2.0e5, R = 1e-3, m = sphere_mass(R, kSoft.rho);
  // The largest net attraction and its overlap (near (pi k sqrt(R)/E*)^2 = 3.3 um, where
  // 2 pi k R = 2 E* sqrt(R delta)).
  const auto [delta_star, minus_f_max] =
      boost::math::tools::brent_find_minima([&](double delta) { return -net_attraction(k, R, delta); }, 1e-9, 1e-4, 50);
  const double f_max = -minus_f_max;
  ASSERT_GT(f_max, 10.0 * m * 9.81);  // 33 times the weight
  // Pulled with 0.9 f_max: it stays, on the stable branch (delta > delta_star) where the net
  // attraction equals the pull; started there at rest.
  const double pull = 0.9 * f_max;
  std::uintmax_t iterations = 200;
  const auto [lo, hi] =
      boost::math::tools::toms748_solve([&](double delta) { return net_attraction(k, R, delta) - pull; }, delta_star,
                                        0.5 * R, boost::math::tools::eps_tolerance<double>(50), iterations);
  const double delta_eq = 0.5 * (lo + hi);
  const Rest held = rest_on_plane(k, R, 0.02, delta_eq, pull / m);
  EXPECT_NEAR(held.overlap, delta_eq, 1e-6 * delta_eq);
  // Pulled with 1.1 f_max from the overlap of the largest attraction: it leaves the plane.
  const Rest pulled = rest_on_plane(k, R, 0.003, delta_star, 1.1 * f_max / m);
  EXPECT_LT(pulled.overlap, -0.1 * R) << "the sphere must have left the plane";
}

}  // namespace
