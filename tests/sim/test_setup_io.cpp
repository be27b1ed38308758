// sim/setup_io: every member of every setup round-trips through its TOML, every contact-law
// field is settable from a file, the shipped files and the TOML older runs stored read back as
// before, and bad files are reported with file, line and key.
#include "analysis/io/error.hpp"
#include "members.hpp"
#include "sim/setup_io.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>

namespace fl::sim::test {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every member perturbed (members.hpp), then the constraints between members restored.
template <class P>
P perturbed() {
  P p;
  int k = 0;
  perturb(p, k);
  if constexpr (std::is_same_v<P, dem::InclineParams>) {
    p.segment1_width = p.bin_width;  // validate(): the bin is as wide as segment 1
    p.periodic_width = 0.0123;       // > 0 must exceed two diameters
  }
  return p;
}

template <class P>
void expect_round_trip() {
  const P p = perturbed<P>();
  ASSERT_NO_THROW(sim::Setup{p}.validate());
  const std::string text = to_toml(p);
  const sim::Setup q = read_setup(text, "round-trip.toml", sim::Setup{P{}});
  // Fails for a member that to_toml does not write or read_setup does not read (it keeps its
  // default), naming the member by its index path (members.hpp says how a new member fails).
  expect_same(p, q.get<P>());
  EXPECT_EQ(to_toml(q), text);
  // Nothing is left at its default: the perturbation reached every member.
  const std::string defaults = to_toml(P{});
  std::istringstream a(text), b(defaults);
  std::string la, lb;
  int lines = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    ++lines;
    if (la == lb && la.find(" = ") != std::string::npos && la.rfind("kind", 0) != 0 && la.rfind("axes", 0) != 0)
      ADD_FAILURE() << "left at its default: " << la;
  }
  EXPECT_GT(lines, 20);
}

TEST(SetupRoundTrip, EveryMemberOfTheDrum) { expect_round_trip<dem::DrumParams>(); }
TEST(SetupRoundTrip, EveryMemberOfTheLedge) { expect_round_trip<dem::LedgeParams>(); }
TEST(SetupRoundTrip, EveryMemberOfTheIncline) { expect_round_trip<dem::InclineParams>(); }

TEST(SetupRoundTrip, ReadingWithoutABaseTakesTheKindFromTheFile) {
  const dem::LedgeParams p = perturbed<dem::LedgeParams>();
  const sim::Setup s = read_setup(to_toml(p), "ledge.toml");
  ASSERT_EQ(s.kind(), SetupKind::Ledge);
  expect_same(p, s.get<dem::LedgeParams>());
  EXPECT_THROW((void)read_setup("[geometry]\nlength = 0.2\n", "nokind.toml"), InputError);
}

TEST(SetupRoundTrip, FloatsAreWrittenShortest) {
  const std::string t = to_toml(dem::DrumParams{});
  EXPECT_NE(t.find("eta_r = 0.3\n"), std::string::npos) << t;
  EXPECT_NE(t.find("diameter = 0.084\n"), std::string::npos) << t;
  EXPECT_NE(t.find("shear_modulus = 33000000.0\n"), std::string::npos) << t;
  EXPECT_NE(t.find("scale = [0.459, 0.644, 0.913, 1.289, 1.598, 1.92]\n"), std::string::npos) << t;
  EXPECT_EQ(t.find("0.2999"), std::string::npos) << t;
}

