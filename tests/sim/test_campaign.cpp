// sim/campaign: designs of experiments (counts, the Plackett–Burman matrix against the paper's
// Table B.2 and its orthogonality, Latin hypercube strata and determinism, errors) and campaign
// files (every shipped file expands to the paper's run counts, factors reach the resolved
// setup by their dotted paths, errors name the file, the factor and the value, run ids and
// setup hashes are stable); the Slurm script's time limits.
#include "analysis/io/error.hpp"
#include "sim/campaign/campaign_file.hpp"
#include "sim/campaign/design.hpp"
#include "sim/campaign/runner.hpp"
#include "sim/campaign/slurm.hpp"
#include "sim/campaign/task.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fl::sim::test {
namespace {

// ---------------------------------------------------------------------------------------------
// Designs

TEST(Design, FullFactorialCountsAndOrder) {
  const auto pts = full_factorial({{"a", linear_levels(0.05, 0.95, 5)}, {"b", linear_levels(0.001, 0.95, 5)}});
  ASSERT_EQ(pts.size(), 25u);
  std::set<std::pair<double, double>> unique;
  for (const auto& p : pts) unique.insert({p.at("a"), p.at("b")});
  EXPECT_EQ(unique.size(), 25u);
  // The first factor slowest, the last fastest.
  EXPECT_EQ(pts[0].at("a"), 0.05);
  EXPECT_EQ(pts[0].at("b"), 0.001);
  EXPECT_EQ(pts[1].at("a"), 0.05);
  EXPECT_EQ(pts[1].at("b"), 0.001 + (0.95 - 0.001) * 1.0 / 4.0);
  EXPECT_EQ(pts[5].at("a"), 0.05 + (0.95 - 0.05) * 1.0 / 4.0);
  EXPECT_EQ(pts[24].at("a"), 0.95);
  EXPECT_EQ(pts[24].at("b"), 0.95);
  EXPECT_EQ(full_factorial({{"a", {1, 2}}, {"b", {1, 2, 3}}, {"c", {7}}}).size(), 6u);
}

TEST(Design, LinearLevels) {
  const std::vector<double> l = linear_levels(0.05, 0.95, 5), want = {0.05, 0.275, 0.5, 0.725, 0.95};
  ASSERT_EQ(l.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_NEAR(l[k], want[k], 1e-15);
  EXPECT_EQ(l.front(), 0.05);
  EXPECT_EQ(l.back(), 0.95);
  EXPECT_EQ(linear_levels(2.0, 2.0, 1), std::vector<double>{2.0});
  EXPECT_EQ(linear_levels(1.0, 3.0, 1), std::vector<double>{1.0});
}

/// Table B.2 of the paper, typed from it (columns: NaBH4-glass e, mu_r, mu_s, NaBH4-NaBH4 e,
/// mu_r, mu_s; runs 1-8).
const std::vector<std::vector<int>> kTableB2 = {
    {1, 1, 1, -1, 1, -1},  {-1, -1, 1, 1, 1, 1},  {1, -1, -1, -1, 1, 1}, {1, 1, -1, 1, -1, 1},
    {1, -1, 1, 1, -1, -1}, {-1, 1, -1, 1, 1, -1}, {-1, 1, 1, -1, -1, 1}, {-1, -1, -1, -1, -1, -1},
};

TEST(Design, PlackettBurmanIsTableB2) {
  const std::vector<std::size_t> cols(kTableB2Columns.begin(), kTableB2Columns.end());
  EXPECT_EQ(plackett_burman_matrix(6, cols), kTableB2);
}

TEST(Design, PlackettBurmanIsCyclicAndOrthogonal) {
  const auto m = plackett_burman8();
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(m[0][j], kPlackettBurman8Generator[j]);
  for (std::size_t r = 1; r < 7; ++r)
    for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(m[r][j], m[r - 1][(j + 6) % 7]) << r << "," << j;
  for (std::size_t j = 0; j < 7; ++j) EXPECT_EQ(m[7][j], -1);
  for (std::size_t a = 0; a < 7; ++a) {
    int sum = 0;
    for (std::size_t r = 0; r < 8; ++r) sum += m[r][a];
    EXPECT_EQ(sum, 0) << "column " << a << " is not balanced";
    for (std::size_t b = a + 1; b < 7; ++b) {
      int dot = 0;
      for (std::size_t r = 0; r < 8; ++r) dot += m[r][a] * m[r][b];
      EXPECT_EQ(dot, 0) << "columns " << a << ", " << b;
    }
  }
  // The published matrix itself: balanced and orthogonal.
  for (std::size_t a = 0; a < 6; ++a)
    for (std::size_t b = a; b < 6; ++b) {
      int dot = 0, sum = 0;
      for (std::size_t r = 0; r < 8; ++r) dot += kTableB2[r][a] * kTableB2[r][b], sum += kTableB2[r][a];
      EXPECT_EQ(dot, a == b ? 8 : 0);
      EXPECT_EQ(sum, 0);
    }
}

TEST(Design, PlackettBurmanPoints) {
  const auto pts = plackett_burman({{"e", 0.25, 0.75}, {"mu_r", 0.001, 0.5}});
  ASSERT_EQ(pts.size(), 8u);
  const auto m = plackett_burman8();
  for (std::size_t r = 0; r < 8; ++r) {
    EXPECT_EQ(pts[r].at("e"), m[r][0] > 0 ? 0.75 : 0.25);
    EXPECT_EQ(pts[r].at("mu_r"), m[r][1] > 0 ? 0.5 : 0.001);
  }
}

TEST(Design, LatinHypercubeStrataAndDeterminism) {
  const std::vector<RangeFactor> fs = {{"x", 0.0, 1.0}, {"y", -2.0, 6.0}, {"z", 0.001, 0.95}};
  const std::size_t n = 17;
  const auto a = latin_hypercube(fs, n, 42);
  ASSERT_EQ(a.size(), n);
  for (const RangeFactor& f : fs) {
    std::vector<int> hits(n, 0);
    for (const auto& p : a) {
      const double x = p.at(f.name);
      ASSERT_GE(x, f.lo);
      ASSERT_LT(x, f.hi);
      ++hits[static_cast<std::size_t>(std::floor((x - f.lo) / (f.hi - f.lo) * static_cast<double>(n)))];
    }
    for (std::size_t s = 0; s < n; ++s) EXPECT_EQ(hits[s], 1) << f.name << " stratum " << s;
  }
  EXPECT_EQ(latin_hypercube(fs, n, 42), a);
  EXPECT_NE(latin_hypercube(fs, n, 43), a);
  EXPECT_EQ(latin_hypercube(fs, 1, 5).size(), 1u);
}

TEST(Design, ExplicitPoints) {
  const auto pts = explicit_points({"a", "b"}, {{1.0, 2.0}, {3.0, 4.0}, {5.0, 6.0}});
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(pts[2].at("a"), 5.0);
  EXPECT_EQ(pts[2].at("b"), 6.0);
}

TEST(Design, ImpossibleDesignsAreInputErrors) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)full_factorial({{"a", {}}}), InputError);
  EXPECT_THROW((void)full_factorial({}), InputError);
  EXPECT_THROW((void)full_factorial({{"a", {1.0, nan}}}), InputError);
  EXPECT_THROW((void)full_factorial({{"a", {1.0}}, {"a", {2.0}}}), InputError);
  EXPECT_THROW((void)linear_levels(0.0, 1.0, 0, "a"), InputError);
  EXPECT_THROW((void)linear_levels(1.0, 0.0, 3, "a"), InputError);
  EXPECT_THROW((void)linear_levels(nan, 1.0, 3, "a"), InputError);
  EXPECT_THROW((void)plackett_burman_matrix(8), InputError);
  EXPECT_NO_THROW((void)plackett_burman_matrix(7));
  EXPECT_THROW((void)plackett_burman_matrix(2, {0, 7}), InputError);
  EXPECT_THROW((void)plackett_burman_matrix(2, {1, 1}), InputError);
  EXPECT_THROW((void)plackett_burman_matrix(2, {1}), InputError);
  EXPECT_THROW((void)plackett_burman({{"a", 1.0, 0.0}}), InputError);
  EXPECT_THROW((void)latin_hypercube({{"a", 0.0, 1.0}}, 0, 1), InputError);
  EXPECT_THROW((void)latin_hypercube({{"a", 0.0, nan}}, 3, 1), InputError);
  EXPECT_THROW((void)explicit_points({"a"}, {{1.0, 2.0}}), InputError);
  EXPECT_THROW((void)explicit_points({"a"}, {{nan}}), InputError);
  try {
    (void)linear_levels(1.0, 0.0, 3, "mu_s");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "mu_s");
    EXPECT_NE(e.value().find('1'), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
// Campaign files

std::filesystem::path shipped(const std::string& name) { return campaigns_directory() / name; }

double pp_value(const sim::Setup& s, double dem::Interaction::*member) {
  return std::visit([&](const auto& p) { return p.particle_particle.*member; }, s.params);
}

TEST(Campaign, ShippedFilesExpandToThePapersCounts) {
  const auto ledge = expand(read_campaign_file(shipped("ledge_calibration.toml")));
  const auto drum = expand(read_campaign_file(shipped("drum_calibration.toml")));
  const auto pb = expand(read_campaign_file(shipped("plackett_burman_drum.toml")));
  const auto smoke = expand(read_campaign_file(shipped("smoke.toml")));
  EXPECT_EQ(ledge.size(), 75u);
  EXPECT_EQ(drum.size(), 75u);
  EXPECT_EQ(pb.size(), 16u);
  EXPECT_EQ(smoke.size(), 4u);
  // Every run id unique within its campaign; ids and hashes as read.
  for (const auto* runs : {&ledge, &drum, &pb, &smoke}) {
    std::set<std::string> ids;
    for (const RunSpec& r : *runs) {
      EXPECT_TRUE(ids.insert(r.id).second) << r.id;
      EXPECT_EQ(r.setup_hash, fnv1a64(r.setup_toml));
      EXPECT_EQ(to_toml(read_setup(r.setup_toml, "resolved")), r.setup_toml);
    }
  }
  // The ledge: 25 points x seeds 1, 2, 3; the paper protocol; sAoR.
  std::set<std::uint64_t> seeds;
  for (const RunSpec& r : ledge) {
    seeds.insert(r.seed);
    EXPECT_EQ(r.kind, SetupKind::Ledge);
    EXPECT_EQ(r.kpis, std::vector<std::string>{"saor"});
  }
  EXPECT_EQ(seeds, (std::set<std::uint64_t>{1, 2, 3}));
  // The drum: 25 points at each of 1, 10, 60 rpm.
  std::map<double, int> per_rpm;
  for (const RunSpec& r : drum) ++per_rpm[r.setup.get<dem::DrumParams>().rpm];
  EXPECT_EQ(per_rpm, (std::map<double, int>{{1.0, 25}, {10.0, 25}, {60.0, 25}}));
  // The smoke campaign's tiny drum.
  for (const RunSpec& r : smoke) {
    const auto& p = r.setup.get<dem::DrumParams>();
    EXPECT_EQ(p.fill_mass, 0.002);
    EXPECT_EQ(p.rotation_time, 0.5);
    EXPECT_EQ(p.particle.shear_modulus, 3.3e6);  // the quick protocol
  }
}

TEST(Campaign, PlackettBurmanFileIsTablesB1AndB2) {
  const auto runs = expand(read_campaign_file(shipped("plackett_burman_drum.toml")));
  ASSERT_EQ(runs.size(), 16u);
  const std::array<double, 6> lo = {0.25, 0.001, 0.25, 0.25, 0.001, 0.25}, hi = {0.75, 0.5, 0.75, 0.75, 0.5, 0.75};
  for (const RunSpec& r : runs) {
    const auto& p = r.setup.get<dem::DrumParams>();
    const std::array<double, 6> got = {p.particle_plates.restitution, p.particle_plates.mu_r,
                                       p.particle_plates.mu_s,        p.particle_particle.restitution,
                                       p.particle_particle.mu_r,      p.particle_particle.mu_s};
    for (std::size_t k = 0; k < 6; ++k)
      EXPECT_EQ(got[k], kTableB2[r.point_index][k] > 0 ? hi[k] : lo[k]) << r.id << " column " << k;
    EXPECT_EQ(p.rpm, r.case_name == "rpm1" ? 1.0 : 60.0);
  }
}

TEST(Campaign, FactorsReachTheSetupByTheirPaths) {
  const Campaign c = read_campaign_file(shipped("ledge_calibration.toml"));
  const auto runs = expand(c);
  for (const RunSpec& r : runs) {
    EXPECT_EQ(pp_value(r.setup, &dem::Interaction::mu_s), r.factors.at("mu_s")) << r.id;
    EXPECT_EQ(pp_value(r.setup, &dem::Interaction::mu_r), r.factors.at("mu_r")) << r.id;
    // ...and through the resolved TOML text.
    const sim::Setup back = read_setup(r.setup_toml, r.id);
    EXPECT_EQ(pp_value(back, &dem::Interaction::mu_s), r.factors.at("mu_s"));
  }
  // Everything else as the protocol resolves it.
  sim::Setup expected = resolve_setup(SetupKind::Ledge, "paper");
  auto& e = expected.get<dem::LedgeParams>();
  e.particle_particle.mu_s = runs[7].factors.at("mu_s");
  e.particle_particle.mu_r = runs[7].factors.at("mu_r");
  e.seed = runs[7].seed;
  EXPECT_EQ(to_toml(expected), runs[7].setup_toml);
}

const char* kSmall = R"(
[campaign]
name = "t"
seeds = [3, 9]

[design]
kind = "FACTORIAL_KIND"

[[design.factor]]
name = "tilt"
path = "tilt_rate"
levels = [0.5, 1.5]

[[design.factor]]
name = "pp_mu_s"
path = "interactions.particle_particle.mu_s"
levels = [0.2, 0.4, 0.6]

[[case]]
name = "inc"
setup = "incline"
protocol = "quick"
kpis = ["psi1", "psi3"]
[case.overrides]
protocol.threads = 2
contact.rolling_model = "A"
)";

