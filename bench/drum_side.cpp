// flowlayer — side-by-side drum benchmark against LIGGGHTS (bench/liggghts/side_by_side.sh).
//
//   bench_drum_side bed   --out DIR                 fill and settle the paper's drum, write
//                                                   DIR/bed.dump (LIGGGHTS dump) and DIR/bed.data
//                                                   (LIGGGHTS read_data file) of the same state
//   bench_drum_side run   --bed DIR/bed.dump --steps N [--warmup W] [--threads T] [--per-step 1]
//                         [--physics-time T --average-from T0 --frame-every S]
//                                                   import the bed, rotate at 60 rpm, time N steps
//                         [--save DIR]             write the state after the physics run as a new bed
//   bench_drum_side params                          print "dt skin" of the benchmark run
//   bench_drum_side build --bed DIR/bed.dump [--reps N] [--threads T]
//                                                   time the neighbour search alone on the bed
//   bench_drum_side angle --dump FILE --timestep DT --average-from T0
//                                                   dynamic angle of a LIGGGHTS dump series
//
// Both codes use the LIGGGHTS-parity contact law (liggghts_parity_law below): Hertz normal
// with the tangent-stiffness dashpot, tangential history projected (not rotated) onto the
// tangent plane, rolling epsd2 (k_r = k_t R*^2, no rolling damping). The dynamic angle is
// measured by one estimator (surface_angle) on both codes' snapshots.
#include "analysis/frame.hpp"
#include "analysis/io/liggghts.hpp"
#include "analysis/io/reader.hpp"
#include "dem/setups/drum.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using fl::dem::Vec3;

/// The contact law in the configuration LIGGGHTS 3.8 runs with
/// `pair_style gran model hertz tangential history rolling_friction epsd2` (defaults:
/// limitForce off, tangential_damping on).
fl::dem::ContactLaw liggghts_parity_law() {
  fl::dem::ContactLaw law;
  law.attractive_normal = true;        // limitForce off
  law.tangential_damping = true;       // tangential_damping on
  law.history_keep_magnitude = false;  // LIGGGHTS projects the shear history (shrinks it)
  law.rolling = fl::dem::RollingModel::C;
  law.rolling_stiffness = fl::dem::RollingStiffness::Epsd2;  // k_r = k_t R*^2, no damping
  return law;
}

fl::dem::DrumParams drum_params(double G, double rpm, int threads) {
  fl::dem::DrumParams p;
  p.particle.shear_modulus = G;
  p.rpm = rpm;
  p.fill_time = 0.0;
  p.settle_time = 0.0;
  p.rotation_time = 0.0;
  p.law = liggghts_parity_law();
  p.threads = threads;
  return p;
}

std::map<std::string, std::string> parse(int argc, char** argv, int first) {
  std::map<std::string, std::string> o;
  for (int k = first; k < argc; ++k) {
    std::string a = argv[k];
    if (a.rfind("--", 0) != 0 || k + 1 >= argc) throw std::invalid_argument("bad argument '" + a + "'");
    o[a.substr(2)] = argv[++k];
  }
  return o;
}
double num(const std::map<std::string, std::string>& o, const std::string& k, double dflt) {
  auto it = o.find(k);
  if (it == o.end()) return dflt;
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size())
    throw std::invalid_argument("--" + k + " '" + it->second + "': not a number");
  return v;
}
std::string str(const std::map<std::string, std::string>& o, const std::string& k) {
  auto it = o.find(k);
  if (it == o.end()) throw std::invalid_argument("missing --" + k);
  return it->second;
}

