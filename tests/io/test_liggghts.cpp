// LIGGGHTS/LAMMPS dump custom: hand-written dumps (plain and gzip), time and mass rules, writer round trip.
#include "analysis/io/liggghts.hpp"

#include "analysis/io/error.hpp"
#include "analysis/io/reader.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <numbers>

namespace fl::io::test {
namespace {

using analysis::Frame;

class Dump : public TempDir {};

void gzip_file(const std::filesystem::path& from, const std::filesystem::path& to) {
  const std::string text = TempDir::read_text(from);
  gzFile g = gzopen(to.string().c_str(), "wb");
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(gzwrite(g, text.data(), static_cast<unsigned>(text.size())), static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(g), Z_OK);
}

void expect_two_frames_file(const std::filesystem::path& p) {
  auto r = open_frames(p);
  EXPECT_EQ(r->frame_count(), -1);
  Frame f;
  ASSERT_TRUE(r->next(f));
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f.step, 1000);
  EXPECT_EQ(f.time, 1000.0);  // no time step given, no ITEM: TIME: time is the step number
  EXPECT_EQ(f.id, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(f.material, (std::vector<std::int32_t>{1, 2, 1}));
  EXPECT_EQ(f.position(1, 0), -0.004);
  EXPECT_EQ(f.position(1, 1), 0.005);
  EXPECT_EQ(f.position(2, 2), 0.02);
  EXPECT_EQ(f.velocity(0, 2), 0.3);
  EXPECT_EQ(f.velocity(2, 2), -0.5);
  ASSERT_TRUE(f.angular_velocity.has_value());
  EXPECT_EQ((*f.angular_velocity)(1, 2), -4.0);
  EXPECT_EQ((*f.angular_velocity)(2, 1), 0.25);
  EXPECT_EQ(f.diameter[0], 0.001);
  EXPECT_EQ(f.diameter[1], 0.0015);
  EXPECT_EQ(f.mass[1], 4.1e-6);
  ASSERT_TRUE(r->next(f));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f.step, 2000);
  EXPECT_EQ(f.id, (std::vector<std::int64_t>{3, 1}));
  EXPECT_EQ(f.position(0, 0), 0.011);
  EXPECT_EQ(f.position(1, 2), 0.0031);
  EXPECT_EQ(f.velocity(1, 2), 0.25);
  EXPECT_FALSE(r->next(f));
  EXPECT_FALSE(r->next(f));
}

TEST_F(Dump, ReadsTwoFramesWithRadiusMassTypeAndOmega) { expect_two_frames_file(data("dump_two_frames.liggghts")); }

TEST_F(Dump, ReadsTheSameFramesFromAGzipFile) {
  const auto gz = tmp("dump_two_frames.liggghts.gz");
  gzip_file(data("dump_two_frames.liggghts"), gz);
  unsigned char magic[2] = {0, 0};
  std::FILE* f = std::fopen(gz.string().c_str(), "rb");
  ASSERT_EQ(std::fread(magic, 1, 2, f), 2u);
  std::fclose(f);
  ASSERT_EQ(magic[0], 0x1f);
  ASSERT_EQ(magic[1], 0x8b);
  EXPECT_EQ(detect_format(gz), Format::LiggghtsDump);
  expect_two_frames_file(gz);
}

TEST_F(Dump, TimeIsStepTimesTimestepWhenGiven) {
  ReadOptions o;
  o.timestep = 2.5e-6;
  auto r = open_frames(data("dump_two_frames.liggghts"), o);
  Frame f;
  ASSERT_TRUE(r->next(f));
  EXPECT_DOUBLE_EQ(f.time, 2.5e-3);
  EXPECT_EQ(f.step, 1000);
  ASSERT_TRUE(r->next(f));
  EXPECT_DOUBLE_EQ(f.time, 5.0e-3);
}

TEST_F(Dump, DiameterColumnMassFromDensityAndTimeItem) {
  ReadOptions o;
  o.density = 2000.0;
  auto r = open_frames(data("dump_diameter_time.lammps"), o);
  Frame f;
  ASSERT_TRUE(r->next(f));
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f.step, 500);
  EXPECT_EQ(f.time, 0.0125);  // from ITEM: TIME
  EXPECT_EQ(f.diameter[0], 0.002);
  EXPECT_EQ(f.diameter[1], 0.003);
  // 2000 kg/m^3 * pi * (2 mm)^3 / 6 and * (3 mm)^3 / 6, evaluated by hand
  EXPECT_NEAR(f.mass[0], 8.377580409572781e-06, 1e-18);
  EXPECT_NEAR(f.mass[1], 2.827433388230814e-05, 1e-17);
  EXPECT_FALSE(f.angular_velocity.has_value());
  EXPECT_TRUE(f.material.empty());
  EXPECT_EQ(f.velocity(1, 0), 1.0);
  EXPECT_FALSE(r->next(f));

