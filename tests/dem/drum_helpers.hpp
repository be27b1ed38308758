// flowlayer tests — a small rotating drum and bit-for-bit state comparison, shared by the
// engine tests (restarts, advance vs step, determinism, the AVX2 kernel against the scalar one).
#pragma once

#include "dem/setups/drum.hpp"
#include "dem/system.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

namespace fl::dem::test {

/// The paper's drum with a small fill at G = 3.3 MPa: 0.0045 kg is ~2100 particles, enough for
/// the force loop to use two threads when asked. The fill runs at 0.1 kg/s.
inline DrumParams small_drum(int threads, double fill_mass, double settle_time, double rotation_time,
                             std::uint64_t seed) {
  DrumParams p;
  p.fill_mass = fill_mass;
  p.fill_rate = 0.1;
  p.fill_time = p.fill_mass / p.fill_rate;
  p.settle_time = settle_time;
  p.rotation_time = rotation_time;
  p.particle.shear_modulus = 3.3e6;
  p.threads = threads;
  p.seed = seed;
  return p;
}

/// Step the drum (inserting particles while its factory fills) until t_end, to the step.
inline void advance_drum(DrumSim& sim, double t_end) {
  while (sim.system->time() + 0.5 * sim.system->dt() < t_end) {
    if (!sim.factory->done()) sim.factory->insert_due(*sim.system);
    sim.system->step();
  }
}

/// Each particle's id, position, velocity and spin in storage order; with `histories` also
/// every live pair contact (ids, shear spring, rolling torque); with `time` the time last.
/// Equal vectors (compared with memcmp) mean bit-identical states.
inline std::vector<double> flatten(const System& s, bool histories = false, bool time = true) {
  std::vector<double> out;
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.push_back(static_cast<double>(p.id[i]));
    for (int k = 0; k < 3; ++k) out.push_back(p.position[i][k]);
    for (int k = 0; k < 3; ++k) out.push_back(p.velocity[i][k]);
    for (int k = 0; k < 3; ++k) out.push_back(p.angular_velocity[i][k]);
  }
  if (histories) {
    for (const auto& c : s.pair_history()) {
      out.push_back(static_cast<double>(c.id_a));
      out.push_back(static_cast<double>(c.id_b));
      for (int k = 0; k < 3; ++k) out.push_back(c.state.shear[k]);
      for (int k = 0; k < 3; ++k) out.push_back(c.state.roll_torque[k]);
    }
  }
  if (time) out.push_back(s.time());
  return out;
}

inline bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// Index of the first differing double, or -1 when the two are bit-identical (0 if the sizes differ).
inline long first_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(double)) != 0) return static_cast<long>(k);
  return -1;
}

}  // namespace fl::dem::test
