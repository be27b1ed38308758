// Every neighbour structure equals a brute-force N^2 search, periodic images included.
#include "dem/neighbours.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <string>

using namespace fl::dem;

namespace {
struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> r;
};
Cloud random_cloud(std::size_t n, const Domain& d, std::uint64_t seed, double rmin, double rmax) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = d.lo[k] + (d.hi[k] - d.lo[k]) * u(rng);
    c.x.push_back(p);
    c.r.push_back(rmin + (rmax - rmin) * u(rng));
  }
  return c;
}
std::set<std::pair<std::uint32_t, std::uint32_t>> as_set(const NeighbourList& nl) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  for (std::size_t k = 0; k < nl.pair_count(); ++k) s.emplace(nl.pair_i()[k], nl.pair_j()[k]);
  return s;
}
}  // namespace

class NeighbourPeriodicity : public ::testing::TestWithParam<std::array<bool, 3>> {};

TEST_P(NeighbourPeriodicity, CellListEqualsBruteForce) {
  Domain d;
  d.lo = Vec3(0.0, -0.01, 0.0);
  d.hi = Vec3(0.03, 0.01, 0.025);
  d.periodic = GetParam();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Cloud c = random_cloud(1500, d, seed, 0.0004, 0.0018);
    const double skin = 0.0003;
    NeighbourList nl;
    nl.build(c.x, c.r, d, skin);
    const auto bf = brute_force_pairs(c.x, c.r, d, skin);
    const std::set<std::pair<std::uint32_t, std::uint32_t>> expected(bf.begin(), bf.end());
    EXPECT_EQ(bf.size(), expected.size());
    EXPECT_EQ(nl.pair_count(), expected.size()) << "duplicates or misses";
    EXPECT_EQ(as_set(nl), expected);
    for (std::size_t k = 0; k < nl.pair_count(); ++k) EXPECT_LT(nl.pair_i()[k], nl.pair_j()[k]);
  }
}

INSTANTIATE_TEST_SUITE_P(AllAxes, NeighbourPeriodicity,
                         ::testing::Values(std::array<bool, 3>{false, false, false},
                                           std::array<bool, 3>{true, false, false},
                                           std::array<bool, 3>{false, true, false},
                                           std::array<bool, 3>{false, false, true},
                                           std::array<bool, 3>{true, true, true}));

TEST(Neighbours, OneListRebuiltForDenserAndSparserCloudsEqualsBruteForce) {
  // The search keeps its per-thread pair buffers between builds (they only grow, their tail is
  // scratch): a list rebuilt for clouds with many more and then fewer pairs must hold exactly
  // the new pairs each time, at 1 and 2 threads.
  Domain d;
  d.lo = Vec3(0.0, 0.0, 0.0);
  d.hi = Vec3(0.02, 0.02, 0.02);
  for (int threads : {1, 2}) {
    NeighbourList nl;
    std::uint64_t seed = 10;
    for (std::size_t n : {300u, 4000u, 800u, 5000u, 50u}) {
      const Cloud c = random_cloud(n, d, ++seed, 0.0002, 0.0012);
      nl.build(c.x, c.r, d, 0.0002, threads);
      const auto bf = brute_force_pairs(c.x, c.r, d, 0.0002);
      const std::set<std::pair<std::uint32_t, std::uint32_t>> expected(bf.begin(), bf.end());
      ASSERT_EQ(nl.pair_count(), expected.size()) << n << " particles, " << threads << " thread(s)";
      EXPECT_EQ(as_set(nl), expected) << n << " particles, " << threads << " thread(s)";
    }
  }
}

TEST(Neighbours, PeriodicImagePairAcrossTheBoundaryIsFound) {
  Domain d;
  d.lo = Vec3::Zero();
  d.hi = Vec3(0.02, 0.02, 0.02);
  d.periodic = {false, true, false};
  const std::vector<Vec3> x{Vec3(0.01, 0.0005, 0.01), Vec3(0.01, 0.0195, 0.01)};  // 1 mm apart through y
  const std::vector<double> r{0.0006, 0.0006};
  NeighbourList nl;
  nl.build(x, r, d, 0.0001);
  ASSERT_EQ(nl.pair_count(), 1u);
  EXPECT_NEAR(d.delta(x[0], x[1]).y(), 0.001, 1e-12);
}

TEST(Neighbours, NeedsRebuildAfterHalfSkinDisplacement) {
  Domain d;
  d.lo = Vec3::Zero();
  d.hi = Vec3::Constant(0.01);
  std::vector<Vec3> x{Vec3::Constant(0.005)};
  const std::vector<double> r{0.001};
  NeighbourList nl;
  nl.build(x, r, d, 0.0002);
  x[0].x() += 0.000099;
  EXPECT_FALSE(nl.needs_rebuild(x, d));
  x[0].x() += 0.000002;
  EXPECT_TRUE(nl.needs_rebuild(x, d));
}

