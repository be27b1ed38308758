#include "sim/export/lammps_deck.hpp"

#include "analysis/io/error.hpp"
#include "dem/contact.hpp"
#include "sim/export/data_file.hpp"
#include "sim/export/law_map.hpp"
#include "sim/export/schedule_formula.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>

namespace fl::sim::exporting {

namespace {

using Out = std::back_insert_iterator<std::string>;
using dem::Vec3;

void system_part(Out o, const ExportModel& m) {
  const auto& d = m.config.domain;
  const auto& p = d.periodic;
  fmt::format_to(o,
                 "atom_style      sphere\natom_modify     map hash\nboundary        {} {} {}\nnewton          off\n"
                 "comm_modify     vel yes\nunits           si\n\n",
                 p[0] ? "p" : "f", p[1] ? "p" : "f", p[2] ? "p" : "f");
  if (m.bed)
    fmt::format_to(o, "read_data       bed.data\n");
  else
    fmt::format_to(o, "region          domain block {} {} {} {} {} {} units box\ncreate_box      1 domain\n",
                   num(d.lo.x()), num(d.hi.x()), num(d.lo.y()), num(d.hi.y()), num(d.lo.z()), num(d.hi.z()));
  fmt::format_to(o, "neighbor        {} bin\nneigh_modify    delay 0\nvariable        t equal time+{}\n\n", num(m.skin),
                 num(m.start_time));
}

/// The axis index of a unit axis vector (x, y, z), else an InputError naming the wall and `field`.
int axis_index(const Vec3& a, const std::string& wall, const std::string& field, const std::string& why) {
  const Vec3 n = a.normalized();
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(n[k]) - 1.0) < 1e-12) return k;
  throw InputError("", 0, "wall '" + wall + "'", why,
                   fmt::format("{} ({} {} {})", field, num(a.x()), num(a.y()), num(a.z())));
}

/// Region keywords of a wall's motion: rotation as the angle integral, translation as the
/// displacement integral of its schedule.
std::string motion_keywords(Out o, const dem::Wall& w, const std::string& id) {
  if (!wall_moves(w)) return "";
  const auto& k = w.motion();
  if (k.type == dem::Kinematics::Type::Rotation) {
    const Vec3 a = k.axis.normalized();
    fmt::format_to(o, "variable        {}_theta equal {}\n", id, schedule_integral_formula(k.omega, "v_t"));
    return fmt::format(" rotate v_{}_theta {} {} {} {} {} {}", id, num(k.axis_point.x()), num(k.axis_point.y()),
                       num(k.axis_point.z()), num(a.x()), num(a.y()), num(a.z()));
  }
  const Vec3 d = k.direction.normalized();
  const std::string x = schedule_integral_formula(k.speed, "v_t");
  fmt::format_to(o,
                 "variable        {0}_dx equal {1}*({4})\nvariable        {0}_dy equal {2}*({4})\n"
                 "variable        {0}_dz equal {3}*({4})\n",
                 id, num(d.x()), num(d.y()), num(d.z()), x);
  return fmt::format(" move v_{0}_dx v_{0}_dy v_{0}_dz", id);
}

std::string pair_args(const LammpsPair& p) {
  std::string s = fmt::format("hertz/material {} {} {} damping tsuji tangential mindlin {} {} {}", num(p.E),
                              num(p.tsuji_e), num(p.nu), num(p.kt), num(p.xgamma_t), num(p.mu_s));
  if (p.k_roll > 0.0) s += fmt::format(" rolling sds {} {} {}", num(p.k_roll), num(p.gamma_roll), num(p.mu_roll));
  return s;
}

