// The record of an executed campaign run carries the provenance of its execution — the same as
// the run file's /provenance — and records written before the full provenance still read.
#include "analysis/io/error.hpp"
#include "analysis/io/provenance.hpp"
#include "analysis/io/reader.hpp"
#include "sim/campaign/exec.hpp"
#include "sim/campaign/record.hpp"
#include "sim/campaign/task.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace fl::sim::campaign;

namespace {

class RecordProvenance : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flowlayer_record_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

/// A 2 g quick drum turning for 0.1 s, frames every 0.02 s from the rotation start.
Task tiny_task() {
  const fl::sim::Setup base = fl::sim::resolve_setup(fl::sim::SetupKind::Drum, "quick");
  const fl::sim::Setup s = fl::sim::read_setup(
      "[protocol]\nfill_mass = 0.002\nfill_rate = 0.1\nfill_time = 0.02\nsettle_time = 0.1\nrotation_time = 0.1\n",
      "tiny", base);
  Task t;
  t.id = "r1";
  t.case_name = "tiny";
  t.setup_toml = fl::sim::to_toml(s);
  t.kpis = {"coi"};
  t.frame_interval = 0.02;
  t.skip = 0.0;
  t.checkpoint_every = 0.0;
  t.keep_run_file = true;
  return t;
}

std::string this_host() {
  std::array<char, 256> b{};
  return gethostname(b.data(), b.size() - 1) == 0 ? std::string(b.data()) : std::string("unknown");
}

}  // namespace

TEST_F(RecordProvenance, AnExecutedRunsRecordHoldsTheProvenanceOfItsRunFile) {
  const fs::path run_dir = dir_ / "r1";
  write_task(run_dir, tiny_task());
  ASSERT_EQ(execute(run_dir, "flowlayer campaign exec D r1").end, ExecResult::End::Done);
  const Record r = read_record(run_dir).value();
  ASSERT_EQ(r.status, "done") << r.error;
  const fl::io::FileProvenance file = fl::io::read_provenance(run_dir / "run.h5");
  ASSERT_TRUE(file.run.has_value());
  const fl::io::Provenance& p = r.provenance;
  EXPECT_EQ(p.command, "flowlayer campaign exec D r1");
  EXPECT_EQ(file.run->command, p.command);
  EXPECT_EQ(p.version, FLOWLAYER_TEST_VERSION);
  EXPECT_EQ(p.threads, 1) << "campaign runs take one thread each";
  EXPECT_EQ(p.host, this_host());
  EXPECT_EQ(p.date_utc, file.run->date_utc);
  EXPECT_LE(p.date_utc, r.finished_utc) << "ISO 8601 dates order as text";
  EXPECT_EQ(p.simd_kernel, file.run->simd_kernel);
  EXPECT_EQ(p.compile_flags, file.run->compile_flags);
  EXPECT_EQ(p.commit, file.run->commit);
  auto frames = fl::io::open_frames(run_dir / "run.h5");
  fl::analysis::Frame a, b;
  ASSERT_TRUE(frames->next(a) && frames->next(b));
  const double dt = (b.time - a.time) / static_cast<double>(b.step - a.step);
  EXPECT_NEAR(p.dt, dt, 1e-9 * dt);
}

TEST_F(RecordProvenance, ARecordWithoutTheNewerProvenanceFieldsStillReads) {
  std::ofstream(dir_ / "record.json") << R"({"format": "flowlayer-campaign-record", "version": 1, "run_id": "x",
    "case": "c", "setup_hash": "0123456789abcdef", "factors": {"mu_s": 0.5}, "seed": 3,
    "command": "flowlayer campaign exec D x", "flowlayer_version": "0.1.0", "flowlayer_commit": "abc",
    "threads": 1, "status": "done", "error": "", "wall_s": 2.5, "executions": 1, "simulated_s": 1.0,
    "kpis": {"coi": 0.25}, "finished_utc": "2026-01-01T00:00:00Z"})";
  const Record r = read_record(dir_).value();
  EXPECT_EQ(r.provenance.command, "flowlayer campaign exec D x");
  EXPECT_EQ(r.provenance.commit, "abc");
  EXPECT_EQ(r.provenance.host, "");
  EXPECT_EQ(r.provenance.dt, 0.0);
  std::ofstream(dir_ / "record.json") << R"({"format": "flowlayer-campaign-record", "version": 1, "run_id": "x",
    "case": "c", "setup_hash": "0", "factors": {}, "seed": 3, "command": "c", "flowlayer_version": "0.1.0",
    "flowlayer_commit": "abc", "threads": 1, "status": "done", "error": "", "wall_s": 2.5, "executions": 1,
    "simulated_s": 1.0, "kpis": {}, "finished_utc": "", "dt": "fast"})";
  try {
    (void)read_record(dir_);
    ADD_FAILURE() << "no error";
  } catch (const fl::InputError& e) {
    EXPECT_EQ(e.field(), "dt");
  }
}

TEST_F(RecordProvenance, ARunWhoseKpiFailsAfterTheRunIsOneExecutionOfItsWallTime) {
  const fs::path run_dir = dir_ / "r1";
  Task t = tiny_task();
  t.kpis = {"coi"};
  t.frame_interval = 0.02;
  // A feed too slow to insert one particle: the run completes with an empty drum, which has no CoI.
  const fl::sim::Setup s = fl::sim::read_setup("[protocol]\nfill_mass = 0.002\nfill_rate = 0.000001\n", "tiny",
                                               fl::sim::read_setup(t.setup_toml, "t"));
  t.setup_toml = fl::sim::to_toml(s);
  write_task(run_dir, t);
  const auto t0 = std::chrono::steady_clock::now();
  const auto end = execute(run_dir, "flowlayer campaign exec D r1").end;
  ASSERT_EQ(end, ExecResult::End::Failed);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Record r = read_record(run_dir).value();
  ASSERT_EQ(r.status, "failed");
  EXPECT_NE(r.error.find("free surface"), std::string::npos) << r.error;
  EXPECT_EQ(r.executions, 1);
  EXPECT_GT(r.wall_s, 0.0);
  EXPECT_LE(r.wall_s, elapsed);
  std::ifstream log(run_dir / "executions.log");
  std::string line;
  int lines = 0;
  while (std::getline(log, line)) ++lines;
  EXPECT_EQ(lines, 1);
}
