// Oblique impacts: Chung & Ooi (2011) tests 4–8 against rigid-body impulse theory in the
// gross-sliding regime and against the qualitative Maw et al. (1976) behaviour below it.
// Inputs: as reconstructed by yade's Chung & Ooi benchmark scripts and the PySPH DEM examples
// (chung_test_*.py).
//
// Frame: the plane is z = 0 (normal +z), the sphere moves in the xz plane, spin about y.
// The contact point of a sphere on the plane is at -R z, so its velocity is
//   v_c = v_x - w_y R   (x component).
// A friction impulse J_t (along -x when v_c > 0) changes v_x by -J_t/m and w_y by -J_t R/I, with
// I = 0.4 m R^2. Normal impulse J_n = m (1 + e) v_n.
//
// Rigid-body gross sliding (slip never stops, J_t = mu J_n):
//   v_x' = v_x - mu (1+e) v_n,   w_y' = w_y - 2.5 mu (1+e) v_n / R,
//   v_c' = v_c - 3.5 mu (1+e) v_n,
// valid while v_c > 3.5 mu (1+e) v_n. Whatever the regime, kinematics ties the outputs:
//   v_c' = v_c - 3.5 J_t/m  and  R (w_y - w_y') = 2.5 J_t/m.
// Bounds for any regime (elastic tangential compliance, Maw): J_t <= mu J_n, and the
// tangential contact motion cannot gain energy, |v_c'| <= |v_c|, so 0 <= J_t/m <= (4/7) v_c.
//
// Rigid-body formulas use the input e, so each test picks a damping option whose rebound e
// equals the input (test_contact_normal.cpp): e = 0.5 (tests 6–8) uses Thornton2013 without
// attraction (0.5000); e = 0.98 (test 4) uses the paper's default, LogFormula without attraction
// (0.9801; the Thornton fit gives only 0.972 there, it does not reach beta = 0 as e -> 1);
// e = 1 (test 5) has no damping at all.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "dem/contact.hpp"
#include "tests/dem/two_body.hpp"