std::string small(const std::string& kind = "full_factorial") {
  std::string s = kSmall;
  s.replace(s.find("FACTORIAL_KIND"), 14, kind);
  return s;
}

TEST(Campaign, AliasesOverridesAndSeeds) {
  const auto runs = expand(read_campaign(small(), "small.toml"));
  ASSERT_EQ(runs.size(), 12u);
  for (const RunSpec& r : runs) {
    const auto& p = r.setup.get<dem::InclineParams>();
    EXPECT_EQ(p.tilt_rate_deg, r.factors.at("tilt"));
    EXPECT_EQ(p.particle_particle.mu_s, r.factors.at("pp_mu_s"));
    EXPECT_EQ(p.threads, 2);
    EXPECT_EQ(p.law.rolling, dem::RollingModel::A);
    EXPECT_EQ(r.seed, r.repetition == 0 ? 3u : 9u);
    EXPECT_EQ(p.seed, r.seed);
    EXPECT_EQ(r.run_index, r.point_index * 2 + r.repetition);
  }
  EXPECT_EQ(runs[0].id.rfind("inc-000-", 0), 0u);
  EXPECT_EQ(runs[11].id.rfind("inc-011-", 0), 0u);
}

TEST(Campaign, StableIdsAndHashes) {
  const auto a = expand(read_campaign(small(), "small.toml"));
  const auto b = expand(read_campaign(small(), "other-name.toml"));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].id, b[k].id);
    EXPECT_EQ(a[k].setup_hash, b[k].setup_hash);
  }
  // A changed factor value: another id for the runs at that value, the others unchanged.
  std::string changed = small();
  changed.replace(changed.find("[0.2, 0.4, 0.6]"), 15, "[0.2, 0.45, 0.6]");
  const auto c = expand(read_campaign(changed, "small.toml"));
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].factors.at("pp_mu_s") == 0.4) {
      EXPECT_NE(a[k].id, c[k].id);
      EXPECT_NE(a[k].setup_hash, c[k].setup_hash);
    } else {
      EXPECT_EQ(a[k].id, c[k].id);
      EXPECT_EQ(a[k].setup_hash, c[k].setup_hash);
    }
  }
  // The same factor values under another seed: another id and hash.
  EXPECT_NE(a[0].id.substr(8), a[1].id.substr(8));
  EXPECT_NE(a[0].setup_hash, a[1].setup_hash);
  // FNV-1a 64 reference values (the algorithm's published test vectors).
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

