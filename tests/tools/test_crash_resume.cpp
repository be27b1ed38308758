// kill -9 at any point of a run, then --resume: the run file equals an uninterrupted run's, frame
// for frame and bit for bit (walls, force and contacts included), and nothing of the unfinished
// run is left; every resume's provenance entry survives. The kills land on the
// writers' crash points (FLOWLAYER_CRASH_AT, analysis/io/crash_point.hpp: a file half written,
// written, synced, renamed; each removal) and at random times drawn from a seeded generator.
// A full disk (RLIMIT_FSIZE in the child, SIGXFSZ ignored: writes fail with EFBIG) ends the run
// with a message naming the file and exit 1, the last checkpoint intact, and the resumed run
// equals the uninterrupted one. The fast set runs in ctest; the hundreds of points of
// CrashResume.DISABLED_* run with -DFLOWLAYER_LONG_TESTS=ON (label long), doc/reliability.md.
#include "analysis/io/provenance.hpp"
#include "analysis/io/reader.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string exe() {
  if (const char* e = std::getenv("FLOWLAYER_EXE")) return e;
  return FLOWLAYER_EXE;
}

std::vector<std::string> split(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A child `flowlayer ARGS` with stdout/stderr in files; crash_at > 0 sets FLOWLAYER_CRASH_AT,
/// fsize > 0 limits the size of every file it writes (SIGXFSZ ignored: writes fail with EFBIG).
/// Without a limit the child skips fsync (FLOWLAYER_SYNC=0): what kill -9 leaves does not
/// depend on it, and it costs seconds per run on a busy disk; the full-disk runs sync.
struct Child {
  pid_t pid = -1;
};
Child spawn(const std::vector<std::string>& args, const fs::path& dir, long crash_at, bool trace, rlim_t fsize) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open((dir / "stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open((dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(err, 2);
    if (fsize == 0) ::setenv("FLOWLAYER_SYNC", "0", 1);  // kill -9 keeps the page cache: fsync changes nothing
    if (crash_at > 0) ::setenv("FLOWLAYER_CRASH_AT", std::to_string(crash_at).c_str(), 1);
    if (trace) ::setenv("FLOWLAYER_CRASH_TRACE", "1", 1);
    if (fsize > 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit lim{fsize, fsize};
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    std::vector<std::string> all{exe()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return {pid};
}

/// Exit status, or 1000 + the signal that ended it.
int wait_for(const Child& c) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

int run(const std::vector<std::string>& args, const fs::path& dir, long crash_at = 0, bool trace = false,
        rlim_t fsize = 0) {
  return wait_for(spawn(args, dir, crash_at, trace, fsize));
}

std::vector<fl::analysis::Frame> read_all(const fs::path& p) {
  std::vector<fl::analysis::Frame> out;
  auto r = fl::io::open_frames(p);
  fl::analysis::Frame f;
  while (r->next(f)) out.push_back(f);
  return out;
}

template <class M>
bool same_bytes(const M& a, const M& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(a[0])) == 0;
}

/// The optional force, contacts and walls bit for bit.
bool same_extras(const fl::analysis::Frame& x, const fl::analysis::Frame& y) {
  const bool force = x.force.has_value() == y.force.has_value() && (!x.force || same_bytes(*x.force, *y.force));
  const bool walls =
      x.walls.has_value() == y.walls.has_value() &&
      (!x.walls || (same_bytes(x.walls->vertices, y.walls->vertices) &&
                    same_bytes(x.walls->triangles, y.walls->triangles) && x.walls->wall == y.walls->wall));
  return force && walls && x.contacts == y.contacts;
}

/// Every field of every frame bit for bit; "" when equal, else what differs.
std::string compare_runs(const fs::path& want, const fs::path& got) {
  const auto a = read_all(want), b = read_all(got);
  if (a.size() != b.size()) return std::to_string(b.size()) + " frames, not " + std::to_string(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto& x = a[k];
    const auto& y = b[k];
    const bool omega = x.angular_velocity.has_value() == y.angular_velocity.has_value() &&
                       (!x.angular_velocity || same_bytes(*x.angular_velocity, *y.angular_velocity));
    if (std::memcmp(&x.time, &y.time, sizeof x.time) != 0 || x.step != y.step || x.id != y.id ||
        !same_bytes(x.position, y.position) || !same_bytes(x.velocity, y.velocity) || !omega ||
        !same_bytes(x.diameter, y.diameter) || !same_bytes(x.mass, y.mass) || x.material != y.material ||
        !same_extras(x, y))
      return "frame " + std::to_string(k) + " differs";
  }
  if (slurp(fs::path(want.string() + ".xdmf")) != slurp(fs::path(got.string() + ".xdmf"))) return "the XDMF differs";
  return "";
}

/// What is left of an unfinished run beside `out` (empty: nothing).
std::string debris(const fs::path& out) {
  std::string left;
  for (const char* s : {".partial", ".partial.d", ".ckpt", ".ckpt.partial", ".xdmf.partial"})
    if (fs::exists(out.string() + s)) left += out.filename().string() + s + " ";
  return left;
}

class CrashResume : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("flowlayer_crash_") + info->name() + "_" + std::to_string(static_cast<long>(::getpid())));
    fs::create_directories(dir_ / "ref");
    fs::create_directories(dir_ / "run");
  }
  void TearDown() override {
    if (HasFailure()) return;  // kept for a look
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  std::vector<std::string> args(const fs::path& out) const {
    auto a = split(setup_);
    a.push_back("--out");
    a.push_back(out.string());
    return a;
  }
  std::vector<std::string> resume_args(const fs::path& out) const {
    return {"simulate", "drum", "--out", out.string(), "--resume", "--frame-fields", "force,contacts"};
  }

  /// The uninterrupted run (its crash points listed), and its wall time.
  void reference() {
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(run(args(ref()), dir_ / "ref", 0, true), 0) << slurp(dir_ / "ref" / "stderr.txt");
    wall_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::istringstream err(slurp(dir_ / "ref" / "stderr.txt"));
    for (std::string line; std::getline(err, line);) {
      const auto colon = line.find(": ");
      if (line.rfind("crash point ", 0) == 0 && colon != std::string::npos) points_.push_back(line.substr(colon + 2));
    }
    ASSERT_GT(points_.size(), 20u) << "the writers' crash points";
  }
  fs::path ref() const { return dir_ / "ref" / "run.h5"; }
  fs::path out() const { return dir_ / "run" / "run.h5"; }

  /// After a kill: --resume (a second kill at `second` > 0 of the resumed run, then --resume
  /// again), or a new run where the kill came before the first checkpoint existed. Counts how.
  void recover(const std::string& what, long second = 0) {
    const fs::path o = out();
    const fs::path rdir = dir_ / "run";
    if (!fs::exists(o.string() + ".ckpt") && !fs::exists(o)) {
      ++outcome_["restarted: killed before its first checkpoint"];
      ASSERT_EQ(run(args(o), rdir), 0) << what << ": " << slurp(rdir / "stderr.txt");
    } else {
      ++outcome_[fs::exists(o.string() + ".ckpt") ? "resumed from its checkpoint"
                                                  : "complete: --resume had nothing to do"];
      if (second > 0 && run(resume_args(o), rdir, second) == 1000 + SIGKILL) {
        ++outcome_["killed again while resuming, resumed again"];
        if (!fs::exists(o.string() + ".ckpt") && !fs::exists(o)) FAIL() << what << ": the checkpoint is gone";
      }
      ASSERT_EQ(run(resume_args(o), rdir), 0) << what << ": " << slurp(rdir / "stderr.txt");
    }
    EXPECT_EQ(compare_runs(ref(), o), "") << what;
    EXPECT_EQ(debris(o), "") << what;
  }

  /// SIGKILL at crash point `n`, then recover.
  void kill_at_point(long n, long second = 0) {
    clear();
    const int rc = run(args(out()), dir_ / "run", n);
    const std::string what = "crash point " + std::to_string(n) + " (" + points_[static_cast<std::size_t>(n - 1)] + ")";
    ASSERT_EQ(rc, 1000 + SIGKILL) << what << ": " << slurp(dir_ / "run" / "stderr.txt");
    ++tried_;
    recover(what, second);
  }

  /// SIGKILL after `seconds` of wall time, then recover.
  void kill_after(double seconds) {
    clear();
    const Child c = spawn(args(out()), dir_ / "run", 0, false, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    ::kill(c.pid, SIGKILL);
    const int rc = wait_for(c);
    ASSERT_TRUE(rc == 0 || rc == 1000 + SIGKILL) << rc;
    ++tried_;
    if (rc == 0) ++outcome_["finished before the kill"];
    recover("kill -9 after " + std::to_string(seconds) + " s");
  }

  void clear() {
    fs::remove_all(dir_ / "run");
    fs::create_directories(dir_ / "run");
  }

  void report() const {
    std::string s = std::to_string(tried_) + " kills:";
    for (const auto& [k, v] : outcome_) s += "\n  " + std::to_string(v) + " " + k;
    std::printf("%s\n", s.c_str());
    std::fflush(stdout);
    RecordProperty("kills", static_cast<int>(tried_));
  }

  std::string setup_ =
      "simulate drum --protocol quick --fill-mass 0.0005 --fill-rate 0.05 --settle 0.01 --rotate 0.01 --seed 1 "
      "--frames-from 0 --frame-interval 0.003 --threads 1 --checkpoint-every 0.006 --frame-fields force,contacts";
  fs::path dir_;
  std::vector<std::string> points_;
  double wall_ = 0.0;
  long tried_ = 0;
  std::map<std::string, long> outcome_;
};

}  // namespace

// One kill at the middle and at the last crash point of each kind (the first ones all lie in
// the header, before the first checkpoint), one more with a second kill of the resumed run, and
// two at random times.
TEST_F(CrashResume, KillNineAtEachKindOfPointResumesBitForBitAndLeavesNothingBehind) {
  reference();
  std::map<std::string, std::vector<long>> kinds;
  for (std::size_t k = 0; k < points_.size(); ++k) kinds[points_[k]].push_back(static_cast<long>(k) + 1);
  std::vector<long> chosen;
  for (const auto& [where, at] : kinds) {
    chosen.push_back(at[at.size() / 2]);
    if (at.size() > 1) chosen.push_back(at.back());
  }
  for (const long n : chosen) kill_at_point(n);
  // Killed again while resuming, after the resumed run's own checkpoints (whose setup must still
  // be the run's: the resume gives no --threads).
  kill_at_point(kinds.at("renamed, directory not synced").front() + 4, 40);
  EXPECT_EQ(outcome_["killed again while resuming, resumed again"], 1);
  // Both resumes' provenance survived: the one killed after its header was rewritten, and the last.
  const fl::io::FileProvenance prov = fl::io::read_provenance(out());
  ASSERT_TRUE(prov.run.has_value());
  EXPECT_EQ(prov.run->command.find("--resume"), std::string::npos) << prov.run->command;
  ASSERT_EQ(prov.resumes.size(), 2u);
  for (const auto& r : prov.resumes) EXPECT_NE(r.command.find("--resume"), std::string::npos) << r.command;
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> when(0.0, wall_);
  for (int k = 0; k < 2; ++k) kill_after(when(rng));
  report();
  EXPECT_GE(tried_, 10);
}

// Every crash point, then every crash point again with a second kill at a random crash point of
// the resumed run, and 200 kills at random times: the figures in doc/reliability.md.
TEST_F(CrashResume, DISABLED_HundredsOfKillsAllResumeBitForBit) {
  reference();
  std::mt19937_64 rng(20261222);
  std::uniform_int_distribution<long> second(1, 40);
  const auto n_points = static_cast<long>(points_.size());
  for (long n = 1; n <= n_points; ++n) kill_at_point(n);
  report();
  for (long n = 1; n <= n_points; ++n) kill_at_point(n, second(rng));
  report();
  std::uniform_real_distribution<double> when(0.0, wall_);
  for (int k = 0; k < 200; ++k) kill_after(when(rng));
  report();
}

// A full disk at the header, a checkpoint, a frame or the complete file: exit 1 with the file
// named, no crash at exit, no temporary left, the last checkpoint resumes to the same run.
TEST_F(CrashResume, AFullDiskEndsTheRunCleanlyAndTheRunResumesBitForBitAfterwards) {
  reference();
  const auto ref_size = static_cast<rlim_t>(fs::file_size(ref()));
  const fs::path o = out(), rdir = dir_ / "run";
  for (const rlim_t limit : {rlim_t{2048}, ref_size / 8, ref_size / 3, ref_size - 1}) {
    SCOPED_TRACE("file size limit " + std::to_string(limit));
    clear();
    ASSERT_EQ(run(args(o), rdir, 0, false, limit), 1) << slurp(rdir / "stderr.txt");
    const std::string err = slurp(rdir / "stderr.txt");
    EXPECT_NE(err.find("File too large"), std::string::npos) << err;
    EXPECT_NE(err.find(o.string()), std::string::npos) << "names the file: " << err;
    EXPECT_FALSE(fs::exists(o.string() + ".ckpt.partial"));
    EXPECT_FALSE(fs::exists(o.string() + ".partial.d/complete.h5"));
    EXPECT_FALSE(fs::exists(o));
    if (!fs::exists(o.string() + ".ckpt")) {  // the header did not fit: the run never started
      EXPECT_EQ(limit, 2048u);
      EXPECT_EQ(debris(o), "");
      continue;
    }
    ASSERT_EQ(run(resume_args(o), rdir), 0) << slurp(rdir / "stderr.txt");
    EXPECT_EQ(compare_runs(ref(), o), "");
    EXPECT_EQ(debris(o), "");
  }
}

// The run's --frame-fields are stored in its checkpoints: killed in the middle and resumed
// without the option, it still writes force and contacts in every frame (bit for bit the
// uninterrupted run); a resume that names other fields is refused, naming both, and leaves the
// unfinished run as it was.
TEST_F(CrashResume, AResumeKeepsTheFrameFieldsOfTheRunAndRefusesOthers) {
  reference();
  const fs::path o = out(), rdir = dir_ / "run";
  const long middle = static_cast<long>(points_.size()) * 2 / 3;
  ASSERT_EQ(run(args(o), rdir, middle), 1000 + SIGKILL);
  ASSERT_TRUE(fs::exists(o.string() + ".ckpt")) << "killed after the first checkpoint";
  const std::string ckpt_before = slurp(o.string() + ".ckpt");
  for (const char* other : {"force", "contacts"}) {
    EXPECT_EQ(run({"simulate", "drum", "--out", o.string(), "--resume", "--frame-fields", other}, rdir), 2);
    const std::string err = slurp(rdir / "stderr.txt");
    EXPECT_NE(err.find("--frame-fields"), std::string::npos) << err;
    EXPECT_NE(err.find("'" + std::string(other) + "'"), std::string::npos) << "names the value given: " << err;
    EXPECT_NE(err.find("(force,contacts,"), std::string::npos) << "names the run's fields: " << err;
    EXPECT_FALSE(fs::exists(o));
    EXPECT_EQ(slurp(o.string() + ".ckpt"), ckpt_before) << "the checkpoint is untouched";
  }
  ASSERT_EQ(run({"simulate", "drum", "--out", o.string(), "--resume"}, rdir), 0) << slurp(rdir / "stderr.txt");
  EXPECT_EQ(compare_runs(ref(), o), "");
  for (const auto& f : read_all(o)) {
    EXPECT_TRUE(f.force.has_value()) << "t = " << f.time;
    EXPECT_EQ(f.contacts.size(), f.size()) << "t = " << f.time;
  }
  EXPECT_EQ(debris(o), "");
}