// toml_float against toml++'s own parser: the short forms by hand, then doubles drawn over every
// bit pattern (all exponents, subnormals, both signs) read back bit for bit.
TEST(TomlFloat, IsTheShortestTextAndEveryDoubleReadsBackExactly) {
  EXPECT_EQ(sim::toml_float(0.3), "0.3");
  EXPECT_EQ(sim::toml_float(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(sim::toml_float(1.0), "1.0");
  EXPECT_EQ(sim::toml_float(-0.0), "-0.0");
  EXPECT_EQ(sim::toml_float(33e6), "33000000.0");
  EXPECT_EQ(sim::toml_float(1e22), "1e+22");
  EXPECT_EQ(sim::toml_float(5e-324), "5e-324");
  std::mt19937_64 rng(20261222);
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    const std::uint64_t bits = rng();
    double x = 0.0;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string text = sim::toml_float(x);
    const toml::table t = toml::parse("x = " + text);
    const std::optional<double> back = t["x"].value<double>();
    ASSERT_TRUE(back.has_value() && t["x"].is_floating_point()) << text;
    ASSERT_EQ(std::memcmp(&x, &*back, sizeof x), 0) << text;
    ++checked;
  }
  EXPECT_GT(checked, 19000);
}

TEST(SetupRoundTrip, NamesWithQuotesAndBackslashes) {
  dem::DrumParams p;
  p.particle.name = "Na\"BH4\\ \t";
  EXPECT_EQ(drum_from_toml(to_toml(p), "names.toml").particle.name, p.particle.name);
}

// ---------------------------------------------------------------------------------------------
// The contact law

TEST(SetupContactLaw, EveryFieldIsSettableFromAFileAndStored) {
  const std::string text =
      "[contact]\n"
      "attractive_normal = false\n"
      "tangential_damping = false\n"
      "history_keep_magnitude = false\n"
      "rolling_model = \"A\"\n"
      "rolling_stiffness = \"secant\"\n"
      "lambda_r = 2.5\n"
      "eta_r = 0.25\n"
      "restitution_mapping = \"thornton2013\"\n";
  for (const SetupKind kind : {SetupKind::Drum, SetupKind::Ledge, SetupKind::Incline}) {
    const sim::Setup s = read_setup(text, "law.toml", sim::Setup::defaults(kind));
    dem::ContactLaw expected;
    expected.attractive_normal = false;
    expected.tangential_damping = false;
    expected.history_keep_magnitude = false;
    expected.rolling = dem::RollingModel::A;
    expected.rolling_stiffness = dem::RollingStiffness::Secant;
    expected.lambda_r = 2.5;
    expected.eta_r = 0.25;
    expected.restitution_mapping = dem::RestitutionMapping::Thornton2013;
    std::visit([&](const auto& p) { expect_same(p.law, expected); }, s.params);
    // Stored: the written TOML reads back to the same law.
    const sim::Setup r = read_setup(to_toml(s), "stored.toml", sim::Setup::defaults(kind));
    std::visit([&](const auto& p) { expect_same(p.law, expected); }, r.params);
  }
  const std::pair<const char*, dem::RollingModel> models[] = {{"none", dem::RollingModel::None},
                                                              {"C", dem::RollingModel::C},
                                                              {"A", dem::RollingModel::A},
                                                              {"epsd2", dem::RollingModel::Epsd2},
                                                              {"epsd3", dem::RollingModel::Epsd3}};
  for (const auto& [name, model] : models) {
    const auto p = drum_from_toml(std::string("[contact]\nrolling_model = \"") + name + "\"\n", "m.toml");
    EXPECT_EQ(p.law.rolling, model) << name;
    // Stored and read back.
    const sim::Setup r = read_setup(to_toml(sim::Setup{p}), "stored.toml", sim::Setup::defaults(SetupKind::Drum));
    std::visit([&](const auto& q) { EXPECT_EQ(q.law.rolling, model) << name; }, r.params);
  }
  EXPECT_EQ(drum_from_toml("[contact]\nrolling_stiffness = \"epsd2\"\n", "m.toml").law.rolling_stiffness,
            dem::RollingStiffness::Epsd2);
  EXPECT_EQ(drum_from_toml("[contact]\nrolling_stiffness = \"paper\"\n", "m.toml").law.rolling_stiffness,
            dem::RollingStiffness::Paper);
  EXPECT_EQ(drum_from_toml("[contact]\nrestitution_mapping = \"log_formula\"\n", "m.toml", perturbed<dem::DrumParams>())
                .law.restitution_mapping,
            dem::RestitutionMapping::LogFormula);
}

// bench/drum_side.cpp's liggghts_parity_law() and drum_params(), copied: the configuration
// LIGGGHTS 3.8 runs with (`pair_style gran model hertz tangential history rolling_friction
// epsd2`; limitForce off, tangential_damping on).
dem::ContactLaw liggghts_parity_law() {
  dem::ContactLaw law;
  law.attractive_normal = true;
  law.tangential_damping = true;
  law.history_keep_magnitude = false;
  law.rolling = dem::RollingModel::C;
  law.rolling_stiffness = dem::RollingStiffness::Epsd2;
  return law;
}

TEST(SetupContactLaw, TheLiggghtsParityDrumOfTheBenchmarkIsASetupFile) {
  dem::DrumParams bench;
  bench.particle.shear_modulus = 3.3e6;
  bench.rpm = 30.0;
  bench.fill_time = 0.0;
  bench.settle_time = 0.0;
  bench.rotation_time = 0.0;
  bench.law = liggghts_parity_law();
  bench.threads = 2;
  const std::string text =
      "[setup]\nkind = \"drum\"\ndescription = \"the LIGGGHTS-parity drum of bench/drum_side.cpp\"\n"
      "[materials.particle]\nshear_modulus = 3.3e6\n"
      "[contact]\n"
      "attractive_normal = true        # limitForce off\n"
      "tangential_damping = true       # tangential_damping on\n"
      "history_keep_magnitude = false  # LIGGGHTS projects the shear history\n"
      "rolling_model = \"C\"\n"
      "rolling_stiffness = \"epsd2\"     # k_r = k_t R*^2, no damping\n"
      "[protocol]\nrpm = 30\nfill_time = 0.0\nsettle_time = 0.0\nrotation_time = 0.0\nthreads = 2\n";
  expect_same(drum_from_toml(text, "parity.toml"), bench);
  expect_same(drum_from_toml(to_toml(bench), "parity-stored.toml"), bench);
}

TEST(SetupNeighbours, TheDrumSkinIsSettableAndStored) {
  const auto p = drum_from_toml("[neighbours]\nskin_fraction = 0.3\nouter_skin_factor = 1.0\n", "skin.toml");
  EXPECT_EQ(p.skin_fraction, 0.3);
  EXPECT_EQ(p.outer_skin_factor, 1.0);
  const auto q = drum_from_toml(to_toml(p), "skin-stored.toml");
  EXPECT_EQ(q.skin_fraction, 0.3);
  EXPECT_EQ(q.outer_skin_factor, 1.0);
}

TEST(SetupCohesion, EveryInteractionTableOfEverySetupHoldsTheKey) {
  for (const SetupKind kind : {SetupKind::Drum, SetupKind::Ledge, SetupKind::Incline}) {
    const std::string text = to_toml(sim::Setup::defaults(kind));
    std::istringstream in(text);
    std::string line;
    int tables = 0, keys = 0;
    while (std::getline(in, line)) {
      if (line.rfind("[interactions.", 0) == 0) ++tables;
      if (line == "cohesion_energy_density = 0.0") ++keys;
    }
    EXPECT_EQ(tables, kind == SetupKind::Drum ? 3 : 4) << to_string(kind);
    EXPECT_EQ(keys, tables) << to_string(kind);
  }
  const auto p = drum_from_toml("[interactions.particle_plates]\ncohesion_energy_density = 2500.0\n", "k.toml");
  EXPECT_EQ(p.particle_plates.cohesion_energy_density, 2500.0);
  EXPECT_EQ(p.particle_particle.cohesion_energy_density, 0.0);
}

TEST(SetupDrumPlates, EndPlatesAreTurningByDefaultAndStaticOnRequest) {
  EXPECT_EQ(dem::DrumParams{}.end_plates, dem::EndPlates::Turning);
  EXPECT_NE(to_toml(dem::DrumParams{}).find("\n[geometry]\ndiameter = 0.084\nwidth = 0.02\nend_plates = \"turning\"\n"),
            std::string::npos);
  const auto p = drum_from_toml("[geometry]\nend_plates = \"static\"\n", "plates.toml");
  EXPECT_EQ(p.end_plates, dem::EndPlates::Static);
  EXPECT_EQ(drum_from_toml(to_toml(p), "plates-stored.toml").end_plates, dem::EndPlates::Static);
}

// ---------------------------------------------------------------------------------------------
// Errors: file, line and key

void expect_error(const std::string& text, long line, const std::string& key, const std::string& what = "",
                  SetupKind kind = SetupKind::Drum) {
  try {
    (void)read_setup(text, "bad.toml", sim::Setup::defaults(kind));
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.toml") << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.toml:" + std::to_string(line)), std::string::npos) << e.what();
    if (!what.empty()) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

TEST(SetupErrors, UnknownKeys) {
  expect_error("[protocol]\nrpm = 10\nrmp = 60\n", 3, "protocol.rmp", "not a known setting");
  expect_error("[geometry]\nlength = 0.2\n", 2, "geometry.length", "not a known setting");  // a ledge key
  expect_error("\n[geometri]\ndiameter = 0.1\n", 2, "geometri", "not a known setting");
  expect_error("[materials.sand]\ndensity = 1.0\n", 1, "materials.sand", "not a known setting");
  expect_error("[materials.particle]\ndensity = 1.0\ncolour = \"red\"\n", 3, "materials.particle.colour");
  expect_error("[contact]\nrolling_friction = 0.1\n", 2, "contact.rolling_friction");
  expect_error("[psd]\nbase_diameter = 1e-3\nscales = [1.0]\n", 3, "psd.scales");
  expect_error("[setup]\nkind = \"drum\"\nkinds = \"drum\"\n", 3, "setup.kinds");
  expect_error("[neighbours]\nskin = 0.3\n", 2, "neighbours.skin", "", SetupKind::Drum);
  expect_error("[neighbours]\nskin_fraction = 0.3\n", 1, "neighbours", "not a known setting", SetupKind::Ledge);
}

TEST(SetupErrors, WrongTypes) {
  expect_error("[geometry]\ndiameter = \"big\"\n", 2, "geometry.diameter", "must be a number");
  expect_error("[geometry]\ndiameter = true\n", 2, "geometry.diameter", "must be a number");
  expect_error("[contact]\nattractive_normal = 1\n", 2, "contact.attractive_normal", "true or false");
  expect_error("[contact]\nrolling_model = 3\n", 2, "contact.rolling_model", "must be a string");
  expect_error("[protocol]\nseed = 1.5\n", 2, "protocol.seed", "non-negative integer");
  expect_error("[protocol]\nseed = -1\n", 2, "protocol.seed", "non-negative integer");
  expect_error("[protocol]\nthreads = \"all\"\n", 2, "protocol.threads", "non-negative integer");
  expect_error("[materials.particle]\nname = 7\n", 2, "materials.particle.name", "must be a string");
  expect_error("geometry = 3\n", 1, "geometry", "must be a table");
  expect_error("[psd]\nscale = 1.0\nmass_fraction = [1.0]\n", 2, "psd.scale", "array of numbers");
  expect_error("[psd]\nscale = [1.0, \"x\"]\nmass_fraction = [1.0, 2.0]\n", 2, "psd.scale", "must be a number");
  expect_error("[interactions.particle_drum]\nnote = 3\n", 2, "interactions.particle_drum.note", "must be a string");
}

TEST(SetupErrors, ImpossibleValues) {
  expect_error("[protocol]\ntimestep_fraction = 1.5\n", 2, "protocol.timestep_fraction", "timestep_fraction");
  expect_error("\n[materials.particle]\npoisson = 0.6\n", 3, "materials.particle.poisson", "poisson");
  expect_error("[interactions.particle_plates]\nrestitution = 0.0\n", 2, "interactions.particle_plates.restitution");
  expect_error("[contact]\nlambda_r = 0.0\n", 2, "contact.lambda_r", "lambda_r");
  expect_error("[contact]\neta_r = -1.0\n", 2, "contact.eta_r", "eta_r");
  expect_error("[contact]\nrolling_model = \"B\"\n", 2, "contact.rolling_model", "C, A, epsd2, epsd3, none");
  expect_error("[contact]\nrolling_model = \"epsd\"\n", 2, "contact.rolling_model", "'epsd'");  // the value
  expect_error("[contact]\nrolling_model = \"cdt\"\n", 2, "contact.rolling_model", "C, A, epsd2, epsd3, none");
  expect_error("[contact]\nrolling_stiffness = \"tangent\"\n", 2, "contact.rolling_stiffness", "paper, secant, epsd2");
  expect_error("[contact]\nrestitution_mapping = \"\"\n", 2, "contact.restitution_mapping", "log_formula");
  expect_error("[geometry]\nend_plates = \"glass\"\n", 2, "geometry.end_plates", "turning, static");
  expect_error("[geometry]\nend_plates = true\n", 2, "geometry.end_plates", "must be a string");
  expect_error("[neighbours]\nouter_skin_factor = 0.5\n", 2, "neighbours.outer_skin_factor", "outer_skin_factor");
  expect_error("[setup]\nkind = \"ledge\"\n", 2, "setup.kind", "must be \"drum\" here");
  expect_error("[setup]\nkind = \"silo\"\n", 2, "setup.kind", "drum, ledge or incline");
  // One value that only conflicts with another: the key whose value broke the setup is named.
  expect_error("[geometry]\nwidth = 0.005\n", 2, "geometry.width", "must fit the drum width");
  expect_error("[protocol]\nhatch_speed = -1.0\n", 2, "protocol.hatch_speed", "hatch_speed", SetupKind::Ledge);
  expect_error("[geometry]\nbin_width = 0.07\n", 2, "geometry.bin_width", "segment1_width", SetupKind::Incline);
  expect_error("[psd]\nscale = [1.0, 2.0]\nmass_fraction = [1.0]\n", 1, "psd", "same length");
}

TEST(SetupErrors, NegativeCohesionNamesFileLineKeyAndValue) {
  const struct {
    SetupKind kind;
    const char* table;
  } cases[] = {{SetupKind::Drum, "particle_particle"},    {SetupKind::Drum, "particle_drum"},
               {SetupKind::Drum, "particle_plates"},      {SetupKind::Ledge, "particle_particle"},
               {SetupKind::Ledge, "particle_wood"},       {SetupKind::Ledge, "particle_perspex"},
               {SetupKind::Ledge, "particle_steel"},      {SetupKind::Incline, "particle_particle"},
               {SetupKind::Incline, "particle_steel"},    {SetupKind::Incline, "particle_perspex"},
               {SetupKind::Incline, "particle_aluminium"}};
  for (const auto& c : cases) {
    const std::string key = std::string("interactions.") + c.table + ".cohesion_energy_density";
    const std::string table = std::string("[interactions.") + c.table + "]\n";
    expect_error(table + "mu_s = 0.3\ncohesion_energy_density = -1500.0\n", 3, key, "cohesion_energy_density", c.kind);
    expect_error(table + "cohesion_energy_density = nan\n", 2, key, "finite", c.kind);
    expect_error(table + "cohesion_energy_density = inf\n", 2, key, "finite", c.kind);
    try {
      (void)read_setup(table + "cohesion_energy_density = -1500.0\n", "bad.toml", sim::Setup::defaults(c.kind));
      ADD_FAILURE() << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.value(), "-1500.0") << e.what();
    }
  }
}

