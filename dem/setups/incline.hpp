// flowlayer DEM — the inclined surface test of the paper (§2.2, §3.4, Figs. 3 and 7, Tables 9, 10).
//
// Axes (doc/heap.md): the flow is in the xz plane, toward +x; the channel's width is along y,
// centred on y = 0; gravity -z. At t = 0 (untilted) the bottom plate is the plane z = 0. The
// top bin spans x in [-bin_length, 0] with the aluminium hatch at x = 0; segment 1 of the
// channel spans [0, segment1_length] (width segment1_width), segment 2 the next segment2_length
// (width segment2_width); its end x_end is the exit. The receiving bin is fixed below the exit.
// The bottom plate, the top bin, the channel side walls (everything except the hatch and the
// receiving bin) tilt about the pivot (x_end, 0, -pivot_depth), axis +y, omega > 0 raising the
// top bin (Fig. 7: "the stainless steel surface ... including the side walls and top bin,
// rotates about a pivot located at the outermost point of the triangular support beneath the
// bottom plate"). The hatch is lifted along +z by hatch_travel, clear of the tilting bin.
//
// Materials follow Fig. 7's caption: the whole bottom plate is stainless steel, every other
// wall perspex, the hatch aluminium (§2.2's text gives segment 1 a perspex bottom:
// `segment1_bottom_perspex = true` selects that reading).
//
// Reduction: periodic_width > 0 replaces the channel's finite width by a periodic slice along
// y of that width (no side walls; both segments and both bins the same width; the fill mass
// scaled by periodic_width / bin_width by the caller or the setup file).
#pragma once

#include "dem/factory.hpp"
#include "dem/system.hpp"

#include <memory>
#include <optional>
#include <string>

namespace fl::dem {

struct InclineParams {
  // Geometry (§2.2, Fig. 7); values marked "chosen" are not given by the paper.
  double bin_length = 0.100;             ///< [m] top bin along x
  double bin_width = 0.068;              ///< [m] top bin along y
  double bin_height = 0.200;             ///< [m] chosen: holds the ~0.12 m fill with room to tilt
  double segment1_length = 0.200;        ///< [m]
  double segment1_width = 0.068;         ///< [m]
  double segment2_length = 0.212;        ///< [m]
  double segment2_width = 0.074;         ///< [m]
  double side_wall_height = 0.120;       ///< [m] chosen: above the Psi_1 heap at the hatch
  double receiver_length = 0.120;        ///< [m] along x
  double receiver_width = 0.098;         ///< [m] along y
  double receiver_depth = 0.100;         ///< [m] chosen
  double receiver_drop = 0.030;          ///< [m] chosen: rim below the (untilted) bottom plate
  double receiver_offset = -0.010;       ///< [m] chosen: upstream rim at x_end + offset (under the exit)
  double pivot_depth = 0.020;            ///< [m] chosen: pivot below the exit edge of the bottom plate
  bool segment1_bottom_perspex = false;  ///< false: Fig. 7's caption (all-steel bottom plate)
  double periodic_width = 0.0;           ///< [m] > 0: periodic slice along y (reduction)
  // Particles (Tables 3, 4, 9).
  Psd psd = Psd::paper_nabh4();
  Material particle{"NaBH4", 1047.0, 33e6, 0.227};
  double fill_mass = 0.5;     ///< [kg]
  double fill_rate = 1.0;     ///< [kg/s]
  double fill_bottom = 0.06;  ///< [m] lowest z of the insertion box in the top bin
  double fill_speed = 0.5;    ///< [m/s]
  // Walls (handbook bulk properties).
  Material steel{"stainless steel", 7900.0, 77e9, 0.29};
  Material perspex{"perspex", 1190.0, 1.1e9, 0.37};
  Material aluminium{"aluminium", 2700.0, 26e9, 0.33};
  Interaction particle_particle{0.5, 0.643, 0.284};
  /// Wall friction: the paper takes mu_s from its ref. [8] (ring shear wall-friction tests), not
  /// reproduced. Chosen: steel 0.5, perspex 0.4, aluminium 0.5 (typical granular-on-wall
  /// values); rolling 0.01 on all walls except 0.3 on the steel surface (§3.4).
  Interaction particle_steel{0.5, 0.5, 0.3};
  Interaction particle_perspex{0.5, 0.4, 0.01};
  Interaction particle_aluminium{0.5, 0.5, 0.01};
  // Protocol (Table 9).
  double settle_time = 1.5;     ///< [s] after generation
  double hatch_speed = 1.0;     ///< [m/s] chosen
  double hatch_travel = 0.6;    ///< [m] chosen: clear of the bin at full tilt
  double hatch_settle = 2.0;    ///< [s] after the hatch starts to lift (Table 9)
  double tilt_rate_deg = 1.90;  ///< [deg/s] 0.556 or 1.90
  /// Tilt angle reached [deg]: Table 9's 21 s at 1.90 deg/s = 39.9 deg. The slow rate needs
  /// 71.8 s to get there (21 s would only reach 11.7 deg, below Psi_2 = 14.4 deg).
  double tilt_angle_deg = 39.9;
  double after_tilt = 5.0;         ///< [s] after the tilt stops (Table 9: 30 s in total at 1.9 deg/s)
  double timestep_fraction = 0.6;  ///< of the Rayleigh time (Table 9)
  ContactLaw law;
  std::uint64_t seed = 1;
  int threads = 0;

  [[nodiscard]] double fill_time() const { return fill_mass / fill_rate; }
  [[nodiscard]] double hatch_time() const { return fill_time() + settle_time; }
  [[nodiscard]] double tilt_start() const { return hatch_time() + hatch_settle; }
  [[nodiscard]] double tilt_time() const { return tilt_angle_deg / tilt_rate_deg; }
  [[nodiscard]] double tilt_end() const { return tilt_start() + tilt_time(); }
  [[nodiscard]] double end_time() const { return tilt_end() + after_tilt; }
  [[nodiscard]] double x_end() const { return segment1_length + segment2_length; }
  [[nodiscard]] Vec3 pivot() const { return {x_end(), 0.0, -pivot_depth}; }
  /// Tilt angle at time t [deg].
  [[nodiscard]] double tilt_deg(double t) const;
  /// Receiving bin: x range, y half width, floor z, rim z.
  [[nodiscard]] double receiver_x0() const { return x_end() + receiver_offset; }
  [[nodiscard]] double receiver_x1() const { return receiver_x0() + receiver_length; }
  [[nodiscard]] double receiver_floor() const { return -receiver_drop - receiver_depth; }
  void validate() const;
};

struct InclineSim {
  std::unique_ptr<System> system;
  std::unique_ptr<Factory> factory;
  InclineParams params;
  int hatch = -1;
  int bottom = -1;  ///< the first bottom-plate wall (tilting)
};

InclineSim build_incline(const InclineParams& p);

/// Where a particle is: in the top bin / channel (on the tilting surface), in the receiving
/// bin, or lost (anywhere else below the receiving bin's floor or outside every part).
enum class InclinePlace { Surface, Receiver, Lost };
/// Classify a position at time t (uses the surface pose at t).
InclinePlace incline_place(const InclineParams& p, const Vec3& x, double t);
/// Position in the surface frame (the untilted coordinates) of a lab position at time t.
Vec3 to_surface_frame(const InclineParams& p, const Vec3& x, double t);

}  // namespace fl::dem
