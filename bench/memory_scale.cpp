// flowlayer — memory and speed of the DEM core against the particle count (doc/performance.md 3).
//
//   bench_memory --particles N [--steps S] [--warmup W] [--threads T]
//
// Builds a box heap of N spheres of the paper's PSD (Table 4): one horizontal slab per size
// class, each a square lattice whose spacing is 0.999 of the class's diameter (every particle
// touches its lattice neighbours with an overlap of 0.1 % of its diameter), the slabs stacked
// in the same overlap, inside a box of five walls (floor and sides), gravity on. Runs W steps,
// then times S steps, and prints the resident memory after the build, after the run (steady)
// and the process's peak (VmHWM), each per particle, with the particle-steps per second.
// Run each N in its own process: the peak is the process's.
#include "dem/factory.hpp"
#include "dem/system.hpp"

#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using fl::dem::Vec3;

/// A field of /proc/self/status in bytes ("VmRSS", "VmHWM"); 0 when absent.
double status_bytes(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == field + ":") {
      double kb = 0.0;
      in >> kb;
      return kb * 1024.0;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0.0;
}

double option(const std::map<std::string, std::string>& o, const std::string& key, double fallback) {
  const auto it = o.find(key);
  if (it == o.end()) return fallback;
  std::size_t used = 0;
  const double v = std::stod(it->second, &used);
  if (used != it->second.size() || !(v >= 0.0))
    throw std::invalid_argument(key + " '" + it->second + "': not a number");
  return v;
}

struct Heap {
  std::vector<Vec3> x;
  std::vector<double> r;
  double side = 0.0;  // footprint [m]
  double top = 0.0;   // [m]
};

/// The heap's particles, by the class number fractions of Table 4.
Heap build_heap(std::size_t n) {
  const fl::dem::Psd psd = fl::dem::Psd::paper_nabh4();
  const auto expect = psd.expected_counts(1.0, 1047.0);
  double total = 0.0;
  for (double c : expect) total += c;
  Heap h;
  h.side = std::cbrt(static_cast<double>(n)) * 2.4e-3;
  double z = 0.0;
  std::size_t placed = 0;
  for (std::size_t c = 0; c < expect.size(); ++c) {
    const double d = psd.classes[c].scale * psd.base_diameter;
    const double s = 0.999 * d;
    const std::size_t want = c + 1 == expect.size()
                                 ? n - placed
                                 : static_cast<std::size_t>(std::llround(expect[c] / total * static_cast<double>(n)));
    const auto per_row = static_cast<std::size_t>(h.side / s);
    for (std::size_t k = 0; k < want; ++k) {
      const std::size_t in_layer = k % (per_row * per_row);
      if (k > 0 && in_layer == 0) z += s;
      h.x.emplace_back((static_cast<double>(in_layer % per_row) + 0.5) * s,
                       (static_cast<double>(in_layer / per_row) + 0.5) * s, z + 0.5 * d);
      h.r.push_back(0.5 * d);
    }
    placed += want;
    z += s;
  }
  h.top = z;
  return h;
}

/// The box of five walls (floor and sides) around the heap.
void add_walls(fl::dem::System& sys, double side, int mw) {
  sys.add_wall(fl::dem::Wall::plane("floor", Vec3::Zero(), Vec3(0, 0, 1), mw));
  for (int k = 0; k < 2; ++k) {
    Vec3 nrm = Vec3::Zero();
    nrm[k] = 1.0;
    Vec3 hi = Vec3::Zero();
    hi[k] = side;
    sys.add_wall(fl::dem::Wall::plane("lo" + std::to_string(k), Vec3::Zero(), nrm, mw));
    sys.add_wall(fl::dem::Wall::plane("hi" + std::to_string(k), hi, -nrm, mw));
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::map<std::string, std::string> o;
    for (int i = 1; i + 1 < argc; i += 2) o[argv[i]] = argv[i + 1];
    if (argc % 2 == 0) throw std::invalid_argument("options come in pairs: --particles N [--steps S] ...");
    const auto n = static_cast<std::size_t>(option(o, "--particles", 133000));
    const auto steps = static_cast<std::int64_t>(option(o, "--steps", 200));
    const auto warmup = static_cast<std::int64_t>(option(o, "--warmup", 100));
    const double base = status_bytes("VmRSS");  // the process before the system: code, libraries
    Heap heap = build_heap(n);
    fl::dem::SystemConfig cfg;
    cfg.domain.lo = Vec3::Constant(-0.01);
    cfg.domain.hi = Vec3(heap.side + 0.01, heap.side + 0.01, heap.top + 0.01);
    cfg.threads = static_cast<int>(option(o, "--threads", 1));
    fl::dem::System sys(cfg);
    const int mp = sys.add_material({"NaBH4", 1047.0, 33e6, 0.227});
    const int mw = sys.add_material({"steel", 7900.0, 77e9, 0.29});
    sys.set_interaction(mp, mp, {0.5, 0.643, 0.284});
    sys.set_interaction(mp, mw, {0.5, 0.5, 0.01});
    add_walls(sys, heap.side, mw);
    for (std::size_t i = 0; i < n; ++i) sys.add_particle(heap.x[i], Vec3::Zero(), heap.r[i], mp);
    heap = Heap{};
    sys.set_timestep_fraction(0.6, 0.5 * 0.459 * 1.862e-3, mp);
    const double built = status_bytes("VmRSS");
    sys.advance(warmup);
    const auto t0 = std::chrono::steady_clock::now();
    sys.advance(steps);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double steady = status_bytes("VmRSS");
    const double peak = status_bytes("VmHWM");
    const double dn = static_cast<double>(n);
    std::printf(
        "particles %zu, threads %d, steps %lld (after %lld); per particle %.3f pair contacts, %.3f listed "
        "pairs, %.3f outer pairs\n",
        n, cfg.threads, static_cast<long long>(steps), static_cast<long long>(warmup),
        static_cast<double>(sys.last_stats().pair_contacts) / dn, static_cast<double>(sys.neighbour_pairs()) / dn,
        static_cast<double>(sys.outer_neighbour_pairs()) / dn);
    std::printf("RSS after the build %.0f B, steady %.0f B, peak %.0f B per particle (peak/steady %.3f)\n", built / dn,
                steady / dn, peak / dn, peak / steady);
    std::printf("without the %.1f MB before the build: steady %.0f B, peak %.0f B per particle (peak/steady %.3f)\n",
                base / 1e6, (steady - base) / dn, (peak - base) / dn, (peak - base) / (steady - base));
    const struct mallinfo2 mi = mallinfo2();
    std::printf("malloc: in use %.0f B per particle (of it %.0f B in mmap blocks), held free %.0f B per particle\n",
                static_cast<double>(mi.uordblks + mi.hblkhd) / dn, static_cast<double>(mi.hblkhd) / dn,
                static_cast<double>(mi.fordblks) / dn);
    std::printf("rate %.4g particle-steps/s (%.3f s)\n", dn * static_cast<double>(steps) / secs, secs);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_memory: %s\n", e.what());
    return 2;
  }
}
