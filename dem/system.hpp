// flowlayer DEM — the system: particles, materials, walls, contact law, and the integrator.
//
// Integration: velocity Verlet for translation and rotation of spheres (half kick, drift,
// forces, half kick), forces evaluated with the half-step velocities, as LIGGGHTS' nve/sphere.
// Forces are accumulated without atomics: each OpenMP thread owns a contiguous block of the
// pair list and its own force buffer, reduced in a fixed order, so a run is bit-for-bit
// reproducible for a fixed thread count. The force pass (dem/force_pass.cpp) is a sequence of
// parts, each in its own file: the pair kernels (pair_kernels.*), the wall contacts
// (wall_contacts.*, wall_reach.*), the threads' work (force_schedule.*), their buffers and
// reduction (thread_buffers.*), the kick and drift (integrator.*), the stiffest contact
// (stiffest.*); the pair arrays follow a rebuild in history_transfer.* and pair_geometry.*.
#pragma once

#include "dem/contact.hpp"
#include "dem/force_schedule.hpp"
#include "dem/integrator.hpp"
#include "dem/material.hpp"
#include "dem/neighbours.hpp"
#include "dem/pair_geometry.hpp"
#include "dem/pair_kernels.hpp"
#include "dem/particles.hpp"
#include "dem/state.hpp"
#include "dem/stiffest.hpp"
#include "dem/thread_buffers.hpp"
#include "dem/wall_contacts.hpp"
#include "dem/wall_reach.hpp"
#include "dem/wall_slots.hpp"
#include "dem/walls.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace fl::dem {

struct SystemConfig {
  Vec3 gravity{0.0, 0.0, -9.81};
  Domain domain;
  ContactLaw law;
  double skin_fraction = 0.25;  ///< Verlet skin as a fraction of the smallest particle diameter
  int sort_every_builds = 20;   ///< re-sort particles by cell every N neighbour builds (0 = never)
  /// Two-level neighbour lists: the grid search runs with this many times the skin and the
  /// builds in between filter its list (the same lists as a search each time; 1 = off). 4 in
  /// the flowing drum: -4.6 % instructions, +4.5-9 % at 2 threads (doc/performance.md).
  double outer_skin_factor = 4.0;
  int threads = 0;  ///< OpenMP threads for the force loop (0 = OpenMP default)
  /// check_stable() fails when a particle moves faster [m/s] (a setup sets a bound well above
  /// its physical speeds; an ejected particle is the signature of a time step too coarse).
  double max_speed = HUGE_VAL;
  /// Use the AVX2 pair kernel where the CPU has it (four contacts per instruction, the same
  /// bits as the scalar kernel; dem/pair_kernel_simd.hpp). The environment variable
  /// FLOWLAYER_SIMD=0 turns it off for every System of a process (for A/B timings).
  bool simd = true;
};

struct StepStats {
  std::size_t pair_contacts = 0;
  std::size_t wall_contacts = 0;
};

class System {
 public:
  static constexpr int kWallSlots = detail::kWallSlots;  ///< simultaneous wall contacts tracked per particle

  explicit System(SystemConfig config);

  // ---- set-up -------------------------------------------------------------------------
  /// Add a material; returns its index. Walls and particles refer to materials by index.
  int add_material(const Material& m);
  /// Interaction between two materials (particle-particle or particle-wall).
  void set_interaction(int a, int b, const Interaction& i);
  int add_wall(Wall w);
  /// Add a solid sphere. Returns its id.
  std::int64_t add_particle(const Vec3& x, const Vec3& v, double radius, int material);
  /// Set the step to `fraction` of the Rayleigh time of the smallest particle that can be
  /// present (r_min given, material given). Throws if fraction is not in (0, 1].
  void set_timestep_fraction(double fraction, double r_min, int material);
  void set_timestep(double dt);