// The list is the same for any thread count (rows are split into blocks, gathered in order).
TEST(Neighbours, TheListDoesNotDependOnTheThreadCount) {
  Domain d;
  d.lo = Vec3(0.0, -0.01, 0.0);
  d.hi = Vec3(0.03, 0.01, 0.025);
  d.periodic = {false, true, false};
  const Cloud c = random_cloud(6000, d, 7, 0.0004, 0.0018);
  NeighbourList one, two;
  one.build(c.x, c.r, d, 0.0003, 1);
  two.build(c.x, c.r, d, 0.0003, 2);
  EXPECT_EQ(one.pair_i(), two.pair_i());
  EXPECT_EQ(one.pair_j(), two.pair_j());
  EXPECT_EQ(one.offsets(), two.offsets());
  const auto bf = brute_force_pairs(c.x, c.r, d, 0.0003);
  EXPECT_EQ(two.pair_count(), bf.size());
}

// Periodic axes only a few cells long (the ledge and incline slices are 2-4 cells wide),
// particles outside a closed box (clamped into its edge cells), a huge sparse domain (the cell
// grid is coarsened), and a monodisperse cloud: each equals the brute-force search.
TEST(Neighbours, ShortPeriodicAxesOutOfBoxParticlesAndSparseDomainsEqualBruteForce) {
  struct Case {
    Vec3 lo, hi;
    std::array<bool, 3> periodic;
    double rmin, rmax;
    std::size_t n;
    double spill;  // particles placed up to this far outside the box
  };
  const std::vector<Case> cases{
      {Vec3(0, 0, 0), Vec3(0.03, 0.0076, 0.02), {false, true, false}, 0.0004, 0.0018, 1200, 0.0},
      {Vec3(0, 0, 0), Vec3(0.03, 0.0045, 0.02), {true, true, false}, 0.0004, 0.0018, 800, 0.0},
      {Vec3(0, 0, 0), Vec3(0.03, 0.0020, 0.02), {false, true, false}, 0.0004, 0.0009, 400, 0.0},
      {Vec3(0, 0, 0), Vec3(0.02, 0.02, 0.02), {false, false, false}, 0.0004, 0.0018, 1500, 0.006},
      {Vec3(-1, -1, -1), Vec3(1, 1, 1), {false, false, false}, 0.0004, 0.0018, 300, 0.0},
      {Vec3(0, 0, 0), Vec3(0.02, 0.02, 0.02), {true, false, true}, 0.001, 0.001, 1500, 0.0},
  };
  for (std::size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& k = cases[ci];
    Domain d;
    d.lo = k.lo;
    d.hi = k.hi;
    d.periodic = k.periodic;
    Domain place = d;
    for (int a = 0; a < 3; ++a) {
      if (!k.periodic[a]) {
        place.lo[a] -= k.spill;
        place.hi[a] += k.spill;
      }
    }
    Cloud c = random_cloud(k.n, place, 11 + ci, k.rmin, k.rmax);
    if (ci == 4) {  // sparse: a dense clump in a 2 m box
      for (auto& p : c.x) p *= 0.01;
    }
    NeighbourList nl;
    nl.build(c.x, c.r, d, 0.0002, 2);
    const auto bf = brute_force_pairs(c.x, c.r, d, 0.0002);
    const std::set<std::pair<std::uint32_t, std::uint32_t>> expected(bf.begin(), bf.end());
    EXPECT_EQ(nl.pair_count(), expected.size()) << "case " << ci;
    EXPECT_EQ(as_set(nl), expected) << "case " << ci;
  }
}

// A domain 2e7 m across (cells would number ~1e10 per axis) and a zero cutoff build a small grid.
TEST(Neighbours, AHugeDomainOrAZeroCutoffKeepsTheGridSmall) {
  Domain d;
  d.lo = Vec3::Constant(-1e7);
  d.hi = Vec3::Constant(1e7);
  const std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(0.0015, 0, 0), Vec3(5e6, 0, 0)};
  const std::vector<double> r{0.001, 0.001, 0.001};
  NeighbourList nl;
  nl.build(x, r, d, 0.0002);
  ASSERT_EQ(nl.pair_count(), 1u);
  EXPECT_EQ(nl.pair_j()[0], 1u);
  NeighbourList none;
  none.build(x, std::vector<double>{0.0, 0.0, 0.0}, d, 0.0);
  EXPECT_EQ(none.pair_count(), 0u);
}

namespace {
/// The two lists are the same list: the same pairs in the same rows and order, the same cells.
void expect_same_list(const NeighbourList& a, const NeighbourList& b, const std::string& what) {
  EXPECT_EQ(a.offsets(), b.offsets()) << what;
  EXPECT_EQ(a.pair_i(), b.pair_i()) << what;
  EXPECT_EQ(a.pair_j(), b.pair_j()) << what;
  EXPECT_EQ(a.cell_of(), b.cell_of()) << what;
  EXPECT_EQ(a.build_positions(), b.build_positions()) << what;
  EXPECT_EQ(a.skin(), b.skin()) << what;
}
}  // namespace

