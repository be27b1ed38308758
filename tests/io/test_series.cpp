// io::SeriesReader on hand-written one-particle dumps whose TIMESTEP tells the frame: files in
// time order whatever the argument order, directories as their files, equal and overlapping
// times and mixed time units refused naming both files.
#include "analysis/io/error.hpp"
#include "analysis/io/series.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fl::io {
namespace {

/// One frame of one particle at TIMESTEP `step`, after an "ITEM: TIME" (as LAMMPS writes it) when
/// `time` >= 0.
std::string frame(long step, double time = -1.0) {
  std::string s = time >= 0.0 ? "ITEM: TIME\n" + std::to_string(time) + "\n" : "";
  s += "ITEM: TIMESTEP\n" + std::to_string(step) + "\n";
  return s +
         "ITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 1\n"
         "ITEM: ATOMS id type x y z vx vy vz radius mass\n1 1 0 0 0 0 0 0 0.001 1e-6\n";
}

class Series : public test::TempDir {
 protected:
  std::string file(const std::string& name, const std::string& text) const {
    write_text(tmp(name), text);
    return tmp(name).string();
  }
  /// The steps of every frame and the file of each, read through the series of `args`.
  static std::vector<std::pair<long, std::string>> read(const std::vector<std::string>& args) {
    ReadOptions o;
    o.timestep = 1e-3;
    auto r = open_series(args, o);
    std::vector<std::pair<long, std::string>> out;
    analysis::Frame f;
    while (r->next(f)) out.emplace_back(static_cast<long>(f.step), r->path().filename().string());
    return out;
  }
};

std::string message_of(const std::vector<std::string>& args, const ReadOptions& o = {}) {
  try {
    auto r = open_series(args, o);
    analysis::Frame f;
    while (r->next(f)) {
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(Series, FilesComeInTheTimeOrderOfTheirFirstFrames) {
  const auto a = file("a.dump", frame(20) + frame(30));
  const auto b = file("b.dump", frame(40));
  const auto c = file("c.dump", frame(10));
  using Row = std::pair<long, std::string>;
  const std::vector<Row> expect = {{10, "c.dump"}, {20, "a.dump"}, {30, "a.dump"}, {40, "b.dump"}};
  EXPECT_EQ(read({a, b, c}), expect);
  EXPECT_EQ(read({c, b, a}), expect);
  write_text(tmp(".hidden"), "x");
  write_text(tmp("run.h5.xdmf"), "<Xdmf/>");
  EXPECT_EQ(read({tmp("").string()}), expect);  // the directory: its files, companions left out
}

TEST_F(Series, EqualAndOverlappingTimesAreRefusedNamingBothFiles) {
  const auto a = file("first.dump", frame(10));
  const auto b = file("again.dump", frame(10));
  std::string m = message_of({a, b});
  EXPECT_NE(m.find("first.dump"), std::string::npos) << m;
  EXPECT_NE(m.find("again.dump"), std::string::npos) << m;
  const auto wide = file("wide.dump", frame(10) + frame(30));
  const auto mid = file("mid.dump", frame(20));
  m = message_of({mid, wide});
  EXPECT_NE(m.find("mid.dump"), std::string::npos) << m;
  EXPECT_NE(m.find("wide.dump"), std::string::npos) << m;
  EXPECT_NE(m.find("overlap"), std::string::npos) << m;
}

TEST_F(Series, SecondsAndStepNumbersDoNotMix) {
  const auto timed = file("timed.dump", frame(10, 0.5));  // ITEM: TIME: seconds
  const auto steps = file("steps.dump", frame(20));       // no time: step numbers
  const std::string m = message_of({timed, steps});
  EXPECT_NE(m.find("--dt"), std::string::npos) << m;
  EXPECT_NE(m.find("timed.dump"), std::string::npos) << m;
  EXPECT_NE(m.find("steps.dump"), std::string::npos) << m;
}

TEST_F(Series, AnEmptyDirectoryAndAMissingFileAreErrors) {
  std::filesystem::create_directories(tmp("empty"));
  EXPECT_NE(message_of({tmp("empty").string()}).find("holds no snapshot files"), std::string::npos);
  EXPECT_NE(message_of({tmp("nope.dump").string()}).find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace fl::io
