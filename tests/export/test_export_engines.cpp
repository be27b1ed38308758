// Exported decks run by Debian's LIGGGHTS (`liggghts`) and LAMMPS (`lmp`), against flowlayer's
// own run of the same state. Skipped, with a message, when the binary is not installed.
//
// 1. The schedule formulas: each engine evaluates the value and the integral of a ramp at two
//    times; the closed forms are worked out below (1e-12).
// 2. Two spheres stacked on the drum's lowest line, touching without overlap and at rest, fall
//    into their contacts for 24 steps (the first compression, when the speeds are largest and
//    the damping has acted for half a contact time): positions and velocities after the last
//    step against flowlayer's run. In the normal direction the law is the same (LIGGGHTS' hertz;
//    LAMMPS' hertz/material with E = 2 E* and Tsuji's alpha matched to eq. 3), the motion is
//    along z only (no tangential or rolling forces), and the lowest line is the middle of a
//    facet of LIGGGHTS' mesh, tangent to the cylinder. The scales are the equilibrium overlap
//    delta under both weights and the speed sqrt(2 g delta).
//    LIGGGHTS runs the same arithmetic: measured 4e-12 of delta and 5e-12 of the speed; the
//    tolerance 1e-6 / 1e-4 leaves room for other compilers. LAMMPS differs by 1.3 % of delta
//    and 0.7 % of the speed (measured); the tolerance is 3 %. Its wall contact is 1.7 % stiffer
//    than the E* the deck gives it (a settled single sphere sits at flowlayer's height when the
//    wall's E is scaled by 0.983), which the deck does not correct. A factor 2 in E* moves the
//    overlap by 59 %. (How far a wrong damping moves this step's speed was not measured.)
#include "analysis/frame.hpp"
#include "analysis/io/reader.hpp"
#include "dem/setups/drum.hpp"
#include "dem/setups/incline.hpp"
#include "dem/setups/ledge.hpp"
#include "export_test_util.hpp"
#include "sim/export/export.hpp"
#include "sim/export/schedule_formula.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include <unistd.h>

