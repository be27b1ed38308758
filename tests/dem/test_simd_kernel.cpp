// The AVX2 pair kernel and wall law against the scalar ones: the same bits for positions,
// velocities, spins and pair and wall contact histories, with the paper's law in the rotating
// drum (1 and 2 threads, across neighbour rebuilds), with the LIGGGHTS-parity law in a
// two-material heap where one material pair has no rolling friction and fast impacts make
// contacts slide, and in a monolayer squeezed between walls of two materials (full batches of
// wall contacts); and with cohesion, which only the scalar kernels have, the scalar ones run.
// The reference is the scalar law, the one the contact-law tests check against
// analytical solutions.
#include "dem/pair_kernel_simd.hpp"
#include "dem/state.hpp"
#include "dem/system.hpp"
#include "drum_helpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace fl::dem;

namespace {

/// Why the two kernels cannot be compared bit for bit here, or nullptr.
const char* kernels_not_comparable() {
  if (!simd::simd_kernel_available()) return "this CPU has no AVX2: only the scalar kernel runs";
#if defined(FLOWLAYER_NATIVE_BUILD)
  return "FLOWLAYER_NATIVE build: the scalar kernel uses FMA, the AVX2 one does not";
#else
  return nullptr;
#endif
}

using test::first_difference;
/// Particles, pair histories, time, and the wall histories (particle id, wall, slot, state).
std::vector<double> flatten(const System& s) {
  std::vector<double> out = test::flatten(s, true, true);
  for (const auto& w : s.checkpoint().walls) {
    out.push_back(static_cast<double>(w.id));
    out.push_back(static_cast<double>(w.wall));
    out.push_back(static_cast<double>(w.slot));
    for (int k = 0; k < 3; ++k) out.push_back(w.state.shear[k]);
    for (int k = 0; k < 3; ++k) out.push_back(w.state.roll_torque[k]);
  }
  return out;
}

void check_drum(int threads) {
  if (const char* why = kernels_not_comparable()) GTEST_SKIP() << why;
  const DrumParams p = test::small_drum(threads, 0.0045, 0.1, 0.03, 11);  // rotating from 0.145 s
  DrumSim a = build_drum(p);
  while (a.system->time() < 0.15) {  // filled, landed, rotating from 0.145 s
    if (!a.factory->done()) a.factory->insert_due(*a.system);
    a.system->step();
  }
  const SystemState state = a.system->checkpoint();
  DrumSim v = build_drum(p);
  DrumSim s = build_drum(p);
  v.system->restore(state, true);
  s.system->restore(state, true);
  s.system->set_simd(false);
  EXPECT_STREQ(v.system->pair_kernel(), "avx2");
  EXPECT_STREQ(s.system->pair_kernel(), "scalar");
  const std::size_t builds0 = v.system->neighbour_builds();
  v.system->advance(600);
  s.system->advance(600);
  ASSERT_GT(v.system->neighbour_builds(), builds0 + 1) << "the interval must cross neighbour rebuilds";
  ASSERT_GT(v.system->last_stats().pair_contacts, 1000u);
  ASSERT_GT(v.system->last_stats().wall_contacts, 100u);
  EXPECT_EQ(first_difference(flatten(*v.system), flatten(*s.system)), -1)
      << "the AVX2 kernel differs from the scalar one (threads = " << threads << ")";
}

}  // namespace

TEST(SimdKernel, DrumWithThePapersLawIsBitIdenticalToTheScalarKernelWithOneThread) { check_drum(1); }

TEST(SimdKernel, DrumWithThePapersLawIsBitIdenticalToTheScalarKernelWithTwoThreads) { check_drum(2); }

