// The integrator and system: Rayleigh step, energy, moving walls carrying particles,
// deterministic runs, contact history surviving neighbour rebuilds and re-sorting.
#include "dem/setups/drum.hpp"
#include "dem/system.hpp"
#include "dem/timestep.hpp"
#include "drum_helpers.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

using namespace fl::dem;

namespace {
Material nabh4() { return Material{"NaBH4", 1047.0, 33e6, 0.227}; }
}  // namespace

TEST(TimeStep, PaperPsdGivesTable5And7Steps) {
  // Tables 5 and 7: 40 % -> 3.31e-6 s, 60 % -> 4.97e-6 s for the smallest particle of Table 4
  // (scale 0.459 x 1.862 mm) with rho = 1047, G = 33 MPa, nu = 0.227.
  SystemConfig cfg;
  System s(cfg);
  const int m = s.add_material(nabh4());
  const double r_min = 0.5 * Psd::paper_nabh4().min_diameter();
  EXPECT_NEAR(r_min, 0.5 * 0.459 * 1.862e-3, 1e-15);
  s.set_timestep_fraction(0.4, r_min, m);
  EXPECT_NEAR(s.dt(), 3.31e-6, 0.005e-6);
  s.set_timestep_fraction(0.6, r_min, m);
  EXPECT_NEAR(s.dt(), 4.97e-6, 0.005e-6);
}

TEST(TimeStep, UnstableFractionIsRefusedWithTheValue) {
  System s{SystemConfig{}};
  const int m = s.add_material(nabh4());
  try {
    s.set_timestep_fraction(1.5, 4e-4, m);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
}

TEST(Materials, ImpossibleValuesAreNamed) {
  System s{SystemConfig{}};
  try {
    s.add_material(Material{"sand", 2600.0, -1.0, 0.3});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("shear_modulus"), std::string::npos) << e.what();
  }
  const int m = s.add_material(nabh4());
  EXPECT_THROW(s.set_interaction(m, m, Interaction{1.5, 0.5, 0.1}), std::invalid_argument);
}

TEST(System, ElasticBouncesConserveEnergy) {
  SystemConfig cfg;
  cfg.domain.lo = Vec3(-0.05, -0.05, -0.01);
  cfg.domain.hi = Vec3(0.05, 0.05, 0.1);
  cfg.law.rolling = RollingModel::None;
  System s(cfg);
  const int m = s.add_material(nabh4());
  const int wm = s.add_material(Material{"steel", 7900.0, 77e9, 0.29});
  s.set_interaction(m, wm, Interaction{1.0, 0.0, 0.0});
  s.add_wall(Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ(), wm));
  s.add_particle(Vec3(0.0, 0.0, 0.02), Vec3::Zero(), 0.001, m);
  s.set_timestep_fraction(0.05, 0.001, m);  // Verlet's energy error is O(dt^2)
  const auto energy = [&]() {
    const auto& p = s.particles();
    return s.kinetic_energy() + p.mass[0] * 9.81 * p.position[0].z();
  };
  const double e0 = energy();
  s.run_until(0.3);  // several bounces (first impact at ~0.06 s)
  // Compare away from a contact: elastic energy is zero then.
  while (s.last_stats().wall_contacts > 0) s.step();
  EXPECT_NEAR(energy() / e0, 1.0, 1e-4);
  EXPECT_GT(s.particles().position[0].z(), 0.001);
}

TEST(System, ParticleRestingOnTheRotatingDrumWallIsCarriedWithIt) {
  // One sphere at the bottom of a drum turning at 1 rpm: with enough wall friction and
  // rolling resistance it turns with the wall (no slip) for angles below its sliding limit.
  SystemConfig cfg;
  cfg.domain.lo = Vec3(-0.05, -0.02, -0.05);
  cfg.domain.hi = Vec3(0.05, 0.02, 0.05);
  System s(cfg);
  const int m = s.add_material(nabh4());
  const int wm = s.add_material(Material{"steel", 7900.0, 77e9, 0.29});
  s.set_interaction(m, wm, Interaction{0.5, 0.9, 0.6});
  const double omega = 2.0 * M_PI / 60.0;
  const double R = 0.042, r = 0.001;
  s.add_wall(Wall::cylinder("drum", Vec3::Zero(), Vec3::UnitY(), R, 0.0, wm)
                 .with_motion(Kinematics::rotation(Vec3::Zero(), Vec3::UnitY(), Schedule::step(0.2, omega))));
  s.add_particle(Vec3(0.0, 0.0, -(R - r)), Vec3::Zero(), r, m);
  s.set_timestep_fraction(0.6, r, m);
  s.run_until(0.2);  // settle on the wall
  s.run_until(2.2);
  const Vec3 x = s.particles().position[0];
  const double phi = std::atan2(x.x(), -x.z());  // angle from the bottom, positive toward +x
  // The wall turned by omega * 2 s = 0.2094 rad; the bottom moves toward -x.
  EXPECT_NEAR(phi, -omega * 2.0, 0.02 * omega * 2.0);
}