/// The InputError of `text`, read and expanded.
InputError error_of(const std::string& text) {
  try {
    (void)expand(read_campaign(text, "bad.toml"));
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", 0, "", "");
}

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Campaign, ErrorsNameTheFileTheFactorAndTheValue) {
  // An impossible value reaches read_setup and is blamed on the factor.
  InputError e = error_of(with(small(), "[0.2, 0.4, 0.6]", "[0.2, -0.4]"));
  EXPECT_EQ(e.file(), "bad.toml");
  EXPECT_EQ(e.field(), "pp_mu_s");
  EXPECT_EQ(e.value(), "-0.4");
  EXPECT_GT(e.line(), 0);
  // An unknown setup key.
  e = error_of(with(small(), "interactions.particle_particle.mu_s", "interactions.particle_particle.mu_z"));
  EXPECT_EQ(e.file(), "bad.toml");
  EXPECT_EQ(e.field(), "pp_mu_s");
  EXPECT_NE(std::string(e.what()).find("not a known setting"), std::string::npos) << e.what();
  // A key of another setup (the drum's rpm on the incline).
  e = error_of(with(small(), "path = \"tilt_rate\"", "path = \"rpm\""));
  EXPECT_EQ(e.field(), "tilt");
  EXPECT_EQ(e.value(), "0.5");
  // A bad override.
  e = error_of(with(small(), "contact.rolling_model = \"A\"", "contact.rolling_model = \"B\""));
  EXPECT_EQ(e.field(), "case.overrides.contact.rolling_model");
  EXPECT_EQ(e.value(), "\"B\"");
  // Impossible designs, named by their factor.
  e = error_of(with(small(), "[0.2, 0.4, 0.6]", "[]"));
  EXPECT_EQ(e.field(), "pp_mu_s");
  e = error_of(with(small(), "levels = [0.2, 0.4, 0.6]", "lo = 0.6\nhi = 0.2\ncount = 3"));
  EXPECT_EQ(e.field(), "pp_mu_s");
  EXPECT_EQ(e.file(), "bad.toml");
  e = error_of(with(small(), "levels = [0.2, 0.4, 0.6]", "lo = 0.1\nhi = nan\ncount = 3"));
  EXPECT_EQ(e.field(), "design.factor.hi");
  e = error_of(small("plackett_burman"));  // a 3-level factor in a two-level design
  EXPECT_EQ(e.field(), "pp_mu_s");
  // More factors than a Plackett–Burman design of 8 runs has columns.
  std::string eight = with(small("plackett_burman"), "levels = [0.2, 0.4, 0.6]", "levels = [0.2, 0.4]");
  for (int k = 0; k < 6; ++k)
    eight = with(eight, "[[case]]",
                 "[[design.factor]]\nname = \"x" + std::to_string(k) +
                     "\"\npath = \"materials.particle.poisson\"\n"
                     "levels = [0.2, 0.3]\n\n[[case]]");
  e = error_of(eight);
  EXPECT_EQ(e.file(), "bad.toml");
  // Unknown keys, kinds, protocols, KPIs.
  e = error_of(with(small(), "seeds = [3, 9]", "seeds = [3, 9]\nrepetition = 2"));
  EXPECT_EQ(e.field(), "campaign.repetition");
  e = error_of(small("full_fractional"));
  EXPECT_EQ(e.field(), "design.kind");
  e = error_of(with(small(), "protocol = \"quick\"", "protocol = \"fast\""));
  EXPECT_NE(std::string(e.what()).find("fast"), std::string::npos);
  e = error_of(with(small(), "[\"psi1\", \"psi3\"]", "[\"coi\"]"));
  EXPECT_EQ(e.field(), "case.kpis");
  EXPECT_NE(e.value().find("coi"), std::string::npos);
  // A factor and an override on the same key; the seed as a factor with two seeds.
  e = error_of(with(small(), "protocol.threads = 2", "protocol.tilt_rate_deg = 2.0"));
  EXPECT_EQ(e.field(), "case.overrides.protocol.tilt_rate_deg");
  e = error_of(with(small(), "path = \"tilt_rate\"", "path = \"seed\""));
  EXPECT_EQ(e.field(), "campaign.seeds");
}

