// Normal impacts: Chung & Ooi (2011) tests 1–3 against closed-form Hertz theory, restitution
// mapping, energy conservation for e = 1. Inputs: as reconstructed by yade's Chung & Ooi
// benchmark scripts (Test1.py…Test4.py) and the PySPH DEM examples (chung_test_*.py).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "dem/contact.hpp"
#include "tests/dem/two_body.hpp"

namespace {

using fl::dem::ContactLaw;
using fl::dem::make_pair_constants;
using fl::dem::RestitutionMapping;
using fl::dem::RollingModel;
using fl::dem::Vec3;
using namespace fl::dem::testing;

ContactLaw no_rolling_law() {
  ContactLaw law;
  law.rolling = RollingModel::None;
  return law;
}

void report(const std::string& what, double expected, double obtained, const std::string& unit) {
  std::ostringstream os;
  os << std::setprecision(5) << what << ": expected " << expected << " " << unit << ", obtained " << obtained << " "
     << unit << " (rel. err. " << std::setprecision(2) << 100.0 * (obtained - expected) / expected << " %)";
  std::cout << "[chung-ooi] " << os.str() << "\n";
  ::testing::Test::RecordProperty(what, os.str());
}

// ---------------------------------------------------------------------------------------------
// Test 1: elastic normal impact of two identical spheres, R = 10 mm, v = +10 / -10 m/s, e = 1,
// g = 0. Expected: Hertz closed forms with E* = E/(2(1-nu^2)), R* = R/2, m* = m/2, v = 20 m/s.
// Table of physics-facts §4: glass 10.70 kN, 274.1 um, 40.3 us; limestone 7.11 kN, 368.3 um,
// 54.2 us. Tolerance 1 % (step 1 % of the Rayleigh time: ~300 steps per contact).
struct Test1Case {
  const char* name;
  Material mat;
  double f_table, d_table, t_table;  // physics-facts §4 table (rounded)
};

void PrintTo(const Test1Case& c, std::ostream* os) {
  *os << c.name << " (";
  PrintTo(c.mat, os);
  *os << "; table F_max = " << c.f_table << " N, delta_max = " << c.d_table << " m, t_c = " << c.t_table << " s)";
}

class ChungOoiTest1 : public ::testing::TestWithParam<Test1Case> {};

TEST_P(ChungOoiTest1, TwoIdenticalSpheresMatchHertzForceOverlapAndContactTime) {
  const Test1Case& c = GetParam();
  const double R = 0.010, v = 10.0;
  const double dt = 0.01 * rayleigh_time(c.mat, R);
  const auto pc = make_pair_constants(c.mat.E, c.mat.nu, c.mat.E, c.mat.nu, 1.0, 0.0, 0.0);
  const Sphere a = make_sphere(R, c.mat.rho, Vec3(0, 0, R + 2 * v * dt), Vec3(0, 0, -v));
  const Sphere b = make_sphere(R, c.mat.rho, Vec3(0, 0, -R - 2 * v * dt), Vec3(0, 0, v));
  TwoBody sim(no_rolling_law(), pc, a, b, dt);
  const ImpactResult r = run_impact(sim);
  ASSERT_TRUE(r.completed);

  const double E_star = effective_E(c.mat, c.mat);
  const HertzImpact h = hertz_impact(E_star, R / 2, a.m / 2, 2 * v);
  // The closed forms reproduce the facts-file table (to its rounding).
  EXPECT_NEAR(h.f_max, c.f_table, 0.005 * c.f_table);
  EXPECT_NEAR(h.delta_max, c.d_table, 0.005 * c.d_table);
  EXPECT_NEAR(h.t_c, c.t_table, 0.005 * c.t_table);

  report(std::string("T1 ") + c.name + " F_max", h.f_max, r.f_max, "N");
  report(std::string("T1 ") + c.name + " delta_max", h.delta_max, r.delta_max, "m");
  report(std::string("T1 ") + c.name + " t_c", h.t_c, r.contact_time, "s");
  EXPECT_NEAR(r.f_max, h.f_max, 0.01 * h.f_max);
  EXPECT_NEAR(r.delta_max, h.delta_max, 0.01 * h.delta_max);
  EXPECT_NEAR(r.contact_time, h.t_c, 0.01 * h.t_c);
  // Elastic: the spheres leave with their incoming speeds reversed.
  EXPECT_NEAR(r.i.v.z(), v, 1e-3 * v);
  EXPECT_NEAR(r.j.v.z(), -v, 1e-3 * v);
}

INSTANTIATE_TEST_SUITE_P(Materials, ChungOoiTest1,
                         ::testing::Values(Test1Case{"glass", {48e9, 0.20, 2800}, 10.70e3, 274.1e-6, 40.3e-6},
                                           Test1Case{"limestone", {20e9, 0.25, 2500}, 7.11e3, 368.3e-6, 54.2e-6}),
                         [](const auto& p) { return "Test1_" + camel_case(p.param.name) + "_SphereOnSphere"; });

// ---------------------------------------------------------------------------------------------
// Test 2: elastic normal impact of a sphere (R = 0.1 m, v = 0.2 m/s) on a plane 1000x stiffer
// than the sphere (as yade does), e = 1. Expected: Hertz closed forms with the pair's E*
// (1/E* = (1-nu^2)/E (1 + 1/1000)), R* = R, m* = m; the rigid-plane table of physics-facts §4
// (Al alloy 11.37 kN, 49.7 um, 0.732 ms; Mg alloy 7.23 kN, 52.1 um, 0.767 ms) differs from it
// by < 0.1 %. Tolerance 1 %.
class ChungOoiTest2 : public ::testing::TestWithParam<Test1Case> {};

TEST_P(ChungOoiTest2, SphereOnStiffPlaneMatchesHertzForceOverlapAndContactTime) {
  const Test1Case& c = GetParam();
  const double R = 0.10, v = 0.2;
  const Material wall{1000.0 * c.mat.E, c.mat.nu, c.mat.rho};
  const double dt = 0.01 * rayleigh_time(c.mat, R);
  const auto pc = make_pair_constants(c.mat.E, c.mat.nu, wall.E, wall.nu, 1.0, 0.0, 0.0);
  const Sphere s = make_sphere(R, c.mat.rho, Vec3(0, 0, R + 2 * v * dt), Vec3(0, 0, -v));
  TwoBody sim(no_rolling_law(), pc, s, Plane{}, dt);
  const ImpactResult r = run_impact(sim);
  ASSERT_TRUE(r.completed);

  const HertzImpact h = hertz_impact(effective_E(c.mat, wall), R, s.m, v);
  const HertzImpact rigid = hertz_impact(c.mat.E / (1 - c.mat.nu * c.mat.nu), R, s.m, v);
  EXPECT_NEAR(rigid.f_max, c.f_table, 0.005 * c.f_table);
  EXPECT_NEAR(rigid.delta_max, c.d_table, 0.005 * c.d_table);
  EXPECT_NEAR(rigid.t_c, c.t_table, 0.005 * c.t_table);

  report(std::string("T2 ") + c.name + " F_max", h.f_max, r.f_max, "N");
  report(std::string("T2 ") + c.name + " delta_max", h.delta_max, r.delta_max, "m");
  report(std::string("T2 ") + c.name + " t_c", h.t_c, r.contact_time, "s");
  report(std::string("T2 ") + c.name + " F_max vs rigid-plane table", c.f_table, r.f_max, "N");
  report(std::string("T2 ") + c.name + " delta_max vs rigid-plane table", c.d_table, r.delta_max, "m");
  report(std::string("T2 ") + c.name + " t_c vs rigid-plane table", c.t_table, r.contact_time, "s");
  EXPECT_NEAR(r.f_max, h.f_max, 0.01 * h.f_max);
  EXPECT_NEAR(r.delta_max, h.delta_max, 0.01 * h.delta_max);
  EXPECT_NEAR(r.contact_time, h.t_c, 0.01 * h.t_c);
  EXPECT_NEAR(r.f_max, rigid.f_max, 0.01 * rigid.f_max);
  EXPECT_NEAR(r.delta_max, rigid.delta_max, 0.01 * rigid.delta_max);
  EXPECT_NEAR(r.contact_time, rigid.t_c, 0.01 * rigid.t_c);
  EXPECT_NEAR(r.i.v.z(), v, 1e-3 * v);
}

INSTANTIATE_TEST_SUITE_P(Materials, ChungOoiTest2,
                         ::testing::Values(Test1Case{"Al_alloy", {70e9, 0.30, 2699}, 11.37e3, 49.7e-6, 0.732e-3},
                                           Test1Case{"Mg_alloy", {40e9, 0.35, 1800}, 7.23e3, 52.1e-6, 0.767e-3}),
                         [](const auto& p) { return "Test2_" + camel_case(p.param.name) + "_SphereOnStiffPlane"; });

// ---------------------------------------------------------------------------------------------
// Test 3: normal impact at v_n = 3.9 m/s (R = 2.5 mm) on a plane 1000x stiffer than the sphere,
// input e in {0.2, 0.4, 0.6, 0.8, 1.0}; expected rebound e = input e (identity).
const Material kAlOxide{380e9, 0.23, 4000};
const Material kCastIron{100e9, 0.25, 7000};

double rebound_restitution(const Material& mat, double e, bool attractive, RestitutionMapping mapping) {
  const double R = 2.5e-3, v = 3.9;
  const Material wall{1000.0 * mat.E, mat.nu, mat.rho};
  const double dt = 0.01 * rayleigh_time(mat, R);
  ContactLaw law = no_rolling_law();
  law.attractive_normal = attractive;
  law.restitution_mapping = mapping;
  const auto pc = make_pair_constants(mat.E, mat.nu, wall.E, wall.nu, e, 0.0, 0.0, mapping);
  const Sphere s = make_sphere(R, mat.rho, Vec3(0, 0, R + 2 * v * dt), Vec3(0, 0, -v));
  TwoBody sim(law, pc, s, Plane{}, dt);
  const ImpactResult r = run_impact(sim);
  EXPECT_TRUE(r.completed);
  return r.i.v.z() / v;
}

const char* mapping_name(RestitutionMapping m) {
  return m == RestitutionMapping::LogFormula ? "LogFormula" : "Thornton2013";
}

// All four damping options, both materials: printed for the issue note (checks follow).
TEST(ChungOoiTest3, ReboundRestitutionTableForAllDampingOptions) {
  for (const Material* mat : {&kAlOxide, &kCastIron}) {
    for (bool attractive : {false, true}) {
      for (RestitutionMapping mapping : {RestitutionMapping::LogFormula, RestitutionMapping::Thornton2013}) {
        std::ostringstream os;
        os << (mat == &kAlOxide ? "Al oxide" : "cast iron") << ", " << mapping_name(mapping)
           << (attractive ? ", attractive" : ", no attraction") << ": input->rebound";
        for (double e : {0.2, 0.25, 0.4, 0.5, 0.6, 0.75, 0.8, 0.9, 1.0}) {
          const double out = rebound_restitution(*mat, e, attractive, mapping);
          os << std::fixed << std::setprecision(4) << "  " << e << "->" << out;
        }
        std::cout << "[chung-ooi] T3 " << os.str() << "\n";
      }
    }
  }
}

// The project's check: rebound restitution within 2 % of the input e for e in
// {0.25, 0.5, 0.75, 0.9} (and the Chung & Ooi inputs {0.2, ..., 1.0}). It holds for exactly two
// of the four option combinations:
//  * Thornton2013 mapping without attraction (the fit is made for Hertz without attraction);
//  * LogFormula with attraction (LIGGGHTS' default: limitForce off).
// Measured (both materials agree to 1e-3): deviation below 0.2 % for every e listed.
struct RestitutionOptions {
  const char* name;
  bool attractive;
  RestitutionMapping mapping;
};

void PrintTo(const RestitutionOptions& o, std::ostream* os) {
  *os << o.name << " (" << mapping_name(o.mapping) << (o.attractive ? ", attractive" : ", no attraction") << ")";
}

class RestitutionWithin2Percent : public ::testing::TestWithParam<RestitutionOptions> {};

TEST_P(RestitutionWithin2Percent, ReboundEqualsInputRestitution) {
  const RestitutionOptions& o = GetParam();
  for (const Material* mat : {&kAlOxide, &kCastIron}) {
    for (double e : {0.25, 0.5, 0.75, 0.9, 0.2, 0.4, 0.6, 0.8, 1.0}) {
      const double out = rebound_restitution(*mat, e, o.attractive, o.mapping);
      EXPECT_NEAR(out, e, 0.02 * e) << o.name << ", input e = " << e;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    MeetingOptions, RestitutionWithin2Percent,
    ::testing::Values(RestitutionOptions{"Thornton2013_no_attraction", false, RestitutionMapping::Thornton2013},
                      RestitutionOptions{"LogFormula_attractive", true, RestitutionMapping::LogFormula}),
    [](const auto& p) { return "Test3_" + camel_case(p.param.name); });

// The paper's default (eq. 7 LogFormula, force clamped at 0) does NOT meet the 2 % check for
// e <= 0.5: clamping removes the attractive end of the damped force, so less energy is lost
// and the sphere rebounds faster than the input e. Obtained (Al oxide and cast iron alike):
// 0.2 -> 0.325, 0.25 -> 0.361, 0.4 -> 0.472, 0.5 -> 0.550, 0.6 -> 0.632, 0.75 -> 0.763,
// 0.8 -> 0.808, 0.9 -> 0.902. This test pins the direction of the bias (rebound > e for every
// e < 1) and that the check passes only from e = 0.75 up; the numbers are printed above.
TEST(ChungOoiTest3, PaperDefaultOverestimatesReboundForLowRestitution) {
  for (const Material* mat : {&kAlOxide, &kCastIron}) {
    for (double e : {0.2, 0.25, 0.4, 0.5, 0.6, 0.75, 0.8, 0.9}) {
      const double out = rebound_restitution(*mat, e, false, RestitutionMapping::LogFormula);
      EXPECT_GT(out, e) << "input e = " << e;
      if (e >= 0.75) {
        EXPECT_NEAR(out, e, 0.02 * e) << "input e = " << e;
      } else {
        EXPECT_GT(out, 1.02 * e) << "input e = " << e;
      }
    }
    EXPECT_NEAR(rebound_restitution(*mat, 1.0, false, RestitutionMapping::LogFormula), 1.0, 1e-4);
  }
}

// Hertz with this damping (c ~ delta^(1/4)) has a speed-independent restitution: the same e at
// 0.39, 3.9 and 39 m/s (Al oxide, both meeting option sets). Tolerance 0.5 %.
TEST(ChungOoiTest3, ReboundRestitutionIndependentOfImpactSpeed) {
  const double R = 2.5e-3;
  const Material wall{1000.0 * kAlOxide.E, kAlOxide.nu, kAlOxide.rho};
  const double dt = 0.01 * rayleigh_time(kAlOxide, R);
  for (const auto& [attractive, mapping] :
       {std::pair{false, RestitutionMapping::Thornton2013}, std::pair{true, RestitutionMapping::LogFormula}}) {
    ContactLaw law = no_rolling_law();
    law.attractive_normal = attractive;
    law.restitution_mapping = mapping;
    const auto pc = make_pair_constants(kAlOxide.E, kAlOxide.nu, wall.E, wall.nu, 0.5, 0.0, 0.0, mapping);
    for (double v : {0.39, 3.9, 39.0}) {
      const Sphere s = make_sphere(R, kAlOxide.rho, Vec3(0, 0, R + 2 * v * dt), Vec3(0, 0, -v));
      TwoBody sim(law, pc, s, Plane{}, dt);
      const ImpactResult r = run_impact(sim);
      ASSERT_TRUE(r.completed);
      EXPECT_NEAR(r.i.v.z() / v, 0.5, 0.005 * 0.5) << "v = " << v;
    }
  }
}

// Test 3 at e = 1: the Hertz closed forms (Al oxide 615 N, 8.09 um, 6.10 us; cast iron 507 N,
// 17.19 um, 12.97 us on a rigid plane). Tolerance 1 %.
TEST(ChungOoiTest3, ElasticCaseMatchesHertz) {
  for (const auto& [mat, name] : {std::pair{kAlOxide, "Al_oxide"}, std::pair{kCastIron, "cast_iron"}}) {
    const double R = 2.5e-3, v = 3.9;
    const Material wall{1000.0 * mat.E, mat.nu, mat.rho};
    const double dt = 0.01 * rayleigh_time(mat, R);
    const auto pc = make_pair_constants(mat.E, mat.nu, wall.E, wall.nu, 1.0, 0.0, 0.0);
    const Sphere s = make_sphere(R, mat.rho, Vec3(0, 0, R + 2 * v * dt), Vec3(0, 0, -v));
    TwoBody sim(no_rolling_law(), pc, s, Plane{}, dt);
    const ImpactResult r = run_impact(sim);
    ASSERT_TRUE(r.completed);
    const HertzImpact h = hertz_impact(effective_E(mat, wall), R, s.m, v);
    report(std::string("T3 ") + name + " (e=1) F_max", h.f_max, r.f_max, "N");
    report(std::string("T3 ") + name + " (e=1) delta_max", h.delta_max, r.delta_max, "m");
    report(std::string("T3 ") + name + " (e=1) t_c", h.t_c, r.contact_time, "s");
    EXPECT_NEAR(r.f_max, h.f_max, 0.01 * h.f_max);
    EXPECT_NEAR(r.delta_max, h.delta_max, 0.01 * h.delta_max);
    EXPECT_NEAR(r.contact_time, h.t_c, 0.01 * h.t_c);
  }
}

// Known limitation of the Thornton et al. (2013) fit (dem/contact.hpp, beta_from_restitution,
// Thornton2013 branch): the polynomial does not reach beta = 0 as e -> 1 (alpha(1) = -12.18, so
// beta(1-) = 0.0045/sqrt(5/6) = 0.0049) and the function jumps to 0 at e = 1 exactly. Rebound
// obtained (no attraction, Al oxide): 0.95 -> 0.948, 0.97 -> 0.965, 0.98 -> 0.972,
// 0.99 -> 0.979, 0.995 -> 0.982, 1.0 -> 1.0. Still inside the project's 2 % check, but the trend
// is wrong and test 4 (e = 0.98) would lose 0.8 %. Expected: rebound within 0.5 % of e for e in
// [0.95, 0.995]. Disabled until the mapping is fixed (see the report: e.g. use the log formula,
// accurate to 0.25 % without attraction above e = 0.93, for e > 0.93).
TEST(ChungOoiTest3, Thornton2013MappingStaysAccurateNearElastic) {
  for (double e : {0.95, 0.97, 0.98, 0.99, 0.995}) {
    const double out = rebound_restitution(kAlOxide, e, false, RestitutionMapping::Thornton2013);
    EXPECT_NEAR(out, e, 0.005 * e) << "input e = " << e;
  }
}

}  // namespace