TEST(SimdKernel, ParityLawTwoMaterialsSlidingAndNoRollingFrictionAreBitIdentical) {
  if (const char* why = kernels_not_comparable()) GTEST_SKIP() << why;
  const auto build = [](bool simd) {
    SystemConfig cfg;
    cfg.domain.lo = Vec3(-0.03, -0.03, -0.005);
    cfg.domain.hi = Vec3(0.03, 0.03, 0.08);
    cfg.law.history_keep_magnitude = false;  // LIGGGHTS' tangential history and epsd2
    cfg.law.rolling_stiffness = RollingStiffness::Epsd2;
    cfg.simd = simd;
    cfg.threads = 1;
    auto sys = std::make_unique<System>(cfg);
    const int a = sys->add_material(Material{"A", 1047.0, 3.3e6, 0.227});
    const int b = sys->add_material(Material{"B", 2500.0, 10e6, 0.3});
    const int wall = sys->add_material(Material{"steel", 7900.0, 77e9, 0.29});
    sys->set_interaction(a, a, Interaction{0.5, 0.5, 0.3});
    sys->set_interaction(a, b, Interaction{0.4, 0.2, 0.0});  // no rolling friction: the law's mu_r = 0 lanes
    sys->set_interaction(b, b, Interaction{0.7, 0.1, 0.1});  // low friction: contacts slide
    for (const int m : {a, b}) sys->set_interaction(m, wall, Interaction{0.5, 0.4, 0.2});
    sys->add_wall(Wall::plane("floor", Vec3::Zero(), Vec3::UnitZ(), wall));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // A jittered lattice (2 mm pitch, no overlaps) of mixed sizes thrown at the floor: impacts
    // at ~1 m/s, spinning particles.
    int k = 0;
    for (int iz = 0; iz < 5; ++iz)
      for (int iy = 0; iy < 15; ++iy)
        for (int ix = 0; ix < 15; ++ix, ++k) {
          const Vec3 x(-0.014 + 0.002 * ix + 1e-4 * u(rng), -0.014 + 0.002 * iy + 1e-4 * u(rng),
                       0.002 + 0.002 * iz + 1e-4 * u(rng));
          const double r = 0.0006 + 0.00015 * (1.0 + u(rng));
          sys->add_particle(x, Vec3(0.3 * u(rng), 0.3 * u(rng), -1.0 + 0.3 * u(rng)), r, k % 3 == 0 ? b : a);
        }
    auto& w = sys->particles_mutable().angular_velocity;
    for (auto& wi : w) wi = Vec3(200.0 * u(rng), 200.0 * u(rng), 200.0 * u(rng));
    sys->set_timestep_fraction(0.3, 0.0006, a);
    return sys;
  };
  auto v = build(true);
  auto s = build(false);
  EXPECT_STREQ(v->pair_kernel(), "avx2");
  EXPECT_STREQ(s->pair_kernel(), "scalar");
  std::size_t most = 0;
  for (int block = 0; block < 60; ++block) {  // 0.06 s: the lattice lands and heaps
    v->run_until(v->time() + 1e-3);
    s->run_until(s->time() + 1e-3);
    most = std::max(most, v->last_stats().pair_contacts);
  }
  ASSERT_GT(most, 600u) << "the heap must have formed (1125 particles)";
  EXPECT_EQ(first_difference(flatten(*v), flatten(*s)), -1) << "the AVX2 kernel differs from the scalar one";
}

TEST(SimdKernel, WallContactsInAVX2LanesAreBitIdenticalIncludingFullBatchesAndTwoWallMaterials) {
  // A monolayer of 2,025 spinning, sliding spheres squeezed between a floor (one half steel, one
  // half glass) and a steel ceiling: two wall contacts per sphere. With one thread a pass chunk
  // holds ~127 spheres, so more wall contacts than one batch of the vector wall law holds (64);
  // the lanes mix pair constants (glass without rolling friction) and sliding contacts. Also
  // with periodic x and y, where the pair kernel is the scalar one and the wall law still runs
  // in lanes.
  if (const char* why = kernels_not_comparable()) GTEST_SKIP() << why;
  constexpr double r = 0.0007;
  for (const bool periodic : {false, true}) {
    const auto build = [periodic](bool simd) {
      SystemConfig cfg;
      cfg.domain.lo = Vec3(-0.05, -0.05, -0.005);
      cfg.domain.hi = Vec3(0.05, 0.05, 0.01);
      cfg.domain.periodic = {periodic, periodic, false};
      cfg.simd = simd;
      cfg.threads = 1;
      auto sys = std::make_unique<System>(cfg);
      const int a = sys->add_material(Material{"A", 1047.0, 3.3e6, 0.227});
      const int steel = sys->add_material(Material{"steel", 7900.0, 77e9, 0.29});
      const int glass = sys->add_material(Material{"glass", 2500.0, 60e9, 0.23});
      sys->set_interaction(a, a, Interaction{0.5, 0.5, 0.3});
      sys->set_interaction(a, steel, Interaction{0.5, 0.2, 0.2});  // low friction: wall contacts slide
      sys->set_interaction(a, glass, Interaction{0.6, 0.6, 0.0});  // no rolling friction on glass
      sys->add_wall(
          Wall::rectangle("steel floor", Vec3(-0.025, 0.0, 0.0), Vec3::UnitZ(), Vec3::UnitX(), 0.025, 0.05, steel));
      sys->add_wall(
          Wall::rectangle("glass floor", Vec3(0.025, 0.0, 0.0), Vec3::UnitZ(), Vec3::UnitX(), 0.025, 0.05, glass));
      sys->add_wall(Wall::plane("ceiling", Vec3(0.0, 0.0, 1.99 * r), -Vec3::UnitZ(), steel));  // 0.5 % overlaps
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      for (int iy = 0; iy < 45; ++iy)
        for (int ix = 0; ix < 45; ++ix) {
          const Vec3 x(-0.0445 + 0.002 * ix + 1e-4 * u(rng), -0.0445 + 0.002 * iy + 1e-4 * u(rng), 0.995 * r);
          sys->add_particle(x, Vec3(0.2 * u(rng), 0.2 * u(rng), 0.0), r, a);
        }
      auto& w = sys->particles_mutable().angular_velocity;
      for (auto& wi : w) wi = Vec3(300.0 * u(rng), 300.0 * u(rng), 300.0 * u(rng));
      sys->set_timestep_fraction(0.3, r, a);
      return sys;
    };
    auto v = build(true);
    auto s = build(false);
    EXPECT_STREQ(v->pair_kernel(), periodic ? "scalar" : "avx2");
    std::size_t least = SIZE_MAX;
    for (int block = 0; block < 40; ++block) {
      v->advance(10);
      s->advance(10);
      least = std::min(least, v->last_stats().wall_contacts);
    }
    ASSERT_GT(least, 3500u) << "the monolayer must stay squeezed between floor and ceiling";
    EXPECT_EQ(first_difference(flatten(*v), flatten(*s)), -1)
        << "the AVX2 wall law differs from the scalar one (periodic x, y: " << periodic << ")";
  }
}

