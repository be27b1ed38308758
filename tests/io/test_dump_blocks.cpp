// LIGGGHTS dumps larger than one read block (1 MiB) and than one parallel batch: every atom read,
// blank lines and shuffled ids across block ends, and the first error in file order named by its
// line whichever thread met it.
#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace fl::io::test {
namespace {

using analysis::Frame;

constexpr int kAtoms = 20000;  // about 2.6 MB of text: three blocks
constexpr int kBlankEvery = 997;
constexpr long kFirstAtomLine = 10;  // 9 header lines

class DumpBlocks : public TempDir {};

std::string g17(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// Atom k's values as written: x, y, z, vx, vy, vz, radius, mass.
std::vector<double> values(int k) {
  const double t = k;
  return {t * 1.0e-4 - 0.7, 0.3 / (t + 1.0), -t * 3.3e-5,       0.001 * t,
          -1.5e-3 * t,      1.0 / 3.0 + t,   4.5e-4 + t * 1e-9, 4.58e-6 * (1.0 + t * 1e-6)};
}

/// A frame of kAtoms atoms, ids kAtoms..1 (reversed), a blank line after every kBlankEvery
/// atoms; `line_of` maps atom k to its line. `edit` may replace atom k's line text.
template <class Edit>
std::string frame_text(long step, std::map<int, long>* line_of, Edit&& edit) {
  std::string s = "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(kAtoms) +
                  "\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 1\nITEM: ATOMS id type x y z vx vy vz radius mass\n";
  long line = kFirstAtomLine;
  for (int k = 0; k < kAtoms; ++k) {
    std::string a = std::to_string(kAtoms - k) + " 1";
    for (double v : values(k)) a += " " + g17(v);
    edit(k, a);
    s += a + "\n";
    if (line_of != nullptr) (*line_of)[k] = line;
    ++line;
    if ((k + 1) % kBlankEvery == 0) {
      s += "   \n";
      ++line;
    }
  }
  return s;
}

std::string plain_frame(long step, std::map<int, long>* line_of = nullptr) {
  return frame_text(step, line_of, [](int, std::string&) {});
}

void gzip_text(const std::filesystem::path& p, const std::string& text) {
  gzFile g = gzopen(p.string().c_str(), "wb1");
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(gzwrite(g, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(g), Z_OK);
}

void expect_frame(const Frame& f) {
  ASSERT_EQ(f.size(), static_cast<std::size_t>(kAtoms));
  for (int k = 0; k < kAtoms; ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const auto v = values(k);
    ASSERT_EQ(f.id[static_cast<std::size_t>(k)], kAtoms - k);
    ASSERT_EQ(f.position(i, 0), v[0]) << "atom " << k;
    ASSERT_EQ(f.position(i, 1), v[1]) << "atom " << k;
    ASSERT_EQ(f.position(i, 2), v[2]) << "atom " << k;
    ASSERT_EQ(f.velocity(i, 0), v[3]) << "atom " << k;
    ASSERT_EQ(f.velocity(i, 1), v[4]) << "atom " << k;
    ASSERT_EQ(f.velocity(i, 2), v[5]) << "atom " << k;
    ASSERT_EQ(f.diameter[i], 2.0 * v[6]) << "atom " << k;
    ASSERT_EQ(f.mass[i], v[7]) << "atom " << k;
  }
}

/// The error of reading `text` as a dump (fails the test when there is none).
InputError error_of(const std::filesystem::path& p, const std::string& text) {
  TempDir::write_text(p, text);
  try {
    auto r = open_frames(p);
    Frame f;
    while (r->next(f)) {
    }
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error reading " << p;
  return InputError("", 0, "", "");
}

TEST_F(DumpBlocks, EveryAtomOfTwoLargeFramesPlainAndGzip) {
  const std::string text = plain_frame(100) + plain_frame(200);
  write_text(tmp("two.dump"), text);
  gzip_text(tmp("two.dump.gz"), text);
  for (const char* name : {"two.dump", "two.dump.gz"}) {
    auto r = open_frames(tmp(name));
    Frame f;
    ASSERT_TRUE(r->next(f)) << name;
    EXPECT_EQ(f.step, 100);
    expect_frame(f);
    ASSERT_TRUE(r->next(f)) << name;
    EXPECT_EQ(f.step, 200);
    expect_frame(f);
    EXPECT_FALSE(r->next(f));
  }
}

TEST_F(DumpBlocks, TheFirstBadValueInFileOrderIsNamedWithItsLine) {
  std::map<int, long> line;
  const std::string text = frame_text(0, &line, [](int k, std::string& a) {
    if (k == 15001) a.replace(a.rfind(' '), std::string::npos, " -1");  // a bad mass, later
    if (k == 12345) a = std::to_string(kAtoms - k) + " 1 0 0 0 0.1x 0 0 0.001 1e-6";
  });
  const InputError e = error_of(tmp("bad.dump"), text);
  EXPECT_EQ(e.line(), line.at(12345));
  EXPECT_EQ(e.line(), kFirstAtomLine + 12345 + 12345 / kBlankEvery);
  EXPECT_EQ(e.field(), "vx");
  EXPECT_EQ(e.value(), "0.1x");
}

TEST_F(DumpBlocks, ADuplicateIdInALaterBlockNamesBothLines) {
  std::map<int, long> line;
  const std::string text = frame_text(0, &line, [](int k, std::string& a) {
    if (k == 17000) a.replace(0, a.find(' '), std::to_string(kAtoms - 3));  // the id of atom 3
  });
  const InputError e = error_of(tmp("dup.dump"), text);
  EXPECT_EQ(e.line(), line.at(17000));
  EXPECT_EQ(e.field(), "id");
  EXPECT_EQ(e.value(), std::to_string(kAtoms - 3));
  EXPECT_NE(e.message().find("first at line " + std::to_string(kFirstAtomLine + 3) + ")"), std::string::npos)
      << e.what();
}

TEST_F(DumpBlocks, ADuplicateBeforeABadValueIsTheErrorAndTheOtherWayRound) {
  std::map<int, long> line;
  const auto dup_at = [](int at) {
    return [at](int k, std::string& a) {
      if (k == at) a.replace(0, a.find(' '), std::to_string(kAtoms));  // the id of atom 0
    };
  };
  const auto bad_at = [](int at) {
    return [at](int k, std::string& a) {
      if (k == at) a.replace(a.rfind(' '), std::string::npos, " nan");
    };
  };
  const std::string dup_first = frame_text(0, &line, [&](int k, std::string& a) {
    dup_at(5000)(k, a);
    bad_at(12000)(k, a);
  });
  const InputError e1 = error_of(tmp("dup_first.dump"), dup_first);
  EXPECT_EQ(e1.line(), line.at(5000));
  EXPECT_EQ(e1.field(), "id");
  const std::string bad_first = frame_text(0, &line, [&](int k, std::string& a) {
    bad_at(4000)(k, a);
    dup_at(12000)(k, a);
  });
  const InputError e2 = error_of(tmp("bad_first.dump"), bad_first);
  EXPECT_EQ(e2.line(), line.at(4000));
  EXPECT_EQ(e2.field(), "mass");
}

TEST_F(DumpBlocks, AnItemLineInsideALargeFrameSaysHowManyAtomsCameFirst) {
  std::string text = plain_frame(0);
  const std::size_t cut = text.find("\n6000 1 ");  // the line of atom 14000 (id 6000)
  ASSERT_NE(cut, std::string::npos);
  text = text.substr(0, cut + 1) + plain_frame(1);
  const InputError e = error_of(tmp("early.dump"), text);
  EXPECT_EQ(e.field(), "ATOMS");
  EXPECT_EQ(e.line(), kFirstAtomLine + 14000 + 14000 / kBlankEvery);
  EXPECT_NE(e.message().find("read 14000 before the next ITEM line"), std::string::npos) << e.what();
}

}  // namespace
}  // namespace fl::io::test