fl::analysis::Frame to_frame(const fl::dem::System& s) {
  const auto& p = s.particles();
  fl::analysis::Frame f;
  f.resize(p.size(), true);
  f.time = s.time();
  f.step = s.step_count();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    f.id[i] = p.id[i] + 1;
    f.position.row(r) = p.position[i].transpose();
    f.velocity.row(r) = p.velocity[i].transpose();
    f.angular_velocity->row(r) = p.angular_velocity[i].transpose();
    f.diameter[r] = 2.0 * p.radius[i];
    f.mass[r] = p.mass[i];
    f.material[i] = 1;  // LIGGGHTS atom type 1 = particles (2 = drum, 3 = plates)
  }
  return f;
}

/// Import a frame as the initial state (positions, velocities, spins, radii; masses follow
/// from the particle material's density, as in LIGGGHTS' read_data with density).
void import_frame(fl::dem::System& s, const fl::analysis::Frame& f, int material) {
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    s.add_particle(f.position.row(r).transpose(), f.velocity.row(r).transpose(), 0.5 * f.diameter[r], material);
  }
  if (f.angular_velocity) {
    auto& p = s.particles_mutable();
    for (std::size_t i = 0; i < f.size(); ++i)
      p.angular_velocity[i] = f.angular_velocity->row(static_cast<Eigen::Index>(i)).transpose();
  }
}

void write_data_file(const std::filesystem::path& path, const fl::dem::System& s, const fl::dem::DrumParams& dp) {
  const auto& p = s.particles();
  const auto& dom = s.config().domain;
  std::FILE* fp = std::fopen(path.c_str(), "w");
  if (!fp) throw std::runtime_error("cannot write " + path.string());
  std::fprintf(fp,
               "LIGGGHTS data file: settled flowlayer drum bed (bench_drum_side bed)\n\n%zu atoms\n3 atom types\n\n",
               p.size());
  std::fprintf(fp, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms\n\n", dom.lo.x(), dom.hi.x(),
               dom.lo.y(), dom.hi.y(), dom.lo.z(), dom.hi.z());
  for (std::size_t i = 0; i < p.size(); ++i)
    std::fprintf(fp, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2.0 * p.radius[i], dp.particle.density,
                 p.position[i].x(), p.position[i].y(), p.position[i].z());
  std::fprintf(fp, "\nVelocities\n\n");
  for (std::size_t i = 0; i < p.size(); ++i)
    std::fprintf(fp, "%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, p.velocity[i].x(), p.velocity[i].y(),
                 p.velocity[i].z(), p.angular_velocity[i].x(), p.angular_velocity[i].y(), p.angular_velocity[i].z());
  std::fclose(fp);
}

/// Free-surface height profile z_s(x) of one frame in the drum cross-section: for each 2 mm
/// bin in x, the 5th-highest particle top (z + r), which ignores a few saltating grains.
struct Profile {
  static constexpr double kBin = 2e-3;
  static constexpr double kHalf = 0.030;  // bins cover |x| <= 30 mm
  static constexpr int kN = static_cast<int>(2 * kHalf / kBin);
  std::vector<double> sum = std::vector<double>(kN, 0.0);
  std::vector<int> count = std::vector<int>(kN, 0);
  void add(const fl::analysis::Frame& f) {
    std::vector<std::vector<double>> tops(kN);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      const double x = f.position(r, 0);
      const int b = static_cast<int>(std::floor((x + kHalf) / kBin));
      if (b < 0 || b >= kN) continue;
      tops[b].push_back(f.position(r, 2) + 0.5 * f.diameter[r]);
    }
    for (int b = 0; b < kN; ++b) {
      auto& t = tops[b];
      if (t.size() < 5) continue;
      std::nth_element(t.begin(), t.begin() + 4, t.end(), std::greater<>());
      sum[b] += t[4];
      ++count[b];
    }
  }
  /// Angle [deg] of the least-squares line through the time-averaged profile over the central
  /// chord |x| <= 20 mm (about D/2, centred on the axis).
  [[nodiscard]] double angle_deg(int frames) const {
    double sx = 0, sz = 0, sxx = 0, sxz = 0;
    int m = 0;
    for (int b = 0; b < kN; ++b) {
      const double x = -kHalf + (b + 0.5) * kBin;
      if (std::abs(x) > 0.020 || count[b] < frames) continue;  // bins present in every frame
      const double z = sum[b] / count[b];
      sx += x, sz += z, sxx += x * x, sxz += x * z;
      ++m;
    }
    if (m < 3) return NAN;
    const double slope = (m * sxz - sx * sz) / (m * sxx - sx * sx);
    return std::atan(std::abs(slope)) * 180.0 / M_PI;
  }
};

