// Physical properties of hertz_mindlin: energy conservation for e = 1, the Coulomb bound
// |F_t| <= mu_s F_n on every step, Newton's third law / exchange symmetry, angular-momentum
// conservation through an impact, and parameter validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "dem/contact.hpp"
#include "tests/dem/two_body.hpp"

namespace {

using fl::dem::ContactForces;
using fl::dem::ContactGeometry;
using fl::dem::ContactLaw;
using fl::dem::ContactState;
using fl::dem::hertz_mindlin;
using fl::dem::make_pair_constants;
using fl::dem::RestitutionMapping;
using fl::dem::RollingModel;
using fl::dem::Vec3;
using namespace fl::dem::testing;

const Material kGlass{48e9, 0.20, 2800};

// ---------------------------------------------------------------------------------------------
// Test 9: e = 1 (beta = 0) and mu = 0: the contact is conservative, so the kinetic energy
// (translation + rotation) after the impact equals the one before. Velocity Verlet at 1 % of
// the Rayleigh time: tolerance 1e-6 relative (the requirement is 1e-4).
TEST(ContactEnergy, ElasticNormalImpactConservesKineticEnergy) {
  const double R = 0.01, v = 10.0;
  const double dt = 0.01 * rayleigh_time(kGlass, R);
  ContactLaw law;
  law.rolling = RollingModel::None;
  const auto pc = make_pair_constants(kGlass.E, kGlass.nu, kGlass.E, kGlass.nu, 1.0, 0.0, 0.0);
  TwoBody sim(law, pc, make_sphere(R, kGlass.rho, Vec3(0, 0, R + 2 * v * dt), Vec3(0, 0, -v)),
              make_sphere(0.6 * R, kGlass.rho, Vec3(0, 0, -0.6 * R - 2 * v * dt), Vec3(0, 0, 0.5 * v)), dt);
  const double k0 = sim.kinetic_energy();
  const ImpactResult r = run_impact(sim);
  ASSERT_TRUE(r.completed);
  EXPECT_NEAR(sim.kinetic_energy(), k0, 1e-6 * k0);
}

TEST(ContactEnergy, ElasticFrictionlessObliqueImpactsConserveKineticEnergy) {
  const double R = 0.01;
  const double dt = 0.01 * rayleigh_time(kGlass, R);
  ContactLaw law;  // rolling model C on, but mu_r = 0 and mu_s = 0: no tangential work
  const auto pc = make_pair_constants(kGlass.E, kGlass.nu, kGlass.E, kGlass.nu, 1.0, 0.0, 0.0);
  // Off-centre pair impact with spins.
  {
    TwoBody sim(law, pc,
                make_sphere(R, kGlass.rho, Vec3(0.004, 0.002, R + 0.02), Vec3(1.0, -0.5, -6.0), Vec3(30, -50, 80)),
                make_sphere(1.5 * R, kGlass.rho, Vec3(0, 0, -1.5 * R), Vec3(-0.5, 0.2, 1.0), Vec3(-20, 10, 5)), dt);
    const double k0 = sim.kinetic_energy();
    const ImpactResult r = run_impact(sim);
    ASSERT_TRUE(r.completed);
    EXPECT_NEAR(sim.kinetic_energy(), k0, 1e-6 * k0);
  }
  // Sphere on a plane at 45 degrees with spin.
  {
    const Material wall{1000 * kGlass.E, kGlass.nu, kGlass.rho};
    const auto pw = make_pair_constants(kGlass.E, kGlass.nu, wall.E, wall.nu, 1.0, 0.0, 0.0);
    TwoBody sim(law, pw, make_sphere(R, kGlass.rho, Vec3(0, 0, R + 0.001), Vec3(3.0, 0, -3.0), Vec3(0, 100, 0)),
                Plane{}, dt);
    const double k0 = sim.kinetic_energy();
    const ImpactResult r = run_impact(sim);
    ASSERT_TRUE(r.completed);
    EXPECT_NEAR(sim.kinetic_energy(), k0, 1e-6 * k0);
    EXPECT_NEAR(r.i.v.x(), 3.0, 1e-12);   // no tangential force at all
    EXPECT_NEAR(r.i.w.y(), 100.0, 1e-9);  // and no torque
  }
}

// ---------------------------------------------------------------------------------------------
// Test 11: the applied tangential force never exceeds mu_s F_n (F_n the applied normal force),
// on any step of many random oblique impacts of spinning spheres, sphere–sphere and
// sphere–plane, with damping on, under every option combination; and F_n >= 0 unless
// attraction is allowed. Seeded RNG. Bound checked to 1e-12 relative.
TEST(ContactCoulombBound, TangentialForceNeverExceedsMuTimesNormalForce) {
  std::mt19937_64 rng(20110643);  // Chung & Ooi, Granular Matter 13:643
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * u(rng); };
  auto random_dir = [&]() {
    Vec3 d;
    do {
      d = Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    } while (d.squaredNorm() > 1.0 || d.squaredNorm() < 1e-4);
    return Vec3(d.normalized());
  };
  long steps_checked = 0, sliding_steps = 0, sticking_steps = 0;
  for (int trial = 0; trial < 160; ++trial) {
    ContactLaw law;
    law.attractive_normal = trial % 2 == 1;
    law.tangential_damping = trial % 4 < 2;
    law.history_keep_magnitude = trial % 8 < 4;
    law.rolling = trial % 3 == 0 ? RollingModel::C : (trial % 3 == 1 ? RollingModel::A : RollingModel::None);
    law.restitution_mapping = trial % 5 < 3 ? RestitutionMapping::LogFormula : RestitutionMapping::Thornton2013;
    law.rolling_stiffness = trial % 7 < 3   ? fl::dem::RollingStiffness::Paper
                            : trial % 7 < 5 ? fl::dem::RollingStiffness::Secant
                                            : fl::dem::RollingStiffness::Epsd2;
    const double e = uniform(0.1, 0.95), mu = uniform(0.05, 0.9), mu_r = uniform(0.0, 0.3);
    const double R1 = uniform(0.002, 0.01), R2 = uniform(0.002, 0.01);
    const double speed = uniform(0.1, 5.0);
    const Vec3 w1 = uniform(0, 2) * speed / R1 * random_dir(), w2 = uniform(0, 2) * speed / R2 * random_dir();
    const double dt = 0.01 * rayleigh_time(kGlass, std::min(R1, R2));
    const auto pc = make_pair_constants(kGlass.E, kGlass.nu, kGlass.E, kGlass.nu, e, mu, mu_r, law.restitution_mapping);
    auto check = [&](const ContactSample& s) {
      const ContactForces& f = s.f;
      const double fn_applied = f.force_i.dot(s.g.n);
      const Vec3 ft = f.force_i - fn_applied * s.g.n;
      const double cap = mu * std::max(fn_applied, 0.0);
      ASSERT_LE(ft.norm(), cap * (1 + 1e-12) + 1e-300) << "trial " << trial << " t " << s.t;
      ASSERT_LE(f.ft, cap * (1 + 1e-12) + 1e-300) << "trial " << trial;
      ASSERT_NEAR(fn_applied, f.fn, 1e-12 * std::abs(f.fn) + 1e-300);
      if (!law.attractive_normal) {
        ASSERT_GE(fn_applied, 0.0);
      }
      // Model A's rolling torque is exactly the limit mu_r R* F_n (or zero).
      if (law.rolling == RollingModel::A) {
        const Vec3 m_r = f.torque_i - (-s.g.arm_i * s.g.n).cross(ft);
        ASSERT_LE(m_r.norm(), mu_r * s.g.R_star * std::max(fn_applied, 0.0) * (1 + 1e-9) + 1e-300);
      }
      ++steps_checked;
      (f.sliding ? sliding_steps : sticking_steps)++;
    };
    if (trial % 2 == 0) {
      // Pair: j at the origin, i just outside contact at a random direction, moving towards j
      // with a random tangential component.
      const Vec3 dir = random_dir();
      const Vec3 x1 = dir * (R1 + R2 + 2 * speed * dt);
      const Vec3 v1 = -speed * dir + uniform(0, 2) * speed * random_dir().cross(dir);
      TwoBody sim(law, pc, make_sphere(R1, kGlass.rho, x1, v1, w1),
                  make_sphere(R2, kGlass.rho, Vec3::Zero(), Vec3::Zero(), w2), dt);
      sim.set_observer(check);
      run_impact(sim, 200000);
    } else {
      const double th = uniform(0, 85) * M_PI / 180.0, phi = uniform(0, 2 * M_PI);
      const Vec3 v1(speed * std::sin(th) * std::cos(phi), speed * std::sin(th) * std::sin(phi), -speed * std::cos(th));
      TwoBody sim(law, pc, make_sphere(R1, kGlass.rho, Vec3(0, 0, R1 + 2 * speed * dt), v1, w1), Plane{}, dt);
      sim.set_observer(check);
      run_impact(sim, 200000);
    }
    if (HasFatalFailure()) return;
  }
  // The sample covers both branches of the law.
  EXPECT_GT(steps_checked, 10000);
  EXPECT_GT(sliding_steps, 1000);
  EXPECT_GT(sticking_steps, 1000);
}

