// Format names, detection from content, and the corpus of bad files (tests/io/data/bad/EXPECTED).
#include "analysis/io/reader.hpp"

#include "analysis/io/error.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

namespace fl::io::test {
namespace {

using analysis::Frame;

class Reader : public TempDir {};

TEST(Format, NamesParseAndPrint) {
  EXPECT_EQ(parse_format("auto"), Format::Auto);
  EXPECT_EQ(parse_format("HDF5"), Format::RunFile);
  EXPECT_EQ(parse_format("run"), Format::RunFile);
  EXPECT_EQ(parse_format("lammps"), Format::LiggghtsDump);
  EXPECT_EQ(parse_format("LIGGGHTS"), Format::LiggghtsDump);
  EXPECT_EQ(parse_format("dump"), Format::LiggghtsDump);
  EXPECT_EQ(parse_format("edem"), Format::EdemCsv);
  EXPECT_EQ(parse_format("csv"), Format::EdemCsv);
  for (Format f : {Format::Auto, Format::RunFile, Format::LiggghtsDump, Format::EdemCsv}) {
    EXPECT_EQ(parse_format(to_string(f)), f);
  }
  try {
    parse_format("vtk");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "format");
    EXPECT_EQ(e.value(), "vtk");
  }
}

TEST_F(Reader, DetectsFormatsFromContentNotName) {
  EXPECT_EQ(detect_format(data("dump_two_frames.liggghts")), Format::LiggghtsDump);
  EXPECT_EQ(detect_format(data("dump_diameter_time.lammps")), Format::LiggghtsDump);
  EXPECT_EQ(detect_format(data("edem_two_frames.csv")), Format::EdemCsv);
  const auto disguised = tmp("really_a_dump.csv");
  write_text(disguised, read_text(data("dump_two_frames.liggghts")));
  EXPECT_EQ(detect_format(disguised), Format::LiggghtsDump);
  const auto h5 = tmp("fake.h5");
  write_text(h5, std::string("\x89HDF\r\n\x1a\n", 8) + std::string(100, '\0'));
  EXPECT_EQ(detect_format(h5), Format::RunFile);
}

TEST_F(Reader, UndetectableEmptyAndMissingFilesAreInputErrors) {
  const auto txt = tmp("notes.txt");
  write_text(txt, "hello\nworld\n");
  EXPECT_THROW(detect_format(txt), InputError);
  const auto empty = tmp("empty.dump");
  write_text(empty, "");
  EXPECT_THROW(detect_format(empty), InputError);
  try {
    open_frames(empty, Format::LiggghtsDump)->next(*std::make_unique<Frame>());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty.dump"), std::string::npos);
  }
  try {
    open_frames(tmp("nope.h5"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.h5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
  }
}

struct BadCase {
  std::string file;
  std::string format;
  long line = 0;
  std::string field;
};

std::vector<BadCase> bad_cases() {
  std::ifstream in(data("bad/EXPECTED"));
  std::vector<BadCase> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    BadCase c;
    is >> c.file >> c.format >> c.line;
    std::getline(is, c.field);
    c.field.erase(0, c.field.find_first_not_of(' '));
    cases.push_back(c);
  }
  return cases;
}

TEST(BadCorpus, EveryFileIsListedInTheManifest) {
  std::set<std::string> listed;
  for (const BadCase& c : bad_cases()) listed.insert(c.file);
  EXPECT_GE(listed.size(), 20u);
  for (const auto& e : std::filesystem::directory_iterator(data("bad"))) {
    const std::string name = e.path().filename().string();
    if (name == "EXPECTED") continue;
    EXPECT_TRUE(listed.count(name)) << name << " is not in bad/EXPECTED";
  }
}

class BadFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadFile, GivesInputErrorNamingFileLineAndField) {
  const BadCase& c = GetParam();
  const auto path = data("bad/" + c.file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  // Both the explicit format and detection must give the same error.
  for (const bool detect : {false, true}) {
    if (detect && c.file == "edem_no_header.csv") continue;  // undetectable by design
    try {
      auto r = open_frames(path, detect ? Format::Auto : parse_format(c.format));
      Frame f;
      while (r->next(f)) {
      }
      ADD_FAILURE() << c.file << ": no InputError";
    } catch (const InputError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find(c.file), std::string::npos) << w;
      EXPECT_NE(w.find(":" + std::to_string(c.line) + ":"), std::string::npos) << w;
      EXPECT_NE(w.find("field '" + c.field + "'"), std::string::npos) << w;
      EXPECT_EQ(e.line(), c.line) << w;
      EXPECT_EQ(e.field(), c.field) << w;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadFile, ::testing::ValuesIn(bad_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& p) {
                           std::string n = p.param.file;
                           for (char& ch : n) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace fl::io::test
