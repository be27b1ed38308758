// Two small reduced runs (tier 3 of the house rules; tolerances documented): a ledge box that
// forms a heap, and a periodic slice of the inclined surface through which mass is conserved.
// Reduced: monodisperse 2 mm spheres, G = 0.3 MPa, 40 % of the Rayleigh step, boxes of a few
// centimetres, short phases: each run a few seconds on one core.
#include "analysis/heap.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"
#include "sim/ledge_run.hpp"
#include "sim/snapshot.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

fl::dem::Psd mono2mm() {
  fl::dem::Psd p;
  p.base_diameter = 2e-3;
  p.classes = {{1.0, 1.0}};
  return p;
}

TEST(LedgeRun, ReducedBoxFormsAHeapOfPlausibleAngle) {
  fl::dem::LedgeParams p;
  p.length = 0.030;
  p.height = 0.045;
  p.width = 0.006;
  p.ledge_height = 0.004;
  p.psd = mono2mm();
  p.particle.shear_modulus = 0.3e6;
  p.fill_mass = 0.0034;  // ~775 spheres, ~30 mm deep
  p.fill_rate = 0.034;   // 0.1 s
  p.fill_bottom = 0.032;
  p.settle_time = 0.15;
  p.hatch_time = 0.25;
  p.hatch_speed = 1.0;
  p.hatch_travel = 0.04;
  p.quiet_time = 0.2;
  p.max_time = 1.3;
  p.timestep_fraction = 0.4;  // at 60 % the soft 2 mm contacts last only ~4 steps: unstable
  p.threads = 1;
  fl::sim::LedgeRun run(p);
  fl::dem::System& s = run.system();
  while (!run.finished()) {  // the driver's pass, one step at a time
    if (!run.factory()->done()) run.factory()->insert_due(s);
    s.step();
    run.after_steps();
  }
  run.finish();
  const double inserted = run.factory()->inserted_mass();
  double retained = 0.0;
  for (double m : s.particles().mass) retained += m;
  // Mass is conserved: what is in the box plus what left is what was inserted.
  EXPECT_NEAR(retained + run.left_mass(), inserted, 1e-12 * inserted);
  EXPECT_GT(run.left_count(), 50u) << "the hatch let material out";
  EXPECT_GT(s.particles().size(), 100u) << "a heap is retained";
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    EXPECT_LT(s.particles().position[i].y(), p.length + p.psd.max_diameter());
    EXPECT_GT(s.particles().position[i].z(), 0.0);
  }
  const auto frame = fl::sim::snapshot(s, {});
  fl::analysis::SurfaceOptions o;
  o.axis = 1;
  o.lo = 0.1 * p.ledge_position();
  o.hi = 0.9 * p.ledge_position();
  o.bin_width = 2e-3;
  o.z_min = 0.0;
  const auto a = fl::analysis::heap_angle(frame, o);
  // [mu_s, mu_r] = [0.643, 0.284]: the paper's ledge gives ~35 deg; monodisperse spheres in a
  // 3 cm box at soft G are expected within 25..45 deg (a heap, neither flat nor a wall).
  EXPECT_GT(a.angle_deg, 25.0);
  EXPECT_LT(a.angle_deg, 45.0);
  // The surface descends toward the hatch.
  EXPECT_LT(a.line.slope, 0.0);
}

TEST(InclineRun, MassIsConservedAndLeavesOnlyIntoTheReceivingBin) {
  fl::dem::InclineParams p;
  p.bin_length = 0.020;
  p.bin_width = p.segment1_width = 0.068;
  p.bin_height = 0.040;
  p.segment1_length = 0.030;
  p.segment2_length = 0.030;
  p.receiver_length = 0.040;
  p.receiver_depth = 0.030;
  p.receiver_drop = 0.010;
  p.receiver_offset = -0.005;
  p.pivot_depth = 0.005;
  p.periodic_width = 0.006;
  p.psd = mono2mm();
  p.particle.shear_modulus = 0.3e6;
  p.fill_mass = 0.0019;  // ~430 spheres
  p.fill_rate = 0.019;   // 0.1 s
  p.fill_bottom = 0.026;
  p.settle_time = 0.1;
  p.hatch_speed = 1.0;
  p.hatch_travel = 0.15;
  p.hatch_settle = 0.2;
  p.tilt_rate_deg = 30.0;
  p.tilt_angle_deg = 45.0;
  p.after_tilt = 0.3;
  p.timestep_fraction = 0.4;
  p.threads = 1;
  auto sim = fl::dem::build_incline(p);
  fl::dem::System& s = *sim.system;
  const auto steps = static_cast<long long>(std::llround(p.end_time() / s.dt()));
  std::size_t n_after_fill = 0;
  for (long long k = 0; k < steps; ++k) {
    if (!sim.factory->done()) sim.factory->insert_due(s);
    s.step();
    if (sim.factory->done() && n_after_fill == 0) n_after_fill = s.particles().size();
    if (k % 500 == 0) {
      for (std::size_t i = 0; i < s.particles().size(); ++i)
        ASSERT_NE(fl::dem::incline_place(p, s.particles().position[i], s.time()), fl::dem::InclinePlace::Lost)
            << "particle " << s.particles().id[i] << " at t = " << s.time();
    }
  }
  ASSERT_TRUE(sim.factory->done());
  EXPECT_EQ(s.particles().size(), n_after_fill) << "no particle appears or disappears";
  double total = 0.0, receiver = 0.0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    total += s.particles().mass[i];
    const auto where = fl::dem::incline_place(p, s.particles().position[i], s.time());
    EXPECT_NE(where, fl::dem::InclinePlace::Lost);
    if (where == fl::dem::InclinePlace::Receiver) receiver += s.particles().mass[i];
  }
  EXPECT_NEAR(total, sim.factory->inserted_mass(), 1e-12 * total);
  // At 45 deg, beyond atan(mu_s steel = 0.5) = 26.6 deg, most of the material has slid into the bin.
  EXPECT_GT(receiver, 0.5 * total);
}

}  // namespace
