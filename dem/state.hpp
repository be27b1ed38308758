// flowlayer DEM — the complete dynamic state of a System (and of a Factory), for checkpoints,
// restarts and reusable particle beds. Plain data: file formats live in tools/checkpoint.*.
//
// A state holds what velocity Verlet carries from one step to the next: positions,
// velocities, angular velocities, the forces and torques of the last evaluation, the contact
// histories (pairs keyed by particle ids, walls by particle and wall index), time, step, the
// positions at the last neighbour build and the build counter (it schedules the re-sort). Walls need no state: their
// poses are closed-form functions of time.
#pragma once

#include "dem/contact.hpp"
#include "dem/particles.hpp"
#include "dem/vec.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace fl::dem {

struct SystemState {
  double time = 0.0;
  std::int64_t step = 0;
  double dt = 0.0;
  std::int64_t next_id = 0;
  std::uint64_t neighbour_builds = 0;
  /// The particles in storage order; force/torque hold the last evaluation when has_forces.
  Particles particles;
  /// Positions at the last neighbour build (empty: none valid); restore() rebuilds the same list.
  std::vector<Vec3> build_position;
  bool has_forces = false;  ///< particles.force/torque are valid (exact restart)
  // Contact histories.
  struct PairRecord {
    std::int64_t id_a = 0, id_b = 0;  ///< id_a < id_b; the state is "a relative to b"
    ContactState state;
  };
  std::vector<PairRecord> pairs;
  struct WallRecord {
    std::int64_t id = 0;     ///< particle id
    std::int32_t wall = -1;  ///< wall index
    std::int32_t slot = 0;   ///< which of the particle's wall slots holds it
    ContactState state;
  };
  std::vector<WallRecord> walls;
  [[nodiscard]] std::size_t size() const { return particles.size(); }
};

struct FactoryState {
  std::string rng;  ///< std::mt19937_64 state as written by operator<<
  std::vector<double> class_mass;
  std::vector<std::uint64_t> class_count;
  double inserted_mass = 0.0;
  std::uint64_t inserted_count = 0;
  double next_event = 0.0;
  bool done = false;
  std::uint64_t backlog = 0;
};

}  // namespace fl::dem
