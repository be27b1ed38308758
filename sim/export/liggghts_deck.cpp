#include "sim/export/liggghts_deck.hpp"

#include "sim/export/data_file.hpp"
#include "sim/export/law_map.hpp"
#include "sim/export/stl.hpp"

#include <fmt/format.h>

#include <iterator>
#include <stdexcept>

namespace fl::sim::exporting {

namespace {

using Out = std::back_insert_iterator<std::string>;

std::string boundary(const ExportModel& m) {
  const auto& p = m.config.domain.periodic;
  return fmt::format("{} {} {}", p[0] ? "p" : "f", p[1] ? "p" : "f", p[2] ? "p" : "f");
}

void system_part(Out o, const ExportModel& m) {
  const auto& d = m.config.domain;
  fmt::format_to(o,
                 "atom_style      granular\natom_modify     map array\nboundary        {}\nnewton          off\n"
                 "communicate     single vel yes\nunits           si\nhard_particles  yes\n\n",
                 boundary(m));
  if (m.bed)
    fmt::format_to(o, "read_data       bed.data\n");
  else
    fmt::format_to(o, "region          domain block {} {} {} {} {} {} units box\ncreate_box      {} domain\n",
                   num(d.lo.x()), num(d.hi.x()), num(d.lo.y()), num(d.hi.y()), num(d.lo.z()), num(d.hi.z()), m.types());
  fmt::format_to(o, "neighbor        {} bin\nneigh_modify    delay 0\nvariable        t equal time+{}\n\n", num(m.skin),
                 num(m.start_time));
}

/// A peratomtypepair table of one interaction field.
template <class Field>
void pair_table(Out o, const ExportModel& m, const std::string& id, const std::string& name, Field field) {
  fmt::format_to(o, "fix {} all property/global {} peratomtypepair {}", id, name, m.types());
  for (int a = 0; a < m.types(); ++a)
    for (int b = 0; b < m.types(); ++b)
      fmt::format_to(o, " {}",
                     num(field(m.interactions.get(static_cast<std::size_t>(a), static_cast<std::size_t>(b)))));
  fmt::format_to(o, "\n");
}

void materials_part(Out o, const ExportModel& m, const LiggghtsLaw& l) {
  fmt::format_to(o, "# Atom type k = flowlayer material k - 1:");
  for (int k = 0; k < m.types(); ++k) fmt::format_to(o, " {} {}", k + 1, m.materials[static_cast<std::size_t>(k)].name);
  fmt::format_to(o, ". E = 2 G (1 + nu).\nfix m1 all property/global youngsModulus peratomtype");
  for (const auto& mat : m.materials) fmt::format_to(o, " {}", num(mat.youngs_modulus()));
  fmt::format_to(o, "\nfix m2 all property/global poissonsRatio peratomtype");
  for (const auto& mat : m.materials) fmt::format_to(o, " {}", num(mat.poisson));
  fmt::format_to(o, "\n");
  const auto mapping = m.config.law.restitution_mapping;
  pair_table(o, m, "m3", "coefficientRestitution", [&](const dem::Interaction& i) {
    return mapping == dem::RestitutionMapping::LogFormula
               ? i.restitution
               : restitution_for_beta(dem::beta_from_restitution(i.restitution, mapping));
  });
  pair_table(o, m, "m4", "coefficientFriction", [](const dem::Interaction& i) { return i.mu_s; });
  if (!l.rolling.empty())
    pair_table(o, m, "m5", "coefficientRollingFriction", [](const dem::Interaction& i) { return i.mu_r; });
  if (l.rolling == "epsd3") {
    fmt::format_to(o, "fix m6 all property/global rollingStiffness scalar {}\n", num(l.roll_stiffness));
    pair_table(o, m, "m7", "coefficientRollingViscousDamping", [&](const dem::Interaction&) { return l.roll_viscous; });
  }
  if (m.interactions.any_cohesion())
    pair_table(o, m, "m8", "cohesionEnergyDensity",
               [](const dem::Interaction& i) { return i.cohesion_energy_density; });
}

std::string model_string(const ExportModel& m, const LiggghtsLaw& l) {
  std::string s = "model hertz tangential history";
  if (m.interactions.any_cohesion()) s += " cohesion sjkr";
  if (!l.rolling.empty()) s += " rolling_friction " + l.rolling;
  if (l.limit_force) s += " limitForce on";
  if (!l.tangential_damping) s += " tangential_damping off";
  return s;
}

void wall_part(Out o, DeckFiles& files, const ExportModel& m, const std::string& model) {
  if (m.walls.empty()) return;
  const double rmin = 0.5 * m.fill.psd.min_diameter();
  std::string ids;
  for (std::size_t k = 0; k < m.walls.size(); ++k) {
    const dem::Wall& w = m.walls[k];
    const std::string id = wall_id(k);
    const int n = w.shape() == dem::Wall::Shape::Cylinder ? cylinder_facets(w.radius(), 0.01 * rmin) : 0;
    files.emplace_back(id + ".stl", wall_stl(w, id, m.config.domain, n));
    fmt::format_to(
        o, "# {}: '{}'{}\nfix {} all mesh/surface file {}.stl type {}\n", id, w.name(),
        n > 0 ? fmt::format(
                    " ({} facets tangent to the cylinder, vertex lines at most 1 % of the smallest radius outside)", n)
              : "",
        id, id, w.material() + 1);
    ids += " " + id;
  }
  fmt::format_to(o, "fix walls all wall/gran {} mesh n_meshes {} meshes{}\n", model, m.walls.size(), ids);
  for (std::size_t k = 0; k < m.walls.size(); ++k) {
    const dem::Wall& w = m.walls[k];
    if (!wall_moves(w)) continue;
    const std::string id = wall_id(k);
    fmt::format_to(o, "{}", motion_variables(w, id));
    const auto& mo = w.motion();
    if (mo.type == dem::Kinematics::Type::Rotation) {
      const dem::Vec3 a = mo.axis.normalized();
      fmt::format_to(
          o, "fix {0}_move all move/mesh mesh {0} rotate/variable origin {1} {2} {3} axis {4} {5} {6} omega v_{0}_w\n",
          id, num(mo.axis_point.x()), num(mo.axis_point.y()), num(mo.axis_point.z()), num(a.x()), num(a.y()),
          num(a.z()));
    } else {
      fmt::format_to(o, "fix {0}_move all move/mesh mesh {0} linear/variable v_{0}_vx v_{0}_vy v_{0}_vz\n", id);
    }
  }
  fmt::format_to(o, "\n");
}

/// The cylinder of the fill region as a LIGGGHTS region (axis-aligned only).
std::string fill_cylinder(const dem::InsertionRegion& r) {
  const dem::Vec3 a = r.cylinder_axis.normalized(), c = *r.cylinder_point;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(a[k]) - 1.0) > 1e-12) continue;
    const int i = (k + 1) % 3, j = (k + 2) % 3, lo = std::min(i, j), hi = std::max(i, j);
    return fmt::format("region          fill_cyl cylinder {} {} {} {} {} {} units box\n", "xyz"[k], num(c[lo]),
                       num(c[hi]), num(r.cylinder_radius), num(r.lo[k]), num(r.hi[k]));
  }
  throw std::invalid_argument("export: the fill region's cylinder is not along x, y or z");
}