/// A rectangle as a block of zero thickness along its normal: LAMMPS' block takes the closest
/// point on the box, which for a flat box is the rectangle's closest point (two-sided, edges and
/// corners included), as flowlayer's. Its normal and in-plane axes must lie along x, y or z.
std::string rectangle_block(const dem::Wall& w, const std::string& id) {
  const std::string why = "LAMMPS blocks are axis-aligned: a rectangle's normal and axes must run along x, y or z";
  const int kn = axis_index(w.normal(), w.name(), "normal", why), ku = axis_index(w.u_axis(), w.name(), "u", why);
  if (kn == ku) throw InputError("", 0, "wall '" + w.name() + "'", why, "u");
  std::array<double, 3> half{0.0, 0.0, 0.0};
  half[static_cast<std::size_t>(ku)] = w.half_u();
  half[static_cast<std::size_t>(3 - kn - ku)] = w.half_v();
  const Vec3& c = w.point();
  return fmt::format("region          {} block {} {} {} {} {} {} side out units box", id, num(c.x() - half[0]),
                     num(c.x() + half[0]), num(c.y() - half[1]), num(c.y() + half[1]), num(c.z() - half[2]),
                     num(c.z() + half[2]));
}

std::string wall_region(Out o, const ExportModel& m, const dem::Wall& w, const std::string& id) {
  const std::string motion = motion_keywords(o, w, id);
  if (w.shape() == dem::Wall::Shape::Rectangle) return rectangle_block(w, id) + motion + "\n";
  if (w.shape() == dem::Wall::Shape::Plane) {
    const Vec3 n = w.normal().normalized();
    return fmt::format("region          {} plane {} {} {} {} {} {} side in units box{}\n", id, num(w.point().x()),
                       num(w.point().y()), num(w.point().z()), num(n.x()), num(n.y()), num(n.z()), motion);
  }
  const int k = axis_index(w.axis(), w.name(), "axis", "LAMMPS cylinders run along x, y or z only");
  const int i = (k + 1) % 3, j = (k + 2) % 3, lo = std::min(i, j), hi = std::max(i, j);
  const double half = w.half_length() > 0.0 ? w.half_length() : m.config.domain.length().norm();
  return fmt::format("region          {} cylinder {} {} {} {} {} {} side in open 1 open 2 units box{}\n", id, "xyz"[k],
                     num(w.point()[lo]), num(w.point()[hi]), num(w.radius()), num(w.point()[k] - half),
                     num(w.point()[k] + half), motion);
}

void wall_part(Out o, const ExportModel& m) {
  for (std::size_t k = 0; k < m.walls.size(); ++k) {
    const dem::Wall& w = m.walls[k];
    const std::string id = wall_id(k);
    fmt::format_to(o, "# {}: '{}'\n{}", id, w.name(), wall_region(o, m, w, id));
    fmt::format_to(o, "fix             {}_f all wall/gran/region granular {} region {}\n", id,
                   lammps_pair_args(m, w.material()), id);
  }
  fmt::format_to(o, "\n");
}

/// The fill box, shrunk about the cylinder's axis until its corners are inside the cylinder
/// (fix pour takes a block, not an intersection).
std::array<double, 6> pour_block(const dem::InsertionRegion& r) {
  Vec3 lo = r.lo, hi = r.hi;
  if (r.cylinder_point) {
    const Vec3 a = r.cylinder_axis.normalized(), c = *r.cylinder_point;
    double far = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 x((corner & 1) ? hi.x() : lo.x(), (corner & 2) ? hi.y() : lo.y(), (corner & 4) ? hi.z() : lo.z());
      const Vec3 rel = x - c;
      far = std::max(far, (rel - rel.dot(a) * a).norm());
    }
    const double s = std::min(1.0, r.cylinder_radius / far);
    for (int k = 0; k < 3; ++k) {
      if (std::abs(a[k]) > 0.5) continue;
      lo[k] = c[k] + s * (lo[k] - c[k]);
      hi[k] = c[k] + s * (hi[k] - c[k]);
    }
  }
  return {lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z()};
}

