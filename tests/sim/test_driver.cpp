// The one driver (sim/driver.hpp) for every setup. Its reference is the plain loop it replaces:
// one step at a time with every rule of the setup looked at after each step. For each setup the
// driver's run file equals that loop's frames bit for bit, and a run stopped with a checkpoint
// and resumed equals the uninterrupted run, counters included.
#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "analysis/io/state_file.hpp"
#include "sim/checkpoint.hpp"
#include "sim/driver.hpp"
#include "sim/drum_run.hpp"
#include "sim/incline_run.hpp"
#include "sim/ledge_run.hpp"
#include "sim/snapshot.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fl::sim {
namespace {

namespace fs = std::filesystem;
using analysis::Frame;

dem::Psd mono2mm() {
  dem::Psd p;
  p.base_diameter = 2e-3;
  p.classes = {{1.0, 1.0}};
  return p;
}

// A 2 g drum at G = 3.3 MPa: fill 0.02 s, settle 0.1 s, rotate 0.04 s.
dem::DrumParams tiny_drum() {
  dem::DrumParams p;
  p.particle.shear_modulus = 3.3e6;
  p.timestep_fraction = 0.45;
  p.fill_mass = 0.002;
  p.fill_rate = 0.1;
  p.fill_time = p.fill_mass / p.fill_rate;
  p.settle_time = 0.1;
  p.rotation_time = 0.04;
  p.threads = 1;
  return p;
}

// A 3 cm ledge box of ~390 spheres: the hatch opens at 0.25 s and material leaves until the cap.
dem::LedgeParams tiny_ledge() {
  dem::LedgeParams p;
  p.length = 0.030;
  p.height = 0.045;
  p.width = 0.006;
  p.ledge_height = 0.004;
  p.psd = mono2mm();
  p.particle.shear_modulus = 0.3e6;
  p.fill_mass = 0.0017;
  p.fill_rate = 0.034;
  p.fill_bottom = 0.032;
  p.settle_time = 0.1;
  p.hatch_time = 0.2;
  p.hatch_travel = 0.04;
  p.quiet_time = 0.1;
  p.max_time = 0.55;
  p.timestep_fraction = 0.4;
  p.threads = 1;
  return p;
}

// A periodic slice of a small inclined surface tilted at 60 deg/s to 40 deg: the pile slides
// into the receiving bin.
dem::InclineParams tiny_incline() {
  dem::InclineParams p;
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
  p.fill_mass = 0.0012;
  p.fill_rate = 0.024;
  p.fill_bottom = 0.026;
  p.settle_time = 0.05;
  p.hatch_travel = 0.08;
  p.hatch_settle = 0.1;
  p.tilt_rate_deg = 60.0;
  p.tilt_angle_deg = 40.0;
  p.after_tilt = 0.1;
  p.timestep_fraction = 0.4;
  p.threads = 1;
  return p;
}

struct Case {
  std::string name;
  std::function<std::unique_ptr<SetupRun>()> make;
  double frame_interval, first_frame, stop_at;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> cases() {
  return {
      {"drum", [] { return std::make_unique<DrumRun>(tiny_drum()); }, 0.01, 0.12, 0.135},
      {"ledge", [] { return std::make_unique<LedgeRun>(tiny_ledge()); }, 0.05, 0.2, 0.33},
      {"incline", [] { return std::make_unique<InclineRun>(tiny_incline()); }, 0.1, 0.2, 0.41},
  };
}

/// The reference: one step at a time, every rule of the setup after each step.
std::vector<Frame> step_by_step(SetupRun& run, const Case& c) {
  dem::System& sys = run.system();
  std::vector<Frame> frames;
  double next_frame = c.first_frame;
  const auto due = [&](double t) { return sys.time() + 0.5 * sys.dt() >= t; };
  while (!run.finished()) {
    if (run.factory() != nullptr && !run.factory()->done()) run.factory()->insert_due(sys);
    run.before_steps();
    sys.step();
    run.after_steps();
    const bool extra = run.extra_frame_due();
    if ((due(next_frame) || extra) && sys.particles().size() > 0) {
      frames.push_back(fl::sim::snapshot(sys, {}));
      if (!extra) next_frame += c.frame_interval;
      run.frame_written(extra);
    }
    run.after_frames();
  }
  if (run.finish()) frames.push_back(fl::sim::snapshot(sys, {}));
  return frames;
}

std::vector<Frame> read_all(const fs::path& p) {
  std::vector<Frame> out;
  auto r = io::open_frames(p);
  Frame f;
  while (r->next(f)) out.push_back(f);
  return out;
}

bool same_bits(const analysis::RowMatX3& a, const analysis::RowMatX3& b) {
  return a.rows() == b.rows() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

void expect_same_frames(const std::vector<Frame>& a, const std::vector<Frame>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(a[k].time, b[k].time);
    EXPECT_EQ(a[k].step, b[k].step);
    EXPECT_EQ(a[k].id, b[k].id);
    EXPECT_TRUE(same_bits(a[k].position, b[k].position));
    EXPECT_TRUE(same_bits(a[k].velocity, b[k].velocity));
  }
}

class Driver : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("flowlayer_driver_" + GetParam().name + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  DriverOptions options(const std::string& file) const {
    DriverOptions d;
    d.out = dir_ / file;
    d.setup_toml = "# " + GetParam().name;
    d.meta.setup_text = d.setup_toml;
    d.frame_interval = GetParam().frame_interval;
    d.first_frame = GetParam().first_frame;
    d.checkpoint_every = 0.0;
    d.verb = GetParam().name;
    return d;
  }
  fs::path dir_;
};

TEST_P(Driver, RunsTheSetupBitForBitLikeTheStepByStepLoop) {
  const Case& c = GetParam();
  auto reference = c.make();
  const std::vector<Frame> want = step_by_step(*reference, c);
  ASSERT_GE(want.size(), 3u);
  auto run = c.make();
  const DriverResult r = run_fresh(*run, options("a.h5"));
  EXPECT_EQ(r.end, DriverResult::End::Complete);
  EXPECT_EQ(r.exit_code(), 0);
  expect_same_frames(want, read_all(dir_ / "a.h5"));
  EXPECT_EQ(run->progress(), reference->progress()) << "the setup's counters";
  // The cases reach the setups' own rules: the ledge's removal, the incline's tilt-start frame.
  if (c.name == "ledge") {
    EXPECT_GT(run->progress().at("left_count"), 20.0);
  }
  if (c.name == "incline") {
    EXPECT_EQ(run->progress().at("wrote_tilt_start"), 1.0);
  }
  EXPECT_FALSE(fs::exists(dir_ / "a.h5.ckpt"));
}

TEST_P(Driver, AStoppedAndResumedRunEqualsTheUninterruptedOne) {
  const Case& c = GetParam();
  auto whole = c.make();
  ASSERT_EQ(run_fresh(*whole, options("a.h5")).end, DriverResult::End::Complete);
  DriverOptions d = options("b.h5");
  d.stop_at = c.stop_at;
  d.checkpoint_every = 0.05;
  {
    auto first = c.make();
    const DriverResult r = run_fresh(*first, d);
    ASSERT_EQ(r.end, DriverResult::End::Stopped);
    EXPECT_FALSE(fs::exists(dir_ / "b.h5"));
  }
  const fl::sim::Checkpoint ckpt = fl::sim::load_checkpoint(checkpoint_path(d.out), "checkpoint");
  EXPECT_EQ(to_string(ckpt.setup_kind), c.name);
  EXPECT_GE(ckpt.system.time + ckpt.system.dt, c.stop_at);
  auto second = c.make();
  restore_checkpoint(*second, ckpt, d.out);
  d.stop_at.reset();
  const DriverResult r = run_resumed(*second, ckpt, d, false);
  ASSERT_EQ(r.end, DriverResult::End::Complete);
  expect_same_frames(read_all(dir_ / "a.h5"), read_all(dir_ / "b.h5"));
  EXPECT_EQ(second->progress(), whole->progress()) << "the setup's counters survive the checkpoint";
  EXPECT_FALSE(fs::exists(checkpoint_path(d.out)));
}

INSTANTIATE_TEST_SUITE_P(EverySetup, Driver, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

// The progress callback: called at every progress update (every 256 to 511 steps) with the simulated
// time, increasing, and the run's end time; an exception from it ends the run with a checkpoint
// at that time and reaches the caller, and the resumed run equals the uninterrupted one.
TEST(DriverProgress, TheCallbackSeesTheRunAndItsExceptionStopsItWithACheckpoint) {
  const fs::path dir = fs::temp_directory_path() / ("flowlayer_driver_progress_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  DriverOptions d;
  d.setup_toml = "# drum";
  d.meta.setup_text = d.setup_toml;
  d.frame_interval = 0.01;
  d.first_frame = 0.12;
  d.checkpoint_every = 0.0;
  d.verb = "drum";
  d.show_progress = false;
  std::vector<double> times;
  double end = 0.0;
  d.out = dir / "a.h5";
  d.on_progress = [&](double t, double e) {
    times.push_back(t);
    end = e;
  };
  DrumRun whole(tiny_drum());
  ASSERT_EQ(run_fresh(whole, d).end, DriverResult::End::Complete);
  ASSERT_GE(times.size(), 10u);
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_GT(times[k], times[k - 1]);
  EXPECT_EQ(end, whole.end_time());
  const double dt = whole.system().dt();
  for (std::size_t k = 1; k < times.size(); ++k) {
    // at least 256 steps since the last call, and fewer than 512 (advances of at most 256 steps)
    EXPECT_GE(times[k] - times[k - 1], 255.5 * dt);
    EXPECT_LT(times[k] - times[k - 1], 512 * dt);
  }

  std::vector<double> seen;
  d.out = dir / "b.h5";
  d.on_progress = [&](double t, double) {
    seen.push_back(t);
    if (seen.size() == 5) throw std::runtime_error("enough");
  };
  DrumRun first(tiny_drum());
  try {
    run_fresh(first, d);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "enough");
  }
  EXPECT_FALSE(fs::exists(d.out));
  const Checkpoint ckpt = load_checkpoint(checkpoint_path(d.out), "checkpoint");
  EXPECT_EQ(ckpt.system.time, seen.back()) << "the checkpoint is where the callback threw";
  d.on_progress = nullptr;
  DrumRun second(tiny_drum());
  restore_checkpoint(second, ckpt, d.out);
  ASSERT_EQ(run_resumed(second, ckpt, d, false).end, DriverResult::End::Complete);
  expect_same_frames(read_all(dir / "a.h5"), read_all(dir / "b.h5"));
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST(DriverCheckpoint, OfAnotherSetupOrWithoutARunIdentityIsRefused) {
  const fs::path out = fs::temp_directory_path() / "flowlayer_driver_kind.h5";
  LedgeRun ledge(tiny_ledge());
  fl::sim::Checkpoint c;
  c.kind = "checkpoint";
  c.setup_kind = SetupKind::Incline;
  c.run_id = "abc";
  c.system = ledge.system().checkpoint();
  try {
    restore_checkpoint(ledge, c, out);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/setup_kind");
    EXPECT_EQ(e.value(), "incline");
  }
  c.setup_kind = SetupKind::Ledge;
  c.run_id.clear();
  try {
    restore_checkpoint(ledge, c, out);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "/run_id");
  }
  c.run_id = "abc";  // the ledge's counters are part of its checkpoint
  EXPECT_THROW(restore_checkpoint(ledge, c, out), InputError);
}

// Integers stored as 64 bits that the state holds narrower (material and wall indices, slots)
// or that are counts: a value out of range is refused naming the field, not wrapped round.
TEST(DriverCheckpoint, IntegersOutOfTheirRangeAreRefusedNotWrapped) {
  const fs::path path = fs::temp_directory_path() / ("flowlayer_ckpt_range_" + std::to_string(::getpid()) + ".h5");
  LedgeRun ledge(tiny_ledge());
  Checkpoint c;
  c.kind = "checkpoint";
  c.setup_kind = SetupKind::Ledge;
  c.run_id = "abc";
  c.system = ledge.system().checkpoint();
  c.system.particles.add(1, dem::Vec3(0.01, 0.01, 0.01), dem::Vec3::Zero(), 1e-3, 1000.0, 0);
  dem::FactoryState factory;  // unsigned 64-bit counts: the whole int64 range is theirs
  factory.rng = "1 2 3";
  factory.class_mass = {0.5, 0.5};
  factory.class_count = {3, 4};
  c.factory = factory;
  save_checkpoint(path, c);
  ASSERT_NO_THROW((void)load_checkpoint(path, "checkpoint"));
  EXPECT_EQ(load_checkpoint(path, "checkpoint").factory->class_count, (std::vector<std::uint64_t>{3, 4}));
  const io::StateFile good = io::read_state_file(path, "flowlayer-state");
  const auto refused = [&](const std::string& field, const std::string& value, const auto& damage) {
    io::StateFile bad = good;
    damage(bad);
    io::write_state_file(path, bad);
    try {
      (void)load_checkpoint(path, "checkpoint");
      ADD_FAILURE() << field << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_EQ(e.value(), value);
    }
  };
  // 2^32 would wrap to material 0, a defined material, and be accepted silently.
  refused("/material[0]", "4294967296", [](io::StateFile& f) { f.i64_arrays["material"].data[0] = 4294967296LL; });
  refused("/material[0]", "-1", [](io::StateFile& f) { f.i64_arrays["material"].data[0] = -1; });
  refused("/@step", "-5", [](io::StateFile& f) { f.i64["step"] = -5; });
  refused("/@neighbour_builds", "-1", [](io::StateFile& f) { f.i64["neighbour_builds"] = -1; });
  refused("/factory_class_count[1]", "-4", [](io::StateFile& f) { f.i64_arrays["factory_class_count"].data[1] = -4; });
  fs::remove(path);
}

}  // namespace
}  // namespace fl::sim
