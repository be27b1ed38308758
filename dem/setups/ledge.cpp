#include "dem/setups/ledge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fl::dem {

namespace {
void require(bool ok, const std::string& field, double value, const char* need) {
  if (!ok) throw std::invalid_argument("ledge setup: " + field + " = " + std::to_string(value) + " (" + need + ")");
}
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

void LedgeParams::validate() const {
  require(positive(length), "length", length, "need > 0 m");
  require(positive(height), "height", height, "need > 0 m");
  require(positive(width), "width", width, "need > 0 m");
  require(positive(ledge_height) && ledge_height < height, "ledge_height", ledge_height, "need 0 < h < height");
  require(std::isfinite(ledge_inset) && ledge_inset >= 0.0 && ledge_inset < 0.5 * length, "ledge_inset", ledge_inset,
          "need 0 <= inset < length / 2");
  require(positive(fill_mass), "fill_mass", fill_mass, "need > 0 kg");
  require(positive(fill_rate), "fill_rate", fill_rate, "need > 0 kg/s");
  require(std::isfinite(fill_bottom) && fill_bottom >= 0.0 && fill_bottom < height, "fill_bottom", fill_bottom,
          "need 0 <= z < height");
  require(std::isfinite(fill_speed) && fill_speed >= 0.0, "fill_speed", fill_speed, "need >= 0 m/s");
  require(std::isfinite(settle_time) && settle_time >= 0.0, "settle_time", settle_time, "need >= 0 s");
  require(std::isfinite(hatch_time) && hatch_time >= 0.0, "hatch_time", hatch_time, "need >= 0 s");
  require(positive(hatch_speed), "hatch_speed", hatch_speed, "need > 0 m/s");
  require(positive(hatch_travel), "hatch_travel", hatch_travel, "need > 0 m");
  require(positive(quiet_time), "quiet_time", quiet_time, "need > 0 s");
  require(positive(max_time) && max_time > hatch_time, "max_time", max_time, "need > hatch_time");
  require(timestep_fraction >= 0.01 && timestep_fraction <= 1.0, "timestep_fraction", timestep_fraction,
          "need 0.01 <= fraction <= 1 of the Rayleigh time (below 1 % a run takes over 40 times the paper's steps)");
  psd.validate();
  require(width > 2.0 * psd.max_diameter(), "width", width,
          "the periodic width must exceed twice the largest diameter (minimum image)");
  require(ledge_height > psd.max_diameter(), "ledge_height", ledge_height, "must exceed the largest diameter");
  require(height - fill_bottom > 2.0 * psd.max_diameter(), "fill_bottom", fill_bottom,
          "leave at least two diameters of insertion box below the top");
  particle.validate();
  wood.validate();
  perspex.validate();
  steel.validate();
  particle_particle.validate("particle-particle");
  particle_wood.validate("particle-wood");
  particle_perspex.validate("particle-perspex");
  particle_steel.validate("particle-steel");
}

LedgeSim build_ledge(const LedgeParams& p) {
  p.validate();
  const double L = p.length, H = p.height, W = p.width, hw = 0.5 * W;
  const double dmax = p.psd.max_diameter();
  SystemConfig cfg;
  cfg.domain.lo = Vec3(-hw, -2.0 * dmax, -4.0 * dmax);
  cfg.domain.hi = Vec3(hw, L + 8.0 * dmax, H + 2.0 * dmax);
  cfg.domain.periodic = {true, false, false};
  cfg.law = p.law;
  cfg.threads = p.threads;
  // No particle moves much faster than a free fall through the box (sqrt(2 g H) = 2.2 m/s) or
  // the hatch; ten times the larger is an ejected particle (System::check_stable).
  cfg.max_speed = 10.0 * std::max(std::sqrt(2.0 * 9.81 * (H + 4.0 * dmax)), p.hatch_speed);
  LedgeSim sim;
  sim.params = p;
  sim.system = std::make_unique<System>(cfg);
  System& s = *sim.system;
  const int mp = s.add_material(p.particle);
  const int mw = s.add_material(p.wood);
  const int mx = s.add_material(p.perspex);
  const int ms = s.add_material(p.steel);
  s.set_interaction(mp, mp, p.particle_particle);
  s.set_interaction(mp, mw, p.particle_wood);
  s.set_interaction(mp, mx, p.particle_perspex);
  s.set_interaction(mp, ms, p.particle_steel);

  // Every wall spans x beyond the periodic width (half extent W > W/2), so no edge is reachable.
  const Vec3 ex = Vec3::UnitX();
  // Floor: normal +z, u = x, v = z x x = y.
  sim.floor =
      s.add_wall(Wall::rectangle("floor (perspex)", Vec3(0.0, 0.5 * L, 0.0), Vec3::UnitZ(), ex, W, 0.5 * L, mx));
  // Back plate: normal +y, v = y x x = -z.
  sim.back_plate =
      s.add_wall(Wall::rectangle("back plate (wood)", Vec3(0.0, 0.0, 0.5 * H), Vec3::UnitY(), ex, W, 0.5 * H, mw));
  // Ledge lip: normal -y (facing the box), v = -y x x = z.
  const double yl = p.ledge_position();
  sim.ledge = s.add_wall(
      Wall::rectangle("ledge", Vec3(0.0, yl, 0.5 * p.ledge_height), -Vec3::UnitY(), ex, W, 0.5 * p.ledge_height, ms));
  // Hatch: the front plate above the ledge, lifted along +z.
  const double t0 = p.hatch_time, t1 = p.hatch_open_time();
  const Schedule lift({{t0, 0.0}, {t0, p.hatch_speed}, {t1, p.hatch_speed}, {t1, 0.0}});
  const double hz = 0.5 * (H - p.ledge_height);
  sim.hatch = s.add_wall(Wall::rectangle("hatch", Vec3(0.0, L, p.ledge_height + hz), -Vec3::UnitY(), ex, W, hz, ms)
                             .with_motion(Kinematics::translation(Vec3::UnitZ(), lift)));
  s.set_timestep_fraction(p.timestep_fraction, 0.5 * p.psd.min_diameter(), mp);

  FactoryConfig fc;
  fc.psd = p.psd;
  fc.total_mass = p.fill_mass;
  fc.mass_rate = p.fill_rate;
  fc.t_start = 0.0;
  // The factory's overlap check does not see periodic images: keep new spheres r_max away from
  // the periodic faces, so none can be born overlapping an image across x.
  const double rmax = 0.5 * dmax;
  fc.region.lo = Vec3(-hw + rmax, 0.0, p.fill_bottom);
  fc.region.hi = Vec3(hw - rmax, std::min(L, yl), H);
  fc.material = mp;
  fc.velocity = Vec3(0.0, 0.0, -p.fill_speed);
  fc.seed = p.seed;
  sim.factory = std::make_unique<Factory>(fc);
  return sim;
}

std::vector<char> ledge_leavers(const System& sys, const LedgeParams& p) {
  const Particles& part = sys.particles();
  const double dmax = p.psd.max_diameter();
  std::vector<char> out(part.size(), 0);
  for (std::size_t i = 0; i < part.size(); ++i) {
    const Vec3& x = part.position[i];
    out[i] = (x.y() > p.length + dmax || x.z() < -dmax) ? 1 : 0;
  }
  return out;
}

}  // namespace fl::dem
