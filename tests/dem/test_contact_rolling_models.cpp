// The rolling models of dem/rolling.hpp against closed forms computed here by hand: model C
// (Ai et al. 2011), model A (Ai et al. 2011; LIGGGHTS `rolling_friction cdt`), and LIGGGHTS'
// `rolling_friction epsd2` and `epsd3` (LIGGGHTS documentation, "gran rolling_friction epsd2
// model", "... epsd3 model").
//
// Single contact: a sphere (R = 5 mm, E = 100 MPa, nu = 0.3) pressed on a plane of the same
// material at a fixed overlap delta, v_rel = 0, so the normal force is the elastic Hertz force
//   F_n = 4/3 E* sqrt(R delta) delta,  1/E* = 2 (1 - nu^2)/E,
// there is no tangential force, and the torque on the sphere is the rolling torque alone. The
// stiffnesses, by hand:
//   k_n = 2 E* sqrt(R delta),  k_t = 8 G* sqrt(R delta),  1/G* = 4 (2 - nu)(1 + nu)/E,
//   model C:  k_r = lambda_r k_n mu_r^2 R^2          (+ dashpot 2 eta_r sqrt(I_r k_r))
//   epsd2:    k_r = k_t R^2                          (no dashpot)
//   epsd3:    k_r = lambda_r 4/3 E* sqrt(R delta) mu_r^2 R^2  (+ dashpot)
// with I_r = I + m R^2 = 1.4 m R^2 for a wall and the limit M_max = mu_r R F_n. A relative
// rotation rate w held for N steps of dt loads the spring to -k_r w N dt.
//
// Two-body runs (tests/dem/two_body.hpp, the engine's velocity Verlet): an undamped epsd2
// sphere rocking on a plane, a damped epsd3 one, and a model A ball rolling to a stop.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "dem/contact.hpp"
#include "tests/dem/two_body.hpp"

namespace {

using fl::dem::ContactForces;
using fl::dem::ContactGeometry;
using fl::dem::ContactLaw;
using fl::dem::ContactState;
using fl::dem::make_pair_constants;
using fl::dem::PairConstants;
using fl::dem::RollingModel;
using fl::dem::RollingStiffness;
using fl::dem::Vec3;
using namespace fl::dem::testing;

const Material kMat{1e8, 0.3, 2500};
constexpr double kR = 0.005;
constexpr double kDelta = 2e-6;
constexpr double kMuR = 0.1;

double E_star() { return 1.0 / (2.0 * (1.0 - kMat.nu * kMat.nu) / kMat.E); }
double G_star() { return 1.0 / (4.0 * (2.0 - kMat.nu) * (1.0 + kMat.nu) / kMat.E); }
double normal_force(double delta) { return 4.0 / 3.0 * E_star() * std::sqrt(kR * delta) * delta; }
double mass() { return kMat.rho * 4.0 / 3.0 * M_PI * kR * kR * kR; }
double inertia() { return 0.4 * mass() * kR * kR; }
double m_max() { return kMuR * kR * normal_force(kDelta); }

/// The fixed sphere-on-plane contact of the header.
struct Contact {
  ContactLaw law;
  PairConstants pc = make_pair_constants(kMat.E, kMat.nu, kMat.E, kMat.nu, 0.5, 0.5, kMuR);
  ContactGeometry g;
  ContactState state;
  double dt = 1e-6;

