// Checkpoint and restore: a run restored from a mid-run state (mid-fill, rotating walls,
// live pair and wall histories) continues bit-for-bit like the run that wrote it.
#include "dem/state.hpp"
#include "drum_helpers.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <vector>

using namespace fl::dem;

namespace {

DrumParams small_drum(int threads) { return test::small_drum(threads, 0.0045, 0.1, 0.03, 7); }

using test::advance_drum;

using test::bit_identical;
using test::flatten;

void check_restart(int threads, double t_checkpoint, double t_end, std::size_t min_pairs) {
  const DrumParams p = small_drum(threads);
  DrumSim a = build_drum(p);
  advance_drum(a, t_checkpoint);
  const SystemState state = a.system->checkpoint();
  const FactoryState fstate = a.factory->state();
  ASSERT_GT(state.size(), 500u);
  ASSERT_GE(state.pairs.size(), min_pairs) << "the state must carry live pair histories";
  ASSERT_TRUE(state.has_forces);
  advance_drum(a, t_end);

  DrumSim b = build_drum(p);
  b.system->restore(state, true);
  b.factory->restore(fstate);
  EXPECT_EQ(b.system->time(), state.time);
  advance_drum(b, t_end);
  EXPECT_EQ(a.system->step_count(), b.system->step_count());
  EXPECT_EQ(a.system->particles().size(), b.system->particles().size());
  EXPECT_TRUE(bit_identical(flatten(*a.system), flatten(*b.system)))
      << "restored run differs from the original (threads = " << threads << ", checkpoint at t = " << t_checkpoint
      << " s)";
}

double p_end_time() { return small_drum(1).end_time(); }

}  // namespace

TEST(State, RestartMidFillIsBitIdentical) { check_restart(1, 0.03, 0.06, 0); }

TEST(State, RestartWhileRotatingIsBitIdenticalWithTwoThreads) {
  check_restart(2, 0.15, p_end_time(), 1000);  // rotation started at 0.145 s: the walls move, histories live
}

TEST(State, RestoreWithoutForcesStillRunsTheSameBed) {
  // A bed reused with other parameters: forces recomputed, the run stays close to the original.
  const DrumParams p = small_drum(1);
  DrumSim a = build_drum(p);
  advance_drum(a, 0.15);
  SystemState s = a.system->checkpoint();
  DrumSim b = build_drum(p);
  b.system->restore(s, false);
  b.factory->mark_done();
  b.system->run_until(0.151);
  a.system->run_until(0.151);
  const auto& pa = a.system->particles();
  const auto& pb = b.system->particles();
  ASSERT_EQ(pa.size(), pb.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, (pa.position[i] - pb.position[i]).norm());
  // The bed is still landing (chaotic collisions at ~1 m/s): within 1 ms the two runs drift
  // apart by microns, far below the smallest diameter (0.85 mm).
  EXPECT_LT(worst, 2e-5) << "1 ms after a force recomputation the bed is the same bed";
}

TEST(State, InconsistentStatesAreRejectedNamingTheField) {
  const DrumParams p = small_drum(1);
  DrumSim a = build_drum(p);
  advance_drum(a, 0.05);
  const SystemState good = a.system->checkpoint();
  const auto expect_error = [&](SystemState s, const char* field) {
    DrumSim b = build_drum(p);
    try {
      b.system->restore(s, true);
      ADD_FAILURE() << "accepted a state with a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  SystemState s = good;
  s.particles.mass.pop_back();
  expect_error(s, "mass");
  s = good;
  s.particles.material[3] = 17;
  expect_error(s, "material");
  s = good;
  s.particles.id[1] = s.particles.id[0];
  expect_error(s, "id");
  s = good;
  s.particles.position[5].x() = std::nan("");
  expect_error(s, "position");
  s = good;
  s.dt *= 2.0;
  expect_error(s, "dt");
  s = good;
  s.walls.push_back({s.particles.id[0], 99, 0, {}});
  expect_error(s, "wall");
  s = good;
  s.pairs.push_back({123456789, s.particles.id[0], {}});
  expect_error(s, "pair");
}

TEST(State, AnEjectedParticleFailsTheStabilityCheckNamingIt) {
  // The drum's speed bound is 10 x max(sqrt(2 g D), omega R) = 12.8 m/s; a particle at 60 m/s
  // (as seen with G = 0.33 MPa, datasets/results/drum.md) is an unstable step, not physics.
  const DrumParams p = small_drum(1);
  DrumSim a = build_drum(p);
  advance_drum(a, 0.05);
  EXPECT_NO_THROW(a.system->check_stable());
  SystemState s = a.system->checkpoint();
  s.particles.velocity[7] = Vec3(0.0, 0.0, 60.0);
  DrumSim b = build_drum(p);
  b.system->restore(s, true);
  try {
    b.system->check_stable();
    ADD_FAILURE() << "a particle at 60 m/s passed the stability check";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("id " + std::to_string(s.particles.id[7])), std::string::npos) << what;
    EXPECT_NE(what.find("m/s"), std::string::npos) << what;
  }
}

namespace {

/// advance(n) fuses each step's closing half kick with the next step's opening kick and drift
/// and runs one parallel region per step; it must give the bits of n single steps, across
/// neighbour rebuilds, with rotating walls and live histories.
void check_advance_equals_single_steps(int threads) {
  const DrumParams p = small_drum(threads);
  DrumSim a = build_drum(p);
  advance_drum(a, 0.15);  // rotating from 0.145 s
  ASSERT_TRUE(a.factory->done());
  const SystemState state = a.system->checkpoint();
  DrumSim b = build_drum(p);
  DrumSim c = build_drum(p);
  b.system->restore(state, true);
  c.system->restore(state, true);
  const std::size_t builds0 = a.system->neighbour_builds();
  constexpr int kSteps = 600;
  for (int k = 0; k < kSteps; ++k) a.system->step();
  b.system->advance(kSteps);
  c.system->advance(250);
  c.system->advance(1);
  c.system->advance(kSteps - 251);
  ASSERT_GT(a.system->neighbour_builds(), builds0 + 1) << "the interval must cross neighbour rebuilds";
  for (const DrumSim* s : {&b, &c}) {
    EXPECT_EQ(a.system->step_count(), s->system->step_count());
    EXPECT_TRUE(bit_identical(flatten(*a.system), flatten(*s->system)))
        << "advance differs from single steps (threads = " << threads << ")";
    const auto ha = a.system->pair_history(), hs = s->system->pair_history();
    ASSERT_EQ(ha.size(), hs.size());
    ASSERT_GT(ha.size(), 500u);
    bool same = true;
    for (std::size_t k = 0; k < ha.size(); ++k)
      same = same && ha[k].id_a == hs[k].id_a && ha[k].id_b == hs[k].id_b && ha[k].state.shear == hs[k].state.shear &&
             ha[k].state.roll_torque == hs[k].state.roll_torque;
    EXPECT_TRUE(same) << "contact histories differ (threads = " << threads << ")";
  }
}

}  // namespace

TEST(State, AdvanceIsBitIdenticalToSingleStepsWithOneThread) { check_advance_equals_single_steps(1); }

TEST(State, AdvanceIsBitIdenticalToSingleStepsWithTwoThreads) { check_advance_equals_single_steps(2); }