void fill_part(Out o, const ExportModel& m) {
  const dem::FactoryConfig& f = m.fill;
  const auto b = pour_block(f.region);
  // Number fractions of the mass fractions: n_k ~ w_k / d_k^3.
  std::vector<double> n;
  double nsum = 0.0, mass = 0.0;
  for (const auto& c : f.psd.classes) {
    n.push_back(c.mass_fraction / (c.scale * c.scale * c.scale));
    nsum += n.back();
  }
  std::string poly;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const double d = f.psd.classes[k].scale * f.psd.base_diameter;
    poly += fmt::format(" {} {}", num(d), num(n[k] / nsum));
    mass += n[k] / nsum * m.particle_density() * M_PI * d * d * d / 6.0;
  }
  const auto count = static_cast<long long>(std::llround(f.total_mass / mass));
  fmt::format_to(
      o,
      "# The fill: {} particles (the setup's {} kg over the PSD's mean mass), the PSD in number fractions,\n"
      "# poured by fix pour from a block inside the setup's fill region.\n"
      "region          fill block {} {} {} {} {} {} units box\n"
      "fix             ins all pour {} 1 {} region fill vol 0.4 200 diam poly {}{} dens {} {} vel {} {} {} {} {}\n\n",
      count, num(f.total_mass), num(b[0]), num(b[1]), num(b[2]), num(b[3]), num(b[4]), num(b[5]), count,
      prime_seed(f.seed, 0), n.size(), poly, num(m.particle_density()), num(m.particle_density()), num(f.velocity.x()),
      num(f.velocity.x()), num(f.velocity.y()), num(f.velocity.y()), num(f.velocity.z()));
}

void run_part(Out o, const ExportModel& m) {
  fmt::format_to(
      o,
      "fix             integr all nve/sphere\n\nthermo_style    custom step atoms ke\nthermo          {}\n"
      "thermo_modify   lost ignore norm no\n\n"
      "dump            dmp all custom {} dump.flowlayer id type x y z vx vy vz omegax omegay omegaz radius mass\n"
      "dump_modify     dmp format float %.17g\n"
      "run             {}\n",
      std::max<std::int64_t>(1, run_steps(m) / 100), dump_every_steps(m), run_steps(m));
}

void gravity_part(Out o, const ExportModel& m) {
  const Vec3 g = m.config.gravity;
  const double gn = g.norm();
  if (gn > 0.0)
    fmt::format_to(o, "fix             grav all gravity {} vector {} {} {}\n", num(gn), num(g.x() / gn),
                   num(g.y() / gn), num(g.z() / gn));
}

}  // namespace

std::string lammps_pair_args(const ExportModel& m, int material_b) {
  const auto a = static_cast<std::size_t>(m.particle_material), b = static_cast<std::size_t>(material_b);
  const dem::Material& ma = m.materials[a];
  const dem::Material& mb = m.materials[b];
  const dem::Interaction& inter = m.interactions.get(a, b);
  const dem::PairConstants pc = dem::make_pair_constants(ma.youngs_modulus(), ma.poisson, mb.youngs_modulus(),
                                                         mb.poisson, inter.restitution, inter.mu_s, inter.mu_r);
  const RepresentativeContact rc = representative_contact(m.fill.psd, ma.density, pc.E_star, m.config.gravity.norm(),
                                                          material_b != m.particle_material);
  return pair_args(lammps_pair(m.config.law, ma, mb, inter, rc));
}

DeckFiles lammps_deck(const ExportModel& m, const std::string& setup_name) {
  std::string s;
  auto o = std::back_inserter(s);
  fmt::format_to(o, "{}\n", deck_banner(m, "LAMMPS (20220106)", setup_name));
  system_part(o, m);
  fmt::format_to(o, "pair_style      granular\npair_coeff      1 1 {}\ntimestep        {}\n\n",
                 lammps_pair_args(m, m.particle_material), num(m.dt));
  wall_part(o, m);
  gravity_part(o, m);
  if (!m.bed) fill_part(o, m);
  run_part(o, m);
  DeckFiles files{{"in.flowlayer", s}};
  if (m.bed) files.emplace_back("bed.data", data_file_text(m, 1));
  return files;
}

}  // namespace fl::sim::exporting
