#include "dem/setups/drum.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fl::dem {

namespace {
void require(bool ok, const std::string& field, double value, const char* need) {
  if (!ok) throw std::invalid_argument("drum setup: " + field + " = " + std::to_string(value) + " (" + need + ")");
}
}  // namespace

void DrumParams::validate() const {
  require(diameter > 0.0 && std::isfinite(diameter), "diameter", diameter, "need > 0 m");
  require(width > 0.0 && std::isfinite(width), "width", width, "need > 0 m");
  require(fill_mass > 0.0, "fill_mass", fill_mass, "need > 0 kg");
  require(fill_rate > 0.0, "fill_rate", fill_rate, "need > 0 kg/s");
  require(fill_time >= 0.0, "fill_time", fill_time, "need >= 0 s");
  require(settle_time >= 0.0, "settle_time", settle_time, "need >= 0 s");
  require(rotation_time >= 0.0, "rotation_time", rotation_time, "need >= 0 s");
  require(std::isfinite(rpm), "rpm", rpm, "need a finite speed");
  require(spin_up_time >= 0.0, "spin_up_time", spin_up_time, "need >= 0 s");
  require(timestep_fraction >= 0.01 && timestep_fraction <= 1.0, "timestep_fraction", timestep_fraction,
          "need 0.01 <= fraction <= 1 of the Rayleigh time (below 1 % a run takes over 40 times the paper's steps)");
  require(skin_fraction > 0.0 && skin_fraction <= 2.0, "skin_fraction", skin_fraction,
          "need 0 < skin <= 2 smallest diameters");
  require(outer_skin_factor >= 1.0 && outer_skin_factor <= 10.0, "outer_skin_factor", outer_skin_factor,
          "need 1 <= factor <= 10 (1 = no two-level neighbour lists)");
  psd.validate();
  require(psd.max_diameter() < 0.5 * width, "psd max diameter", psd.max_diameter(), "must fit the drum width");
  particle.validate();
  drum_wall.validate();
  plates.validate();
  particle_particle.validate("particle-particle");
  particle_drum.validate("particle-drum");
  particle_plates.validate("particle-plates");
}

DrumSim build_drum(const DrumParams& p) {
  p.validate();
  const double R = 0.5 * p.diameter, hw = 0.5 * p.width;
  const double margin = 2.0 * p.psd.max_diameter();
  SystemConfig cfg;
  cfg.domain.lo = Vec3(-R - margin, -hw - margin, -R - margin);
  cfg.domain.hi = Vec3(R + margin, hw + margin, R + margin);
  cfg.law = p.law;
  cfg.threads = p.threads;
  cfg.skin_fraction = p.skin_fraction;
  cfg.outer_skin_factor = p.outer_skin_factor;
  // No particle in the drum moves much faster than a free fall across it (sqrt(2 g D) = 1.3 m/s)
  // or the wall (omega R = 0.26 m/s at 60 rpm); ten times the larger is an ejected particle.
  cfg.max_speed = 10.0 * std::max(std::sqrt(2.0 * 9.81 * p.diameter), p.omega() * R);
  DrumSim sim;
  sim.params = p;
  sim.system = std::make_unique<System>(cfg);
  System& s = *sim.system;
  const int mp = s.add_material(p.particle);
  const int md = s.add_material(p.drum_wall);
  const int mg = s.add_material(p.plates);
  s.set_interaction(mp, mp, p.particle_particle);
  s.set_interaction(mp, md, p.particle_drum);
  s.set_interaction(mp, mg, p.particle_plates);

  const Schedule omega = p.spin_up_time > 0.0
                             ? Schedule::ramp(p.rotation_start(), p.rotation_start() + p.spin_up_time, p.omega())
                             : Schedule::step(p.rotation_start(), p.omega());
  const Kinematics turn = Kinematics::rotation(Vec3::Zero(), Vec3::UnitY(), omega);
  const Kinematics plates = p.end_plates == EndPlates::Turning ? turn : Kinematics::fixed();
  sim.drum_wall = s.add_wall(Wall::cylinder("drum", Vec3::Zero(), Vec3::UnitY(), R, hw, md).with_motion(turn));
  sim.front_plate = s.add_wall(Wall::plane("front plate", Vec3(0.0, -hw, 0.0), Vec3::UnitY(), mg).with_motion(plates));
  sim.back_plate = s.add_wall(Wall::plane("back plate", Vec3(0.0, hw, 0.0), -Vec3::UnitY(), mg).with_motion(plates));
  s.set_timestep_fraction(p.timestep_fraction, 0.5 * p.psd.min_diameter(), mp);

  FactoryConfig fc;
  fc.psd = p.psd;
  fc.total_mass = p.fill_mass;
  fc.mass_rate = p.fill_rate;
  fc.t_start = 0.0;
  fc.region.lo = Vec3(-0.8 * R, -hw, -0.1 * R);
  fc.region.hi = Vec3(0.8 * R, hw, 0.95 * R);
  fc.region.cylinder_point = Vec3::Zero();
  fc.region.cylinder_axis = Vec3::UnitY();
  fc.region.cylinder_radius = 0.97 * R;
  fc.material = mp;
  fc.velocity = Vec3(0.0, 0.0, -0.3);
  fc.seed = p.seed;
  sim.factory = std::make_unique<Factory>(fc);
  return sim;
}

}  // namespace fl::dem
