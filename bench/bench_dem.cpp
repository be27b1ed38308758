// flowlayer — Google Benchmark kernels of the DEM core: the contact law per pair, the wall law
// (one at a time and in AVX2 lanes), the neighbour build, and one full step of a dense bed, so
// that a regression in any of them is visible. Run: build/bench/bench_dem
// [--benchmark_filter=...]. items_per_second is pairs/s (contact law), contacts/s (wall law),
// particles/s (neighbour build) or particle-steps/s (step).
//
// The bed: spheres on a simple-cubic lattice of spacing s, radii 0.5 s x (1.0005 .. 1.005)
// (six overlapping neighbours each, about the coordination of a settled random bed), in a box
// closed by walls, under gravity, with the drum's NaBH4 material at G = 33 MPa and the drum
// time step.
#include "dem/contact.hpp"
#include "dem/neighbours.hpp"
#include "dem/pair_kernel_simd.hpp"
#include "dem/system.hpp"
#include "dem/timestep.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace {

using fl::dem::Vec3;

constexpr double kSpacing = 1.7e-3;  // about the mean diameter of the Table 4 PSD
const fl::dem::Material kNaBH4{"NaBH4", 1047.0, 33e6, 0.227};

fl::dem::ContactLaw parity_law() {
  fl::dem::ContactLaw law;
  law.history_keep_magnitude = false;
  law.rolling_stiffness = fl::dem::RollingStiffness::Epsd2;
  return law;
}

struct Lattice {
  std::vector<Vec3> x;
  std::vector<double> r;
  Vec3 lo, hi;
};

Lattice lattice(std::size_t n_target) {
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n_target))));
  Lattice l;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(1.0005, 1.005), jit(-1e-6, 1e-6);
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side && l.x.size() < n_target; ++i) {
        l.x.emplace_back((i + 0.5) * kSpacing + jit(rng), (j + 0.5) * kSpacing + jit(rng),
                         (k + 0.5) * kSpacing + jit(rng));
        l.r.push_back(0.5 * kSpacing * u(rng));
      }
  l.lo = Vec3::Zero();
  l.hi = Vec3::Constant(side * kSpacing);
  return l;
}

/// n contacts with random unit normals, overlaps of 0.5-2.5 um, relative velocities up to
/// 5 cm/s and spins up to 20 rad/s, no history yet. A pair of two particles of radius 8e-4
/// (R* = 4e-4, both arms 8e-4) or, with `wall`, a particle of radius 8e-4 on a wall (R* = r,
/// arm r - delta/2, arm_j = 0).
struct Contacts {
  std::vector<fl::dem::ContactGeometry> geo;
  std::vector<Vec3> vrel, wrel;
  std::vector<fl::dem::ContactState> st;
};
Contacts random_contacts(unsigned n, unsigned seed, bool wall) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Contacts c;
  c.geo.resize(n);
  c.vrel.resize(n);
  c.wrel.resize(n);
  c.st.resize(n);
  for (unsigned k = 0; k < n; ++k) {
    auto& g = c.geo[k];
    g.n = Vec3(u(rng), u(rng), u(rng)).normalized();
    g.delta = 1e-6 * (1.5 + u(rng));
    g.R_star = wall ? 8e-4 : 4e-4;
    g.m_star = 2e-6;
    g.I_r = wall ? 2e-12 : 1e-12;
    g.arm_i = wall ? g.R_star - 0.5 * g.delta : 8e-4;
    g.arm_j = wall ? 0.0 : 8e-4;
    c.vrel[k] = 0.05 * Vec3(u(rng), u(rng), u(rng));
    c.wrel[k] = 20.0 * Vec3(u(rng), u(rng), u(rng));
  }
  return c;
}

