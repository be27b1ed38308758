// flowlayer — seeded synthetic frames with known answers, for tests and benchmarks.
//
// Every generator is deterministic for a given seed (its own 64-bit generator; no <random>
// distributions, so the frames are identical across standard libraries).
//
// Incline geometry (xz plane): the slope makes angle theta0 with the horizontal and the flow
// runs down it towards +x: tangent t = (cos theta0, 0, -sin theta0), upward normal
// n = (sin theta0, 0, cos theta0). A particle at slope coordinate a (along t), depth coordinate
// nu (along n; nu = 0 at the bottom of the flowing layer) and y sits at a t + nu n + y e_y.
// Algorithm 1 then finds theta = -theta0.
//
// Bagnold profile (notes/physics-facts.md §5): u(nu) = u_s f(nu / h), f(s) = 1 - (1 - s)^{3/2},
// u_s = (2/3) (I0 / d) sqrt(g h^3 cos theta0). Its depth average is (3/5) u_s, which is where the
// 5/2 of eq. 14 comes from: for the whole flowing layer eq. 14 gives back I0. A speed interval
// [a, b] of u / u_s selects the band s in [s(a), s(b)], s(v) = 1 - (1 - v)^{2/3}.
#pragma once

#include "analysis/frame.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fl::analysis::synthetic {

/// SplitMix64-seeded xoshiro256** with uniform doubles in [0, 1).
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  double uniform();                      ///< [0, 1)
  double uniform(double lo, double hi);  ///< [lo, hi)

 private:
  std::uint64_t s_[4];
};

/// f(s) = 1 - (1 - s)^{3/2}, the Bagnold shape (s = nu / h in [0, 1]).
double bagnold_shape(double s);
/// The inverse: the depth fraction where f = v.
double bagnold_depth(double v);
/// u_s = (2/3) (I0 / d) sqrt(g h^3 cos theta0).
double bagnold_surface_speed(double inertial, double d, double h, double theta0, double gravity = 9.81);

struct InclineParams {
  double theta0 = 0.4363323129985824;  ///< [rad] slope angle (25 deg)
  double h0 = 0.02;                    ///< [m] flowing-layer thickness (at the middle of the slope)
  double bed = 0.01;                   ///< [m] static bed below the layer (speed 0)
  double length = 0.2;                 ///< [m] slope length covered, a in [0, length)
  double width = 0.02;                 ///< [m] out-of-plane extent, y in [0, width)
  double d = 0.001;                    ///< [m] particle diameter (mean)
  double d_spread = 0.0;               ///< relative half-width of a uniform diameter spread
  double inertial = 0.01;              ///< I0, sets u_s through the Bagnold relation
  double gravity = 9.81;
  std::size_t n_layer = 20000;  ///< particles in the flowing layer, uniform in (a, nu / h, y)
  std::size_t n_bed = 5000;     ///< particles in the static bed
  /// Relative thickness change along the flow: h(a) = h0 (1 + taper (a / length - 1/2)).
  double taper = 0.0;
  /// Random velocity fluctuation: each component gets + fluctuation * u_s * U(-1, 1).
  double fluctuation = 0.0;
  /// Optional fast sublayer on top of the layer: nu in [h, h + sub_thickness), speed
  /// sub_speed * U(1 - sub_spread, 1) along t.
  double sub_thickness = 0.0;
  double sub_speed = 0.0;
  double sub_spread = 0.1;
  std::size_t n_sub = 0;
  double origin_x = 0.0;  ///< [m] where a = 0 lies (shifts the whole frame)
  double origin_z = 0.0;
};

/// A flowing Bagnold layer over a static bed on an incline (optionally tapered and/or with a
/// fast sublayer). Particles are ordered: layer, then bed, then sublayer. Setup kind "incline".
Frame incline_layer(const InclineParams& p, std::uint64_t seed);

struct DrumParams {
  double radius = 0.042;                      ///< [m] drum inner radius
  double center_x = 0.0;                      ///< [m]
  double center_z = 0.0;                      ///< [m]
  double omega = 0.5;                         ///< [rad/s] solid-body rotation of the bed about +y
  double surface_angle = 0.5235987755982988;  ///< [rad] free surface through the centre (30 deg)
  double layer_thickness = 0.005;             ///< [m] surface layer below the free surface
  double layer_speed = 0.3;                   ///< [m/s] plug speed down the surface, times U(1 - spread, 1)
  double speed_spread = 0.1;
  double width = 0.01;  ///< [m] y extent
  double d = 0.0018;    ///< [m]
  std::size_t n_bed = 20000;
  std::size_t n_layer = 5000;
};

/// A drum-like frame: a bed in solid-body rotation (v = omega e_y x r: up on the -x side)
/// below a surface layer flowing down the free surface towards +x (Vx >= 0, Vz <= 0).
/// Surface tangent t = (cos b, 0, -sin b), upward normal n = (sin b, 0, cos b); the layer is
/// nu in [-layer_thickness, 0] below the surface line through the centre. Setup kind "drum".
/// Particles are ordered: bed, then layer.
Frame drum_frame(const DrumParams& p, std::uint64_t seed);

/// Rotate positions and velocities of the whole frame by `angle` about the y axis through
/// (cx, cz): (x, z) -> (cx + c dx - s dz, cz + s dx + c dz) with c = cos angle, s = sin angle.
/// (Positive angles turn +x towards +z, so a flow angle theta becomes theta + angle.)
void rotate_about_y(Frame& f, double angle, double cx = 0.0, double cz = 0.0);

// ---------------------------------------------------------------------------------------------
// Hidden-effect cases: parameters drawn from the seed, kept away from the assertions
// ---------------------------------------------------------------------------------------------

enum class HiddenEffect {
  Stratified,  ///< a thin fast sublayer over a dense Bagnold bulk (or, when absent, the bulk alone)
  Taper,       ///< the layer thickness changes linearly along the flow (or, when absent, it does not)
};

/// What the generator did. Tests read it only after the analysis has made its decision.
struct HiddenTruth {
  bool present = false;
  double layer_slope = 0.0;      ///< Taper: dh/da of the whole flowing layer (h = h0 at mid-slope)
  double inertial = 0.0;         ///< I0 of the bulk
  double sub_speed_ratio = 0.0;  ///< Stratified: sublayer speed / bulk surface speed
};

struct HiddenCase {
  std::vector<Frame> frames;  ///< independent draws of the same configuration, times 0, 0.1, ...
  HiddenTruth truth;
};

/// Draw a case from `seed`: whether the effect is present (about half the seeds) and its size.
HiddenCase hidden_case(HiddenEffect effect, std::uint64_t seed, std::size_t frames = 4);

}  // namespace fl::analysis::synthetic