TEST(SetupErrors, NotANumberAndInfinity) {
  expect_error("[geometry]\ndiameter = nan\n", 2, "geometry.diameter", "finite");
  expect_error("[protocol]\nrpm = inf\n", 2, "protocol.rpm", "finite");
  expect_error("[contact]\neta_r = -nan\n", 2, "contact.eta_r", "finite");
  expect_error("[psd]\nscale = [1.0, nan]\nmass_fraction = [1.0, 2.0]\n", 2, "psd.scale", "finite");
  expect_error("[protocol]\nhatch_travel = nan\n", 2, "protocol.hatch_travel", "finite", SetupKind::Ledge);
  expect_error("[geometry]\nreceiver_offset = -inf\n", 2, "geometry.receiver_offset", "finite", SetupKind::Incline);
}

TEST(SetupErrors, SyntaxErrorsNameTheLine) {
  try {
    (void)drum_from_toml("[protocol\nrpm = 1\n", "syntax.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "syntax.toml");
    EXPECT_EQ(e.line(), 1);
  }
}

// ---------------------------------------------------------------------------------------------
// Files that exist: read as before

TEST(SetupFiles, ShippedFilesAreTheDefaults) {
  const std::string dir = std::string(FLOWLAYER_SOURCE_DIR) + "/datasets/setups/";
  expect_same(drum_from_toml(read(dir + "drum.toml"), dir + "drum.toml"), dem::DrumParams{});
  expect_same(ledge_from_toml(read(dir + "ledge.toml"), dir + "ledge.toml"), dem::LedgeParams{});
  expect_same(incline_from_toml(read(dir + "incline.toml"), dir + "incline.toml"), dem::InclineParams{});
  for (const char* kind : {"drum", "ledge", "incline"}) {
    const sim::Setup s = read_setup(read(dir + kind + ".toml"), kind);
    EXPECT_EQ(to_string(s.kind()), kind);
  }
}

// tests/sim/data/*.toml: the /setup/setup_toml texts the serialisers before sim/setup_io wrote
// (tools/snapshot.cpp's drum_to_toml, tools/heap_setup.cpp's Bindings; toml++'s float format).
TEST(SetupFiles, TomlStoredByEarlierRunsReadsBackTheSame) {
  const std::string dir = std::string(FLOWLAYER_TEST_DATA) + "/";
  expect_same(drum_from_toml(read(dir + "drum_default.toml"), "drum_default.toml"), dem::DrumParams{});
  expect_same(ledge_from_toml(read(dir + "ledge_default.toml"), "ledge_default.toml"), dem::LedgeParams{});
  expect_same(incline_from_toml(read(dir + "incline_default.toml"), "incline_default.toml"), dem::InclineParams{});
  dem::DrumParams d;
  d.rpm = 30.0;
  d.law.rolling = dem::RollingModel::A;
  d.law.eta_r = 0.2;
  d.seed = 7;
  d.spin_up_time = 0.5;
  expect_same(drum_from_toml(read(dir + "drum_changed.toml"), "drum_changed.toml"), d);
  dem::LedgeParams l;
  l.width = 5.0 * dem::kLedgeD50;
  l.law.attractive_normal = false;
  l.seed = 3;
  expect_same(ledge_from_toml(read(dir + "ledge_changed.toml"), "ledge_changed.toml"), l);
  dem::InclineParams i;
  i.periodic_width = 5.0 * dem::kLedgeD50;
  i.segment1_bottom_perspex = true;
  i.tilt_rate_deg = 0.556;
  expect_same(incline_from_toml(read(dir + "incline_changed.toml"), "incline_changed.toml"), i);
}

TEST(SetupKinds, NamesRoundTripAndErrorsNameTheValue) {
  for (const SetupKind k : {SetupKind::Drum, SetupKind::Ledge, SetupKind::Incline})
    EXPECT_EQ(setup_kind_from_string(to_string(k)), k);
  try {
    (void)setup_kind_from_string("Drum", "cli", 0, "--setup");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--setup");
    EXPECT_EQ(e.value(), "Drum");
  }
  EXPECT_EQ(sim::Setup::defaults(SetupKind::Incline).kind(), SetupKind::Incline);
}

}  // namespace
}  // namespace fl::sim::test