void fill_part(Out o, const ExportModel& m, std::uint64_t seed) {
  const dem::FactoryConfig& f = m.fill;
  const auto& r = f.region;
  fmt::format_to(o, "# The fill: {} kg at {} kg/s every {} s from the setup's region, its PSD by mass.\n",
                 num(f.total_mass), num(f.mass_rate), num(f.interval));
  fmt::format_to(o, "region          fill_box block {} {} {} {} {} {} units box\n", num(r.lo.x()), num(r.hi.x()),
                 num(r.lo.y()), num(r.hi.y()), num(r.lo.z()), num(r.hi.z()));
  std::string region = "fill_box";
  if (r.cylinder_point) {
    fmt::format_to(o, "{}region          fill intersect 2 fill_box fill_cyl\n", fill_cylinder(r));
    region = "fill";
  }
  double wsum = 0.0;
  for (const auto& c : f.psd.classes) wsum += c.mass_fraction;
  std::string dist;
  for (std::size_t k = 0; k < f.psd.classes.size(); ++k) {
    const auto& c = f.psd.classes[k];
    fmt::format_to(o, "fix pts{} all particletemplate/sphere {} atom_type {} density constant {} radius constant {}\n",
                   k + 1, prime_seed(seed, static_cast<int>(k)), m.particle_material + 1, num(m.particle_density()),
                   num(0.5 * c.scale * f.psd.base_diameter));
    dist += fmt::format(" pts{} {}", k + 1, num(c.mass_fraction / wsum));
  }
  const int n = static_cast<int>(f.psd.classes.size());
  fmt::format_to(o, "fix pdd all particledistribution/discrete {} {}{}\n", prime_seed(seed, n), n, dist);
  fmt::format_to(o,
                 "fix ins all insert/rate/region seed {} distributiontemplate pdd mass {} massrate {} insert_every {} "
                 "overlapcheck yes all_in yes vel constant {} {} {} region {}\n\n",
                 prime_seed(seed, n + 1), num(f.total_mass), num(f.mass_rate),
                 std::max<long long>(1, std::llround(f.interval / m.dt)), num(f.velocity.x()), num(f.velocity.y()),
                 num(f.velocity.z()), region);
}

void run_part(Out o, const ExportModel& m) {
  const dem::Vec3 g = m.config.gravity;
  const double gn = g.norm();
  if (gn > 0.0)
    fmt::format_to(o, "fix grav all gravity {} vector {} {} {}\n", num(gn), num(g.x() / gn), num(g.y() / gn),
                   num(g.z() / gn));
  fmt::format_to(
      o,
      "fix integr all nve/sphere\n\nthermo_style    custom step atoms ke\nthermo          {}\n"
      "thermo_modify   lost ignore norm no\n\n"
      "dump            dmp all custom {} dump.flowlayer id type x y z vx vy vz omegax omegay omegaz radius mass\n"
      "dump_modify     dmp format \"%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n"
      "run             {}\n",
      std::max<std::int64_t>(1, run_steps(m) / 100), dump_every_steps(m), run_steps(m));
}

}  // namespace

DeckFiles liggghts_deck(const ExportModel& m, const std::string& setup_name) {
  const LiggghtsLaw l = liggghts_law(m.config.law);
  DeckFiles files;
  std::string s;
  auto o = std::back_inserter(s);
  fmt::format_to(o, "{}\n", deck_banner(m, "LIGGGHTS 3.8", setup_name));
  system_part(o, m);
  materials_part(o, m, l);
  const std::string model = model_string(m, l);
  fmt::format_to(o, "\npair_style      gran {}\npair_coeff      * *\ntimestep        {}\n\n", model, num(m.dt));
  wall_part(o, files, m, model);
  if (!m.bed) fill_part(o, m, m.fill.seed);
  run_part(o, m);
  files.insert(files.begin(), {"in.flowlayer", s});
  if (m.bed) files.emplace_back("bed.data", data_file_text(m, m.types()));
  return files;
}

}  // namespace fl::sim::exporting