TEST(Campaign, SeedAsAFactor) {
  std::string text = with(small(), "seeds = [3, 9]", "repetitions = 1");
  text = with(text, "path = \"tilt_rate\"\nlevels = [0.5, 1.5]", "path = \"seed\"\nlevels = [11, 12]");
  const auto runs = expand(read_campaign(text, "seed.toml"));
  ASSERT_EQ(runs.size(), 6u);
  for (const RunSpec& r : runs) EXPECT_EQ(static_cast<double>(r.seed), r.factors.at("tilt"));
  // A seed that is not an integer is the setup's error, blamed on the factor.
  const InputError e = error_of(with(text, "[11, 12]", "[11.5, 12]"));
  EXPECT_EQ(e.field(), "tilt");
  EXPECT_EQ(e.value(), "11.5");
}

TEST(Campaign, LatinHypercubeAndExplicitFiles) {
  const std::string lhs = R"(
[campaign]
name = "lhs"
[design]
kind = "latin_hypercube"
samples = 6
seed = 7
[[design.factor]]
path = "interactions.particle_particle.mu_r"
lo = 0.001
hi = 0.95
[[case]]
name = "d"
setup = "drum"
)";
  const auto a = expand(read_campaign(lhs, "lhs.toml"));
  ASSERT_EQ(a.size(), 6u);
  for (const RunSpec& r : a)
    EXPECT_EQ(r.setup.get<dem::DrumParams>().particle_particle.mu_r,
              r.factors.at("interactions.particle_particle.mu_r"));
  EXPECT_EQ(a[3].id, expand(read_campaign(lhs, "lhs.toml"))[3].id);
  const std::string expl = R"(