namespace {
/// `make()` must throw std::invalid_argument naming `field` (`what` says which input it was).
template <typename Make>
void expect_refused_naming(const std::string& field, const std::string& what, Make make) {
  try {
    make();
    ADD_FAILURE() << what << " was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Drum, TheSkinFractionReachesTheSystemAndImpossibleValuesAreNamed) {
  DrumParams p;
  p.skin_fraction = 0.4;
  EXPECT_DOUBLE_EQ(build_drum(p).system->config().skin_fraction, 0.4);
  for (double bad : {0.0, -0.1, 2.5, std::numeric_limits<double>::quiet_NaN()}) {
    p.skin_fraction = bad;
    expect_refused_naming("skin_fraction", "skin_fraction " + std::to_string(bad), [&] { (void)build_drum(p); });
  }
}

TEST(Drum, TheOuterSkinFactorReachesTheSystemAndImpossibleValuesAreNamed) {
  DrumParams p;
  p.outer_skin_factor = 3.0;
  EXPECT_DOUBLE_EQ(build_drum(p).system->config().outer_skin_factor, 3.0);
  for (double bad : {0.5, 0.0, 11.0, std::numeric_limits<double>::quiet_NaN()}) {
    p.outer_skin_factor = bad;
    expect_refused_naming("outer_skin_factor", "outer_skin_factor " + std::to_string(bad),
                          [&] { (void)build_drum(p); });
    SystemConfig cfg;
    cfg.outer_skin_factor = bad;
    expect_refused_naming("outer_skin_factor", "SystemConfig::outer_skin_factor " + std::to_string(bad),
                          [&] { System s(cfg); });
  }
}

namespace {
std::vector<double> run_small_drum(int threads, double outer_skin_factor = DrumParams{}.outer_skin_factor,
                                   bool histories = false) {
  DrumParams p = test::small_drum(threads, 0.005, 0.01, 0.01, 42);  // ~2300 particles
  p.outer_skin_factor = outer_skin_factor;
  DrumSim sim = build_drum(p);
  test::advance_drum(sim, p.end_time());
  return test::flatten(*sim.system, histories, false);
}
using test::bit_identical;
}  // namespace

TEST(System, SameSeedGivesBitIdenticalFrames) {
  const auto a = run_small_drum(1), b = run_small_drum(1);
  ASSERT_GT(a.size(), 2000u * 10u);
  EXPECT_TRUE(bit_identical(a, b));
  const auto c = run_small_drum(2), d = run_small_drum(2);
  EXPECT_TRUE(bit_identical(c, d)) << "two threads must be deterministic too";
}

TEST(System, TwoLevelNeighbourListsGiveTheOneLevelRunsBits) {
  // Filling (particles added), settling and rotating, with re-sorts every 20 builds and the
  // histories they carry: the two-level lists (outer skin 4 and 2.5 skins) must change nothing,
  // at 1 and 2 threads.
  ASSERT_GT(DrumParams{}.outer_skin_factor, 1.0) << "the drum's default should use two-level lists";
  for (int threads : {1, 2}) {
    const auto one = run_small_drum(threads, 1.0, true);
    for (double factor : {4.0, 2.5}) {
      const auto two = run_small_drum(threads, factor, true);
      EXPECT_TRUE(bit_identical(one, two))
          << threads << " thread(s), factor " << factor << ": first difference at " << test::first_difference(one, two);
    }
  }
}

TEST(System, ThreeThreadsAreDeterministicToo) {
  // Over 3000 particles, so three threads share the kernel's rows and the per-particle pass's
  // chunks (which thread takes a chunk depends on timing; its arithmetic must not), on a
  // machine that may have fewer cores than threads.
  const auto run = [] {
    DrumParams p = test::small_drum(3, 0.0072, 0.002, 0.003, 42);
    p.fill_rate = 0.6;
    p.fill_time = p.fill_mass / p.fill_rate;
    DrumSim sim = build_drum(p);
    test::advance_drum(sim, p.end_time());
    EXPECT_GE(sim.system->particles().size(), 3000u) << "too few particles for three threads";
    return test::flatten(*sim.system, true, false);
  };
  const auto a = run(), b = run();
  EXPECT_TRUE(bit_identical(a, b)) << "first difference at " << test::first_difference(a, b);
}

TEST(System, AStepFromInsideAnotherParallelRegionGivesTheSameBits) {
  // Called from inside a parallel region (nested regions inactive), the system's own region
  // gets a team of one: that thread must run both threads' kernels and the whole pass (not
  // hang waiting for a second thread, nor skip its rows), with the 2-thread run's bits.
  const auto a = run_small_drum(2);
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);
  std::vector<double> b;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    b = run_small_drum(2);
  }
  omp_set_max_active_levels(levels);
  EXPECT_TRUE(bit_identical(a, b)) << "first difference at " << test::first_difference(a, b);
}

