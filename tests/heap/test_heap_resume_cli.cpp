// `flowlayer simulate ledge|incline --stop-at T` then `--resume`: the resumed run file equals the
// uninterrupted one bit for bit (the ledge stopped while particles leave the box, the incline
// after its tilt started), and --resume refuses options that would change the setup.
#include "analysis/io/reader.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = std::string("'") + FLOWLAYER_EXE + "' " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<fl::analysis::Frame> read_all(const fs::path& p) {
  std::vector<fl::analysis::Frame> out;
  auto r = fl::io::open_frames(p);
  fl::analysis::Frame f;
  while (r->next(f)) out.push_back(f);
  return out;
}

void expect_same(const fs::path& a, const fs::path& b) {
  const auto fa = read_all(a), fb = read_all(b);
  ASSERT_EQ(fa.size(), fb.size());
  ASSERT_GE(fa.size(), 3u);
  for (std::size_t k = 0; k < fa.size(); ++k) {
    EXPECT_EQ(fa[k].time, fb[k].time);
    EXPECT_EQ(fa[k].id, fb[k].id);
    ASSERT_EQ(fa[k].position.size(), fb[k].position.size());
    EXPECT_EQ(std::memcmp(fa[k].position.data(), fb[k].position.data(),
                          static_cast<std::size_t>(fa[k].position.size()) * sizeof(double)),
              0)
        << "frame " << k;
  }
}

struct Case {
  const char* verb;
  const char* args;
  const char* stop_at;
};

TEST(HeapResumeCli, LedgeAndInclineStoppedAndResumedEqualTheUninterruptedRun) {
  const fs::path dir = fs::temp_directory_path() / ("flowlayer_heap_resume_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Case cases[] = {
      {"ledge", "--protocol reduced --fill-mass 0.003 --max-time 0.9 --frame-interval 0.1 --threads 1", "0.6"},
      {"incline",
       "--protocol reduced --fill-mass 0.001 --rate 19 --tilt-angle 5 --after-tilt 0.05 --frame-interval 0.2 "
       "--threads 1",
       "2.05"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.verb);
    const std::string v = std::string("simulate ") + c.verb + " ";
    const fs::path a = dir / (std::string(c.verb) + "_a.h5"), b = dir / (std::string(c.verb) + "_b.h5");
    ASSERT_EQ(run(v + c.args + " --out '" + a.string() + "'"), 0);
    ASSERT_EQ(run(v + c.args + " --out '" + b.string() + "' --stop-at " + c.stop_at), 0);
    EXPECT_FALSE(fs::exists(b));
    EXPECT_TRUE(fs::exists(b.string() + ".ckpt"));
    EXPECT_EQ(run(v + "--out '" + b.string() + "' --resume --mu-s 0.3"), 2) << "the setup is the checkpoint's";
    EXPECT_EQ(run(v + c.args + " --out '" + b.string() + "'"), 2) << "a new run may not take over its frames";
    ASSERT_EQ(run(v + "--out '" + b.string() + "' --resume"), 0);
    EXPECT_FALSE(fs::exists(b.string() + ".ckpt"));
    expect_same(a, b);
  }
  fs::remove_all(dir);
}

}  // namespace