// ---------------------------------------------------------------------------------------------
// Test 12a: exchange symmetry (Newton's third law). Evaluating the law for the pair (j, i) —
// n -> -n, v_rel -> -v_rel, omega_rel -> -omega_rel, arms swapped, its own history — along a
// whole oblique impact of spinning spheres gives force_ji = -force_ij and swapped torques on
// every step (relative 1e-9).
TEST(ContactNewtonThirdLaw, SwappingTheBodiesNegatesTheForceAndSwapsTheTorques) {
  const double R1 = 0.01, R2 = 0.006;
  const double dt = 0.01 * rayleigh_time(kGlass, R2);
  ContactLaw law;  // paper default: rolling C, damping on
  const auto pc = make_pair_constants(kGlass.E, kGlass.nu, kGlass.E, kGlass.nu, 0.5, 0.4, 0.1);
  TwoBody sim(law, pc,
              make_sphere(R1, kGlass.rho, Vec3(0.003, 0.001, R1 + R2 + 0.001), Vec3(0.8, 0.3, -2.0), Vec3(40, -70, 20)),
              make_sphere(R2, kGlass.rho, Vec3::Zero(), Vec3(-0.2, 0.0, 0.5), Vec3(-30, 60, 90)), dt);
  ContactState swapped;
  int steps = 0;
  sim.set_observer([&](const ContactSample& s) {
    ContactGeometry g = s.g;
    g.n = -s.g.n;
    std::swap(g.arm_i, g.arm_j);
    const ContactForces f = hertz_mindlin(law, pc, g, -s.v_rel, -s.omega_rel, dt, swapped);
    const double scale = s.f.force_i.norm() + 1e-300;
    const double tscale = s.f.torque_i.norm() + s.f.torque_j.norm() + 1e-300;
    EXPECT_LT((f.force_i + s.f.force_i).norm(), 1e-9 * scale);
    EXPECT_LT((f.torque_i - s.f.torque_j).norm(), 1e-9 * tscale);
    EXPECT_LT((f.torque_j - s.f.torque_i).norm(), 1e-9 * tscale);
    ++steps;
  });
  const ImpactResult r = run_impact(sim);
  ASSERT_TRUE(r.completed);
  EXPECT_GT(steps, 100);
}

