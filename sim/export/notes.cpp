#include "sim/export/notes.hpp"

#include "sim/export/deck_common.hpp"
#include "sim/export/lammps_deck.hpp"
#include "sim/export/law_map.hpp"
#include "sim/export/stl.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>

namespace fl::sim::exporting {

namespace {

using Out = std::back_insert_iterator<std::string>;

std::string rolling_name(const dem::ContactLaw& l) {
  switch (l.rolling) {
    case dem::RollingModel::None:
      return "none";
    case dem::RollingModel::A:
      return "A (Ai et al. 2011)";
    case dem::RollingModel::Epsd2:
      return "epsd2";
    case dem::RollingModel::Epsd3:
      return fmt::format("epsd3 (lambda_r = {}, eta_r = {})", num(l.lambda_r), num(l.eta_r));
    case dem::RollingModel::C:
      break;
  }
  const char* k = l.rolling_stiffness == dem::RollingStiffness::Paper    ? "tangent k_n, eq. 13"
                  : l.rolling_stiffness == dem::RollingStiffness::Secant ? "secant k_n"
                                                                         : "epsd2 stiffness k_t R*^2";
  return fmt::format("C (Ai et al. 2011; {}; lambda_r = {}, eta_r = {})", k, num(l.lambda_r), num(l.eta_r));
}

/// " --drum-radius R" for a drum (its shell's radius), else "".
std::string drum_radius_option(const ExportModel& m) {
  for (const auto& w : m.walls)
    if (m.kind == SetupKind::Drum && w.shape() == dem::Wall::Shape::Cylinder)
      return " --drum-radius " + num(w.radius());
  return "";
}

void head(Out o, const ExportModel& m, const std::string& engine, const std::string& setup_name) {
  fmt::format_to(o, "# {} deck of the {} setup '{}'\n\n", engine, to_string(m.kind), setup_name);
  fmt::format_to(o,
                 "Run: `{}` in this directory. Time step {} s = {} of the Rayleigh time of the smallest particle, as "
                 "flowlayer; {} steps from setup time {} s to {} s, a dump every {} steps (`dump.flowlayer`).\n\n",
                 engine == "LIGGGHTS" ? "liggghts -in in.flowlayer" : "lmp -in in.flowlayer", num(m.dt),
                 num(m.timestep_fraction), run_steps(m), num(m.start_time), num(m.end_time), dump_every_steps(m));
  fmt::format_to(
      o,
      "Read it back: `flowlayer layer dump.flowlayer --setup {}{} --dt {}` (the dump has a mass column; its "
      "times are steps x dt from deck time 0, which is setup time {} s).\n\n## What differs from flowlayer\n\n",
      to_string(m.kind), drum_radius_option(m), num(m.dt), num(m.start_time));
}

void start_and_stops(Out o, const ExportModel& m) {
  if (m.bed)
    fmt::format_to(o,
                   "- Start: the bed's {} particles (`bed.data`), without their contact histories: the engine starts "
                   "every contact afresh, `flowlayer simulate drum --bed` keeps the bed's.\n",
                   m.bed->size());
  if (m.kind == SetupKind::Ledge)
    fmt::format_to(o,
                   "- Stop rule: flowlayer stops once no particle has left for the quiet time and removes leavers "
                   "about every millisecond; the deck runs to the cap ({} s) and loses particles as they leave the "
                   "domain (`thermo_modify lost ignore`).\n",
                   num(m.end_time));
  if (m.kind == SetupKind::Incline)
    fmt::format_to(o,
                   "- Escaped particles: flowlayer removes them every 256 steps; the deck loses them when they leave "
                   "the domain.\n");
}

}  // namespace

std::string liggghts_notes(const ExportModel& m, const std::string& setup_name) {
  const dem::ContactLaw& law = m.config.law;
  const LiggghtsLaw l = liggghts_law(law);
  std::string s;
  auto o = std::back_inserter(s);
  head(o, m, "LIGGGHTS", setup_name);
  fmt::format_to(o, "- Rolling: flowlayer model {}; LIGGGHTS `{}`", rolling_name(law),
                 l.rolling.empty() ? "none" : l.rolling);
  if (l.rolling == "epsd3")
    fmt::format_to(o, " with rollingStiffness = {} and coefficientRollingViscousDamping = {}", num(l.roll_stiffness),
                   num(l.roll_viscous));
  fmt::format_to(o,
                 "{}. LIGGGHTS keeps the rolling spring torque unrotated between steps (flowlayer projects it onto "
                 "the tangent plane) and ignores a wall's spin in the relative rotation (flowlayer uses "
                 "omega_i - Omega_wall).\n",
                 law.rolling == dem::RollingModel::C && law.rolling_stiffness == dem::RollingStiffness::Paper
                     ? " (LIGGGHTS' epsd3 scales its secant k_n = 4/3 E* sqrt(R* delta), two thirds of eq. 8's tangent "
                       "k_n, so 1.5 lambda_r gives model C's k_r and C_r)"
                     : "");
  fmt::format_to(o, "- Tangential history: {}.\n",
                 law.history_keep_magnitude
                     ? "flowlayer rotates the spring into the tangent plane keeping its length; LIGGGHTS projects it "
                       "(shrinks it). Set `[contact] history_keep_magnitude = false` for the same law in both"
                     : "projected in both codes (`history_keep_magnitude = false`)");
  fmt::format_to(o,
                 "- Coulomb cap: LIGGGHTS caps at mu |F_n| and adds the damping without re-capping; flowlayer caps "
                 "at mu max(F_n, 0) and scales spring + damping onto the cap.\n");
  if (law.restitution_mapping != dem::RestitutionMapping::LogFormula)
    fmt::format_to(o,
                   "- Restitution: flowlayer maps e with Thornton et al. (2013); the deck gives LIGGGHTS the e whose "
                   "eq. 7 damping ratio is the same.\n");
  if (m.interactions.any_cohesion())
    fmt::format_to(o, "- Cohesion: `cohesion sjkr` with the setup's cohesion energy densities, as flowlayer's SJKR.\n");
  const double rmin = 0.5 * m.fill.psd.min_diameter();
  for (const auto& w : m.walls)
    if (w.shape() == dem::Wall::Shape::Cylinder)
      fmt::format_to(o,
                     "- Wall '{}': an STL ring of {} facets (tangent to the cylinder along their middle lines, vertex "
                     "lines at most {} m = 1 % of the "
                     "smallest radius outside it); flowlayer's cylinder is exact.\n",
                     w.name(), cylinder_facets(w.radius(), 0.01 * rmin), num(0.01 * rmin));
    else if (w.shape() == dem::Wall::Shape::Plane)
      fmt::format_to(
          o,
          "- Wall '{}': flowlayer's one-sided infinite plane is a two-sided rectangle mesh where it cuts the "
          "domain.\n",
          w.name());
  fmt::format_to(o,
                 "- Wall motion: the setup's piecewise-linear schedules as equal-style variables of time "
                 "(`move/mesh rotate/variable`, `linear/variable`); flowlayer integrates the pose in closed form.\n");
  if (!m.bed)
    fmt::format_to(o,
                   "- Fill: `insert/rate/region` with the setup's mass, rate, interval, velocity, region and PSD "
                   "(mass fractions); its random placement is LIGGGHTS' own, not flowlayer's seeded sequence.\n");
  start_and_stops(o, m);
  return s;
}

namespace {

/// The walls of a LAMMPS deck: which region each is and how it moves.
void lammps_wall_notes(Out o, const ExportModel& m) {
  const bool cylinder = std::any_of(m.walls.begin(), m.walls.end(),
                                    [](const dem::Wall& w) { return w.shape() == dem::Wall::Shape::Cylinder; });
  if (cylinder)
    fmt::format_to(o,
                   "- Wall stiffness: LAMMPS' contact with the cylinder region came out 1.7 % stiffer than the E* "
                   "the deck gives it (a settled sphere on the drum shell sits at flowlayer's height when the "
                   "wall's E is scaled by 0.983; doc/export.md); the deck does not correct it.\n");
  fmt::format_to(o,
                 "- Walls: one `fix wall/gran/region` per wall with its own pair coefficients; cylinders (open "
                 "ends) and planes are exact primitives.\n");
  std::string rectangles;
  for (const auto& w : m.walls)
    if (w.shape() == dem::Wall::Shape::Rectangle) rectangles += (rectangles.empty() ? "'" : ", '") + w.name() + "'";
  if (!rectangles.empty())
    fmt::format_to(o,
                   "- Walls {}: each a `region block` of zero thickness, `side out`: LAMMPS' closest point on the "
                   "flat box is flowlayer's closest point on the two-sided rectangle, edges and corners included.\n",
                   rectangles);
  fmt::format_to(o,
                 "- Wall motion: a turning wall's region carries `rotate` with the integral of its omega schedule "
                 "(the incline's plates tilt about the pivot so), a moving one `move` with the integral of its "
                 "speed (the hatches lift so, and stay in the deck at their open position; no `unfix` and no "
                 "second `run`, which would make `fix wall/gran` convert Tsuji's e to alpha twice).\n");
}

}  // namespace

std::string lammps_notes(const ExportModel& m, const std::string& setup_name) {
  const dem::ContactLaw& law = m.config.law;
  std::string s;
  auto o = std::back_inserter(s);
  head(o, m, "LAMMPS", setup_name);
  fmt::format_to(
      o,
      "- Normal force and damping: the same law. `hertz/material E 0` with E = 2 E* gives LAMMPS' 4/3 E* "
      "sqrt(R* delta) delta; `damping tsuji` damps with alpha(e) sqrt(m* 4/3 E* a), and the deck's e is the "
      "one whose Tsuji alpha equals sqrt(5) beta, which is flowlayer's 2 sqrt(5/6) beta sqrt(m* 2 E* a).\n"
      "- Tangential: `mindlin` with k_t = 8 G* (times a) and xgamma_t = sqrt(4 G*/E*), which makes LAMMPS' "
      "tangential damping flowlayer's eq. 6. LAMMPS rotates the history keeping its length (flowlayer does "
      "with `history_keep_magnitude = true`, now {}). LAMMPS caps spring + damping at mu |F_n| and keeps the "
      "damping in the capped force; flowlayer caps the spring alone at mu max(F_n, 0) and drops the damping "
      "while sliding. LAMMPS' tangential velocity uses the radii, flowlayer the lever arms R - delta/2.\n",
      law.history_keep_magnitude ? "true" : "false: they differ");
  fmt::format_to(o,
                 "- Rolling: flowlayer model {}; LAMMPS `rolling sds`, a constant spring-dashpot-slider. Its "
                 "spring is flowlayer's k_r / R*^2 at one representative contact (two spheres of the PSD's "
                 "mass-mean diameter, or one on a wall, pressed by one particle's weight); flowlayer's k_r grows "
                 "as delta^(1/2), so a contact carrying ten weights is 2.2 times stiffer there. The limit mu_r R* "
                 "|F_n| is the same. Per pair, the particle's own first:\n",
                 rolling_name(law));
  fmt::format_to(o, "  - particle-particle: `{}`\n", lammps_pair_args(m, m.particle_material));
  for (const auto& w : m.walls)
    fmt::format_to(o, "  - particle-'{}': `{}`\n", w.name(), lammps_pair_args(m, w.material()));
  if (law.rolling == dem::RollingModel::A)
    fmt::format_to(o,
                   "- Model A (constant torque) has no LAMMPS counterpart: the sds spring here is the stiff epsd2 "
                   "one, k_t R*^2, without damping.\n");
  if (m.interactions.any_cohesion())
    fmt::format_to(o,
                   "- Cohesion: not exported. LAMMPS' `jkr` is the full JKR model (pull-off force, contact beyond "
                   "touching, a surface energy); flowlayer's SJKR is a force k A inside the contact only.\n");
  if (!law.attractive_normal)
    fmt::format_to(o, "- flowlayer clamps F_n >= 0 (`attractive_normal = false`); the deck does not.\n");
  lammps_wall_notes(o, m);
  if (!m.bed)
    fmt::format_to(o,
                   "- Fill: `fix pour` of the setup's mass as a particle count over the PSD's number fractions, "
                   "poured in waves from a block inside the setup's fill region (not at the setup's mass rate); a log "
                   "line 'Less insertions than requested' means a wave found no room for all.\n");
  start_and_stops(o, m);
  return s;
}

}  // namespace fl::sim::exporting
