// flowlayer DEM — the rotating drum of the paper (§2.2, §3.3, Fig. 6, Table 7).
//
// Axes: drum axis along y through the origin, cross-section in xz, gravity -z. The drum
// turns with omega > 0 about +y, so the wall at the bottom moves toward -x, the bed is lifted
// on the -x side and the flowing layer runs toward +x and down (V_x >= 0, V_z <= 0 as
// Algorithm 1's drum filter expects). The front and back plates turn with the drum (they are
// part of the instrument) or, with EndPlates::Static, stay fixed while the shell turns.
#pragma once

#include "dem/factory.hpp"
#include "dem/system.hpp"

#include <memory>
#include <string>

namespace fl::dem {

/// The drum's front and back plates: turning with the shell (the paper's instrument) or fixed
/// (instruments whose glass end plates do not rotate).
enum class EndPlates { Turning, Static };

struct DrumParams {
  // Geometry (Fig. 6).
  double diameter = 0.084;  ///< [m]
  double width = 0.020;     ///< [m] between the plates
  EndPlates end_plates = EndPlates::Turning;
  // Particles (Tables 3, 4, 7).
  Psd psd = Psd::paper_nabh4();
  Material particle{"NaBH4", 1047.0, 33e6, 0.227};
  double fill_mass = 0.0275;  ///< [kg]
  double fill_rate = 0.0275;  ///< [kg/s]
  // Walls. Steel and glass bulk properties are handbook values; the particle G dominates E*.
  Material drum_wall{"stainless steel", 7900.0, 77e9, 0.29};
  Material plates{"glass", 2500.0, 26e9, 0.22};
  // Interactions: particle-particle = the paper's validated [mu_s, mu_r] = [0.643, 0.284].
  Interaction particle_particle{0.5, 0.643, 0.284};
  /// NaBH4-steel: the paper takes it from its ref. [25], not reproduced; we use mu_s = 0.5
  /// (a typical granular-on-stainless value) and the EDEM default rolling friction 0.01.
  Interaction particle_drum{0.5, 0.5, 0.01};
  /// NaBH4-glass: §3.3 gives 0.5 / 0.001 (the calibration runs); §5.4 says zero. We follow §3.3.
  Interaction particle_plates{0.5, 0.5, 0.001};
  // Protocol (Table 7): fill, settle, rotate.
  double fill_time = 1.0;       ///< [s] generation time (fill_mass / fill_rate)
  double settle_time = 1.0;     ///< [s] after filling
  double rotation_time = 20.0;  ///< [s]
  double rpm = 60.0;
  double spin_up_time = 0.0;       ///< [s] linear ramp of omega (0 = impulsive start)
  double timestep_fraction = 0.6;  ///< of the Rayleigh time of the smallest particle
  double skin_fraction = 0.25;     ///< Verlet skin as a fraction of the smallest diameter
  double outer_skin_factor = 4.0;  ///< two-level neighbour lists' outer skin / skin (1 = off)
  ContactLaw law;
  std::uint64_t seed = 1;
  int threads = 0;

  [[nodiscard]] double rotation_start() const { return fill_time + settle_time; }
  [[nodiscard]] double end_time() const { return rotation_start() + rotation_time; }
  [[nodiscard]] double omega() const { return rpm * 2.0 * M_PI / 60.0; }
  /// Throws std::invalid_argument naming the field and value for impossible values.
  void validate() const;
};

struct DrumSim {
  std::unique_ptr<System> system;
  std::unique_ptr<Factory> factory;
  DrumParams params;
  int drum_wall = -1, front_plate = -1, back_plate = -1;
};

/// Build the drum system (walls, materials, interactions, time step) and its filling factory.
DrumSim build_drum(const DrumParams& p);

}  // namespace fl::dem