  // ---- running ------------------------------------------------------------------------
  void step();
  /// n steps at once: the same arithmetic in the same order as n calls of step() (the same
  /// bits), with each step's closing half kick and the next step's opening half kick and drift
  /// fused into one per-particle pass and the pair kernel and that pass in one parallel region:
  /// one fork/join per step instead of three. The state between the n steps is not observable.
  void advance(std::int64_t n);
  /// Advance to time t (whole steps).
  void run_until(double t);
  /// Whole steps until time() + dt/2 >= t first holds (the test a driver loop applies to its
  /// events: frames, checkpoints, stops); 0 if it holds now, at most 1e9.
  [[nodiscard]] std::int64_t steps_until(double t) const;

  // ---- access -------------------------------------------------------------------------
  [[nodiscard]] const Particles& particles() const { return p_; }
  Particles& particles_mutable() {
    nlist_.forget_outer();  // (the caller may reorder or replace particles)
    stale_.forces = true;
    stale_.wall_reach = true;
    stale_.pair_geometry = true;
    return p_;
  }
  [[nodiscard]] const std::vector<Wall>& walls() const { return walls_; }
  [[nodiscard]] Wall& wall(int k) {
    stale_.wall_reach = true;
    return walls_[static_cast<std::size_t>(k)];
  }
  [[nodiscard]] const std::vector<Material>& materials() const { return materials_; }
  [[nodiscard]] const InteractionTable& interactions() const { return table_; }
  [[nodiscard]] const SystemConfig& config() const { return cfg_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::int64_t step_count() const { return step_; }
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] const StepStats& last_stats() const { return stats_; }
  /// The stiffest contact since the run started.
  [[nodiscard]] const ContactResolution& contact_resolution() const { return resolution_; }
  /// The explicit stability limit of omega_n dt for this contact law, measured for a loaded
  /// sphere on a wall (see ContactResolution).
  [[nodiscard]] double resolution_limit() const;
  /// "stiffest contact so far: omega_n dt = ... at t = ... (particle ... on wall '...'), stable
  /// below about ..." for messages.
  [[nodiscard]] std::string describe_resolution() const;
  /// The pair kernel the force loop runs: "avx2" (four contacts per instruction) or "scalar";
  /// both give the same bits (see SystemConfig::simd). The AVX2 kernels have no cohesion: with
  /// any interaction's cohesion_energy_density > 0 the scalar ones run.
  [[nodiscard]] const char* pair_kernel() const;
  /// Switch the AVX2 pair kernel on or off (SystemConfig::simd) between steps.
  void set_simd(bool on) { cfg_.simd = on; }
  [[nodiscard]] std::size_t neighbour_builds() const { return nlist_.builds(); }
  /// Grid searches among them (the others filtered the two-level lists' outer list).
  [[nodiscard]] std::size_t neighbour_searches() const {
    return cfg_.outer_skin_factor > 1.0 ? nlist_.outer_builds() : nlist_.builds();
  }
  /// Pairs in the two-level lists' outer list (0 without).
  [[nodiscard]] std::size_t outer_neighbour_pairs() const { return nlist_.outer_pair_count(); }
  [[nodiscard]] std::size_t neighbour_pairs() const { return nlist_.pair_count(); }
  [[nodiscard]] double kinetic_energy() const;
  /// Remove particles flagged true (e.g. those that left the domain). History is kept for
  /// the rest.
  void remove_particles(const std::vector<char>& remove);
  /// Throws std::runtime_error naming the particle if a position/velocity is not finite, a
  /// speed exceeds SystemConfig::max_speed, or an overlap exceeds the given fraction of the
  /// smaller radius (an unstable time step).
  void check_stable(double max_overlap_fraction = 0.5) const;

  /// A live pair contact's history keyed by particle ids (id_a < id_b; the state is "a
  /// relative to b"). Used to check history transfer and to write checkpoints.
  struct ContactRecord {
    std::int64_t id_a = 0, id_b = 0;
    ContactState state;
  };
  [[nodiscard]] std::vector<ContactRecord> pair_history() const;
  /// Rebuild the neighbour list now (optionally re-sorting particles by cell).
  void rebuild_neighbours_now(bool sort);

