// `flowlayer campaign`: a 4-run campaign of a tiny drum run uninterrupted, then again with the
// runner killed with SIGKILL at seeded random moments and restarted until it completes — every
// run done, the same KPIs — and once more through the Slurm script's command, run for each array
// task by bash (no Slurm needed), with the same records.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The standard output of a shell command.
std::string slurp_cmd(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ::pclose(p);
  }
  return out;
}

int sh(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The smoke campaign's design on a shorter rotation (0.25 s): four runs of a few seconds each.
constexpr const char* kCampaign = R"(
[campaign]
name = "tiny"
repetitions = 1

[design]
kind = "full_factorial"

[[design.factor]]
name = "mu_s"
path = "interactions.particle_particle.mu_s"
levels = [0.3, 0.7]

[[design.factor]]
name = "mu_r"
path = "interactions.particle_particle.mu_r"
levels = [0.1, 0.3]

[[case]]
name = "drum60"
setup = "drum"
protocol = "quick"
kpis = ["coi"]

[case.overrides]
rpm = 60.0
protocol.fill_mass = 0.002
protocol.fill_rate = 0.1
protocol.fill_time = 0.02
protocol.settle_time = 0.1
protocol.rotation_time = 0.3
)";

class Campaign : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("flowlayer_campaign_" + std::to_string(static_cast<long>(::getpid())));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "tiny.toml") << kCampaign;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string exe() const { return FLOWLAYER_EXE; }
  std::string run_cmd(const std::string& d) const {
    return "'" + exe() + "' campaign run '" + (dir_ / "tiny.toml").string() + "' --dir '" + (dir_ / d).string() +
           "' --workers 2";
  }
  std::string runs_csv(const std::string& d) const {
    const fs::path out = dir_ / (d + "_report");
    EXPECT_EQ(
        sh("'" + exe() + "' campaign report '" + (dir_ / d).string() + "' --out '" + out.string() + "' >/dev/null"), 0);
    return slurp(out / "runs.csv");
  }
  fs::path dir_;
};

TEST_F(Campaign, KilledRunnerResumesToTheKpisOfAnUninterruptedCampaignAndSlurmTasksGiveTheSame) {
  ASSERT_EQ(sh(run_cmd("a") + " >/dev/null 2>&1"), 0);
  const std::string want = runs_csv("a");
  ASSERT_EQ(std::count(want.begin(), want.end(), '\n'), 5) << want;
  EXPECT_EQ(want.find(",failed,"), std::string::npos) << want;

  // kill -9 of the runner at random moments (seeded), then the same command until it completes.
  std::mt19937 rng(20261222);
  std::uniform_int_distribution<int> delay_ms(200, 1000);
  int kills = 0;
  for (int round = 0; round < 8; ++round) {
    const std::string cmd = "exec 2>/dev/null; " + run_cmd("b") + " >>'" + (dir_ / "b.log").string() +
                            "' 2>&1 & pid=$!; sleep " + std::to_string(delay_ms(rng) / 1000.0) +
                            "; kill -9 $pid 2>/dev/null && echo killed; wait $pid";
    if (slurp_cmd(cmd).find("killed") == std::string::npos) break;
    ++kills;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the workers' checkpoints
  }
  EXPECT_GE(kills, 2) << "the campaign ended before the runner could be killed";
  ASSERT_EQ(sh(run_cmd("b") + " >>'" + (dir_ / "b.log").string() + "' 2>&1"), 0) << slurp(dir_ / "b.log");
  EXPECT_EQ(runs_csv("b"), want) << "same runs, same KPIs after " << kills << " kills";
  EXPECT_EQ(slurp_cmd("'" + exe() + "' campaign status '" + (dir_ / "b").string() + "' --json"),
            "{\"done\":4,\"failed\":0,\"not_started\":0,\"resumable\":0,\"total\":4}\n");

  // The Slurm script, each array task's command run by bash.
  const fs::path job = dir_ / "job.sbatch";
  ASSERT_EQ(sh("'" + exe() + "' campaign slurm '" + (dir_ / "tiny.toml").string() + "' --dir '" +
               (dir_ / "c").string() + "' --out '" + job.string() + "' >/dev/null"),
            0);
  const std::string script = slurp(job);
  EXPECT_NE(script.find("#SBATCH --array=1-4\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --signal=B:USR1@120\n"), std::string::npos) << script;
  for (int task = 1; task <= 4; ++task)
    ASSERT_EQ(sh("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash '" + job.string() + "' >/dev/null 2>&1"), 0);
  EXPECT_EQ(runs_csv("c"), want);
}

}  // namespace

namespace {

TEST(CampaignReportCli, PlotFormatsAreThoseOfThePlotVerbsEachOnce) {
  const fs::path dir = fs::temp_directory_path() / ("flowlayer_report_formats_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string report = std::string("'") + FLOWLAYER_EXE + "' campaign report '" + dir.string() + "' --out '" +
                             (dir / "report").string() + "' --formats ";
  const fs::path err = dir / "err.txt";
  EXPECT_EQ(sh(report + "png,gif 2>'" + err.string() + "'"), 2);
  EXPECT_NE(slurp(err).find("field '--formats': expected png, svg or pdf (value 'gif')"), std::string::npos)
      << slurp(err);
  EXPECT_EQ(sh(report + "pdf,svg,pdf 2>'" + err.string() + "'"), 2);
  EXPECT_NE(slurp(err).find("field '--formats': names a format twice"), std::string::npos) << slurp(err);
  // Accepted formats get as far as the directory, which is no campaign.
  EXPECT_EQ(sh(report + "pdf,svg,png 2>'" + err.string() + "'"), 2);
  EXPECT_NE(slurp(err).find("field '--dir'"), std::string::npos) << slurp(err);
  fs::remove_all(dir);
}

}  // namespace