TEST(SimdKernel, CohesionRunsTheScalarKernelsForPairsAndWalls) {
  // The AVX2 kernels have no cohesion: with k > 0 on any pair the System runs the scalar pair
  // kernel and wall law whatever its switch says, so the switch changes no bit of the run.
  if (const char* why = kernels_not_comparable()) GTEST_SKIP() << why;
  DrumParams p = test::small_drum(1, 0.002, 0.12, 0.01, 9);
  EXPECT_STREQ(build_drum(p).system->pair_kernel(), "avx2");
  p.particle_particle.cohesion_energy_density = 2.0e4;
  p.particle_drum.cohesion_energy_density = 1.0e4;
  p.particle_plates.cohesion_energy_density = 5.0e3;
  DrumSim v = build_drum(p);
  DrumSim s = build_drum(p);
  s.system->set_simd(false);
  EXPECT_STREQ(v.system->pair_kernel(), "scalar");
  test::advance_drum(v, p.end_time());
  test::advance_drum(s, p.end_time());
  ASSERT_GT(v.system->last_stats().pair_contacts, 500u);
  ASSERT_GT(v.system->last_stats().wall_contacts, 50u);
  EXPECT_EQ(first_difference(flatten(*v.system), flatten(*s.system)), -1);
  // Only one wall pair with cohesion is enough.
  p.particle_particle.cohesion_energy_density = 0.0;
  p.particle_drum.cohesion_energy_density = 0.0;
  EXPECT_STREQ(build_drum(p).system->pair_kernel(), "scalar");
}

TEST(SimdKernel, RollingModelsOtherThanCRunTheScalarKernelsAndEpsd2IsTheParityLawBitForBit) {
  // The AVX2 kernels implement rolling model C only: A, epsd2, epsd3 and none run the scalar
  // pair kernel and wall law. epsd2 with the projected history is the LIGGGHTS-parity law (model
  // C with rolling_stiffness epsd2, which runs in AVX2 lanes): the same run, bit for bit.
  if (const char* why = kernels_not_comparable()) GTEST_SKIP() << why;
  DrumParams p = test::small_drum(1, 0.002, 0.12, 0.01, 9);
  for (RollingModel m : {RollingModel::A, RollingModel::Epsd2, RollingModel::Epsd3, RollingModel::None}) {
    DrumParams q = p;
    q.law.rolling = m;
    EXPECT_STREQ(build_drum(q).system->pair_kernel(), "scalar");
  }
  p.law.history_keep_magnitude = false;
  DrumParams parity = p;
  parity.law.rolling_stiffness = RollingStiffness::Epsd2;
  p.law.rolling = RollingModel::Epsd2;
  DrumSim v = build_drum(parity);
  DrumSim s = build_drum(p);
  EXPECT_STREQ(v.system->pair_kernel(), "avx2");
  test::advance_drum(v, p.end_time());
  test::advance_drum(s, p.end_time());
  ASSERT_GT(s.system->last_stats().pair_contacts, 300u);
  ASSERT_GT(s.system->last_stats().wall_contacts, 30u);
  EXPECT_EQ(first_difference(flatten(*v.system), flatten(*s.system)), -1);
}

TEST(SimdKernel, TheEnvironmentSwitchTakesZeroOrOneAndNamesABadValue) {
  // Each test runs in its own process (gtest_discover_tests), so the variable stays here.
  ::setenv("FLOWLAYER_SIMD", "0", 1);
  EXPECT_STREQ(System(SystemConfig{}).pair_kernel(), "scalar");
  ::setenv("FLOWLAYER_SIMD", "off", 1);
  try {
    System s{SystemConfig{}};
    ADD_FAILURE() << "FLOWLAYER_SIMD=off was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("FLOWLAYER_SIMD"), std::string::npos) << what;
    EXPECT_NE(what.find("'off'"), std::string::npos) << what;
  }
  ::setenv("FLOWLAYER_SIMD", "1", 1);
  EXPECT_NO_THROW(System{SystemConfig{}});
  ::unsetenv("FLOWLAYER_SIMD");
}