// Test 12b: linear and angular momentum (about a fixed point away from both bodies) are
// conserved through an oblique impact of spinning spheres with friction, damping and rolling
// resistance: forces are equal and opposite and act at one contact point (arm_i + arm_j equals
// the centre distance). Relative tolerance 1e-10 of the momentum scale.
TEST(ContactNewtonThirdLaw, ObliqueImpactOfSpinningSpheresConservesMomentumAndAngularMomentum) {
  const double R1 = 0.01, R2 = 0.004;
  const double dt = 0.01 * rayleigh_time(kGlass, R2);
  for (RollingModel rolling : {RollingModel::C, RollingModel::A, RollingModel::None}) {
    ContactLaw law;
    law.rolling = rolling;
    const auto pc = make_pair_constants(kGlass.E, kGlass.nu, kGlass.E, kGlass.nu, 0.6, 0.5, 0.2);
    TwoBody sim(law, pc,
                make_sphere(R1, kGlass.rho, (R1 + R2 + 1e-4) * Vec3(0.3, -0.1, 1.0).normalized(), Vec3(1.5, -0.4, -3.0),
                            Vec3(60, 20, -40)),
                make_sphere(R2, kGlass.rho, Vec3::Zero(), Vec3(0.0, 0.3, 0.2), Vec3(-80, 100, 50)), dt);
    const Vec3 origin(0.3, -0.2, 0.1);
    const Vec3 L0 = sim.angular_momentum(origin), p0 = sim.linear_momentum();
    const double Lscale = L0.norm(), pscale = p0.norm();
    const Vec3 w1_0 = sim.i().w;
    const ImpactResult r = run_impact(sim);
    ASSERT_TRUE(r.completed);
    EXPECT_LT((sim.angular_momentum(origin) - L0).norm(), 1e-10 * Lscale);
    EXPECT_LT((sim.linear_momentum() - p0).norm(), 1e-10 * pscale);
    EXPECT_GT((r.i.w - w1_0).norm(), 1.0);  // the impact did exchange spin
  }
}

// ---------------------------------------------------------------------------------------------
// Test 13: ContactLaw::validate rejects impossible rolling parameters with a message that names
// the field: lambda_r <= 0 (or not finite), eta_r < 0 (or not finite).
void expect_invalid(const ContactLaw& law, const std::string& field) {
  try {
    law.validate();
    ADD_FAILURE() << "validate() accepted an invalid " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(ContactLawValidation, RejectsNonPositiveRollingStiffnessAndNegativeDampingNamingTheField) {
  EXPECT_NO_THROW(ContactLaw{}.validate());
  ContactLaw ok;
  ok.eta_r = 0.0;  // zero damping is allowed
  EXPECT_NO_THROW(ok.validate());
  for (double bad : {0.0, -1.0, -0.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    ContactLaw law;
    law.lambda_r = bad;
    expect_invalid(law, "lambda_r");
  }
  for (double bad : {-0.1, -1e-12, std::nan(""), std::numeric_limits<double>::infinity()}) {
    ContactLaw law;
    law.eta_r = bad;
    expect_invalid(law, "eta_r");
  }
}

}  // namespace
