// Rolling resistance (paper eqs. 10–13, rolling models A and C): a sphere on an inclined plane
// under gravity stays put below the angle its mu_r allows and rolls above it, with the
// acceleration of a rolling sphere braked by the limit torque.
//
// Theory (rigid sphere, no slip, mu_s large): about the contact point the gravity torque is
// m g sin(alpha) R; the rolling torque is at most mu_r R* F_n = mu_r R m g cos(alpha) (R* = R
// for a plane). So the sphere stays when tan(alpha) <= mu_r and rolls when tan(alpha) > mu_r,
// needing F_t = m g sin(alpha) - m a <= mu_s F_n (true for mu_s = 0.9 here). Rolling at the limit
// torque:  m a = m g sin(alpha) - F_t,  I a / R = F_t R - mu_r R m g cos(alpha)  =>
//   a = (5/7) g (sin(alpha) - mu_r cos(alpha)).
// (The lever arm R - delta/2 differs from R by 2e-4 relative here; neglected.)
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <string>

#include "dem/contact.hpp"
#include "tests/dem/two_body.hpp"

namespace {

using fl::dem::ContactLaw;
using fl::dem::make_pair_constants;
using fl::dem::RollingModel;
using fl::dem::Vec3;
using namespace fl::dem::testing;

struct InclineRun {
  double displacement = 0.0;   ///< along the slope after t_end [m]
  double accel = 0.0;          ///< mean acceleration along the slope over [t_end/2, t_end] [m/s^2]
  double max_gap = -INFINITY;  ///< largest surface gap (the sphere must never leave the plane)
};

// Sphere (R = 5 mm, E = 100 MPa, nu = 0.3, rho = 2500) on a plane of the same material; the
// slope is modelled by tilting gravity: g = 9.81 (sin a, 0, -cos a). Starts at rest at the
// static Hertz overlap for F_n = m g cos a. mu_s = 0.9, e = 0.5, step 1 % of the Rayleigh time.
InclineRun run_incline(RollingModel model, double mu_r, double tan_alpha, double t_end) {
  const Material mat{1e8, 0.3, 2500};
  const double R = 0.005, g0 = 9.81;
  const double alpha = std::atan(tan_alpha);
  const double dt = 0.01 * rayleigh_time(mat, R);
  ContactLaw law;
  law.rolling = model;
  const auto pc = make_pair_constants(mat.E, mat.nu, mat.E, mat.nu, 0.5, 0.9, mu_r);
  const double m = sphere_mass(R, mat.rho);
  const double E_star = effective_E(mat, mat);
  const double delta0 = std::pow(3 * m * g0 * std::cos(alpha) / (4 * E_star * std::sqrt(R)), 2.0 / 3.0);
  TwoBody sim(law, pc, make_sphere(R, mat.rho, Vec3(0, 0, R - delta0)), Plane{}, dt);
  sim.set_gravity(g0 * Vec3(std::sin(alpha), 0, -std::cos(alpha)));
  InclineRun out;
  const long n = std::lround(t_end / dt);
  double v_half = 0.0, t_half = 0.0;
  for (long k = 0; k < n; ++k) {
    sim.step();
    out.max_gap = std::max(out.max_gap, sim.gap());
    if (k == n / 2) {
      v_half = sim.i().v.x();
      t_half = sim.time();
    }
  }
  out.displacement = sim.i().x.x();
  out.accel = (sim.i().v.x() - v_half) / (sim.time() - t_half);
  return out;
}

class RollingOnIncline : public ::testing::TestWithParam<RollingModel> {};

TEST_P(RollingOnIncline, StaysBelowTanAlphaEqualsMuRAndRollsWithBrakedAccelerationAbove) {
  const RollingModel model = GetParam();
  const double mu_r = 0.1, R = 0.005, g0 = 9.81, t_end = 0.4;
  const char* name = model == RollingModel::C ? "C" : "A";

  // tan(alpha) = 0.7 and 0.9 mu_r: stays. Model C holds the load on its elastic spring (rotation
  // M/k_r ~ 6e-4 rad, i.e. ~3 um at the centre); model A chatters about omega = 0. Tolerance:
  // 1 % of R over 0.4 s (a free sphere would travel 0.5 (5/7) g sin(alpha) t^2 = 39 mm = 8 R).
  for (double f : {0.7, 0.9}) {
    const InclineRun stay = run_incline(model, mu_r, f * mu_r, t_end);
    std::cout << "[rolling] model " << name << " tan(a) = " << f << " mu_r: displacement " << stay.displacement
              << " m after " << t_end << " s (theory: stays)\n";
    EXPECT_LT(std::abs(stay.displacement), 0.01 * R) << "tan(alpha) = " << f << " mu_r";
    EXPECT_LT(stay.max_gap, 0.0);  // never bounced off
  }

  // tan(alpha) = 1.1 and 1.5 mu_r: rolls with a = (5/7) g (sin a - mu_r cos a). Tolerance 2 %.
  for (double f : {1.1, 1.5}) {
    const double alpha = std::atan(f * mu_r);
    const double a_theory = 5.0 / 7.0 * g0 * (std::sin(alpha) - mu_r * std::cos(alpha));
    const InclineRun roll = run_incline(model, mu_r, f * mu_r, t_end);
    std::cout << "[rolling] model " << name << " tan(a) = " << f << " mu_r: displacement " << roll.displacement
              << " m, acceleration " << roll.accel << " m/s^2 (theory " << a_theory << ")\n";
    EXPECT_GT(roll.displacement, 0.25 * 0.5 * a_theory * t_end * t_end) << "tan(alpha) = " << f << " mu_r";
    EXPECT_NEAR(roll.accel, a_theory, 0.02 * a_theory) << "tan(alpha) = " << f << " mu_r";
    EXPECT_LT(roll.max_gap, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, RollingOnIncline, ::testing::Values(RollingModel::C, RollingModel::A),
                         [](const auto& p) { return std::string(p.param == RollingModel::C ? "ModelC" : "ModelA"); });

}  // namespace
