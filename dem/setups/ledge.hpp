// flowlayer DEM — the ledge test of the paper (§2.2, §3.2, Fig. 5, Table 5, Table A.1).
//
// Axes (doc/heap.md): the flow is in the yz plane. The box runs along y from the wooden back
// plate (y = 0) to the hatch (y = length), its height along z (floor at z = 0, gravity -z), and
// it is periodic across x with the width W (the paper's W/D50 = 10, 15.2 mm). The bottom plate
// is perspex. A ledge, a vertical lip of height `ledge_height` standing at y = ledge_position
// (the hatch plane by default), retains a few particle layers on the floor. The hatch is the front
// plate above the ledge (z from ledge_height to height, at y = length); it is lifted along +z
// at `hatch_speed` from t = hatch_time for `hatch_travel`. Particles that leave the box through
// the opening (past y = length + d_max, or below the floor) are removed and counted by
// sim::LedgeRun; the run stops when none has left for `quiet_time` (the paper's rule) or at
// `max_time`. The retained heap is on the side y < ledge_position (Algorithm 1's ledge filter:
// axis y, sign -1).
//
// Values the paper does not give are chosen here and documented in datasets/setups/ledge.toml
// and doc/heap.md: ledge height 8 mm (about five D50 layers: "a few particle layers"), ledge
// in the hatch plane (the fixed lower part of the front plate), hatch speed 1 m/s over 150 mm ("rapidly"; fully open in
// 0.15 s, above the final heap everywhere), wood and perspex friction.
#pragma once

#include "dem/factory.hpp"
#include "dem/system.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace fl::dem {

struct LedgeParams {
  // Geometry (Fig. 5).
  double length = 0.183;  ///< [m] along y, back plate (y = 0) to hatch (y = length)
  double height = 0.250;  ///< [m] along z
  double width = 0.0152;  ///< [m] periodic along x (W/D50 = 10 with D50 = 1.52 mm, Fig. 5)
  /// Chosen (the paper gives none): a lip of ~5 D50 retains "a few particle layers".
  double ledge_height = 0.008;  ///< [m]
  /// Chosen: 0, the ledge is the fixed lower part of the front plate, in the hatch plane
  /// (y = length - ledge_inset; > 0 sets it back into the box).
  double ledge_inset = 0.0;  ///< [m]
  // Particles (Tables 3, 4, 5).
  Psd psd = Psd::paper_nabh4();
  Material particle{"NaBH4", 1047.0, 33e6, 0.227};
  double fill_mass = 0.289;   ///< [kg] (Table 5)
  double fill_rate = 0.304;   ///< [kg/s] (Table 5: ~1 s generation)
  double fill_bottom = 0.08;  ///< [m] lowest z of the insertion box (particles rain onto the bed)
  double fill_speed = 0.5;    ///< [m/s] downward speed of inserted particles
  // Walls (handbook bulk properties; the particle's G dominates E*).
  Material wood{"wood", 600.0, 0.6e9, 0.3};
  Material perspex{"perspex", 1190.0, 1.1e9, 0.37};
  Material steel{"stainless steel", 7900.0, 77e9, 0.29};  ///< the hatch and the ledge lip
  Interaction particle_particle{0.5, 0.643, 0.284};       ///< the paper's verified set (§4.2)
  /// NaBH4-wood (the back plate): the paper's ref. [8] is not reproduced; mu_s = 0.5 (a typical
  /// granular-on-wood value), mu_r = 0.01 (the EDEM default the paper keeps for walls, §3.4).
  Interaction particle_wood{0.5, 0.5, 0.01};
  /// NaBH4-perspex (floor): mu_s = 0.4, mu_r = 0.01 (see datasets/setups/incline.toml).
  Interaction particle_perspex{0.5, 0.4, 0.01};
  /// NaBH4-steel (hatch, ledge lip): mu_s = 0.5, mu_r = 0.01 (as the drum's steel).
  Interaction particle_steel{0.5, 0.5, 0.01};
  // Protocol (Table 5, Table A.1).
  double settle_time = 1.0;        ///< [s] after the fill time
  double hatch_time = 2.0;         ///< [s] the hatch starts to open ("rapidly opens after 2 s")
  double hatch_speed = 1.0;        ///< [m/s] chosen
  double hatch_travel = 0.15;      ///< [m] chosen: opening of 150 mm (the fill is ~165 mm high)
  double quiet_time = 1.0;         ///< [s] stop when no particle has left for this long (§3.2)
  double max_time = 30.0;          ///< [s] cap (the paper's runs took < 10 to > 20 s)
  double timestep_fraction = 0.4;  ///< of the Rayleigh time of the smallest particle (Table 5)
  ContactLaw law;
  std::uint64_t seed = 1;
  int threads = 0;

  [[nodiscard]] double fill_time() const { return fill_mass / fill_rate; }
  [[nodiscard]] double ledge_position() const { return length - ledge_inset; }
  /// Time at which the hatch is fully open.
  [[nodiscard]] double hatch_open_time() const { return hatch_time + hatch_travel / hatch_speed; }
  /// Throws std::invalid_argument naming the field and value for impossible values.
  void validate() const;
};

/// The paper's D50 behind "W/D50 = 10 <-> 15.2 mm" (Fig. 5).
inline constexpr double kLedgeD50 = 1.52e-3;

struct LedgeSim {
  std::unique_ptr<System> system;
  std::unique_ptr<Factory> factory;
  LedgeParams params;
  int floor = -1, back_plate = -1, ledge = -1, hatch = -1;
};

/// Build the ledge box (walls, materials, interactions, time step) and its filling factory.
LedgeSim build_ledge(const LedgeParams& p);

/// Flags the particles that are out of the box (past y = length + d_max, or below z = -d_max):
/// those a ledge run removes and counts (sim::LedgeRun).
[[nodiscard]] std::vector<char> ledge_leavers(const System& sys, const LedgeParams& p);

}  // namespace fl::dem
