#include "sim/snapshot.hpp"

#include "sim/wall_mesh.hpp"

#include <fmt/core.h>

#include <string>

namespace fl::sim {

void print_contact_resolution(const dem::System& sys) {
  const dem::ContactResolution& r = sys.contact_resolution();
  const double limit = sys.resolution_limit();
  // The limit is the explicit stability limit of a sustained contact; brief peaks past it come
  // with every filling (the paper protocol reaches 0.84-0.99 with model C) and are tolerated up
  // to 1.5x, past which the run warns.
  const std::string bound = fmt::format("stable limit {:.2f} for a sustained contact", limit);
  const std::string verdict =
      r.omega_dt <= limit ? fmt::format("within the stable range ({})", bound)
      : r.omega_dt <= 1.5 * limit
          ? fmt::format("past the {}, within the 1.5x ({:.3g}) tolerated for brief peaks", bound, 1.5 * limit)
          : fmt::format("NOT within the stable range: past 1.5x ({:.3g}) the {}", 1.5 * limit, bound);
  fmt::print("  resolution       stiffest contact omega_n dt = {:.3f} at t = {:.4g} s: {}\n", r.omega_dt, r.time,
             verdict);
  if (r.omega_dt > 1.5 * limit)
    fmt::print(stderr,
               "flowlayer simulate: warning: the time step resolves the stiffest contacts poorly: {}. Small "
               "particles held past the limit spin up (doc/dem.md, \"Contact resolution\"); lower "
               "--timestep-fraction if the run shows fast particles\n",
               sys.describe_resolution());
}

analysis::Frame snapshot(const dem::System& sys, const analysis::SetupMeta& setup, const FrameFields& fields) {
  const dem::Particles& p = sys.particles();
  analysis::Frame f;
  f.resize(p.size(), true);
  f.time = sys.time();
  f.step = sys.step_count();
  f.setup = setup;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    f.id[i] = p.id[i];
    f.position.row(k) = p.position[i].transpose();
    f.velocity.row(k) = p.velocity[i].transpose();
    f.angular_velocity->row(k) = p.angular_velocity[i].transpose();
    f.diameter[k] = 2.0 * p.radius[i];
    f.mass[k] = p.mass[i];
    f.material[i] = p.material[i];
  }
  if (fields.force) {
    f.force.emplace(static_cast<Eigen::Index>(p.size()), 3);
    for (std::size_t i = 0; i < p.size(); ++i) f.force->row(static_cast<Eigen::Index>(i)) = p.force[i].transpose();
  }
  if (fields.contacts) f.contacts = contact_counts(sys);
  if (!sys.walls().empty()) f.walls = wall_mesh(sys.walls(), f.time);
  return f;
}

}  // namespace fl::sim