/// The state as DIR/bed.dump (read by flowlayer) and DIR/bed.data (read by LIGGGHTS), time 0.
void write_bed(const std::filesystem::path& dir, const fl::dem::System& s, const fl::dem::DrumParams& p) {
  fl::analysis::Frame f = to_frame(s);
  f.time = 0.0;
  f.step = 0;
  const auto& dom = s.config().domain;
  fl::io::DumpWriteOptions wo;
  wo.box = std::array<double, 6>{dom.lo.x(), dom.hi.x(), dom.lo.y(), dom.hi.y(), dom.lo.z(), dom.hi.z()};
  fl::io::write_liggghts_dump(dir / "bed.dump", f, wo);
  write_data_file(dir / "bed.data", s, p);
}

int cmd_bed(const std::map<std::string, std::string>& o) {
  const std::filesystem::path dir = str(o, "out");
  std::filesystem::create_directories(dir);
  const int threads = static_cast<int>(num(o, "threads", 0));
  // Stage 1: fill and settle with the quick protocol's softer particles (G = 3.3 MPa).
  fl::dem::DrumParams p1 = drum_params(3.3e6, 0.0, threads);
  p1.fill_rate = num(o, "fill-rate", 0.11);
  p1.fill_time = p1.fill_mass / p1.fill_rate;
  p1.settle_time = num(o, "settle", 0.25);
  fl::dem::DrumSim sim1 = fl::dem::build_drum(p1);
  const double t1 = p1.fill_time + p1.settle_time;
  const auto c0 = std::chrono::steady_clock::now();
  while (sim1.system->time() < t1) {
    if (!sim1.factory->done()) sim1.factory->insert_due(*sim1.system);
    sim1.system->step();
  }
  std::printf("bed stage 1: %zu particles filled and settled at G = 3.3 MPa (%.3g s simulated, %.0f s wall)\n",
              sim1.system->particles().size(), t1,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
  // Stage 2: relax at the paper's G = 33 MPa (the benchmark's stiffness), drum at rest.
  fl::dem::DrumParams p2 = drum_params(33e6, 0.0, threads);
  fl::dem::DrumSim sim2 = fl::dem::build_drum(p2);
  import_frame(*sim2.system, to_frame(*sim1.system), 0);
  const double t2 = num(o, "relax", 0.05);
  sim2.system->run_until(t2);
  sim2.system->check_stable();
  write_bed(dir, *sim2.system, p2);
  std::printf("bed stage 2: relaxed %.3g s at G = 33 MPa (dt = %.4g s), KE = %.3g J; wrote %s and %s\n", t2,
              sim2.system->dt(), sim2.system->kinetic_energy(), (dir / "bed.dump").c_str(), (dir / "bed.data").c_str());
  return 0;
}

/// The benchmark drum (--threads, --shear-modulus, --rpm, --skin-fraction, --outer-factor) with the bed of
/// --bed imported.
fl::dem::DrumSim drum_with_bed(const std::map<std::string, std::string>& o, fl::dem::DrumParams& p) {
  p = drum_params(num(o, "shear-modulus", 33e6), num(o, "rpm", 60.0), static_cast<int>(num(o, "threads", 1)));
  p.skin_fraction = num(o, "skin-fraction", p.skin_fraction);
  p.outer_skin_factor = num(o, "outer-factor", p.outer_skin_factor);
  fl::dem::DrumSim sim = fl::dem::build_drum(p);
  fl::io::ReadOptions ro;
  ro.density = p.particle.density;
  auto reader = fl::io::open_liggghts_dump(str(o, "bed"), ro);
  fl::analysis::Frame bed;
  if (!reader->next(bed)) throw std::runtime_error("empty bed dump");
  import_frame(*sim.system, bed, 0);
  return sim;
}

int cmd_run(const std::map<std::string, std::string>& o) {
  const int threads = static_cast<int>(num(o, "threads", 1));
  fl::dem::DrumParams p;
  fl::dem::DrumSim sim = drum_with_bed(o, p);
  fl::dem::System& s = *sim.system;
  const auto n = static_cast<double>(s.particles().size());
  const auto steps = static_cast<long>(num(o, "steps", 2000));
  const auto warmup = static_cast<long>(num(o, "warmup", 200));
  // --per-step 1: one System::step() call per step (two parallel regions per step) instead of
  // System::advance (one), for comparing the two; the same bits either way.
  const bool per_step = num(o, "per-step", 0.0) != 0.0;
  const auto run_steps = [&](long k) {
    if (per_step) {
      for (long q = 0; q < k; ++q) s.step();
    } else {
      s.advance(k);
    }
  };
  run_steps(warmup);
  const std::size_t builds0 = s.neighbour_builds(), searches0 = s.neighbour_searches();
  const auto c0 = std::chrono::steady_clock::now();
  run_steps(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  std::printf(
      "flowlayer: %.0f particles, %ld steps (after %ld warm-up) of dt = %.4g s at %g rpm, %d thread(s), %s pair "
      "kernel: "
      "%.3f s wall, %.4g particle-steps/s (%zu neighbour builds of which %zu grid searches, %zu listed pairs, %zu "
      "outer, %zu pair + %zu wall contacts)\n",
      n, steps, warmup, s.dt(), p.rpm, threads, s.pair_kernel(), wall, n * static_cast<double>(steps) / wall,
      s.neighbour_builds() - builds0, s.neighbour_searches() - searches0, s.neighbour_pairs(),
      s.outer_neighbour_pairs(), s.last_stats().pair_contacts, s.last_stats().wall_contacts);
  {
    // FNV-1a of the final positions, velocities and spins: equal hashes = bit-identical runs.
    std::uint64_t h = 1469598103934665603ull;
    const auto& pp = s.particles();
    auto mix = [&](const Vec3& v) {
      for (int c = 0; c < 3; ++c) {
        std::uint64_t b;
        std::memcpy(&b, &v[c], 8);
        for (int k = 0; k < 8; ++k) h = (h ^ ((b >> (8 * k)) & 0xffu)) * 1099511628211ull;
      }
    };
    for (std::size_t i = 0; i < pp.size(); ++i) {
      mix(pp.position[i]);
      mix(pp.velocity[i]);
      mix(pp.angular_velocity[i]);
    }
    std::printf("flowlayer state hash after %ld steps: %016llx\n", s.step_count(), static_cast<unsigned long long>(h));
  }
  const double t_phys = num(o, "physics-time", 0.0);
  if (t_phys > 0.0) {
    const double t_avg = num(o, "average-from", 0.5 * t_phys), every = num(o, "frame-every", 0.01);
    Profile prof;
    int frames = 0;
    double next = t_avg;
    const auto c1 = std::chrono::steady_clock::now();
    const long steps0 = s.step_count();
    while (s.time() < t_phys - 0.5 * s.dt()) {
      // Whole steps up to one short of the next frame (or the end), then single steps: the
      // frames fall on the same steps as with one step() call per step.
      run_steps(std::max<long>(1, s.steps_until(std::min(next, t_phys)) - 1));
      if (s.time() >= next - 0.5 * s.dt()) {
        prof.add(to_frame(s));
        ++frames;
        next += every;
      }
    }
    const double wall1 = std::chrono::duration<double>(std::chrono::steady_clock::now() - c1).count();
    s.check_stable();
    if (o.count("save")) {  // e.g. a bed already flowing at 60 rpm, for the timed block
      std::filesystem::create_directories(o.at("save"));
      write_bed(o.at("save"), s, p);
    }
    std::printf(
        "flowlayer physics: %.3g s simulated (%ld steps, %.4g particle-steps/s), %d frames from t = %.3g s: "
        "dynamic angle %.2f deg\n",
        s.time(), s.step_count() - steps0, n * static_cast<double>(s.step_count() - steps0) / wall1, frames, t_avg,
        prof.angle_deg(frames));
  }
  return 0;
}

/// The neighbour search alone: --reps builds of the list for the bed's positions (in the
/// bed's cell order, as the run stores them), the median wall time per build.
int cmd_build(const std::map<std::string, std::string>& o) {
  const int threads = static_cast<int>(num(o, "threads", 1));
  fl::dem::DrumParams p;
  fl::dem::DrumSim sim = drum_with_bed(o, p);
  fl::dem::System& s = *sim.system;
  s.rebuild_neighbours_now(true);  // cell-ordered storage, as a run keeps it
  const auto& pp = s.particles();
  const double skin = p.skin_fraction * p.psd.min_diameter();
  fl::dem::NeighbourList nl;
  const auto reps = static_cast<int>(num(o, "reps", 200));
  if (reps < 1) throw std::invalid_argument("--reps " + std::to_string(reps) + ": need at least 1 build");
  std::vector<double> ms;
  for (int k = 0; k < reps; ++k) {
    const auto c0 = std::chrono::steady_clock::now();
    nl.build(pp.position, pp.radius, s.config().domain, skin, threads);
    ms.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::printf(
      "flowlayer neighbour build: %zu particles, skin %.4g m, %d thread(s): %.3f ms per build (median of %d; "
      "min %.3f), %zu pairs\n",
      pp.size(), skin, threads, ms[ms.size() / 2], reps, ms.front(), nl.pair_count());
  return 0;
}

/// The time step and neighbour skin our run uses, for the LIGGGHTS input.
int cmd_params(const std::map<std::string, std::string>& o) {
  fl::dem::DrumParams p = drum_params(num(o, "shear-modulus", 33e6), 60.0, 1);
  fl::dem::DrumSim sim = fl::dem::build_drum(p);
  const double skin = sim.system->config().skin_fraction * p.psd.min_diameter();
  std::printf("%.17g %.17g\n", sim.system->dt(), skin);
  return 0;
}

int cmd_angle(const std::map<std::string, std::string>& o) {
  fl::io::ReadOptions ro;
  ro.density = 1047.0;
  ro.timestep = num(o, "timestep", 0.0);
  const double t_avg = num(o, "average-from", 0.0);
  auto reader = fl::io::open_liggghts_dump(str(o, "dump"), ro);
  fl::analysis::Frame f;
  Profile prof;
  int frames = 0;
  while (reader->next(f)) {
    if (f.time < t_avg - 0.5 * ro.timestep.value_or(0.0)) continue;
    prof.add(f);
    ++frames;
  }
  std::printf("liggghts physics: %d frames from t = %.3g s: dynamic angle %.2f deg\n", frames, t_avg,
              prof.angle_deg(frames));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) throw std::invalid_argument("usage: bench_drum_side bed|run|angle --option value ...");
    const std::string cmd = argv[1];
    const auto o = parse(argc, argv, 2);
    if (cmd == "bed") return cmd_bed(o);
    if (cmd == "run") return cmd_run(o);
    if (cmd == "angle") return cmd_angle(o);
    if (cmd == "params") return cmd_params(o);
    if (cmd == "build") return cmd_build(o);
    throw std::invalid_argument("unknown command '" + cmd + "'");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_drum_side: %s\n", e.what());
    return 2;
  }
}