[campaign]
name = "ex"
[design]
kind = "explicit"
points = [[0.643, 0.284], [0.5, 0.1]]
[[design.factor]]
name = "s"
path = "interactions.particle_particle.mu_s"
[[design.factor]]
name = "r"
path = "interactions.particle_particle.mu_r"
[[case]]
name = "l"
setup = "ledge"
protocol = "reduced"
)";
  const auto b = expand(read_campaign(expl, "ex.toml"));
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0].setup.get<dem::LedgeParams>().particle_particle.mu_s, 0.643);
  EXPECT_EQ(b[1].setup.get<dem::LedgeParams>().particle_particle.mu_r, 0.1);
  EXPECT_THROW((void)read_campaign(with(expl, "[0.5, 0.1]]", "[0.5]]"), "ex.toml"), InputError);
}

// ---------------------------------------------------------------------------------------------
// Slurm

TEST(Slurm, TimeLimitsInEverySlurmFormatAndTooShortOnesRefused) {
  using campaign::slurm_time_seconds;
  EXPECT_EQ(slurm_time_seconds("30"), 1800);
  EXPECT_EQ(slurm_time_seconds("30:15"), 1815);
  EXPECT_EQ(slurm_time_seconds("24:00:00"), 86400);
  EXPECT_EQ(slurm_time_seconds("2-12"), 216000);
  EXPECT_EQ(slurm_time_seconds("1-00:05"), 86700);
  EXPECT_EQ(slurm_time_seconds("1-00:00:07"), 86407);
  EXPECT_EQ(slurm_time_seconds("UNLIMITED"), -1);
  EXPECT_EQ(slurm_time_seconds("INFINITE"), -1);
  for (const char* bad : {"", "1h", "1:2:3:4", "-5", "1-", "1-2:3:4:5", ":30", "30:", "1.5", " 30"})
    EXPECT_THROW((void)slurm_time_seconds(bad), InputError) << bad;

  campaign::SlurmOptions o;
  EXPECT_NO_THROW(campaign::check_slurm_options(o));  // 24:00:00
  o.time_limit = "5";
  EXPECT_NO_THROW(campaign::check_slurm_options(o));
  for (const char* too_short : {"4", "2:00", "00:04:59", "0-00:04"}) {
    o.time_limit = too_short;
    EXPECT_THROW(campaign::check_slurm_options(o), InputError) << too_short;
    EXPECT_THROW((void)campaign::slurm_script("d", 1, "flowlayer", o), InputError) << too_short;
  }
  o.time_limit = "10";
  o.max_parallel = -1;
  EXPECT_THROW(campaign::check_slurm_options(o), InputError);
}