  o.timestep = 1e-5;  // an explicit time step wins over ITEM: TIME
  r = open_frames(data("dump_diameter_time.lammps"), o);
  ASSERT_TRUE(r->next(f));
  EXPECT_DOUBLE_EQ(f.time, 0.005);
}

TEST_F(Dump, MissingMassWithoutDensityNamesTheColumnAndTheFix) {
  try {
    auto r = open_frames(data("dump_diameter_time.lammps"));
    Frame f;
    r->next(f);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_EQ(e.field(), "mass");
    EXPECT_EQ(e.line(), 13);
    EXPECT_NE(w.find("dump_diameter_time.lammps"), std::string::npos) << w;
    EXPECT_NE(w.find("density"), std::string::npos) << w;
  }
}

TEST_F(Dump, ScaledCoordinatesAreMappedWithTheBox) {
  auto r = open_frames(data("dump_scaled.liggghts"));
  Frame f;
  ASSERT_TRUE(r->next(f));
  // x = -0.1 + 0.25 * 0.2, y = 0 + 0.5 * 0.02, z = 0 + 0.1 * 0.5
  EXPECT_NEAR(f.position(0, 0), -0.05, 1e-15);
  EXPECT_NEAR(f.position(0, 1), 0.01, 1e-15);
  EXPECT_NEAR(f.position(0, 2), 0.05, 1e-15);
  EXPECT_NEAR(f.position(1, 0), 0.1, 1e-15);
  EXPECT_NEAR(f.position(1, 1), 0.0, 1e-15);
  EXPECT_NEAR(f.position(1, 2), 0.25, 1e-15);
}

TEST_F(Dump, TriclinicScaledCoordinatesUseTheTiltFactors) {
  auto r = open_frames(data("dump_triclinic.liggghts"));
  Frame f;
  ASSERT_TRUE(r->next(f));
  // true box [0,1]x[0,2]x[0,3], xy = 0.5: x = 0.5*1 + 0.5*0.5, y = 0.5*2, z = 0.5*3
  EXPECT_NEAR(f.position(0, 0), 0.75, 1e-15);
  EXPECT_NEAR(f.position(0, 1), 1.0, 1e-15);
  EXPECT_NEAR(f.position(0, 2), 1.5, 1e-15);
}

TEST_F(Dump, UnwrappedCoordinatesAndLengthScale) {
  const auto p = tmp("mm.dump");
  write_text(p,
             "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\n"
             "ITEM: ATOMS id xu yu zu vx vy vz radius mass\n\n3 12 -1 5 100 0 0 0.5 1e-6\n\n");
  ReadOptions o;
  o.length_scale = 1e-3;
  auto r = open_frames(p, o);
  Frame f;
  ASSERT_TRUE(r->next(f));
  EXPECT_DOUBLE_EQ(f.position(0, 0), 0.012);
  EXPECT_DOUBLE_EQ(f.position(0, 1), -0.001);
  EXPECT_DOUBLE_EQ(f.velocity(0, 0), 0.1);
  EXPECT_DOUBLE_EQ(f.diameter[0], 0.001);
  EXPECT_EQ(f.mass[0], 1e-6);  // mass is not scaled
}

TEST_F(Dump, EmptyFramesAreSkippedOrRejected) {
  const auto p = tmp("insertion.dump");
  write_text(p,
             "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
             "ITEM: ATOMS id type x y z vx vy vz radius mass\n"
             "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
             "ITEM: ATOMS id type x y z vx vy vz radius mass\n1 1 0.5 0.5 0.5 0 0 0 0.01 1e-5\n");
  auto r = open_frames(p);
  Frame f;
  ASSERT_TRUE(r->next(f));
  EXPECT_EQ(f.step, 100);
  EXPECT_FALSE(r->next(f));
  ReadOptions strict;
  strict.skip_empty_frames = false;
  r = open_frames(p, strict);
  try {
    r->next(f);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.field(), "NUMBER OF ATOMS");
  }
}

