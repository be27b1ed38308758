// Tests that hide an effect in DEM data: "measured" frames are made with our own DEM from the
// base model with one cause changed — the cause and its magnitude drawn from a seeded generator
// whose draw the assertions never see — and `flowlayer diagnose` must name that cause as the top
// one and its extended model must remove most of the fit set's chi². The fast case runs in ctest;
// the full set (every cause type, several seeds) is DISABLED_ here and runs with
// -DFLOWLAYER_LONG_TESTS=ON under the ctest label `long` (its results: doc/diagnose.md).
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

/// A cause the test can hide, with the range its magnitude is drawn from: far enough from the
/// base model (tests/diagnose/data/tiny_drum.toml) to stand out of the run-to-run noise.
struct Hidden {
  const char* cause;
  const char* key;
  double lo, hi;
};
const std::vector<Hidden> kHidden = {
    {"wall-friction", "interactions.particle_drum.mu_s", 0.05, 0.15},                  // base 0.5: the bed slips
    {"end-plate-friction", "interactions.particle_plates.mu_s", 0.7, 1.0},             // base 0.1
    {"particle-rolling", "interactions.particle_particle.mu_r", 0.6, 0.95},            // base 0.1
    {"cohesion", "interactions.particle_particle.cohesion_energy_density", 3e4, 6e4},  // base none [J/m3]
};
constexpr const char* kCandidates = "wall-friction,end-plate-friction,particle-rolling,cohesion";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The flowlayer executable: $FLOWLAYER_EXE (a copy, for a long set run beside rebuilds), else the build's.
std::string exe() {
  const char* e = std::getenv("FLOWLAYER_EXE");  // NOLINT(concurrency-mt-unsafe)
  return e != nullptr ? e : FLOWLAYER_EXE;
}

int sh(const std::string& cmd) { return std::system(cmd.c_str()); }  // NOLINT(cert-env33-c)

struct Outcome {
  fs::path dir;  ///< the draw's files, kept when the test fails
  std::string hidden, named;
  double fit_gain = 0.0, held_out_gain = 0.0, score = 0.0;
};

/// Draw a cause and a magnitude from `seed`, make three measured runs with it, diagnose them.
/// `cause`: the index into kHidden, else drawn from `seed` too.
Outcome hide_and_find(std::uint64_t seed, std::optional<std::size_t> cause = std::nullopt) {
  std::mt19937_64 rng(seed);
  const std::size_t drawn = std::uniform_int_distribution<std::size_t>(0, kHidden.size() - 1)(rng);
  const Hidden& h = kHidden[cause.value_or(drawn)];
  const double value = std::uniform_real_distribution<double>(h.lo, h.hi)(rng);
  const fs::path dir =
      fs::path(testing::TempDir()) / ("hidden-" + std::to_string(seed) + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string base = FLOWLAYER_TEST_DATA "/tiny_drum.toml";
  // The truth: the base model with the hidden key changed.
  toml::table truth = toml::parse_file(base);
  const std::string key = h.key;
  const std::size_t dot = key.rfind('.');
  truth.at_path(key.substr(0, dot)).as_table()->insert_or_assign(key.substr(dot + 1), value);
  std::ofstream(dir / "truth.toml") << truth << "\n";
  std::string frames;
  for (int k = 0; k < 3; ++k) {
    const fs::path out = dir / ("measured" + std::to_string(k) + ".h5");
    const std::string cmd = exe() + " simulate drum --setup-file " + (dir / "truth.toml").string() + " --seed " +
                            std::to_string(101 + k) + " --out " + out.string() + " > " + (dir / "sim.log").string() +
                            " 2>&1";
    EXPECT_EQ(sh(cmd), 0) << slurp(dir / "sim.log");
    frames += " " + out.string();
  }
  const fs::path report = dir / "report";
  const std::string cmd = exe() + " diagnose --setup-file " + base + " --frames" + frames + " --causes " + kCandidates +
                          " --fit-iterations 2 --workers 2 --out " + report.string() + " > " +
                          (dir / "diagnose.log").string() + " 2>&1";
  EXPECT_EQ(sh(cmd), 0) << slurp(dir / "diagnose.log");
  const auto j = nlohmann::json::parse(slurp(report / "report.json"));
  Outcome o{dir, h.cause, j.at("causes").at(0).at("name").get<std::string>()};
  o.fit_gain = j.at("gain").at("fit").at("gain").get<double>();
  o.held_out_gain = j.at("gain").at("held_out").at("gain").get<double>();
  o.score = j.at("causes").at(0).at("score").get<double>();
  // The record of the draw, printed once the diagnosis is made (doc/diagnose.md quotes these).
  std::cout << "hidden-effect seed " << seed << ": hidden " << h.cause << ", named " << o.named << " (score " << o.score
            << "), gain fit " << o.fit_gain << ", held out " << o.held_out_gain << "\n";
  return o;
}

void expect_found(std::uint64_t seed, std::optional<std::size_t> cause = std::nullopt) {
  const Outcome o = hide_and_find(seed, cause);
  EXPECT_EQ(o.named, o.hidden) << "seed " << seed;
  EXPECT_GT(o.fit_gain, 0.5) << "seed " << seed << ": the extended model removes less than half the fit set's chi2";
  if (!testing::Test::HasFailure()) fs::remove_all(o.dir);
}

TEST(HiddenEffect, OneDrawIsNamedAndTheExtensionGains) { expect_found(1); }

TEST(HiddenEffect, DISABLED_EveryCauseOverSeveralSeeds) {
  // Every cause type three times, in an order drawn from a seeded shuffle, each with its
  // magnitude drawn from the draw's seed.
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < kHidden.size(); ++k) order.insert(order.end(), 3, k);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(2026));
  for (std::size_t i = 0; i < order.size(); ++i) expect_found(2 + i, order[i]);
}

}  // namespace
