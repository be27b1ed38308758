// Measured-data loader (analysis/kpi/measured.hpp): returns the published Table 1, 2 and 4
// values (typed here from the paper, the one place they are typed), and names file, line and
// field of a bad entry.
#include "analysis/kpi/measured.hpp"

#include "analysis/io/error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numeric>

namespace fl::kpi {
namespace {

const std::string kDir = FLOWLAYER_MEASURED;

TEST(LoadMeasured, Table1ValuesAsPublished) {
  const auto d = load_measured(kDir + "/table1_ledge_drum.toml");
  const auto& s = d.get("sAoR");
  EXPECT_EQ(s.setup, "ledge");
  EXPECT_DOUBLE_EQ(s.mean, 34.93);
  EXPECT_DOUBLE_EQ(*s.ci95, 0.31);
  EXPECT_EQ(s.unit, "deg");
  const struct { double rpm, mean, ci; } coi[] = {{1, 12.13, 1.3}, {10, 8.70, 0.25}, {60, 8.77, 0.35}};
  for (const auto& c : coi) {
    const auto& k = d.get("CoI", {{"rpm", c.rpm}});
    EXPECT_EQ(k.setup, "drum");
    EXPECT_DOUBLE_EQ(k.mean, c.mean) << c.rpm << " rpm";
    EXPECT_DOUBLE_EQ(*k.ci95, c.ci) << c.rpm << " rpm";
  }
  EXPECT_EQ(d.find("CoI").size(), 3u);
  EXPECT_NE(d.provenance().find("[8]"), std::string::npos);  // the experiments of ref. [8]
}

TEST(LoadMeasured, Table2ValuesAsPublished) {
  const auto d = load_measured(kDir + "/table2_inclined_surface.toml");
  EXPECT_DOUBLE_EQ(d.get("Psi1", {{"tilt_rate_deg_s", 0.556}}).mean, 29.15);
  EXPECT_DOUBLE_EQ(*d.get("Psi2", {{"tilt_rate_deg_s", 0.556}}).ci95, 3.32);
  EXPECT_DOUBLE_EQ(d.get("Psi3", {{"tilt_rate_deg_s", 1.90}}).mean, 30.54);
  EXPECT_DOUBLE_EQ(*d.get("Psi3", {{"tilt_rate_deg_s", 1.90}}).ci95, 1.50);
  EXPECT_DOUBLE_EQ(d.get("Psi2", {{"tilt_rate_deg_s", 1.90}}).mean, 7.88);
}

TEST(LoadMeasured, ReferenceSimulationsMarkTheGarbledTable11Cells) {
  const auto d = load_measured(kDir + "/reference_paper_simulations.toml");
  const auto& c1 = d.get("CoI", {{"rpm", 1}});
  EXPECT_DOUBLE_EQ(c1.mean, 12.06);
  EXPECT_TRUE(c1.uncertain);
  EXPECT_FALSE(c1.ci95.has_value());  // one drum run per speed
  EXPECT_DOUBLE_EQ(d.get("CoI", {{"rpm", 60}, {"mu_s", 0.429}}).mean, 9.70);
  EXPECT_DOUBLE_EQ(d.get("CoI", {{"rpm", 60}, {"mu_s", 0.643}}).mean, 8.37);
  EXPECT_DOUBLE_EQ(d.get("Psi3", {{"rayleigh_fraction", 0.6}}).mean, 34.31);
  EXPECT_EQ(d.get("sAoR", {{"mu_s", 0.643}}).attributes.at("table"), "11");
}

TEST(LoadMeasured, AmbiguousOrMissingLookupIsAnInputError) {
  const auto d = load_measured(kDir + "/table1_ledge_drum.toml");
  EXPECT_THROW((void)d.get("CoI"), InputError);                 // three speeds
  EXPECT_THROW((void)d.get("CoI", {{"rpm", 30}}), InputError);  // none
}

TEST(LoadPsd, Table4) {
  const auto p = load_psd(kDir + "/table4_psd.csv");
  EXPECT_DOUBLE_EQ(p.base_diameter, 1.862e-3);
  ASSERT_EQ(p.scale.size(), 6u);
  EXPECT_DOUBLE_EQ(p.scale.front(), 0.459);
  EXPECT_DOUBLE_EQ(p.scale.back(), 1.920);
  EXPECT_DOUBLE_EQ(p.mass_fraction[2], 0.52559);
  EXPECT_NEAR(std::accumulate(p.mass_fraction.begin(), p.mass_fraction.end(), 0.0), 1.0, 1e-12);
}

class BadMeasured : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto dir = std::filesystem::temp_directory_path() / "flowlayer_kpi_measured";
    std::filesystem::create_directories(dir);
    const auto p = dir / name;
    std::ofstream(p) << text;
    return p;
  }
};

TEST_F(BadMeasured, ErrorsNameFileLineAndField) {
  const auto expect_error = [](const std::filesystem::path& p, long line, const std::string& field) {
    try {
      (void)load_measured(p);
      ADD_FAILURE() << "no error for " << p;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  expect_error(write("syntax.toml", "[[kpi]]\nname = \"CoI\n"), 2, "");
  expect_error(write("nomean.toml", "[[kpi]]\nsetup = \"drum\"\nname = \"CoI\"\nunit = \"px800\"\n"), 1, "mean");
  expect_error(
      write("negci.toml", "[[kpi]]\nsetup = \"drum\"\nname = \"CoI\"\nunit = \"px800\"\nmean = 1\nci95 = -2\n"), 6,
      "ci95");
  expect_error(write("badtype.toml", "[[kpi]]\nsetup = \"drum\"\nname = \"CoI\"\nunit = \"px800\"\nmean = \"x\"\n"), 5,
               "mean");
  expect_error(write("nokpi.toml", "[source]\npaper = \"x\"\n"), 0, "kpi");
  EXPECT_THROW((void)load_measured("/nonexistent/file.toml"), InputError);
}

}  // namespace
}  // namespace fl::kpi
