// `simulate drum --frame-fields force,contacts` on a tiny drum: the fields are in every frame and
// in the XDMF (every reference resolving next to it), the particles are the same as without the
// option, and a run without it holds none of the fields' datasets.
#include "analysis/io/reader.hpp"
#include "tests/io/xdmf_check.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;

int run(const std::string& args, const fs::path& dir) {
  const std::string cmd = std::string("'") + FLOWLAYER_EXE + "' " + args + " >'" + (dir / "out.txt").string() +
                          "' 2>'" + (dir / "err.txt").string() + "'";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

constexpr const char* kTiny =
    "simulate drum --protocol quick --fill-mass 0.002 --fill-rate 0.1 --settle 0.2 --rotate 0.02 --seed 1 "
    "--frame-interval 0.01 --threads 1 --checkpoint-every 0 ";

TEST(FrameFieldsCli, ForceAndContactsAreWrittenOnlyWhenAskedAndChangeNothingElse) {
  const fs::path dir = fs::temp_directory_path() / ("flowlayer_frame_fields_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path plain = dir / "plain.h5", with = dir / "with.h5";
  ASSERT_EQ(run(std::string(kTiny) + "--out '" + plain.string() + "'", dir), 0);
  ASSERT_EQ(run(std::string(kTiny) + "--frame-fields force,contacts --out '" + with.string() + "'", dir), 0);
  std::set<std::string> plain_sets, with_sets;
  for (const auto& it : fl::test::check_xdmf(fs::path(plain.string() + ".xdmf")))
    plain_sets.insert(it.dataset.substr(it.dataset.rfind('/') + 1));
  for (const auto& it : fl::test::check_xdmf(fs::path(with.string() + ".xdmf")))
    with_sets.insert(it.dataset.substr(it.dataset.rfind('/') + 1));
  EXPECT_FALSE(plain_sets.count("force") || plain_sets.count("contacts"));
  EXPECT_TRUE(with_sets.count("force") && with_sets.count("contacts"));

  auto a = fl::io::open_frames(plain), b = fl::io::open_frames(with);
  ASSERT_EQ(a->frame_count(), b->frame_count());
  ASSERT_GT(a->frame_count(), 1);
  fl::analysis::Frame fa, fb;
  while (a->next(fa) && b->next(fb)) {
    EXPECT_FALSE(fa.force.has_value());
    EXPECT_TRUE(fa.contacts.empty());
    ASSERT_TRUE(fb.force.has_value());
    ASSERT_EQ(fb.contacts.size(), fb.size());
    EXPECT_EQ(fa.position, fb.position) << "the option does not change the run";
    EXPECT_EQ(fa.velocity, fb.velocity);
    // A settled bed (0.2 s after the fill): most particles touch something, none touches more than a dense packing
    // allows.
    long touching = 0;
    for (const auto n : fb.contacts) {
      EXPECT_GE(n, 0);
      EXPECT_LE(n, 20);
      touching += n > 0;
    }
    EXPECT_GT(touching, static_cast<long>(fb.size()) / 2) << "at t = " << fb.time;
  }
  EXPECT_EQ(run(std::string(kTiny) + "--frame-fields stress --out '" + (dir / "x.h5").string() + "'", dir), 2);
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
  fs::remove_all(dir);
}

}  // namespace
