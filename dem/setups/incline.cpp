#include "dem/setups/incline.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fl::dem {

namespace {
void require(bool ok, const std::string& field, double value, const char* need) {
  if (!ok) throw std::invalid_argument("incline setup: " + field + " = " + std::to_string(value) + " (" + need + ")");
}
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

double InclineParams::tilt_deg(double t) const {
  return tilt_rate_deg * std::clamp(t - tilt_start(), 0.0, tilt_time());
}

void InclineParams::validate() const {
  require(positive(bin_length), "bin_length", bin_length, "need > 0 m");
  require(positive(bin_width), "bin_width", bin_width, "need > 0 m");
  require(positive(bin_height), "bin_height", bin_height, "need > 0 m");
  require(positive(segment1_length), "segment1_length", segment1_length, "need > 0 m");
  require(positive(segment1_width), "segment1_width", segment1_width, "need > 0 m");
  require(positive(segment2_length), "segment2_length", segment2_length, "need > 0 m");
  require(positive(segment2_width) && segment2_width >= segment1_width, "segment2_width", segment2_width,
          "need >= segment1_width");
  require(std::abs(bin_width - segment1_width) < 1e-12, "bin_width", bin_width, "must equal segment1_width");
  require(positive(side_wall_height), "side_wall_height", side_wall_height, "need > 0 m");
  require(positive(receiver_length), "receiver_length", receiver_length, "need > 0 m");
  require(positive(receiver_width) && receiver_width >= segment2_width, "receiver_width", receiver_width,
          "need >= segment2_width");
  require(positive(receiver_depth), "receiver_depth", receiver_depth, "need > 0 m");
  require(std::isfinite(receiver_drop) && receiver_drop >= 0.0, "receiver_drop", receiver_drop, "need >= 0 m");
  require(std::isfinite(receiver_offset) && receiver_offset < receiver_length, "receiver_offset", receiver_offset,
          "need < receiver_length");
  require(std::isfinite(pivot_depth) && pivot_depth >= 0.0, "pivot_depth", pivot_depth, "need >= 0 m");
  require(std::isfinite(periodic_width) && periodic_width >= 0.0, "periodic_width", periodic_width, "need >= 0 m");
  require(positive(fill_mass), "fill_mass", fill_mass, "need > 0 kg");
  require(positive(fill_rate), "fill_rate", fill_rate, "need > 0 kg/s");
  require(std::isfinite(fill_bottom) && fill_bottom >= 0.0 && fill_bottom < bin_height, "fill_bottom", fill_bottom,
          "need 0 <= z < bin_height");
  require(std::isfinite(fill_speed) && fill_speed >= 0.0, "fill_speed", fill_speed, "need >= 0 m/s");
  require(std::isfinite(settle_time) && settle_time >= 0.0, "settle_time", settle_time, "need >= 0 s");
  require(positive(hatch_speed), "hatch_speed", hatch_speed, "need > 0 m/s");
  require(positive(hatch_travel), "hatch_travel", hatch_travel, "need > 0 m");
  require(std::isfinite(hatch_settle) && hatch_settle >= hatch_travel / hatch_speed, "hatch_settle", hatch_settle,
          "need >= hatch_travel / hatch_speed (the hatch must be clear before tilting)");
  require(positive(tilt_rate_deg), "tilt_rate_deg", tilt_rate_deg, "need > 0 deg/s");
  require(positive(tilt_angle_deg) && tilt_angle_deg < 80.0, "tilt_angle_deg", tilt_angle_deg, "need 0 < angle < 80");
  require(std::isfinite(after_tilt) && after_tilt >= 0.0, "after_tilt", after_tilt, "need >= 0 s");
  require(timestep_fraction >= 0.01 && timestep_fraction <= 1.0, "timestep_fraction", timestep_fraction,
          "need 0.01 <= fraction <= 1 of the Rayleigh time (below 1 % a run takes over 40 times the paper's steps)");
  psd.validate();
  const double dmax = psd.max_diameter();
  if (periodic_width > 0.0)
    require(periodic_width > 2.0 * dmax, "periodic_width", periodic_width, "must exceed twice the largest diameter");
  require(bin_height - fill_bottom > 2.0 * dmax, "fill_bottom", fill_bottom, "leave two diameters below the bin top");
  particle.validate();
  steel.validate();
  perspex.validate();
  aluminium.validate();
  particle_particle.validate("particle-particle");
  particle_steel.validate("particle-steel");
  particle_perspex.validate("particle-perspex");
  particle_aluminium.validate("particle-aluminium");
}

InclineSim build_incline(const InclineParams& p) {
  p.validate();
  const bool periodic = p.periodic_width > 0.0;
  const double dmax = p.psd.max_diameter();
  const double big = periodic ? p.periodic_width : 0.0;  // half extent spanning a periodic y
  const double w1 = periodic ? big : 0.5 * p.segment1_width;
  const double w2 = periodic ? big : 0.5 * p.segment2_width;
  const double wr = periodic ? big : 0.5 * p.receiver_width;
  const double s1 = p.segment1_length, bl = p.bin_length;

  // The highest point a particle can reach: the top bin's upper back corner at full tilt.
  const Vec3 pv = p.pivot();
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(p.tilt_angle_deg * kDeg, Vec3::UnitY()).toRotationMatrix();
  const Vec3 corner = pv + rot * (Vec3(-bl, 0.0, p.bin_height) - pv);
  SystemConfig cfg;
  const double ymax = periodic ? 0.5 * p.periodic_width : 0.5 * p.receiver_width + 2.0 * dmax;
  cfg.domain.lo = Vec3(-bl - 4.0 * dmax, -ymax, p.receiver_floor() - 4.0 * dmax);
  cfg.domain.hi = Vec3(p.receiver_x1() + 4.0 * dmax, ymax, std::max(p.bin_height, corner.z()) + 4.0 * dmax);
  cfg.domain.periodic = {false, periodic, false};
  cfg.law = p.law;
  cfg.threads = p.threads;
  // No particle moves much faster than a free fall from the highest point to the receiving bin's
  // floor or the hatch; ten times the larger is an ejected particle (System::check_stable).
  const double drop = cfg.domain.hi.z() - cfg.domain.lo.z();
  cfg.max_speed = 10.0 * std::max(std::sqrt(2.0 * 9.81 * drop), p.hatch_speed);
  InclineSim sim;
  sim.params = p;
  sim.system = std::make_unique<System>(cfg);
  System& s = *sim.system;
  const int mp = s.add_material(p.particle);
  const int ms = s.add_material(p.steel);
  const int mx = s.add_material(p.perspex);
  const int ma = s.add_material(p.aluminium);
  s.set_interaction(mp, mp, p.particle_particle);
  s.set_interaction(mp, ms, p.particle_steel);
  s.set_interaction(mp, mx, p.particle_perspex);
  s.set_interaction(mp, ma, p.particle_aluminium);

  const double w = p.tilt_rate_deg * kDeg;
  const Kinematics tilt = Kinematics::rotation(
      pv, Vec3::UnitY(),
      Schedule({{p.tilt_start(), 0.0}, {p.tilt_start(), w}, {p.tilt_end(), w}, {p.tilt_end(), 0.0}}));
  const Vec3 ex = Vec3::UnitX(), ey = Vec3::UnitY(), ez = Vec3::UnitZ();
  auto tilted = [&](const std::string& name, const Vec3& c, const Vec3& n, const Vec3& u, double hu, double hv,
                    int mat) { return s.add_wall(Wall::rectangle(name, c, n, u, hu, hv, mat).with_motion(tilt)); };

  // Bottom plate (u = x, v = z x x = y).
  const int m1 = p.segment1_bottom_perspex ? mx : ms;
  sim.bottom = tilted("bottom: top bin + segment 1", Vec3(0.5 * (s1 - bl), 0.0, 0.0), ez, ex, 0.5 * (s1 + bl), w1, m1);
  tilted("bottom: segment 2 (stainless steel)", Vec3(s1 + 0.5 * p.segment2_length, 0.0, 0.0), ez, ex,
         0.5 * p.segment2_length, w2, ms);
  // Top bin back wall (u = y, v = x x y = z).
  const double hb = 0.5 * p.bin_height, hs = 0.5 * p.side_wall_height;
  tilted("top bin back wall", Vec3(-bl, 0.0, hb), ex, ey, w1, hb, mx);
  if (!periodic) {
    for (double sy : {-1.0, 1.0}) {
      tilted("top bin side wall", Vec3(-0.5 * bl, sy * w1, hb), -sy * ey, ex, 0.5 * bl, hb, mx);
      tilted("segment 1 side wall", Vec3(0.5 * s1, sy * w1, hs), -sy * ey, ex, 0.5 * s1, hs, mx);
      tilted("segment 2 side wall", Vec3(s1 + 0.5 * p.segment2_length, sy * w2, hs), -sy * ey, ex,
             0.5 * p.segment2_length, hs, mx);
      if (w2 > w1) tilted("segment step", Vec3(s1, sy * 0.5 * (w1 + w2), hs), ex, ey, 0.5 * (w2 - w1), hs, mx);
    }
  }
  // Hatch (aluminium), lifted along +z.
  const double th = p.hatch_time(), t1 = th + p.hatch_travel / p.hatch_speed;
  sim.hatch = s.add_wall(Wall::rectangle("hatch (aluminium)", Vec3(0.0, 0.0, hb), -ex, ey, w1, hb, ma)
                             .with_motion(Kinematics::translation(
                                 ez, Schedule({{th, 0.0}, {th, p.hatch_speed}, {t1, p.hatch_speed}, {t1, 0.0}}))));
  // Receiving bin (perspex, fixed).
  const double x0 = p.receiver_x0(), x1 = p.receiver_x1(), zf = p.receiver_floor(), hd = 0.5 * p.receiver_depth;
  s.add_wall(
      Wall::rectangle("receiving bin floor", Vec3(0.5 * (x0 + x1), 0.0, zf), ez, ex, 0.5 * p.receiver_length, wr, mx));
  s.add_wall(Wall::rectangle("receiving bin upstream wall", Vec3(x0, 0.0, zf + hd), ex, ey, wr, hd, mx));
  s.add_wall(Wall::rectangle("receiving bin downstream wall", Vec3(x1, 0.0, zf + hd), -ex, ey, wr, hd, mx));
  if (!periodic) {
    for (double sy : {-1.0, 1.0})
      s.add_wall(Wall::rectangle("receiving bin side wall", Vec3(0.5 * (x0 + x1), sy * wr, zf + hd), -sy * ey, ex,
                                 0.5 * p.receiver_length, hd, mx));
  }
  s.set_timestep_fraction(p.timestep_fraction, 0.5 * p.psd.min_diameter(), mp);

  FactoryConfig fc;
  fc.psd = p.psd;
  fc.total_mass = p.fill_mass;
  fc.mass_rate = p.fill_rate;
  // Periodic: keep new spheres r_max from the periodic faces (the factory's overlap check does
  // not see periodic images).
  const double yfill = periodic ? 0.5 * (p.periodic_width - dmax) : w1;
  fc.region.lo = Vec3(-bl, -yfill, p.fill_bottom);
  fc.region.hi = Vec3(0.0, yfill, p.bin_height);
  fc.material = mp;
  fc.velocity = Vec3(0.0, 0.0, -p.fill_speed);
  fc.seed = p.seed;
  sim.factory = std::make_unique<Factory>(fc);
  return sim;
}

Vec3 to_surface_frame(const InclineParams& p, const Vec3& x, double t) {
  const Vec3 pv = p.pivot();
  const Eigen::Matrix3d back = Eigen::AngleAxisd(-p.tilt_deg(t) * kDeg, Vec3::UnitY()).toRotationMatrix();
  return pv + back * (x - pv);
}

InclinePlace incline_place(const InclineParams& p, const Vec3& x, double t) {
  const double dmax = p.psd.max_diameter();
  const bool periodic = p.periodic_width > 0.0;
  const Vec3 xs = to_surface_frame(p, x, t);
  const double wmax = periodic ? 1e9 : 0.5 * p.segment2_width + dmax;
  if (xs.x() >= -p.bin_length - dmax && xs.x() <= p.x_end() + dmax && xs.z() >= -dmax && std::abs(xs.y()) <= wmax)
    return InclinePlace::Surface;
  const double wr = periodic ? 1e9 : 0.5 * p.receiver_width + dmax;
  if (x.x() >= p.receiver_x0() - dmax && x.x() <= p.receiver_x1() + dmax && x.z() >= p.receiver_floor() - dmax &&
      std::abs(x.y()) <= wr)
    return InclinePlace::Receiver;
  return InclinePlace::Lost;
}

}  // namespace fl::dem