TEST(System, ContactHistorySurvivesRebuildAndCellResort) {
  // A frictional heap: after settling, many contacts carry tangential and rolling history.
  SystemConfig cfg;
  cfg.domain.lo = Vec3(-0.01, -0.01, -0.001);
  cfg.domain.hi = Vec3(0.01, 0.01, 0.03);
  cfg.domain.periodic = {true, true, false};
  cfg.sort_every_builds = 0;
  System s(cfg);
  const int m = s.add_material(nabh4());
  s.set_interaction(m, m, Interaction{0.5, 0.6, 0.3});
  s.add_wall(Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ(), m));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.0001, 0.0001);
  for (int a = 0; a < 10; ++a)  // a jittered lattice: no initial overlaps
    for (int b = 0; b < 10; ++b)
      for (int c = 0; c < 3; ++c)
        s.add_particle(Vec3(-0.009 + 0.002 * a + jitter(rng), -0.009 + 0.002 * b + jitter(rng), 0.002 + 0.002 * c),
                       Vec3::Zero(), 0.0008, m);
  s.set_timestep_fraction(0.5, 0.0008, m);
  s.run_until(0.1);
  const auto before = s.pair_history();
  ASSERT_GT(before.size(), 100u);
  s.rebuild_neighbours_now(true);
  const auto after = s.pair_history();
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t k = 0; k < before.size(); ++k) {
    EXPECT_EQ(before[k].id_a, after[k].id_a);
    EXPECT_EQ(before[k].id_b, after[k].id_b);
    EXPECT_EQ(before[k].state.shear, after[k].state.shear);
    EXPECT_EQ(before[k].state.roll_torque, after[k].state.roll_torque);
  }
}

TEST(System, ForcesWithTwoAndThreeThreadsEqualOneThreadsToRounding) {
  // A dense, overlapping, moving lattice of 4096 spheres on a floor: each thread sums its rows'
  // contacts into its own buffer and the per-particle pass adds the buffers that cover a
  // particle. With 2 or 3 threads every particle's force and torque must be the 1-thread sum
  // up to the rounding of a different summation order (a buffer left out, or added twice,
  // would be off by a whole contact force).
  const auto forces = [](int threads) {
    SystemConfig cfg;
    cfg.domain.lo = Vec3(-0.001, -0.001, -0.001);
    cfg.domain.hi = Vec3(0.025, 0.025, 0.025);
    cfg.threads = threads;
    System s(cfg);
    const int m = s.add_material(nabh4());
    s.set_interaction(m, m, Interaction{0.5, 0.6, 0.3});
    s.add_wall(Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ(), m));
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> jitter(-0.00005, 0.00005), speed(-0.05, 0.05), radius(0.00072, 0.00082);
    for (int a = 0; a < 16; ++a)
      for (int b = 0; b < 16; ++b)
        for (int c = 0; c < 16; ++c) {
          const Vec3 x(0.0015 * a + jitter(rng), 0.0015 * b + jitter(rng), 0.0007 + 0.0015 * c + jitter(rng));
          const std::int64_t id = s.add_particle(x, Vec3(speed(rng), speed(rng), speed(rng)), radius(rng), m);
          s.particles_mutable().angular_velocity[static_cast<std::size_t>(id)] =
              Vec3(20.0 * speed(rng), 20.0 * speed(rng), 20.0 * speed(rng));
        }
    s.set_timestep_fraction(0.5, 0.00072, m);
    for (int k = 0; k < 3; ++k) s.step();
    const Particles& p = s.particles();
    std::vector<Vec3> out(2 * p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      out[2 * static_cast<std::size_t>(p.id[i])] = p.force[i];
      out[2 * static_cast<std::size_t>(p.id[i]) + 1] = p.torque[i];
    }
    EXPECT_GT(s.last_stats().pair_contacts, 4096u) << "the lattice should be overlapping";
    EXPECT_GT(s.last_stats().wall_contacts, 100u);
    return out;
  };
  const auto one = forces(1);
  double f_max = 0.0, t_max = 0.0;
  for (std::size_t k = 0; k < one.size(); k += 2) {
    f_max = std::max(f_max, one[k].norm());
    t_max = std::max(t_max, one[k + 1].norm());
  }
  ASSERT_GT(f_max, 0.0);
  for (int threads : {2, 3}) {
    const auto many = forces(threads);
    ASSERT_EQ(many.size(), one.size());
    std::size_t off = 0;
    for (std::size_t k = 0; k < one.size(); ++k) {
      const double scale = k % 2 == 0 ? f_max : t_max;
      if ((many[k] - one[k]).norm() > 1e-12 * scale) ++off;
    }
    EXPECT_EQ(off, 0u) << threads << " threads: forces or torques differ beyond rounding";
  }
}
