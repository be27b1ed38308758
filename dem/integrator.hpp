// flowlayer DEM — velocity Verlet per particle: the half kicks and the drift.
//
// One definition for the separate opening pass (System::kick_drift) and the pass fused into the
// force reduction (closing kick, then the next step's opening kick and drift), so all do the same
// arithmetic. Defined here, inline, so that the per-particle loops of the pass inline it.
#pragma once

#include "dem/neighbours.hpp"
#include "dem/particles.hpp"
#include "dem/vec.hpp"

#include <cstddef>

namespace fl::dem {

struct SystemConfig;

namespace detail {

/// The half kick v += dt/2 a (used for both half kicks of a step) and the drift with the
/// rebuild test (has the particle moved more than skin/2 since the list's build?).
struct Drift {
  Vec3* x;
  Vec3* v;
  Vec3* w;
  const Vec3* f;
  const Vec3* t;
  const double* m;
  const double* inertia;
  double dt, h;
  Vec3 g;
  Domain dom;
  bool periodic;
  bool list_ok;
  const Vec3* xb;
  double lim2;

  void kick(std::size_t i) const {
    v[i] += h * (f[i] / m[i] + g);
    w[i] += (h / inertia[i]) * t[i];
  }
  /// Opening half kick and drift; returns 1 if particle i is now beyond skin/2 of its build position.
  [[nodiscard]] int operator()(std::size_t i) const {
    kick(i);
    return move(i);
  }
  /// The closing half kick of a step and the next step's opening half kick and drift: the two
  /// kicks add the same increments (computed once: the same bits as two kick() calls).
  [[nodiscard]] int kick_kick_drift(std::size_t i) const {
    const Vec3 dv = h * (f[i] / m[i] + g);
    const Vec3 dw = (h / inertia[i]) * t[i];
    v[i] = (v[i] + dv) + dv;
    w[i] = (w[i] + dw) + dw;
    return move(i);
  }

 private:
  [[nodiscard]] int move(std::size_t i) const {
    x[i] += dt * v[i];
    if (periodic) dom.wrap(x[i]);
    if (!list_ok) return 0;
    const Vec3 d = periodic ? dom.delta(x[i], xb[i]) : Vec3(x[i] - xb[i]);
    return d.squaredNorm() > lim2 ? 1 : 0;
  }
};

/// The integrator over the particles' arrays, with the list's build positions for the rebuild test.
[[nodiscard]] Drift make_drift(Particles& p, const SystemConfig& cfg, const NeighbourList& nl, double dt);

}  // namespace detail
}  // namespace fl::dem
