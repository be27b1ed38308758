// The force pass's results pinned bit for bit: FNV-1a 64 hashes of the complete state
// (positions, velocities, spins, pair and wall histories, time), the last step's contact counts
// and the stiffest contact, after short runs along every path of System's force pass: the AVX2
// and the scalar pair kernel and wall law, the generic scalar kernel (rolling model A), cohesion,
// static end plates, a periodic domain, 1 and 2 threads, step() and advance(), rebuilds, cell
// re-sorts and a particle removal. The expected values were recorded from the force pass as one
// function (commit a3e1152), before it was split into its parts; the AVX2 and the scalar kernel
// give the same bits, so they hold on CPUs without AVX2. A FLOWLAYER_NATIVE build has other last
// bits and skips them.
#include "dem/setups/drum.hpp"
#include "dem/state.hpp"
#include "dem/system.hpp"
#include "drum_helpers.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace fl::dem;

namespace {

/// FNV-1a 64 over the bytes of the doubles (the hash of bench_drum_side's "state hash").
std::uint64_t fnv1a(const std::vector<double>& values) {
  std::uint64_t h = 1469598103934665603ull;
  for (const double d : values) {
    std::uint64_t b = 0;
    std::memcpy(&b, &d, sizeof b);
    for (int k = 0; k < 8; ++k) h = (h ^ ((b >> (8 * k)) & 0xffu)) * 1099511628211ull;
  }
  return h;
}

/// Particles, pair and wall histories, time, the last step's counts and the stiffest contact.
std::vector<double> state_of(const System& s) {
  std::vector<double> out = test::flatten(s, true, true);
  for (const auto& w : s.checkpoint().walls) {
    out.push_back(static_cast<double>(w.id));
    out.push_back(static_cast<double>(w.wall));
    out.push_back(static_cast<double>(w.slot));
    for (int k = 0; k < 3; ++k) out.push_back(w.state.shear[k]);
    for (int k = 0; k < 3; ++k) out.push_back(w.state.roll_torque[k]);
  }
  out.push_back(static_cast<double>(s.last_stats().pair_contacts));
  out.push_back(static_cast<double>(s.last_stats().wall_contacts));
  const ContactResolution& r = s.contact_resolution();
  out.insert(out.end(), {r.omega_dt, r.time, static_cast<double>(r.id_a), static_cast<double>(r.id_b),
                         static_cast<double>(r.wall)});
  return out;
}

std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

const char* bits_not_comparable() {
#if defined(FLOWLAYER_NATIVE_BUILD)
  return "FLOWLAYER_NATIVE build: other last bits than the portable build that recorded the hashes";
#else
  return nullptr;
#endif
}

/// The small drum (about 2,100 particles) filled, landed and turning from 0.145 s, at 2 threads.
const SystemState& filled_drum() {
  static const SystemState state = [] {
    const DrumParams p = test::small_drum(2, 0.0045, 0.1, 0.03, 11);
    DrumSim a = build_drum(p);
    test::advance_drum(a, 0.15);
    return a.system->checkpoint();
  }();
  return state;
}

/// A variant of the drum restored from the filled one (forces recomputed unless `use_forces`).
DrumSim drum_variant(DrumParams p, bool use_forces) {
  DrumSim d = build_drum(p);
  d.system->restore(filled_drum(), use_forces);
  return d;
}

DrumParams drum_params(int threads) { return test::small_drum(threads, 0.0045, 0.1, 0.03, 11); }

void expect_hash(const System& s, std::uint64_t expected, const char* what) {
  EXPECT_EQ(hex(fnv1a(state_of(s))), hex(expected)) << what;
}

TEST(ForcePassBits, TheFilledDrumIsTheRecordedOne) {
  if (const char* why = bits_not_comparable()) GTEST_SKIP() << why;
  DrumSim d = drum_variant(drum_params(2), true);
  EXPECT_GT(d.system->particles().size(), 2000u);
  EXPECT_EQ(hex(fnv1a(test::flatten(*d.system, true, true))), hex(0xb7efd0a0d8005736ull));
}

TEST(ForcePassBits, PapersLawOneThreadSingleSteps) {
  if (const char* why = bits_not_comparable()) GTEST_SKIP() << why;
  DrumSim d = drum_variant(drum_params(1), true);
  for (int k = 0; k < 400; ++k) d.system->step();
  ASSERT_GT(d.system->last_stats().wall_contacts, 100u);
  expect_hash(*d.system, 0x77dfe9a0cc6e1476ull, "paper's law, 1 thread, step()");
}

TEST(ForcePassBits, PapersLawTwoThreadsAdvanceAndRemovalBothKernels) {
  if (const char* why = bits_not_comparable()) GTEST_SKIP() << why;
  for (const bool simd : {true, false}) {
    DrumSim d = drum_variant(drum_params(2), true);
    d.system->set_simd(simd);
    const std::size_t builds0 = d.system->neighbour_builds();
    d.system->advance(600);
    ASSERT_GT(d.system->neighbour_builds(), builds0 + 1) << "the run must cross neighbour rebuilds";
    std::vector<char> remove(d.system->particles().size(), 0);
    for (std::size_t i = 0; i < remove.size(); i += 40) remove[i] = 1;  // (2,000 left: still 2 threads)
    d.system->remove_particles(remove);
    d.system->advance(200);
    ASSERT_GE(d.system->particles().size(), 2000u);
    expect_hash(*d.system, 0x8d52cac326b80d52ull,
                simd ? "paper's law, 2 threads, AVX2 kernel" : "paper's law, 2 threads, scalar");
  }
}

TEST(ForcePassBits, ParityLawTwoThreads) {
  if (const char* why = bits_not_comparable()) GTEST_SKIP() << why;
  DrumParams p = drum_params(2);
  p.law.history_keep_magnitude = false;
  p.law.rolling_stiffness = RollingStiffness::Epsd2;
  DrumSim d = drum_variant(p, false);
  d.system->advance(500);
  expect_hash(*d.system, 0x99ed898b7e0e6022ull, "parity law, 2 threads");
}

TEST(ForcePassBits, CohesionTwoThreads) {
  if (const char* why = bits_not_comparable()) GTEST_SKIP() << why;
  DrumParams p = drum_params(2);
  p.particle_particle.cohesion_energy_density = 2.0e4;
  p.particle_drum.cohesion_energy_density = 1.0e4;
  p.particle_plates.cohesion_energy_density = 5.0e3;
  DrumSim d = drum_variant(p, false);
  ASSERT_STREQ(d.system->pair_kernel(), "scalar");
  d.system->advance(500);
  expect_hash(*d.system, 0x76f1043a4dcb1512ull, "cohesion, 2 threads");
}

TEST(ForcePassBits, RollingModelAOneThread) {
  if (const char* why = bits_not_comparable()) GTEST_SKIP() << why;
  DrumParams p = drum_params(1);
  p.law.rolling = RollingModel::A;
  DrumSim d = drum_variant(p, false);
  ASSERT_STREQ(d.system->pair_kernel(), "scalar");
  d.system->advance(500);
  expect_hash(*d.system, 0xd6f383b54825b6e8ull, "rolling model A, 1 thread");
}

TEST(ForcePassBits, StaticEndPlatesTwoThreads) {
  if (const char* why = bits_not_comparable()) GTEST_SKIP() << why;
  DrumParams p = drum_params(2);
  p.end_plates = EndPlates::Static;
  DrumSim d = drum_variant(p, true);
  d.system->advance(500);
  expect_hash(*d.system, 0xed6d5decfe66b5d5ull, "static end plates, 2 threads");
}

TEST(ForcePassBits, PeriodicMonolayerBetweenTwoFloorsAndACeiling) {
  // Periodic x and y: the periodic scalar pair kernel, the wall law in lanes where the CPU has
  // AVX2; two wall materials, one without rolling friction.
  if (const char* why = bits_not_comparable()) GTEST_SKIP() << why;
  constexpr double r = 0.0007;
  SystemConfig cfg;
  cfg.domain.lo = Vec3(-0.05, -0.05, -0.005);
  cfg.domain.hi = Vec3(0.05, 0.05, 0.01);
  cfg.domain.periodic = {true, true, false};
  cfg.threads = 2;
  System s(cfg);
  const int a = s.add_material(Material{"A", 1047.0, 3.3e6, 0.227});
  const int steel = s.add_material(Material{"steel", 7900.0, 77e9, 0.29});
  const int glass = s.add_material(Material{"glass", 2500.0, 60e9, 0.23});
  s.set_interaction(a, a, Interaction{0.5, 0.5, 0.3});
  s.set_interaction(a, steel, Interaction{0.5, 0.2, 0.2});
  s.set_interaction(a, glass, Interaction{0.6, 0.6, 0.0});
  s.add_wall(Wall::rectangle("steel floor", Vec3(-0.025, 0.0, 0.0), Vec3::UnitZ(), Vec3::UnitX(), 0.025, 0.05, steel));
  s.add_wall(Wall::rectangle("glass floor", Vec3(0.025, 0.0, 0.0), Vec3::UnitZ(), Vec3::UnitX(), 0.025, 0.05, glass));
  s.add_wall(Wall::plane("ceiling", Vec3(0.0, 0.0, 1.99 * r), -Vec3::UnitZ(), steel));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int iy = 0; iy < 45; ++iy)
    for (int ix = 0; ix < 45; ++ix) {
      const Vec3 x(-0.0445 + 0.002 * ix + 1e-4 * u(rng), -0.0445 + 0.002 * iy + 1e-4 * u(rng), 0.995 * r);
      s.add_particle(x, Vec3(0.2 * u(rng), 0.2 * u(rng), 0.0), r, a);
    }
  for (auto& wi : s.particles_mutable().angular_velocity) wi = Vec3(300.0 * u(rng), 300.0 * u(rng), 300.0 * u(rng));
  s.set_timestep_fraction(0.3, r, a);
  s.advance(300);
  ASSERT_GT(s.last_stats().wall_contacts, 3500u);
  expect_hash(s, 0x5cadff5231ad58bcull, "periodic monolayer, 2 threads");
}

}  // namespace
