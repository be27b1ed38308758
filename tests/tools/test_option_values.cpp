// Every numeric option of the verbs that run or read is checked while the command line is parsed:
// NaN, infinities, negative and absurd values are refused with exit 2, a message naming the option
// and the value, and nothing written (tools/option_checks.hpp). The table lists, per verb, the
// option and the values it must refuse; the command around it needs only to parse.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Row {
  const char* verb;  ///< the command before the option; OUT is replaced by a file in an empty directory
  const char* option;
  std::vector<const char*> values;
};

const std::vector<const char*> kAll = {"nan", "inf", "-inf", "-1", "1e300"};
const std::vector<const char*> kNotFinite = {"nan", "inf", "-inf"};

const char* const kDrum = "simulate drum --out OUT";
const char* const kLedge = "simulate ledge --out OUT";
const char* const kIncline = "simulate incline --out OUT";

std::vector<Row> table() {
  std::vector<Row> rows = {
      {kDrum, "--rpm", {"nan", "inf", "-inf", "1e300", "-1e300"}},  // a negative speed turns the other way
      {kDrum, "--threads", {"-1", "100000"}},
      {kLedge, "--threads", {"-1", "100000"}},
      {kIncline, "--threads", {"-1", "100000"}},
      {"layer in.h5 --out OUT", "--wall-fraction", {"nan", "inf", "-1", "2"}},
      {"quiver in.h5 --out OUT", "--time", kNotFinite},
      {"kpi drum in.h5 --out OUT", "--crop", kNotFinite},
      {"kpi drum in.h5 --out OUT", "--rpm", kNotFinite},
      {"kpi drum in.h5 --out OUT", "--from", kNotFinite},
      {"kpi ledge in.h5 --out OUT", "--bin-width", kNotFinite},
      {"kpi incline in.h5 --out OUT", "--psi3-fraction", kNotFinite},
      {"diagnose --measured m.toml --dir OUT", "--rpm", kNotFinite},
      {"diagnose --measured m.toml --dir OUT", "--density", kNotFinite},
      {"diagnose --measured m.toml --dir OUT", "--workers", {"-1", "100000"}},
      {"campaign run c.toml --dir OUT", "--workers", {"-1", "100000"}},
  };
  for (const char* o :
       {"--fill-mass", "--fill-rate", "--settle", "--rotate", "--frame-interval", "--frames-from", "--skip-rotation",
        "--shear-modulus", "--timestep-fraction", "--mu-s", "--mu-r", "--checkpoint-every", "--stop-at"})
    rows.push_back({kDrum, o, kAll});
  for (const char* o : {"--width-over-d50", "--fill-mass", "--max-time", "--frame-interval", "--frames-from",
                        "--shear-modulus", "--mu-s", "--checkpoint-every", "--stop-at"})
    rows.push_back({kLedge, o, kAll});
  for (const char* o : {"--rate", "--periodic-width", "--fill-mass", "--tilt-angle", "--after-tilt", "--frame-interval",
                        "--frames-from", "--mu-r", "--timestep-fraction"})
    rows.push_back({kIncline, o, kAll});
  for (const char* verb : {"layer in.h5 --out OUT", "sweep in.h5 --out OUT", "quiver in.h5 --out OUT"}) {
    for (const char* o : {"--density", "--dt", "--length-scale", "--drum-radius", "--gravity"})
      rows.push_back({verb, o, kAll});
    for (const char* o : {"--from", "--to", "--ledge-x", "--quasi-static-below", "--gaseous-above"})
      rows.push_back({verb, o, kNotFinite});
  }
  return rows;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Run `flowlayer VERB OPTION=VALUE` (OUT: a file in `dir`); exit status (124: still running after
/// 20 s), stderr in `err`.
int run(const Row& r, const char* value, const fs::path& dir, std::string& err) {
  std::string verb = r.verb;
  verb.replace(verb.find("OUT"), 3, "'" + (dir / "out").string() + "'");
  const fs::path err_file = dir.parent_path() / "stderr.txt";
  // timeout(1): a value that is not refused may start a run that never ends
  const std::string cmd = std::string("timeout 20 '") + FLOWLAYER_EXE + "' " + verb + " " + r.option + "=" + value +
                          " >/dev/null 2>'" + err_file.string() + "'";
  const int status = std::system(cmd.c_str());
  err = slurp(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(OptionValues, NanInfNegativeAndAbsurdValuesAreRefusedNamingOptionAndValueBeforeAnyWork) {
  const fs::path top = fs::temp_directory_path() / ("flowlayer_option_values_" + std::to_string(::getpid()));
  const fs::path dir = top / "work";
  long cases = 0;
  for (const Row& r : table()) {
    for (const char* v : r.values) {
      fs::remove_all(dir);
      fs::create_directories(dir);
      std::string err;
      const int rc = run(r, v, dir, err);
      SCOPED_TRACE(std::string(r.verb) + " " + r.option + "=" + v);
      EXPECT_EQ(rc, 2) << err;
      EXPECT_NE(err.find(std::string(r.option) + ": "), std::string::npos) << "names the option: " << err;
      EXPECT_NE(err.find("(value '" + std::string(v) + "')"), std::string::npos) << "names the value: " << err;
      EXPECT_TRUE(fs::is_empty(dir)) << "nothing written";
      ++cases;
    }
  }
  EXPECT_GT(cases, 300);
  fs::remove_all(top);
}

}  // namespace