class TwoLevelLists : public ::testing::TestWithParam<std::array<bool, 3>> {};

TEST_P(TwoLevelLists, FilteringTheOuterListGivesTheSearchsListThroughSmallAndLargeMoves) {
  // A list with an outer skin of 4 skins filters the outer list while every particle is within
  // 1.5 skins of its place at the outer search; it must give exactly the one-level list at each
  // build: through many small moves (filters), a move past that limit, a changed radius, other
  // thread counts, particles crossing periodic boundaries.
  Domain d;
  d.lo = Vec3(0.0, -0.01, 0.0);
  d.hi = Vec3(0.02, 0.01, 0.02);
  d.periodic = GetParam();
  Cloud c = random_cloud(3000, d, 5, 0.0003, 0.0011);
  const double skin = 0.0002;
  NeighbourList two, one;
  two.set_outer_factor(4.0);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> step(0.0, 0.00002);
  std::size_t filtered = 0;
  for (int b = 0; b < 40; ++b) {
    const std::size_t searches = two.outer_builds();
    if (b == 25) c.x[17] += Vec3(0.0, 0.00031, 0.0);  // one particle past 1.5 skins
    if (b == 32) c.r[40] *= 1.01;                     // a radius changes
    two.build(c.x, c.r, d, skin, 1 + b % 2);
    one.build(c.x, c.r, d, skin, 1);
    expect_same_list(two, one, "build " + std::to_string(b));
    if (two.outer_builds() == searches) ++filtered;
    if (b == 25 || b == 32) {
      EXPECT_EQ(two.outer_builds(), searches + 1) << "build " << b << " must search again";
    }
    EXPECT_GT(two.outer_pair_count(), two.pair_count());
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      c.x[i] += Vec3(step(rng), step(rng), step(rng));
      d.wrap(c.x[i]);
    }
  }
  EXPECT_GT(filtered, 20u) << "the builds should mostly filter the outer list";
  const auto bf = brute_force_pairs(c.x, c.r, d, skin);
  two.build(c.x, c.r, d, skin);
  const std::set<std::pair<std::uint32_t, std::uint32_t>> expected(bf.begin(), bf.end());
  EXPECT_EQ(as_set(two), expected);
}

INSTANTIATE_TEST_SUITE_P(SomeAxes, TwoLevelLists,
                         ::testing::Values(std::array<bool, 3>{false, false, false},
                                           std::array<bool, 3>{true, false, true},
                                           std::array<bool, 3>{true, true, true}));

TEST(Neighbours, ATwoLevelListSearchesAgainForRenumberedParticlesAndAnotherDomainOrSkin) {
  // Renumbered particles (two neighbours swapped, each well within the move limit of the
  // other's old place) would make the outer list's indices mean other particles: forget_outer()
  // must force a search, as must another domain or skin.
  Domain d;
  d.lo = Vec3::Zero();
  d.hi = Vec3(0.01, 0.01, 0.01);
  Cloud c = random_cloud(800, d, 3, 0.0004, 0.0004);  // equal radii: the radius check cannot tell
  const double skin = 0.0001;
  NeighbourList two, one;
  two.set_outer_factor(4.0);
  two.build(c.x, c.r, d, skin);
  ASSERT_EQ(two.outer_builds(), 1u);
  // The closest pair of particles, swapped.
  std::size_t a = 0, b = 1;
  double best = 1e300;
  for (std::size_t k = 0; k < two.pair_count(); ++k) {
    const double dist = (c.x[two.pair_i()[k]] - c.x[two.pair_j()[k]]).norm();
    if (dist < best) {
      best = dist;
      a = two.pair_i()[k];
      b = two.pair_j()[k];
    }
  }
  std::swap(c.x[a], c.x[b]);
  two.forget_outer();
  two.build(c.x, c.r, d, skin);
  one.build(c.x, c.r, d, skin);
  EXPECT_EQ(two.outer_builds(), 2u);
  expect_same_list(two, one, "after renumbering");
  Domain bigger = d;
  bigger.hi = Vec3(0.012, 0.01, 0.01);
  two.build(c.x, c.r, bigger, skin);
  one.build(c.x, c.r, bigger, skin);
  EXPECT_EQ(two.outer_builds(), 3u);
  expect_same_list(two, one, "another domain");
  two.build(c.x, c.r, bigger, 2.0 * skin);
  one.build(c.x, c.r, bigger, 2.0 * skin);
  EXPECT_EQ(two.outer_builds(), 4u);
  expect_same_list(two, one, "another skin");
  two.build(c.x, c.r, bigger, 2.0 * skin);
  EXPECT_EQ(two.outer_builds(), 4u) << "nothing changed: a filter";
}