void BM_ContactLaw(benchmark::State& state) {
  const fl::dem::ContactLaw law = state.range(0) == 0 ? fl::dem::ContactLaw{} : parity_law();
  const fl::dem::PairConstants pc = fl::dem::make_pair_constants(
      kNaBH4.youngs_modulus(), kNaBH4.poisson, kNaBH4.youngs_modulus(), kNaBH4.poisson, 0.5, 0.643, 0.284);
  constexpr unsigned kPairs = 1024;
  Contacts c = random_contacts(kPairs, 3, false);
  const double dt = 5e-6;
  for (auto _ : state) {
    Vec3 sum = Vec3::Zero();
    for (unsigned k = 0; k < kPairs; ++k) {
      const auto out = fl::dem::hertz_mindlin(law, pc, c.geo[k], c.vrel[k], c.wrel[k], dt, c.st[k]);
      sum += out.force_i + out.torque_i;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kPairs);
  state.SetLabel(state.range(0) == 0 ? "paper law" : "LIGGGHTS-parity law");
}
BENCHMARK(BM_ContactLaw)->Arg(0)->Arg(1);

/// Wall contacts with the paper's law: one at a time (hertz_mindlin, arg 0) or in AVX2 lanes,
/// 64 per batch as System's pass queues them (simd::wall_law_avx2, arg 1). The same inputs and
/// histories for both, so their items/s (contacts/s) compare directly.
void BM_WallLaw(benchmark::State& state) {
  namespace simd = fl::dem::simd;
  const bool lanes = state.range(0) == 1;
  if (lanes && !simd::simd_kernel_available()) {
    state.SkipWithError("this CPU or build has no AVX2 kernel");
    return;
  }
  const fl::dem::ContactLaw law;
  const fl::dem::PairConstants pc =
      fl::dem::make_pair_constants(kNaBH4.youngs_modulus(), kNaBH4.poisson, 77e9, 0.29, 0.5, 0.5, 0.1);
  constexpr unsigned kBatch = simd::WallBatch::kCapacity;
  constexpr unsigned kContacts = 16 * kBatch;
  Contacts c = random_contacts(kContacts, 5, true);
  std::vector<simd::WallBatch> batches(kContacts / kBatch);
  const double dt = 5e-6;
  for (auto _ : state) {
    Vec3 sum = Vec3::Zero();
    if (!lanes) {
      for (unsigned k = 0; k < kContacts; ++k) {
        const auto out = fl::dem::hertz_mindlin(law, pc, c.geo[k], c.vrel[k], c.wrel[k], dt, c.st[k]);
        sum += out.force_i + out.torque_i;
      }
    } else {
      for (unsigned b = 0; b < batches.size(); ++b) {
        simd::WallBatch& wb = batches[b];
        for (unsigned e = 0; e < kBatch; ++e) {
          const unsigned k = b * kBatch + e;
          const auto& g = c.geo[k];
          wb.nx[e] = g.n.x();
          wb.ny[e] = g.n.y();
          wb.nz[e] = g.n.z();
          wb.delta[e] = g.delta;
          wb.R[e] = g.R_star;
          wb.Ms[e] = g.m_star;
          wb.Ir[e] = g.I_r;
          wb.arm[e] = g.arm_i;
          wb.vx[e] = c.vrel[k].x();
          wb.vy[e] = c.vrel[k].y();
          wb.vz[e] = c.vrel[k].z();
          wb.wx[e] = c.wrel[k].x();
          wb.wy[e] = c.wrel[k].y();
          wb.wz[e] = c.wrel[k].z();
          wb.pc[e] = reinterpret_cast<const double*>(&pc);    // 5 doubles, as System passes them
          wb.state[e] = reinterpret_cast<double*>(&c.st[k]);  // shear xyz, roll xyz
        }
        wb.count = kBatch;
        simd::wall_law_avx2(simd::Law::Paper, wb, dt, law.lambda_r, law.eta_r);
        for (unsigned e = 0; e < kBatch; ++e)
          sum += Vec3(wb.fx[e] + wb.tx[e], wb.fy[e] + wb.ty[e], wb.fz[e] + wb.tz[e]);
      }
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kContacts);
  state.SetLabel(lanes ? "AVX2 lanes, 64 per batch (with the queueing)" : "one at a time");
}
BENCHMARK(BM_WallLaw)->Arg(0)->Arg(1);

void BM_NeighbourBuild(benchmark::State& state) {
  const Lattice l = lattice(static_cast<std::size_t>(state.range(0)));
  fl::dem::Domain dom;
  dom.lo = l.lo - Vec3::Constant(kSpacing);
  dom.hi = l.hi + Vec3::Constant(kSpacing);
  fl::dem::NeighbourList nl;
  const double skin = 0.25 * 0.459 * 1.862e-3;
  for (auto _ : state) {
    nl.build(l.x, l.r, dom, skin);
    benchmark::DoNotOptimize(nl.pair_count());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs_per_particle"] = static_cast<double>(nl.pair_count()) / static_cast<double>(state.range(0));
}
BENCHMARK(BM_NeighbourBuild)->Arg(12677)->Arg(100000)->Unit(benchmark::kMillisecond);

/// The lattice of n spheres in a closed box of six planes (the floor turning slowly: a moving
/// wall, like the drum's), warmed by 20 steps (neighbour list, history, buffers).
std::unique_ptr<fl::dem::System> lattice_system(std::size_t n, int threads) {
  const Lattice l = lattice(n);
  fl::dem::SystemConfig cfg;
  cfg.domain.lo = l.lo - Vec3::Constant(2 * kSpacing);
  cfg.domain.hi = l.hi + Vec3::Constant(2 * kSpacing);
  cfg.law = parity_law();
  cfg.threads = threads;
  auto sys = std::make_unique<fl::dem::System>(cfg);
  const int mp = sys->add_material(kNaBH4);
  const int mw = sys->add_material({"steel", 7900.0, 77e9, 0.29});
  sys->set_interaction(mp, mp, {0.5, 0.643, 0.284});
  sys->set_interaction(mp, mw, {0.5, 0.5, 0.01});
  for (int k = 0; k < 3; ++k) {
    Vec3 nrm = Vec3::Zero();
    nrm[k] = 1.0;
    sys->add_wall(fl::dem::Wall::plane("lo" + std::to_string(k), l.lo, nrm, mw));
    sys->add_wall(fl::dem::Wall::plane("hi" + std::to_string(k), l.hi, -nrm, mw));
  }
  for (std::size_t i = 0; i < l.x.size(); ++i) sys->add_particle(l.x[i], Vec3::Zero(), l.r[i], mp);
  sys->set_timestep_fraction(0.6, 0.5 * 0.459 * 1.862e-3, mp);
  for (int k = 0; k < 20; ++k) sys->step();
  return sys;
}

/// One step per call (System::step: two parallel regions).
void BM_Step(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto sys = lattice_system(n, static_cast<int>(state.range(1)));
  for (auto _ : state) sys->step();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["contacts_per_particle"] =
      static_cast<double>(sys->last_stats().pair_contacts) / static_cast<double>(n);
}
BENCHMARK(BM_Step)->Args({12677, 1})->Args({12677, 2})->Args({100000, 1})->Unit(benchmark::kMillisecond);

/// 100 steps per call (System::advance: one parallel region per step, the same bits); items are
/// particle-steps, so its items/s compare with BM_Step's directly.
void BM_Advance100(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto sys = lattice_system(n, static_cast<int>(state.range(1)));
  for (auto _ : state) sys->advance(100);
  state.SetItemsProcessed(state.iterations() * 100 * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_Advance100)->Args({12677, 1})->Args({12677, 2})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