  explicit Contact(RollingModel model) {
    law.rolling = model;
    g.n = Vec3::UnitZ();
    g.delta = kDelta;
    g.R_star = kR;
    g.m_star = mass();
    g.I_r = 1.4 * mass() * kR * kR;
    g.arm_i = kR - 0.5 * kDelta;
    g.arm_j = 0.0;
  }
  /// The torque on the sphere after `steps` evaluations at relative rotation rate w.
  Vec3 roll(const Vec3& w, int steps) {
    ContactForces f;
    for (int k = 0; k < steps; ++k) f = fl::dem::hertz_mindlin(law, pc, g, Vec3::Zero(), w, dt, state);
    EXPECT_NEAR(f.fn, normal_force(kDelta), 1e-12 * normal_force(kDelta));
    EXPECT_EQ(f.ft, 0.0);
    return f.torque_i;
  }
};

void expect_vec_near(const Vec3& a, const Vec3& b, double rel) {
  EXPECT_LT((a - b).norm(), rel * b.norm()) << "got (" << a.transpose() << "), expected (" << b.transpose() << ")";
}

TEST(RollingModels, ModelCTorqueIsTheSpringPlusDashpotComputedByHand) {
  Contact c(RollingModel::C);
  const double k_r = c.law.lambda_r * 2.0 * E_star() * std::sqrt(kR * kDelta) * kMuR * kMuR * kR * kR;
  const int N = 50;
  const double w = 0.5 * m_max() / (k_r * N * c.dt);  // half the limit after N steps
  const Vec3 dir = Vec3(0.6, -0.8, 0.0);
  // A torsional part (along n) is ignored.
  const Vec3 torque = c.roll(w * dir + 3.0 * w * Vec3::UnitZ(), N);
  const Vec3 spring = -k_r * w * N * c.dt * dir;
  expect_vec_near(c.state.roll_torque, spring, 1e-12);
  expect_vec_near(torque, spring - 2.0 * c.law.eta_r * std::sqrt(c.g.I_r * k_r) * w * dir, 1e-12);
  // Past the limit: the spring is held at mu_r R F_n and the dashpot is off.
  const Vec3 held = c.roll(w * dir, 3 * N);
  expect_vec_near(held, -m_max() * dir, 1e-12);
}

TEST(RollingModels, ModelAIsTheLimitTorqueAgainstTheRollingDirection) {
  for (double w : {1e-9, 1e-3, 1.0, 1e4}) {
    Contact c(RollingModel::A);
    const Vec3 dir = Vec3(-0.28, 0.96, 0.0);
    const Vec3 torque = c.roll(w * dir + 5.0 * Vec3::UnitZ(), 1);  // torsion ignored
    expect_vec_near(torque, -m_max() * dir, 1e-12);
    EXPECT_LT(torque.dot(dir), 0.0);  // opposes the relative rolling
    EXPECT_TRUE(c.state.empty());     // no history
  }
  Contact c(RollingModel::A);
  EXPECT_EQ(c.roll(Vec3::Zero(), 1), Vec3::Zero());         // the direction is undefined: none
  EXPECT_EQ(c.roll(7.0 * Vec3::UnitZ(), 1), Vec3::Zero());  // pure torsion: none
}

TEST(RollingModels, Epsd2SpringHasStiffnessKtRSquaredAndNoDashpot) {
  Contact c(RollingModel::Epsd2);
  const double k_t = 8.0 * G_star() * std::sqrt(kR * kDelta);
  const double k_r = k_t * kR * kR;
  const int N = 40;
  const double w = 0.7 * m_max() / (k_r * N * c.dt);
  const Vec3 dir = Vec3(0.0, 1.0, 0.0);
  const Vec3 torque = c.roll(w * dir, N);
  expect_vec_near(torque, -k_r * w * N * c.dt * dir, 1e-12);  // the spring alone
  EXPECT_EQ(torque, c.state.roll_torque);
}

TEST(RollingModels, Epsd2RolledPastTheLimitHoldsMuRRFnAndUnloadsElastically) {
  Contact c(RollingModel::Epsd2);
  const double k_r = 8.0 * G_star() * std::sqrt(kR * kDelta) * kR * kR;
  const double w = m_max() / (k_r * 20 * c.dt);  // reaches the limit in 20 steps
  const Vec3 dir = Vec3(0.8, 0.6, 0.0);
  for (int steps : {25, 100, 1000}) {
    const Vec3 torque = c.roll(w * dir, steps);
    expect_vec_near(torque, -m_max() * dir, 1e-12);
  }
  // Reversing the rotation unloads the spring from the limit at its stiffness.
  const Vec3 back = c.roll(-w * dir, 5);
  expect_vec_near(back, -(m_max() - k_r * w * 5 * c.dt) * dir, 1e-12);
}

TEST(RollingModels, Epsd3IsTheSecantSpringWithDashpotOffAtTheLimit) {
  Contact c(RollingModel::Epsd3);
  c.law.lambda_r = 2.25;  // LIGGGHTS' epsd prefactor, its coeffRollStiffness here
  c.law.eta_r = 0.2;      // coeffRollVisc
  const double k_r = 2.25 * (4.0 / 3.0) * E_star() * std::sqrt(kR * kDelta) * kMuR * kMuR * kR * kR;
  const int N = 30;
  const double w = 0.4 * m_max() / (k_r * N * c.dt);
  const Vec3 dir = Vec3(1.0, 0.0, 0.0);
  const Vec3 torque = c.roll(w * dir, N);
  const double damping = 2.0 * 0.2 * std::sqrt(1.4 * mass() * kR * kR * k_r);
  expect_vec_near(torque, -(k_r * w * N * c.dt + damping * w) * dir, 1e-12);
  expect_vec_near(c.roll(w * dir, 4 * N), -m_max() * dir, 1e-12);
}

// epsd2 and epsd3 are model C's spring with the stiffness options "epsd2" and "secant": the same
// torques and histories, bit for bit, along a sequence of varying rates that crosses the limit.
TEST(RollingModels, Epsd2AndEpsd3GiveModelCsTorquesWithTheMatchingStiffnessOption) {
  const std::pair<RollingModel, RollingStiffness> cases[] = {{RollingModel::Epsd2, RollingStiffness::Epsd2},
                                                             {RollingModel::Epsd3, RollingStiffness::Secant}};
  for (const auto& [model, option] : cases) {
    Contact a(model), b(RollingModel::C);
    b.law.rolling_stiffness = option;
    for (int k = 0; k < 400; ++k) {
      const Vec3 w(30.0 * std::sin(0.05 * k), 20.0 * std::cos(0.031 * k), 4.0);
      EXPECT_EQ(a.roll(w, 1), b.roll(w, 1)) << "step " << k;
      EXPECT_EQ(a.state.roll_torque, b.state.roll_torque);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Rocking. A sphere resting on a plane under gravity at its static overlap delta_0 =
// (3 m g/(4 E* sqrt(R)))^(2/3), mu_s = 0 (no tangential force: the centre stays, the sphere
// turns about it, I_eff = I = 0.4 m R^2), started with spin w_0 about y. Below the limit the
// rolling spring is a torsional spring, I theta'' = -k_r theta - c_r theta', so
//   undamped (epsd2, k_r = k_t R^2 at delta_0):  theta = (w_0/Omega) sin(Omega t), Omega = sqrt(k_r/I),
//     energy 1/2 I w^2 + 1/2 M^2/k_r conserved;
//   damped (epsd3, c_r = 2 eta_r sqrt(I_r k_r), I_r = 1.4 m R^2): damping ratio
//     zeta = c_r/(2 sqrt(I k_r)) = eta_r sqrt(I_r/I) = eta_r sqrt(3.5), period 2 pi/(Omega sqrt(1 - zeta^2)),
//     successive maxima of w in the ratio exp(-2 pi zeta/sqrt(1 - zeta^2)).

struct Rocking {
  std::vector<double> crossings;  ///< times where w_y goes from + to -
  std::vector<double> maxima;     ///< successive maxima of w_y
  double max_energy_error = 0.0;  ///< relative, undamped only
  double max_centre_shift = 0.0;  ///< horizontal travel of the centre [m]
};

Rocking rock(RollingModel model, double eta_r, double lambda_r, double w0, double t_end, double k_r_energy) {
  const double g0 = 9.81;
  const double delta0 = std::pow(3.0 * mass() * g0 / (4.0 * E_star() * std::sqrt(kR)), 2.0 / 3.0);
  ContactLaw law;
  law.rolling = model;
  law.eta_r = eta_r;
  law.lambda_r = lambda_r;
  const auto pc = make_pair_constants(kMat.E, kMat.nu, kMat.E, kMat.nu, 0.5, 0.0, kMuR);
  const double dt = 0.01 * rayleigh_time(kMat, kR);
  TwoBody sim(law, pc, make_sphere(kR, kMat.rho, Vec3(0, 0, kR - delta0), Vec3::Zero(), Vec3(0, w0, 0)), Plane{}, dt);
  sim.set_gravity(Vec3(0, 0, -g0));
  Rocking out;
  const double e0 = 0.5 * inertia() * w0 * w0;
  double w_prev = w0, w_prev2 = w0;
  const long n = std::lround(t_end / dt);
  for (long k = 0; k < n; ++k) {
    sim.step();
    const double w = sim.i().w.y();
    if (w_prev > 0.0 && w <= 0.0) out.crossings.push_back(sim.time() - dt * w / (w - w_prev));
    if (k > 1 && w_prev >= w_prev2 && w_prev > w) out.maxima.push_back(w_prev);
    w_prev2 = w_prev;
    w_prev = w;
    out.max_centre_shift = std::max(out.max_centre_shift, std::hypot(sim.i().x.x(), sim.i().x.y()));
    if (k_r_energy > 0.0) {
      const double m = sim.state().roll_torque.norm();
      const double e = 0.5 * inertia() * sim.i().w.squaredNorm() + 0.5 * m * m / k_r_energy;
      out.max_energy_error = std::max(out.max_energy_error, std::abs(e - e0) / e0);
    }
  }
  return out;
}

double mean_period(const std::vector<double>& crossings) {
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(RollingOscillation, UndampedEpsd2SphereOnPlaneRocksWithTheTorsionalSpringPeriod) {
  const double delta0 = std::pow(3.0 * mass() * 9.81 / (4.0 * E_star() * std::sqrt(kR)), 2.0 / 3.0);
  const double k_r = 8.0 * G_star() * std::sqrt(kR * delta0) * kR * kR;
  const double omega = std::sqrt(k_r / inertia());
  const double period = 2.0 * M_PI / omega;
  const double m_lim = kMuR * kR * mass() * 9.81;
  const double w0 = 0.4 * omega * m_lim / k_r;  // amplitude k_r theta_max = 0.4 of the limit
  const Rocking r = rock(RollingModel::Epsd2, 0.3, 3.0, w0, 12.0 * period, k_r);
  std::cout << "[rolling] epsd2 rocking: period " << mean_period(r.crossings) << " s (theory " << period
            << "), energy error " << r.max_energy_error << "\n";
  ASSERT_GE(r.crossings.size(), 10u);
  EXPECT_NEAR(mean_period(r.crossings), period, 1e-3 * period);
  EXPECT_LT(r.max_energy_error, 1e-3);
  EXPECT_NEAR(r.maxima.back(), w0, 1e-3 * w0);  // no decay: eta_r is not used by epsd2
  EXPECT_LT(r.max_centre_shift, 1e-12);
}

TEST(RollingOscillation, Epsd3DashpotDecaysTheRockingAtItsDampingRatio) {
  const double eta = 0.1, lambda = 2.25;
  const double delta0 = std::pow(3.0 * mass() * 9.81 / (4.0 * E_star() * std::sqrt(kR)), 2.0 / 3.0);
  const double k_r = lambda * 4.0 / 3.0 * E_star() * std::sqrt(kR * delta0) * kMuR * kMuR * kR * kR;
  const double omega = std::sqrt(k_r / inertia());
  const double zeta = eta * std::sqrt(3.5);
  const double period = 2.0 * M_PI / (omega * std::sqrt(1.0 - zeta * zeta));
  const double ratio = std::exp(-2.0 * M_PI * zeta / std::sqrt(1.0 - zeta * zeta));
  const double m_lim = kMuR * kR * mass() * 9.81;
  const double w0 = 0.3 * omega * m_lim / k_r;
  const Rocking r = rock(RollingModel::Epsd3, eta, lambda, w0, 4.5 * period, 0.0);
  ASSERT_GE(r.crossings.size(), 4u);
  ASSERT_GE(r.maxima.size(), 3u);
  const double measured = r.maxima[2] / r.maxima[1];
  std::cout << "[rolling] epsd3 rocking: period " << mean_period(r.crossings) << " s (theory " << period
            << "), maxima ratio " << measured << " (theory " << ratio << ")\n";
  EXPECT_NEAR(mean_period(r.crossings), period, 2e-3 * period);
  EXPECT_NEAR(measured, ratio, 0.01 * ratio);
}

// ---------------------------------------------------------------------------------------------
// Rolling to a stop under model A. A ball rolling along +x on a flat wall (gravity -z, F_n = m g)
// with v = a w_y, a = R - delta/2 the lever arm, and mu_s large (no slip). With F the friction on
// the ball along x and the rolling torque mu_r R* F_n against w_y (R* = R):
//   m v' = F,   I w_y' = -a F - mu_r R F_n,   v' = a w_y'
//   =>  v' = -mu_r R F_n a/(I + m a^2)  ~  -(5/7) mu_r R* F_n/(m R) = -(5/7) mu_r g,
// a constant deceleration until it stops at v_0^2/(2 |v'|), after which model A holds it
// (chattering about w = 0). Tolerance 0.5 % on the deceleration, 1 % on the distance.
TEST(RollingDeceleration, ModelABallOnPlaneDeceleratesAtFiveSeventhsMuRG) {
  const double g0 = 9.81, v0 = 0.1;
  const double m = mass(), I = inertia(), Fn = m * g0;
  const double delta0 = std::pow(3.0 * Fn / (4.0 * E_star() * std::sqrt(kR)), 2.0 / 3.0);
  const double arm = kR - 0.5 * delta0;
  const double decel = kMuR * kR * Fn * arm / (I + m * arm * arm);
  EXPECT_NEAR(decel, 5.0 / 7.0 * kMuR * g0, 1e-3 * decel);  // the lever arm changes it by 4e-4
  ContactLaw law;
  law.rolling = RollingModel::A;
  const auto pc = make_pair_constants(kMat.E, kMat.nu, kMat.E, kMat.nu, 0.5, 0.9, kMuR);
  const double dt = 0.01 * rayleigh_time(kMat, kR);
  TwoBody sim(law, pc, make_sphere(kR, kMat.rho, Vec3(0, 0, kR - delta0), Vec3(v0, 0, 0), Vec3(0, v0 / arm, 0)),
              Plane{}, dt);
  sim.set_gravity(Vec3(0, 0, -g0));
  const double t_stop = v0 / decel;
  double t1 = 0.0, v1 = 0.0, t2 = 0.0, v2 = 0.0;
  while (sim.time() < 1.5 * t_stop) {
    sim.step();
    if (t1 == 0.0 && sim.time() >= 0.2 * t_stop) {
      t1 = sim.time();
      v1 = sim.i().v.x();
    }
    if (t2 == 0.0 && sim.time() >= 0.8 * t_stop) {
      t2 = sim.time();
      v2 = sim.i().v.x();
    }
    ASSERT_LT(sim.gap(), 0.0);
  }
  const double measured = (v1 - v2) / (t2 - t1);
  const double distance = v0 * v0 / (2.0 * decel);
  std::cout << "[rolling] model A ball: deceleration " << measured << " m/s^2 (theory " << decel << "), stopped at "
            << sim.i().x.x() << " m (theory " << distance << ")\n";
  EXPECT_NEAR(measured, decel, 5e-3 * decel);
  EXPECT_NEAR(sim.i().x.x(), distance, 0.01 * distance);
  EXPECT_LT(std::abs(sim.i().v.x()), 0.01 * v0);
}

}  // namespace
