// EDEM CSV exports: frames grouped by time, header names with units, semicolons and decimal commas.
#include "analysis/io/edem.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

namespace fl::io::test {
namespace {

using analysis::Frame;

class Edem : public TempDir {};

TEST_F(Edem, RowsAreGroupedIntoFramesByTime) {
  auto r = open_frames(data("edem_two_frames.csv"));
  Frame f;
  ASSERT_TRUE(r->next(f));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f.time, 0.1);
  EXPECT_EQ(f.step, -1);
  EXPECT_EQ(f.id, (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(f.material, (std::vector<std::int32_t>{1, 2}));
  EXPECT_EQ(f.position(1, 0), -0.004);
  EXPECT_EQ(f.velocity(1, 2), 0.05);
  ASSERT_TRUE(f.angular_velocity.has_value());
  EXPECT_EQ((*f.angular_velocity)(1, 2), -4.0);
  EXPECT_EQ(f.diameter[1], 0.0015);
  EXPECT_EQ(f.mass[1], 4.1e-6);
  ASSERT_TRUE(r->next(f));
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f.time, 0.2);
  EXPECT_EQ(f.id, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(f.position(1, 0), -0.0041);
  EXPECT_EQ(f.position(2, 2), 0.01);
  EXPECT_FALSE(r->next(f));
}

TEST_F(Edem, SemicolonsDecimalCommasUnitsRadiusAndTypeNames) {
  EXPECT_EQ(detect_format(data("edem_semicolon_mm.csv")), Format::EdemCsv);
  auto r = open_frames(data("edem_semicolon_mm.csv"));
  Frame f;
  ASSERT_TRUE(r->next(f));  // no Time column: one frame at t = 0
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f.time, 0.0);
  EXPECT_DOUBLE_EQ(f.position(0, 0), 0.0015);
  EXPECT_DOUBLE_EQ(f.position(0, 2), -0.00325);
  EXPECT_DOUBLE_EQ(f.position(1, 1), 0.0055);
  EXPECT_DOUBLE_EQ(f.velocity(0, 0), 0.01);
  EXPECT_DOUBLE_EQ(f.velocity(0, 2), -0.02);
  EXPECT_DOUBLE_EQ(f.diameter[0], 0.001);   // radius 0.5 mm
  EXPECT_DOUBLE_EQ(f.diameter[1], 0.0015);  // radius 0.75 mm
  EXPECT_DOUBLE_EQ(f.mass[0], 1.2e-6);      // 0.0012 g
  EXPECT_DOUBLE_EQ(f.mass[1], 4.1e-6);
  EXPECT_FALSE(f.angular_velocity.has_value());
  // text types are numbered 1, 2, ... in order of first appearance
  EXPECT_EQ(f.material, (std::vector<std::int32_t>{1, 2, 1}));
  EXPECT_FALSE(r->next(f));
}

TEST_F(Edem, ShortNamesWithSpacesAfterAPreambleAndLengthScale) {
  EXPECT_EQ(detect_format(data("edem_short_names_preamble.csv")), Format::EdemCsv);
  ReadOptions o;
  o.length_scale = 1e-3;  // this export is in mm and says so nowhere
  auto r = open_frames(data("edem_short_names_preamble.csv"), o);
  Frame f;
  ASSERT_TRUE(r->next(f));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_DOUBLE_EQ(f.position(1, 0), 0.004);
  EXPECT_DOUBLE_EQ(f.position(1, 2), 0.006);
  EXPECT_DOUBLE_EQ(f.diameter[0], 0.001);
  EXPECT_EQ(f.mass[0], 1e-6);
  EXPECT_TRUE(f.material.empty());
  EXPECT_FALSE(r->next(f));
}

TEST_F(Edem, MassFromDensityWhenTheExportHasNone) {
  const auto p = tmp("nomass.csv");
  write_text(p, "Time (ms),ID,X,Y,Z,Vx,Vy,Vz,Diameter (mm)\n5,1,0,0,0,0,0,0,3\n");
  ReadOptions o;
  o.density = 1000.0;
  auto r = open_frames(p, o);
  Frame f;
  ASSERT_TRUE(r->next(f));
  EXPECT_DOUBLE_EQ(f.time, 0.005);
  EXPECT_DOUBLE_EQ(f.diameter[0], 0.003);
  EXPECT_NEAR(f.mass[0], 1.4137166941154069e-05, 1e-18);  // 1000 * pi * (3 mm)^3 / 6
  EXPECT_THROW(open_frames(p), InputError);
}

TEST_F(Edem, MicrometresDegreesPerSecondAndGrams) {
  const auto p = tmp("units.csv");
  write_text(p,
             "ID,X [\xc2\xb5m],Y [um],Z [cm],Vx [m s^-1],Vy,Vz,Omega X [deg/s],Omega Y [rpm],Omega Z [rad/s],"
             "Diameter [mm],Mass [mg]\n1,250,-500,2,0.5,0,0,180,60,1,2,4\n");
  auto r = open_frames(p);
  analysis::Frame f;
  ASSERT_TRUE(r->next(f));
  EXPECT_DOUBLE_EQ(f.position(0, 0), 2.5e-4);
  EXPECT_DOUBLE_EQ(f.position(0, 1), -5e-4);
  EXPECT_DOUBLE_EQ(f.position(0, 2), 0.02);
  EXPECT_DOUBLE_EQ(f.velocity(0, 0), 0.5);
  EXPECT_DOUBLE_EQ((*f.angular_velocity)(0, 0), 3.141592653589793);  // 180 deg/s
  EXPECT_DOUBLE_EQ((*f.angular_velocity)(0, 1), 6.283185307179586);  // 60 rpm
  EXPECT_DOUBLE_EQ(f.diameter[0], 0.002);
  EXPECT_DOUBLE_EQ(f.mass[0], 4e-6);
}

TEST_F(Edem, TabsQuotesAndTrailingDelimiter) {
  const auto p = tmp("tabs.txt");
  write_text(p,
             "\"Particle ID\"\t\"Position X\"\t\"Position Y\"\t\"Position Z\"\tVelocity X\tVelocity Y\tVelocity "
             "Z\tRadius\tMass\t\r\n\"4\"\t1\t2\t3\t0\t0\t0\t0.1\t1\t\r\n");
  auto r = open_frames(p, Format::EdemCsv);
  Frame f;
  ASSERT_TRUE(r->next(f));
  EXPECT_EQ(f.id, (std::vector<std::int64_t>{4}));
  EXPECT_EQ(f.position(0, 2), 3.0);
  EXPECT_EQ(f.diameter[0], 0.2);
}

/// The InputError of reading every frame of `path` as EDEM CSV (fails the test if there is none).
InputError edem_error(const std::filesystem::path& path) {
  try {
    auto r = open_frames(path, Format::EdemCsv);
    Frame f;
    while (r->next(f)) {
    }
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << path << ": no InputError";
  return InputError("", 0, "", "");
}

TEST_F(Edem, AnEmptyFileOrAHeaderWithoutPositionsIsRefusedAtLineOne) {
  const auto empty = tmp("empty.csv");
  write_text(empty, "");
  const InputError e = edem_error(empty);
  EXPECT_EQ(e.file(), empty.string());
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.field(), "header");
  const auto no_pos = tmp("no_position.csv");
  write_text(no_pos, "ID,Velocity X,Velocity Y,Velocity Z,Diameter,Mass\n1,0,0,0,0.001,1e-6\n");
  const InputError h = edem_error(no_pos);
  EXPECT_EQ(h.field(), "header");
  EXPECT_NE(std::string(h.what()).find("position"), std::string::npos) << h.what();
}

TEST_F(Edem, EveryDuplicateOfAColumnIsRefusedNotJustTheSecond) {
  // Same quantity under two names, and the same name three times: the header line, the later name.
  const auto p = tmp("dup.csv");
  write_text(p, "ID,X,Y,Z,Position X [mm],Vx,Vy,Vz,Diameter,Mass\n1,0,0,0,0,0,0,0,0.001,1e-6\n");
  const InputError e = edem_error(p);
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.field(), "Position X [mm]");
  EXPECT_NE(e.message().find("'X'"), std::string::npos) << e.what();
  write_text(p, "ID,ID,ID,X,Y,Z,Vx,Vy,Vz,Diameter,Mass\n1,1,1,0,0,0,0,0,0,0.001,1e-6\n");
  EXPECT_EQ(edem_error(p).field(), "ID");
}

TEST_F(Edem, ShortLongAndNonNumericRowsNameTheirLine) {
  const std::string head = "ID,X,Y,Z,Vx,Vy,Vz,Diameter,Mass\n1,0,0,0,0,0,0,0.001,1e-6\n";
  const auto p = tmp("rows.csv");
  for (const auto& [row, field] :
       std::vector<std::pair<std::string, std::string>>{{"2,0,0,0,0,0,0.001,1e-6", "row"},
                                                        {"2,0,0,0,0,0,0,0.001,1e-6,5,6", "row"},
                                                        {"2,0,0,0,0,0,nan,0.001,1e-6", "Vz"},
                                                        {"2,0,-inf,0,0,0,0,0.001,1e-6", "Y"},
                                                        {"2,0,0,0,0,0,0,0.001,heavy", "Mass"},
                                                        {"two,0,0,0,0,0,0,0.001,1e-6", "ID"}}) {
    write_text(p, head + row + "\n");
    const InputError e = edem_error(p);
    EXPECT_EQ(e.line(), 3) << row << ": " << e.what();
    EXPECT_EQ(e.field(), field) << row << ": " << e.what();
  }
}

}  // namespace
}  // namespace fl::io::test
