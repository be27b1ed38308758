// flowlayer DEM — particle size distribution and the dynamic particle factory.
//
// A PSD is given as diameter scale factors times a base diameter with mass fractions (paper
// Table 4). The factory inserts particles at a mass rate inside a region, without overlaps,
// from a seeded RNG. Sizes follow the mass fractions exactly in the limit of many particles:
// each new particle is taken from the class that is most particles behind its target
// (deterministic largest-deficit rule), so even the rare large classes are represented.
#pragma once

#include "dem/state.hpp"
#include "dem/system.hpp"

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace fl::dem {

struct PsdClass {
  double scale = 1.0;          ///< diameter = scale * base_diameter
  double mass_fraction = 1.0;  ///< of the total mass (normalised on use)
};

struct Psd {
  double base_diameter = 0.0;  ///< [m]
  std::vector<PsdClass> classes;
  /// Throws std::invalid_argument naming the class and value.
  void validate() const;
  [[nodiscard]] double min_diameter() const;
  [[nodiscard]] double max_diameter() const;
  /// Expected number of particles of each class in `total_mass` of material of `density`.
  [[nodiscard]] std::vector<double> expected_counts(double total_mass, double density) const;
  /// The paper's NaBH4 PSD (Table 4), base diameter 1.862 mm (Table 3).
  static Psd paper_nabh4();
};

/// Where particles are born: an axis-aligned box, optionally intersected with the inside of a
/// cylinder (for filling a drum), keeping each sphere wholly inside. Along a periodic axis that
/// the box spans completely, particles are born anywhere (the box does not cut them), and they
/// overlap neither particles nor their periodic images.
struct InsertionRegion {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  std::optional<Vec3> cylinder_point;  ///< if set: also inside the cylinder
  Vec3 cylinder_axis = Vec3::UnitY();
  double cylinder_radius = 0.0;
  [[nodiscard]] bool contains(const Vec3& x, double r) const;
};

struct FactoryConfig {
  Psd psd;
  double total_mass = 0.0;  ///< [kg]
  double mass_rate = 0.0;   ///< [kg/s]
  double t_start = 0.0;     ///< [s]
  InsertionRegion region;
  int material = 0;
  Vec3 velocity = Vec3::Zero();  ///< initial velocity of inserted particles
  double interval = 0.005;       ///< [s] between insertion events
  int max_attempts = 500;        ///< placement trials per particle per event
  std::uint64_t seed = 1;
};

class Factory {
 public:
  explicit Factory(FactoryConfig cfg);
  /// Insert the particles due by the system's current time. Returns how many were inserted.
  std::size_t insert_due(System& sys);
  /// True once the total mass has been inserted.
  [[nodiscard]] bool done() const { return st_.done; }
  /// Time of the next insertion event: insert_due() inserts nothing while time + 1e-12 is below it.
  [[nodiscard]] double next_event() const { return st_.next_event; }
  [[nodiscard]] double inserted_mass() const { return st_.inserted_mass; }
  [[nodiscard]] std::size_t inserted_count() const { return st_.inserted_count; }
  [[nodiscard]] const std::vector<double>& inserted_mass_per_class() const { return st_.class_mass; }
  /// Time at which all mass is due (t_start + total/rate).
  [[nodiscard]] double end_time() const { return cfg_.t_start + cfg_.total_mass / cfg_.mass_rate; }
  /// Particles that could not be placed at the last event (region too crowded).
  [[nodiscard]] std::size_t backlog() const { return st_.backlog; }
  [[nodiscard]] const FactoryConfig& config() const { return cfg_; }
  /// The factory's progress and RNG, for checkpoints; restore() continues exactly.
  [[nodiscard]] FactoryState state() const;
  /// Throws std::invalid_argument if the state does not fit this factory's PSD.
  void restore(const FactoryState& s);
  /// Mark the filling as finished (a run that starts from a stored bed).
  void mark_done() { st_.done = true; }

 private:
  int next_class() const;
  FactoryConfig cfg_;
  std::mt19937_64 rng_;
  std::vector<double> class_particle_mass_, class_fraction_;
  FactoryState st_;  ///< progress (st_.rng is only filled by state())
};

}  // namespace fl::dem