TEST_F(Dump, WriterOutputReadsBackExactly) {
  Frame f;
  f.resize(3, true);
  f.time = 0.5;
  f.step = 12345;
  f.id = {10, 11, 12};
  f.material = {1, 2, 1};
  f.position << 1.0 / 3.0, -2e-3, 5.0, 0.1, 0.2, 0.3, -1e-9, 7.0, 1e5;
  f.velocity << 0.1, -0.0, 3.0, 1.0 / 7.0, 0, 0, 2, 2, 2;
  *f.angular_velocity << 1, 2, 3, 4, 5, 6, 7, 8, 9.5;
  f.diameter << 0.001, 0.00123456789012345, 0.002;
  f.mass << 1e-6, 2.5e-6, 8e-6;
  for (const char* name : {"bed.liggghts", "bed.liggghts.gz"}) {
    const auto p = tmp(name);
    write_liggghts_dump(p, f);
    EXPECT_FALSE(std::filesystem::exists(tmp(std::string(name) + ".partial")));
    auto r = open_frames(p);
    Frame g;
    ASSERT_TRUE(r->next(g)) << name;
    EXPECT_EQ(g.step, 12345);
    EXPECT_EQ(g.id, f.id);
    EXPECT_EQ(g.material, f.material);
    EXPECT_EQ(g.position, f.position);
    EXPECT_EQ(g.velocity, f.velocity);
    EXPECT_TRUE(std::signbit(g.velocity(0, 1)));
    EXPECT_EQ(*g.angular_velocity, *f.angular_velocity);
    EXPECT_EQ(g.diameter, f.diameter);
    EXPECT_EQ(g.mass, f.mass);
    EXPECT_FALSE(r->next(g));
  }
  const std::string text = read_text(tmp("bed.liggghts"));
  EXPECT_NE(text.find("ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius mass\n"), std::string::npos);
  EXPECT_EQ(text.find("ITEM: TIMESTEP\n12345\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n"), 0u);
}

TEST_F(Dump, WriterChecksTypesAndBoxAndNeverLeavesAPartialFile) {
  Frame f;
  f.resize(1, false);
  f.id = {1};
  f.material = {0};
  f.position << 0, 0, 0;
  f.velocity << 0, 0, 0;
  f.diameter << 0.001;
  f.mass << 1e-6;
  const auto p = tmp("bed.dump");
  write_text(p, "old");
  EXPECT_THROW(write_liggghts_dump(p, f), std::invalid_argument);  // type 0
  EXPECT_EQ(read_text(p), "old");
  DumpWriteOptions o;
  o.type_offset = 1;
  o.box = std::array<double, 6>{-1, 1, -1, 1, 0, 2};
  o.boundary = "pp pp ff";
  write_liggghts_dump(p, f, o);
  const std::string text = read_text(p);
  EXPECT_NE(text.find("ITEM: BOX BOUNDS pp pp ff\n-1 1\n-1 1\n0 2\n"), std::string::npos) << text;
  auto r = open_frames(p);
  Frame g;
  ASSERT_TRUE(r->next(g));
  EXPECT_EQ(g.material, (std::vector<std::int32_t>{1}));
  EXPECT_EQ(g.step, 0);
  EXPECT_THROW(write_liggghts_dump(p, Frame{}), std::invalid_argument);
}

TEST_F(Dump, ALineLongerThanOneMebibyteIsRefusedEvenFromAGzipBomb) {
  // 8 MiB of digits on line 2 compress to a few kB: the reader must stop at 1 MiB of it.
  const auto plain = tmp("long.liggghts");
  write_text(plain, "ITEM: TIMESTEP\n" + std::string(std::size_t{8} << 20, '1') + "\n");
  const auto gz = tmp("long.liggghts.gz");
  gzip_file(plain, gz);
  for (const auto& p : {plain, gz}) {
    try {
      auto r = open_frames(p, Format::LiggghtsDump);
      Frame f;
      r->next(f);
      ADD_FAILURE() << p << ": no InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 2) << e.what();
      EXPECT_NE(e.message().find("1 MiB"), std::string::npos) << e.what();
      EXPECT_LE(e.value().size(), 64u);
    }
  }
}

}  // namespace
}  // namespace fl::io::test
