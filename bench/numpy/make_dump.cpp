// flowlayer — a LIGGGHTS text dump of one synthetic drum frame (analysis/synthetic.hpp), the
// input of the sweep-against-numpy benchmark (bench/numpy/sweep_vs_numpy.sh).
//
//   bench_make_dump --particles N --out FILE [--seed S] [--step K]
//
// A fifth of the particles flow in the surface layer, the rest turn with the bed; the bed's
// width grows with N so that the packing stays that of 25,000 particles in 10 mm.
#include "analysis/io/liggghts.hpp"
#include "analysis/synthetic.hpp"

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>

namespace {

namespace syn = fl::analysis::synthetic;

std::uint64_t whole(const std::map<std::string, std::string>& o, const std::string& key, std::uint64_t fallback) {
  const auto it = o.find(key);
  if (it == o.end()) return fallback;
  std::uint64_t v = 0;
  const char* end = it->second.data() + it->second.size();
  const auto [p, ec] = std::from_chars(it->second.data(), end, v);
  if (ec != std::errc() || p != end) throw std::invalid_argument(key + " '" + it->second + "': not a whole number");
  return v;
}

std::map<std::string, std::string> parse(int argc, char** argv) {
  std::map<std::string, std::string> o;
  for (int i = 1; i < argc; i += 2) {
    const std::string key = argv[i];
    if (key != "--particles" && key != "--out" && key != "--seed" && key != "--step") {
      throw std::invalid_argument("unknown option '" + key + "' (--particles, --out, --seed, --step)");
    }
    if (i + 1 >= argc) throw std::invalid_argument(key + ": needs a value");
    o[key] = argv[i + 1];
  }
  if (!o.contains("--out")) throw std::invalid_argument("--out FILE is required");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto o = parse(argc, argv);
    const std::uint64_t n = whole(o, "--particles", 1000000);
    if (n < 10) throw std::invalid_argument("--particles '" + std::to_string(n) + "': needs at least 10");
    syn::DrumParams p;
    p.n_bed = n * 4 / 5;
    p.n_layer = n - p.n_bed;
    p.width = 0.01 * static_cast<double>(n) / 25000.0;
    p.speed_spread = 0.9;
    auto f = syn::drum_frame(p, whole(o, "--seed", 1));
    f.step = static_cast<std::int64_t>(whole(o, "--step", 0));
    fl::io::DumpWriteOptions w;
    w.type_offset = 1;  // LIGGGHTS types start at 1; material 0 is type 1
    fl::io::write_liggghts_dump(o.at("--out"), f, w);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_make_dump: %s\n", e.what());
    return 2;
  }
}