TEST(Campaign, APreparedRunWhoseSetupLacksANewerKeyIsTheSameRunAnotherSetupIsRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(testing::TempDir()) / "campaign-prepared-before";
  fs::remove_all(dir);
  campaign::Task t;
  t.id = "drum-000-00000000";
  t.case_name = "drum";
  t.setup_toml = to_toml(Setup::defaults(SetupKind::Drum));
  t.kpis = {"coi"};
  campaign::prepare(dir, {t});
  // The run as an older build prepared it: its setup text without the keys added since.
  const fs::path setup = dir / "runs" / t.id / "setup.toml";
  std::ifstream in(setup);
  std::string line, older;
  while (std::getline(in, line))
    if (line.find("cohesion_energy_density") == std::string::npos && line.find("end_plates") == std::string::npos)
      older += line + "\n";
  in.close();
  std::ofstream(setup, std::ios::trunc) << older;
  const fs::path task = dir / "runs" / t.id / "task.json";
  nlohmann::json j = nlohmann::json::parse(std::ifstream(task));
  j["setup_hash"] = campaign::text_hash(older);
  std::ofstream(task, std::ios::trunc) << j.dump(2) << "\n";
  campaign::Task renamed = t;
  EXPECT_NO_THROW(campaign::prepare(dir, {renamed}));
  campaign::Task other = t;
  other.setup_toml =
      to_toml(read_setup("interactions.particle_drum.mu_s = 0.25\n", "test", Setup::defaults(SetupKind::Drum)));
  EXPECT_THROW(campaign::prepare(dir, {other}), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fl::sim::test