  // ---- checkpoints ----------------------------------------------------------------------
  /// The full dynamic state for a checkpoint. Taking it changes nothing: a run restored from
  /// it continues bit-for-bit like this one (same setup and thread count).
  [[nodiscard]] SystemState checkpoint() const;
  /// Replace particles, histories, time and step by `s`. The system must have been set up
  /// (materials, walls, interactions) as the one that wrote the state. With use_forces the
  /// stored forces are kept (an exact restart, dt must be equal); otherwise they are
  /// recomputed on the next step (e.g. a particle bed reused with other contact parameters).
  /// Throws std::invalid_argument naming the field on an inconsistent state.
  void restore(const SystemState& s, bool use_forces);

 private:
  /// SystemConfig::simd, unless some interaction has cohesion (the AVX2 kernels have none).
  [[nodiscard]] bool simd_allowed() const { return cfg_.simd && !table_.any_cohesion(); }
  void prepare();
  [[nodiscard]] int active_threads() const;
  void rebuild_neighbours(bool force_sort = false);
  /// Forces and torques of the current state; with kick, also the closing half kick
  /// v += dt/2 a (fused into the per-particle reduction pass); with drift (needs kick), also
  /// the next step's opening half kick and drift. Returns whether that drift moved a particle
  /// far enough that the list must be rebuilt (always false without drift). (dem/force_pass.cpp)
  bool compute_forces(bool kick, bool drift = false);
  /// The opening half kick and drift of a step as its own pass; returns whether the list must
  /// be rebuilt before the forces.
  bool kick_drift();
  // The parts of compute_forces (dem/force_pass.cpp).
  void prepare_pass(int nthreads);
  [[nodiscard]] detail::PairRows pair_inputs();
  [[nodiscard]] detail::WallInputs wall_inputs();
  std::size_t run_kernels(detail::PairKernel kernel, const detail::PairRows& rows, int nthreads,
                          detail::ForceSchedule::Claimer& claimer);
  int pass_chunk(std::size_t ck, int nthreads, detail::WallContacts& wall_pass, const detail::Drift& drift_one,
                 bool kick, bool drift);
  /// The histories of the old list carried onto the new one (detail::transfer_history).
  void transfer_history(const std::vector<std::uint32_t>& old_i, const std::vector<std::uint32_t>& old_j,
                        const std::vector<ContactState>& old_state, const std::vector<std::size_t>* inverse);

  /// What must be recomputed before the next force pass (true: stale).
  struct Stale {
    bool setup = true;          ///< pair constants, thread buffers, walls' poses (prepare())
    bool forces = true;         ///< the particles' forces are not those of their state
    bool neighbours = true;     ///< the list must be rebuilt before the next pass
    bool wall_reach = true;     ///< which particles each wall can touch (detail::WallReach)
    bool pair_geometry = true;  ///< the listed pairs' geometry (detail::PairGeometry)
    bool work_split = true;     ///< the rows' split among threads and the pass's chunks
  };

  SystemConfig cfg_;
  Particles p_;
  std::vector<Material> materials_;
  InteractionTable table_;
  std::vector<PairConstants> pair_constants_;  // [n_mat * n_mat]
  std::vector<Wall> walls_;
  NeighbourList nlist_;
  std::vector<ContactState> pair_state_;         // parallel to the neighbour list
  std::vector<std::uint8_t> pair_touch_;         // parallel: 1 while the pair's history may be non-zero
  std::vector<detail::PairGeometry> pair_geom_;  // parallel to the neighbour list
  using WallSlot = detail::WallSlot;
  detail::WallSlotTable wall_slots_;  // kWallSlots per particle in reach of a wall
  detail::WallReach wall_reach_;
  detail::ThreadBuffers buffers_;
  detail::ForceSchedule schedule_;
  detail::StiffestContacts stiffest_;
  Stale stale_;
  double time_ = 0.0;
  double dt_ = 0.0;
  std::int64_t step_ = 0;
  std::int64_t next_id_ = 0;
  StepStats stats_;
  ContactResolution resolution_;
};

}  // namespace fl::dem
