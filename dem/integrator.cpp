#include "dem/integrator.hpp"

#include "dem/system.hpp"

namespace fl::dem::detail {

Drift make_drift(Particles& p, const SystemConfig& cfg, const NeighbourList& nl, double dt) {
  const Domain& dom = cfg.domain;
  return Drift{p.position.data(),
               p.velocity.data(),
               p.angular_velocity.data(),
               p.force.data(),
               p.torque.data(),
               p.mass.data(),
               p.inertia.data(),
               dt,
               0.5 * dt,
               cfg.gravity,
               dom,
               dom.periodic[0] || dom.periodic[1] || dom.periodic[2],
               nl.builds() > 0 && nl.build_positions().size() == p.size(),
               nl.build_positions().data(),
               0.25 * nl.skin() * nl.skin()};
}

}  // namespace fl::dem::detail