namespace {

using namespace fl::sim::exporting;
namespace fs = std::filesystem;

std::string engine_binary(Engine e) { return fl::test_export::find_binary(e == Engine::Liggghts ? "liggghts" : "lmp"); }
const char* engine_name(Engine e) {
  return e == Engine::Liggghts ? "liggghts (apt-get install liggghts)" : "lmp (apt-get install lammps)";
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("flowlayer_export_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Runs `bin -in in.flowlayer` in `dir`; returns its exit status and leaves its output in log.txt.
int run_engine(const std::string& bin, const fs::path& dir) {
  const std::string cmd = "cd '" + dir.string() + "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 '" +
                          bin + "' -echo screen -in in.flowlayer > log.txt 2>&1";
  return std::system(cmd.c_str());
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

class EngineTest : public ::testing::TestWithParam<Engine> {
 protected:
  void SetUp() override {
    bin_ = engine_binary(GetParam());
    if (bin_.empty()) GTEST_SKIP() << "not installed: " << engine_name(GetParam());
  }
  std::string bin_;
};

TEST_P(EngineTest, SchedulesEvaluateAsTheirClosedForms) {
  // omega: 0 before 0.1 s, ramp to 2 rad/s at 0.3 s, then constant. At 0.2 s: value 1,
  // integral 10 (0.1)^2 / 2 = 0.05; at 0.5 s: 2 and 0.2 + 2 (0.2) = 0.6.
  const fl::dem::Schedule s = fl::dem::Schedule::ramp(0.1, 0.3, 2.0);
  const fs::path dir = fresh_dir(std::string("formula_") + (GetParam() == Engine::Liggghts ? "lig" : "lmp"));
  std::ofstream(dir / "in.flowlayer") << "variable t equal 0.2\nvariable f equal " << schedule_value_formula(s, "v_t")
                                      << "\nvariable g equal " << schedule_integral_formula(s, "v_t")
                                      << "\nprint \"VAL ${f} ${g}\"\nvariable t delete\nvariable t equal 0.5\n"
                                         "print \"VAL ${f} ${g}\"\n";
  ASSERT_EQ(run_engine(bin_, dir), 0) << slurp(dir / "log.txt");
  std::istringstream log(slurp(dir / "log.txt"));
  std::vector<std::pair<double, double>> got;
  for (std::string l; std::getline(log, l);)
    if (l.rfind("VAL ", 0) == 0) {
      double f = 0, g = 0;
      std::sscanf(l.c_str(), "VAL %lf %lf", &f, &g);
      got.emplace_back(f, g);
    }
  ASSERT_EQ(got.size(), 2u) << slurp(dir / "log.txt");
  EXPECT_NEAR(got[0].first, 1.0, 1e-12);
  EXPECT_NEAR(got[0].second, 0.05, 1e-12);
  EXPECT_NEAR(got[1].first, 2.0, 1e-12);
  EXPECT_NEAR(got[1].second, 0.6, 1e-12);
  if (!HasFailure()) fs::remove_all(dir);
}

constexpr int kSteps = 24;

/// The tiny drum, not turning, ending kSteps after the bed's time; its dt.
fl::sim::Setup stack_setup(double& dt) {
  fl::sim::Setup s = fl::test_export::tiny_drum_setup();
  auto& p = s.get<fl::dem::DrumParams>();
  p.rpm = 0.0;
  dt = fl::dem::build_drum(p).system->dt();
  p.rotation_time = kSteps * dt;
  return s;
}

/// Two spheres (r 1.35 and 1.65 mm) on the drum's lowest line, touching, at rest, at the
/// rotation start.
fl::sim::Checkpoint stack_bed(const fl::sim::Setup& s, double dt) {
  const auto& p = s.get<fl::dem::DrumParams>();
  const double R = 0.5 * p.diameter, r1 = 1.35e-3, r2 = 1.65e-3;
  fl::sim::Checkpoint c;
  c.kind = "bed";
  c.setup_kind = fl::sim::SetupKind::Drum;
  c.system.time = p.rotation_start();
  c.system.dt = dt;
  c.system.next_id = 2;
  c.system.particles.add(0, {0.0, 0.0, -R + r1}, fl::dem::Vec3::Zero(), r1, p.particle.density, 0);
  c.system.particles.add(1, {0.0, 0.0, -R + 2.0 * r1 + r2}, fl::dem::Vec3::Zero(), r2, p.particle.density, 0);
  return c;
}

TEST_P(EngineTest, StackedSpheresFallIntoTheirContactsAsInFlowlayer) {
  double dt = 0.0;
  const fl::sim::Setup setup = stack_setup(dt);
  const fl::sim::Checkpoint bed = stack_bed(setup, dt);
  ExportModel m = make_export_model(setup, bed, "stack");
  m.frame_interval = kSteps * dt;
  ASSERT_EQ(run_steps(m), kSteps);
  const fs::path dir = fresh_dir(std::string("stack_") + (GetParam() == Engine::Liggghts ? "lig" : "lmp"));
  write_deck(dir, deck_files(GetParam(), m, "stack"));
  ASSERT_EQ(run_engine(bin_, dir), 0) << slurp(dir / "log.txt");

  // flowlayer's run of the same state.
  fl::dem::DrumSim sim = fl::dem::build_drum(setup.get<fl::dem::DrumParams>());
  sim.system->restore(bed.system, false);
  sim.system->advance(kSteps);
  const auto& ours = sim.system->particles();

  fl::io::ReadOptions ro;
  ro.timestep = dt;
  auto reader = fl::io::open_frames(dir / "dump.flowlayer", ro);
  fl::analysis::Frame f, last;
  while (reader->next(f)) last = f;
  ASSERT_EQ(last.step, kSteps);
  ASSERT_EQ(last.size(), 2u);
  // Equilibrium overlap of the lower sphere on the steel shell under both weights, and the
  // speed of a 1 g drop through it, set the scales of the tolerances.
  const double E1 = 2.0 * 3.3e6 * 1.227, E2 = 2.0 * 77e9 * 1.29;
  const double Es = 1.0 / ((1 - 0.227 * 0.227) / E1 + (1 - 0.29 * 0.29) / E2);
  const double W = (ours.mass[0] + ours.mass[1]) * 9.81;
  const double delta = std::pow(3.0 * W / (4.0 * Es * std::sqrt(ours.radius[0])), 2.0 / 3.0);
  const double vmax = std::sqrt(2.0 * 9.81 * delta);
  const bool lig = GetParam() == Engine::Liggghts;
  const double tol_x = lig ? 1e-6 : 3e-2, tol_v = lig ? 1e-4 : 3e-2;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto k = static_cast<Eigen::Index>(last.id[i] == 1 ? 0 : 1);  // dump id = flowlayer id + 1
    const auto& x = ours.position[static_cast<std::size_t>(k)];
    const auto& v = ours.velocity[static_cast<std::size_t>(k)];
    const auto row = static_cast<Eigen::Index>(i);
    EXPECT_LT(std::abs(last.position(row, 2) - x.z()), tol_x * delta)
        << "particle " << k << ": z " << last.position(row, 2) << " (engine) vs " << x.z() << " (flowlayer), start "
        << bed.system.particles.position[static_cast<std::size_t>(k)].z() << ", overlap scale " << delta;
    EXPECT_LT(std::abs(last.velocity(row, 2) - v.z()), tol_v * vmax)
        << "particle " << k << ": vz " << last.velocity(row, 2) << " (engine) vs " << v.z() << " (flowlayer)";
    EXPECT_LT(std::abs(last.position(row, 0)) + std::abs(last.position(row, 1)), 1e-15);
  }
  // The fall went into the contact: the lower sphere sank by a good part of the overlap.
  EXPECT_LT(ours.position[0].z() - bed.system.particles.position[0].z(), -0.1 * delta);
  if (!HasFailure()) fs::remove_all(dir);
}

// 3. LAMMPS' plate walls (flat region blocks): one sphere, touching a plate without overlap
//    and at rest, settles on it for kRest steps; the ledge's floor while the hatch's block
//    lifts, and the incline's first bottom plate tilted by 10 degrees about the pivot (the
//    block rotated by `rotate v_theta`). The sphere's height over the plate after the last step
//    against flowlayer's run, in units of the equilibrium overlap delta under its weight (Hertz
//    with the E* of the two materials, worked out here), and both codes in contact. Both
//    reach the Hertz equilibrium: measured the same height to 3e-13 of delta (the flat block
//    has none of the drum shell's 1.7 %); tolerance 1e-6. A factor 2 in E* moves it by 59 %
//    of delta, a plate offset by its own thickness or an untilted plate by far more.
constexpr int kRest = 400;

struct RestCase {
  fl::sim::Setup setup;
  fl::sim::Checkpoint bed;
  fl::dem::Vec3 plate_point, plate_normal;  ///< the plate at the bed's time
  double r = 0.0, E_star = 0.0, g_normal = 0.0;
};

double e_star(const fl::dem::Material& a, const fl::dem::Material& b) {
  return 1.0 /
         ((1.0 - a.poisson * a.poisson) / a.youngs_modulus() + (1.0 - b.poisson * b.poisson) / b.youngs_modulus());
}

fl::sim::Checkpoint one_sphere(fl::sim::SetupKind kind, double time, double dt, const fl::dem::Vec3& x, double r,
                               double density) {
  fl::sim::Checkpoint c;
  c.kind = "bed";
  c.setup_kind = kind;
  c.system.time = time;
  c.system.dt = dt;
  c.system.next_id = 1;
  c.system.particles.add(0, x, fl::dem::Vec3::Zero(), r, density, 0);
  return c;
}

/// The ledge's floor (perspex, z = 0) with the hatch lifting from 0.5 s; the sphere at y = 5 cm.
RestCase ledge_case() {
  RestCase c{fl::sim::Setup::defaults(fl::sim::SetupKind::Ledge), {}, {0, 0, 0}, {0, 0, 1}, 0.75e-3, 0, 9.81};
  auto& p = c.setup.get<fl::dem::LedgeParams>();
  p.hatch_time = 0.5;
  const double t0 = 0.55, dt = fl::dem::build_ledge(p).system->dt();
  p.max_time = t0 + kRest * dt;
  c.E_star = e_star(p.particle, p.perspex);
  c.bed = one_sphere(fl::sim::SetupKind::Ledge, t0, dt, {0.0, 0.05, c.r}, c.r, p.particle.density);
  return c;
}

/// The incline's first bottom plate (steel, z = 0 untilted) at 10 degrees about the pivot
/// (0.412, 0, -0.02) on +y; the sphere 0.1 m down segment 1.
RestCase incline_case() {
  RestCase c{fl::sim::Setup::defaults(fl::sim::SetupKind::Incline), {}, {}, {}, 0.75e-3, 0, 0};
  auto& p = c.setup.get<fl::dem::InclineParams>();
  p.tilt_angle_deg = 10.0;
  p.tilt_rate_deg = 100.0;
  const double t0 = p.tilt_end() + 0.01, dt = fl::dem::build_incline(p).system->dt(), th = 10.0 * M_PI / 180.0;
  p.after_tilt = 0.01 + kRest * dt;
  const fl::dem::Vec3 pv(0.412, 0.0, -0.02);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(th, fl::dem::Vec3::UnitY()).toRotationMatrix();
  c.plate_point = pv + R * (fl::dem::Vec3::Zero() - pv);
  c.plate_normal = R * fl::dem::Vec3::UnitZ();
  c.g_normal = 9.81 * std::cos(th);
  c.E_star = e_star(p.particle, p.steel);
  c.bed = one_sphere(fl::sim::SetupKind::Incline, t0, dt, pv + R * (fl::dem::Vec3(0.1, 0.0, c.r) - pv), c.r,
                     p.particle.density);
  return c;
}

/// flowlayer's position of the sphere after kRest steps from the bed.
fl::dem::Vec3 flowlayer_rest(const RestCase& c) {
  auto run = [&](const auto& sim) {
    sim.system->restore(c.bed.system, false);
    sim.system->advance(kRest);
    return sim.system->particles().position[0];
  };
  if (c.setup.kind() == fl::sim::SetupKind::Ledge)
    return run(fl::dem::build_ledge(c.setup.get<fl::dem::LedgeParams>()));
  return run(fl::dem::build_incline(c.setup.get<fl::dem::InclineParams>()));
}

class LammpsPlateTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    bin_ = engine_binary(Engine::Lammps);
    if (bin_.empty()) GTEST_SKIP() << "not installed: " << engine_name(Engine::Lammps);
  }
  std::string bin_;
};

TEST_P(LammpsPlateTest, SphereSettlesOnThePlateAsInFlowlayer) {
  const RestCase c = GetParam() == "ledge" ? ledge_case() : incline_case();
  ExportModel m = make_export_model(c.setup, c.bed, GetParam());
  m.frame_interval = kRest * c.bed.system.dt;
  ASSERT_EQ(run_steps(m), kRest);
  const fs::path dir = fresh_dir("plate_" + GetParam());
  write_deck(dir, deck_files(Engine::Lammps, m, GetParam()));
  ASSERT_EQ(run_engine(bin_, dir), 0) << slurp(dir / "log.txt");

  fl::io::ReadOptions ro;
  ro.timestep = c.bed.system.dt;
  auto reader = fl::io::open_frames(dir / "dump.flowlayer", ro);
  fl::analysis::Frame f, last;
  while (reader->next(f)) last = f;
  ASSERT_EQ(last.step, kRest);
  ASSERT_EQ(last.size(), 1u);
  const fl::dem::Vec3 x_lmp(last.position(0, 0), last.position(0, 1), last.position(0, 2));
  const fl::dem::Vec3 x_fl = flowlayer_rest(c);
  const double mass = c.bed.system.particles.mass[0];
  const double delta = std::pow(3.0 * mass * c.g_normal / (4.0 * c.E_star * std::sqrt(c.r)), 2.0 / 3.0);
  const double h_lmp = (x_lmp - c.plate_point).dot(c.plate_normal), h_fl = (x_fl - c.plate_point).dot(c.plate_normal);
  EXPECT_LT(std::abs(h_lmp - h_fl), 1e-6 * delta)
      << "height over the plate: " << h_lmp << " (lmp) vs " << h_fl << " (flowlayer), overlap scale " << delta;
  for (double h : {h_lmp, h_fl}) {
    EXPECT_LT(h, c.r - 0.3 * delta);
    EXPECT_GT(h, c.r - 3.0 * delta);
  }
  if (!HasFailure()) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Plates, LammpsPlateTest, ::testing::Values("ledge", "incline"),
                         [](const auto& p) { return p.param; });

INSTANTIATE_TEST_SUITE_P(Engines, EngineTest, ::testing::Values(Engine::Liggghts, Engine::Lammps),
                         [](const auto& p) { return p.param == Engine::Liggghts ? "liggghts" : "lammps"; });

}  // namespace