namespace {

using fl::dem::ContactLaw;
using fl::dem::make_pair_constants;
using fl::dem::PairConstants;
using fl::dem::RestitutionMapping;
using fl::dem::RollingModel;
using fl::dem::Vec3;
using namespace fl::dem::testing;

constexpr double kDeg = M_PI / 180.0;

ContactLaw oblique_law(RestitutionMapping mapping = RestitutionMapping::Thornton2013) {
  ContactLaw law;
  law.rolling = RollingModel::None;
  law.restitution_mapping = mapping;
  law.attractive_normal = false;
  return law;
}

PairConstants pair_constants(const Material& a, const Material& b, double e, double mu,
                             RestitutionMapping mapping = RestitutionMapping::Thornton2013) {
  return make_pair_constants(a.E, a.nu, b.E, b.nu, e, mu, 0.0, mapping);
}

/// Sphere of `mat` (radius R) hits the plane z = 0 of material `wall` with velocity
/// (v_t, 0, -v_n) and spin (0, w0, 0). Returns the sphere after separation.
Sphere impact_on_plane(const Material& mat, const Material& wall, double R, double v_t, double v_n, double w0, double e,
                       double mu, RestitutionMapping mapping = RestitutionMapping::Thornton2013) {
  const double dt = 0.01 * rayleigh_time(mat, R);
  const Sphere s = make_sphere(R, mat.rho, Vec3(0, 0, R + 2 * v_n * dt), Vec3(v_t, 0, -v_n), Vec3(0, w0, 0));
  TwoBody sim(oblique_law(mapping), pair_constants(mat, wall, e, mu, mapping), s, Plane{}, dt);
  const ImpactResult r = run_impact(sim);
  EXPECT_TRUE(r.completed);
  return r.i;
}

Material stiff_wall_of(const Material& m) { return Material{1000.0 * m.E, m.nu, m.rho}; }

void print_row(const std::string& line) { std::cout << "[chung-ooi] " << line << "\n"; }

// ---------------------------------------------------------------------------------------------
// Test 4: Al oxide sphere (R = 2.5 mm) on an Al alloy plane, |v| = 3.9 m/s at theta from the
// normal, mu = 0.092, e = 0.98, no initial spin. Gross sliding for tan(theta) > 3.5 mu (1+e),
// theta > 32.5 deg: e_t = v_x'/v_x = 1 - mu (1+e)/tan(theta), w' = 2.5 mu (1+e) v_n / R.
// Tolerance 1 % on e_t and w' from 40 deg up (edge effects of the slip/stick transition and the
// lever arm R - delta/2 stay well below that); qualitative bounds below 32.5 deg.
TEST(ChungOoiTest4, ObliqueImpactFollowsRigidBodySlidingAboveCriticalAngleAndMawBelow) {
  const Material al_oxide{380e9, 0.23, 4000}, al_alloy{70e9, 0.33, 2700};
  const double R = 2.5e-3, v = 3.9, mu = 0.092, e = 0.98;
  const double theta_c = std::atan(3.5 * mu * (1 + e)) / kDeg;
  EXPECT_NEAR(theta_c, 32.5, 0.05);  // the facts-file threshold
  for (int deg = 5; deg <= 85; deg += 5) {
    const double th = deg * kDeg;
    const double v_t = v * std::sin(th), v_n = v * std::cos(th);
    const Sphere out = impact_on_plane(al_oxide, al_alloy, R, v_t, v_n, 0.0, e, mu, RestitutionMapping::LogFormula);
    const double e_t = out.v.x() / v_t;
    const double w = out.w.y();
    const double e_t_slide = 1 - mu * (1 + e) / std::tan(th);
    const double w_slide = 2.5 * mu * (1 + e) * v_n / R;
    std::ostringstream os;
    os << std::fixed << std::setprecision(4) << "T4 theta=" << deg << " deg: e_t " << e_t << " (sliding theory "
       << e_t_slide << "), w' " << std::setprecision(2) << w << " rad/s (sliding theory " << w_slide
       << "), rebound angle " << std::atan2(out.v.x(), out.v.z()) / kDeg << " deg";
    print_row(os.str());
    if (deg >= 40) {
      EXPECT_NEAR(e_t, e_t_slide, 0.01 * e_t_slide) << "theta = " << deg;
      EXPECT_NEAR(w, w_slide, 0.01 * w_slide) << "theta = " << deg;
    } else if (deg < 30) {
      // Maw regime: the friction impulse stays below the sliding one, and below what reverses the
      // contact-point velocity without loss: 3/7 <= e_t <= 1, 0 <= w' < w_slide.
      EXPECT_GT(e_t, 3.0 / 7.0 - 1e-3) << "theta = " << deg;
      EXPECT_LT(e_t, 1.0) << "theta = " << deg;
      EXPECT_GT(e_t, e_t_slide) << "theta = " << deg;
      EXPECT_GT(w, 0.0) << "theta = " << deg;
      EXPECT_LT(w, w_slide) << "theta = " << deg;
    }
    // Any regime: the rebound normal speed is e v_n (tolerance 1 %).
    EXPECT_NEAR(out.v.z(), e * v_n, 0.01 * e * v_n) << "theta = " << deg;
  }
}

// ---------------------------------------------------------------------------------------------
// Test 5: constant v_n = 5 m/s, varying v_t, R = 10 um, mu = 0.3, e = 1, on a plane 1000x
// stiffer than the sphere (steel and polyethylene spheres). Normalised incident angle
// psi1 = v_t/(mu v_n) (Maw et al. use chi psi1 with chi = 2(1-nu)/(2-nu); here unscaled),
// normalised recoil psi2 = v_c'/(mu v_n), normalised spin Omega = w' R/(mu v_n) and normalised
// friction impulse j = (v_t - v_x')/(mu v_n).
// Rigid-body sliding (psi1 > 3.5 (1+e) = 7): j = 1+e = 2, Omega = 2.5 (1+e) = 5,
// psi2 = psi1 - 7. Tolerances: j 0.1 % (the cap mu F_n is applied every step, so the impulse
// ratio is exact up to the normal rebound); Omega and psi2 1 % plus delta_max/(2R) from the Hertz
// closed form, because the lever arm is R - delta/2, not R (delta_max/R = 0.65 % for steel,
// 2.7 % for polyethylene at 5 m/s).
// Every regime: 0 < j <= 2, 0 < Omega <= 5, psi2 < psi1 and psi2 >= -psi1 (the tangential
// contact motion cannot gain energy).
// Note (Maw regime, printed): at psi1 <= 1 the elastic tangential oscillation (frequency ratio
// to the normal one sqrt(14 G*/E*) = 1.70 for nu = 0.3) almost completes a full cycle during the
// contact, so psi2 comes out positive (0.47 at psi1 = 0.5) rather than reversed; this follows
// from the total-displacement spring of eq. 5, F_t = k_t(delta) delta_t.
struct Test5Case {
  const char* name;
  Material mat;
};

void PrintTo(const Test5Case& c, std::ostream* os) {
  *os << c.name << " (";
  PrintTo(c.mat, os);
  *os << ")";
}

class ChungOoiTest5 : public ::testing::TestWithParam<Test5Case> {};

TEST_P(ChungOoiTest5, RecoilAndSpinVersusNormalisedIncidentAngle) {
  const Test5Case& c = GetParam();
  const double R = 10e-6, v_n = 5.0, mu = 0.3, e = 1.0;
  const Material wall = stiff_wall_of(c.mat);
  const double m = sphere_mass(R, c.mat.rho);
  const double arm_tol = hertz_impact(effective_E(c.mat, wall), R, m, v_n).delta_max / (2 * R);
  for (double psi1 : {0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 14.0, 20.0}) {
    const double v_t = psi1 * mu * v_n;
    const Sphere out = impact_on_plane(c.mat, wall, R, v_t, v_n, 0.0, e, mu);
    const double psi2 = (out.v.x() - out.w.y() * R) / (mu * v_n);
    const double omega = out.w.y() * R / (mu * v_n);
    const double j = (v_t - out.v.x()) / (mu * v_n);
    std::ostringstream os;
    os << std::fixed << std::setprecision(3) << "T5 " << c.name << " psi1=" << psi1 << ": psi2 " << psi2
       << " (sliding theory " << psi1 - 7.0 << "), Omega " << omega << " (sliding theory 5), j " << j
       << " (sliding theory 2)";
    print_row(os.str());
    EXPECT_GT(j, 0.0);
    EXPECT_LE(j, 2.0 * (1 + 1e-3));
    EXPECT_GT(omega, 0.0);
    EXPECT_LE(omega, 5.0 * (1 + 1e-3));
    EXPECT_GE(psi2, -psi1 - 1e-3);
    EXPECT_LT(psi2, psi1);
    if (psi1 >= 8.0) {
      EXPECT_NEAR(j, 2.0, 0.001 * 2.0) << "psi1 = " << psi1;
      EXPECT_NEAR(omega, 5.0, (0.01 + arm_tol) * 5.0) << "psi1 = " << psi1;
      EXPECT_NEAR(psi2, psi1 - 7.0, (0.01 + arm_tol) * 5.0) << "psi1 = " << psi1;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Materials, ChungOoiTest5,
                         ::testing::Values(Test5Case{"steel", {208e9, 0.30, 7850}},
                                           Test5Case{"polyethylene", {1e9, 0.40, 1400}}),
                         [](const auto& p) { return "Test5_" + camel_case(p.param.name) + "_IncidentAngleSweep"; });

// ---------------------------------------------------------------------------------------------
// Test 6: sphere (R = 0.1 m) on a plane 1000x stiffer, v_n = 0.2 m/s, no tangential velocity,
// initial spin w0 in [0.175, 21] rad/s about y, mu = 0.4, e = 0.5 (Al alloy and nylon spheres).
// The contact point starts slipping backwards at v_c = -w0 R. Normalised input W = w0 R/v_n;
// outputs: normalised post-impact slip s' = (w' R - v_x')/v_n (Chung & Ooi's (wR + v_t)/v_n with
// their sign convention) and rebound angle atan(v_x'/v_z').
// Rigid-body sliding (W > 3.5 mu (1+e) = 2.1): s' = W - 2.1, v_x' = mu (1+e) v_n, so the rebound
// angle is atan(mu (1+e)/e) = 50.19 deg for every W. Any regime: s' = W - 3.5 v_x'/v_n,
// -W <= s' <= W, 0 <= v_x' <= mu (1+e) v_n. Tolerance 1 % (sliding), 0.5 % of W (identity).
struct SpinCase {
  const char* name;
  Material mat;
};

void PrintTo(const SpinCase& c, std::ostream* os) {
  *os << c.name << " (";
  PrintTo(c.mat, os);
  *os << ")";
}

struct SpinResult {
  double W, s_out, rebound_deg;
};

std::vector<SpinResult> spin_sweep_on_plane(const Material& mat, const Material& wall) {
  const double R = 0.1, v_n = 0.2, mu = 0.4, e = 0.5;
  std::vector<SpinResult> res;
  for (double w0 : {0.175, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 14.0, 21.0}) {
    const Sphere out = impact_on_plane(mat, wall, R, 0.0, v_n, w0, e, mu);
    res.push_back({w0 * R / v_n, (out.w.y() * R - out.v.x()) / v_n, std::atan2(out.v.x(), out.v.z()) / kDeg});
  }
  return res;
}

class ChungOoiTest6 : public ::testing::TestWithParam<SpinCase> {};

TEST_P(ChungOoiTest6, SpinningSphereOnPlaneFollowsRigidBodySlidingAtHighSpin) {
  const SpinCase& c = GetParam();
  const double mu = 0.4, e = 0.5;
  const double angle_slide = std::atan(mu * (1 + e) / e) / kDeg;
  EXPECT_NEAR(angle_slide, 50.19, 0.01);
  for (const SpinResult& r : spin_sweep_on_plane(c.mat, stiff_wall_of(c.mat))) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(3) << "T6 " << c.name << " w0R/v_n=" << r.W << ": s' " << r.s_out
       << " (sliding theory " << r.W - 2.1 << "), rebound angle " << std::setprecision(2) << r.rebound_deg
       << " deg (sliding theory " << angle_slide << ")";
    print_row(os.str());
    const double vx = std::tan(r.rebound_deg * kDeg) * e;  // v_x'/v_n
    EXPECT_NEAR(r.s_out, r.W - 3.5 * vx, 0.005 * r.W);
    EXPECT_LE(std::abs(r.s_out), r.W * (1 + 1e-3));
    EXPECT_GE(vx, 0.0);
    EXPECT_LE(vx, mu * (1 + e) * (1 + 1e-3));
    if (r.W > 2.5) {
      EXPECT_NEAR(r.s_out, r.W - 2.1, 0.01 * r.W);
      EXPECT_NEAR(r.rebound_deg, angle_slide, 0.01 * angle_slide);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Materials, ChungOoiTest6,
                         ::testing::Values(SpinCase{"Al_alloy", {70e9, 0.33, 2700}},
                                           SpinCase{"nylon", {2.5e9, 0.40, 1000}}),
                         [](const auto& p) { return "Test6_" + camel_case(p.param.name) + "_SpinningOnPlane"; });

// ---------------------------------------------------------------------------------------------
// Test 7: two identical spheres (R = 0.1 m) approach at +/-0.2 m/s along z, both spinning at w0
// about +y (in each sphere's own frame facing the contact the spins are opposite, so the
// surfaces slide past each other at 2 w0 R). mu = 0.4, e = 0.5 (Al alloy, copper).
// Rigid-body sliding: normal impulse J = m* (1+e) 2 v_n = m (1+e) v_n; upper sphere
// v_x' = +mu (1+e) v_n, lower sphere -mu (1+e) v_n, both w' = w0 - 2.5 mu (1+e) v_n/R. Sliding
// holds while w0 R/v_n > 3.5 mu (1+e) = 2.1 (the relative slip 2 w0 R - 7 mu (1+e) v_n > 0).
// Any regime: symmetry (v_x' opposite, w' equal) and 0 <= v_x' <= mu (1+e) v_n.
// Tolerance 1 %.
class ChungOoiTest7 : public ::testing::TestWithParam<SpinCase> {};

TEST_P(ChungOoiTest7, TwoSpinningSpheresFollowRigidBodySlidingAtHighSpin) {
  const SpinCase& c = GetParam();
  const double R = 0.1, v_n = 0.2, mu = 0.4, e = 0.5;
  const double dt = 0.01 * rayleigh_time(c.mat, R);
  for (double w0 : {0.175, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 21.0}) {
    const Sphere a = make_sphere(R, c.mat.rho, Vec3(0, 0, R + 2 * v_n * dt), Vec3(0, 0, -v_n), Vec3(0, w0, 0));
    const Sphere b = make_sphere(R, c.mat.rho, Vec3(0, 0, -R - 2 * v_n * dt), Vec3(0, 0, v_n), Vec3(0, w0, 0));
    TwoBody sim(oblique_law(), pair_constants(c.mat, c.mat, e, mu), a, b, dt);
    const ImpactResult r = run_impact(sim);
    ASSERT_TRUE(r.completed);
    const double vx = r.i.v.x(), w = r.i.w.y();
    const double vx_slide = mu * (1 + e) * v_n, w_slide = w0 - 2.5 * mu * (1 + e) * v_n / R;
    std::ostringstream os;
    os << std::fixed << std::setprecision(4) << "T7 " << c.name << " w0=" << w0 << " rad/s: v_t' " << vx
       << " m/s (sliding theory " << vx_slide << "), w' " << w << " rad/s (sliding theory " << w_slide << ")";
    print_row(os.str());
    EXPECT_NEAR(r.j.v.x(), -vx, 1e-9 + 1e-6 * std::abs(vx));
    EXPECT_NEAR(r.j.w.y(), w, 1e-9 + 1e-6 * std::abs(w));
    EXPECT_GE(vx, 0.0);
    EXPECT_LE(vx, vx_slide * (1 + 1e-3));
    EXPECT_NEAR(r.i.v.z(), e * v_n, 0.01 * e * v_n);
    if (w0 * R / v_n > 2.5) {
      EXPECT_NEAR(vx, vx_slide, 0.01 * vx_slide) << "w0 = " << w0;
      EXPECT_NEAR(w, w_slide, 0.01 * w0) << "w0 = " << w0;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Materials, ChungOoiTest7,
                         ::testing::Values(SpinCase{"Al_alloy", {70e9, 0.33, 2700}},
                                           SpinCase{"copper", {120e9, 0.35, 8900}}),
                         [](const auto& p) { return "Test7_" + camel_case(p.param.name) + "_TwoSpinningSpheres"; });

// ---------------------------------------------------------------------------------------------
// Test 8: a small sphere (R1 = 0.1 m, v_n = 0.2 m/s, spin w0) hits a large one (R2 = 0.5 m,
// density x1000, at rest): the large sphere acts as a plane of the same material. With
// Hertz–Mindlin the normalised tangential response depends only on k_t/k_n = 4G*/E* and the
// mass ratios, not on R*, so s' and the rebound angle must equal those of the same sphere on a
// plane with the large sphere's E and nu (tolerance 0.01 in s' and 0.2 deg), and follow the
// rigid-body sliding values of test 6 at high spin (1 %). Al alloy and nylon.
class ChungOoiTest8 : public ::testing::TestWithParam<SpinCase> {};

TEST_P(ChungOoiTest8, SmallOnLargeSphereAgreesWithSphereOnPlane) {
  const SpinCase& c = GetParam();
  const double R1 = 0.1, R2 = 0.5, v_n = 0.2, mu = 0.4, e = 0.5;
  const double dt = 0.01 * rayleigh_time(c.mat, R1);
  const Material heavy{c.mat.E, c.mat.nu, 1000.0 * c.mat.rho};
  const std::vector<SpinResult> wall = spin_sweep_on_plane(c.mat, c.mat);
  const double angle_slide = std::atan(mu * (1 + e) / e) / kDeg;
  for (const SpinResult& ref : wall) {
    const double w0 = ref.W * v_n / R1;
    const Sphere a = make_sphere(R1, c.mat.rho, Vec3(0, 0, R1 + 2 * v_n * dt), Vec3(0, 0, -v_n), Vec3(0, w0, 0));
    const Sphere b = make_sphere(R2, heavy.rho, Vec3(0, 0, -R2), Vec3::Zero());
    TwoBody sim(oblique_law(), pair_constants(c.mat, heavy, e, mu), a, b, dt);
    const ImpactResult r = run_impact(sim);
    ASSERT_TRUE(r.completed);
    // Relative to the large sphere's (tiny) motion.
    const Vec3 dv = r.i.v - r.j.v;
    const double s_out = (r.i.w.y() * R1 + r.j.w.y() * R2 - dv.x()) / v_n;
    const double angle = std::atan2(dv.x(), dv.z()) / kDeg;
    std::ostringstream os;
    os << std::fixed << std::setprecision(3) << "T8 " << c.name << " w0R/v_n=" << ref.W << ": s' " << s_out
       << " (sphere-on-plane " << ref.s_out << "), rebound angle " << std::setprecision(2) << angle
       << " deg (sphere-on-plane " << ref.rebound_deg << ")";
    print_row(os.str());
    EXPECT_NEAR(s_out, ref.s_out, 0.01) << "W = " << ref.W;
    EXPECT_NEAR(angle, ref.rebound_deg, 0.2) << "W = " << ref.W;
    if (ref.W > 2.5) {
      EXPECT_NEAR(s_out, ref.W - 2.1, 0.01 * ref.W);
      EXPECT_NEAR(angle, angle_slide, 0.01 * angle_slide);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Materials, ChungOoiTest8,
                         ::testing::Values(SpinCase{"Al_alloy", {70e9, 0.33, 2700}},
                                           SpinCase{"nylon", {2.5e9, 0.40, 1000}}),
                         [](const auto& p) { return "Test8_" + camel_case(p.param.name) + "_SmallOnLargeSphere"; });

}  // namespace
