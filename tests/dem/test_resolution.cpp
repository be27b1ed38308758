// Contact resolution (dem/stiffest.hpp, ContactResolution): the omega_n dt the system reports
// for a loaded contact equals the Hertz value computed here from the load, and the explicit
// stability limit it is compared with (System::resolution_limit) is real — a sphere pressed on
// a wall stays at rest below it and spins up above it.
//
// Why this matters: the Rayleigh step bounds wave propagation, not the frequency of a loaded
// contact. A small sphere squeezed by a heavy one, or pressed on a steel wall, has a stiff
// tangential-rotational mode (k_t (1/m + r^2/I) = 3.5 k_t/m for a solid sphere) that the
// velocity-Verlet step stops resolving well before the normal mode does. In a 2 g drum at
// G = 3.3 MPa and 60 % of the Rayleigh time this ejected a 0.855 mm particle at 1286 m/s.
#include "dem/system.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace fl::dem;

namespace {

constexpr double kR = 4.275e-4;  // the smallest particle of the Table 4 PSD [m]
constexpr double kRho = 1047.0;
constexpr double kG = 3.3e6;
constexpr double kNu = 0.227;
constexpr double kGWall = 77e9;  // stainless steel
constexpr double kNuWall = 0.29;

/// The particle material and a steel floor z = 0 (wall 0); returns the particle material.
int add_particles_and_floor(System& s) {
  const int mp = s.add_material(Material{"NaBH4", kRho, kG, kNu});
  const int mw = s.add_material(Material{"steel", 7800.0, kGWall, kNuWall});
  s.set_interaction(mp, mp, Interaction{0.5, 0.643, 0.284});
  s.set_interaction(mp, mw, Interaction{0.5, 0.643, 0.284});
  s.add_wall(Wall::plane("floor", Vec3::Zero(), Vec3(0.0, 0.0, 1.0), mw));
  return mp;
}

struct Loaded {
  double omega_dt_expected = 0.0;
  double reported = 0.0;
  double max_spin = 0.0;  // [rad/s]
};

/// A sphere pressed on the plane z = 0 by a body force chosen so that the Hertz contact has
/// omega_n dt = target at equilibrium; it starts at the equilibrium overlap, at rest, with a
/// spin of 1e-3 rad/s. Runs `steps` steps at 60 % of the Rayleigh time.
Loaded press_on_wall(double target, RollingModel rolling, int steps) {
  SystemConfig cfg;
  cfg.law.rolling = rolling;
  cfg.threads = 1;
  cfg.domain.lo = Vec3(-0.002, -0.002, -0.001);
  cfg.domain.hi = Vec3(0.002, 0.002, 0.002);
  // The load: k_n = m target^2 / dt^2 (eq. 8: k_n = 2 E* sqrt(R delta)) -> delta -> F (eq. 2).
  const double E = 2.0 * kG * (1.0 + kNu), E_wall = 2.0 * kGWall * (1.0 + kNuWall);
  const double E_star = 1.0 / ((1.0 - kNu * kNu) / E + (1.0 - kNuWall * kNuWall) / E_wall);
  const double m = kRho * 4.0 / 3.0 * M_PI * kR * kR * kR;
  const double T_R = M_PI * kR * std::sqrt(kRho / kG) / (0.1631 * kNu + 0.8766);
  const double dt = 0.6 * T_R;
  const double k_n = m * target * target / (dt * dt);
  const double sqrt_Rd = k_n / (2.0 * E_star);
  const double delta = sqrt_Rd * sqrt_Rd / kR;
  const double F = 4.0 / 3.0 * E_star * sqrt_Rd * delta;
  cfg.gravity = Vec3(0.0, 0.0, -F / m);
  System s(cfg);
  const int mp = add_particles_and_floor(s);
  s.add_particle(Vec3(0.0, 0.0, kR - delta), Vec3::Zero(), kR, mp);
  s.set_timestep(dt);
  s.particles_mutable().angular_velocity[0] = Vec3(0.0, 1e-3, 0.0);
  Loaded out;
  out.omega_dt_expected = target;
  for (int k = 0; k < steps; ++k) {
    s.step();
    out.max_spin = std::max(out.max_spin, s.particles().angular_velocity[0].norm());
  }
  out.reported = s.contact_resolution().omega_dt;
  EXPECT_EQ(s.contact_resolution().id_a, 0);
  EXPECT_EQ(s.contact_resolution().wall, 0);
  EXPECT_EQ(s.contact_resolution().id_b, -1);
  return out;
}

}  // namespace

TEST(Resolution, ReportedOmegaDtIsTheHertzValueOfTheLoad) {
  for (double target : {0.2, 0.4}) {
    const Loaded r = press_on_wall(target, RollingModel::C, 2000);
    // At rest the overlap stays at equilibrium: the largest omega_n dt seen is the target
    // (the sphere settles from 1e-3 rad/s; the overlap moves by far less than 1 %).
    EXPECT_NEAR(r.reported, target, 0.01 * target) << "target " << target;
    EXPECT_LT(r.max_spin, 0.01);
  }
}

TEST(Resolution, ALoadedSphereIsStableBelowTheLimitAndSpinsUpAboveIt) {
  SystemConfig cfg;
  for (RollingModel model : {RollingModel::C, RollingModel::None}) {
    cfg.law.rolling = model;
    const double limit = System(cfg).resolution_limit();
    const Loaded below = press_on_wall(0.8 * limit, model, 20000);
    const Loaded above = press_on_wall(1.25 * limit, model, 20000);
    // Below: the 1e-3 rad/s perturbation decays. Above: it grows by orders of magnitude until
    // the Coulomb limit caps it (a spinning, chattering particle: the start of an ejection).
    EXPECT_LT(below.max_spin, 0.01) << "rolling model " << static_cast<int>(model);
    EXPECT_GT(above.max_spin, 10.0) << "rolling model " << static_cast<int>(model);
    EXPECT_GT(above.reported, 1.25 * limit * 0.99);
  }
}

TEST(Resolution, TheStiffestOfEqualWallContactsDoesNotDependOnTheThreads) {
  // 2500 equal spheres, apart, each pressed on the floor with the same overlap: every wall
  // contact is equally stiff, and the one reported must be the same at 1 and 2 threads (the
  // lowest particle index), whichever thread ran which part of the per-particle pass.
  for (int threads : {1, 2}) {
    SystemConfig cfg;
    cfg.threads = threads;
    cfg.gravity = Vec3(0.0, 0.0, -100.0);
    cfg.domain.lo = Vec3(-0.001, -0.001, -0.001);
    cfg.domain.hi = Vec3(0.066, 0.066, 0.002);
    System s(cfg);
    const int mp = add_particles_and_floor(s);
    for (int a = 0; a < 50; ++a)
      for (int b = 0; b < 50; ++b)
        s.add_particle(Vec3(3.0 * kR * (a + 0.5), 3.0 * kR * (b + 0.5), 0.9 * kR), Vec3::Zero(), kR, mp);
    s.set_timestep_fraction(0.6, kR, mp);
    s.step();
    const ContactResolution& r = s.contact_resolution();
    EXPECT_GT(r.omega_dt, 0.0) << threads << " thread(s)";
    EXPECT_EQ(r.wall, 0) << threads << " thread(s)";
    EXPECT_EQ(r.id_a, s.particles().id[0]) << threads << " thread(s)";
  }
}
