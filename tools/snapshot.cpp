#include "tools/snapshot.hpp"

#include "analysis/io/error.hpp"
#include "tools/setup_file.hpp"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <sstream>

namespace fl::tools {

void print_contact_resolution(const dem::System& sys) {
  const dem::ContactResolution& r = sys.contact_resolution();
  const double limit = sys.resolution_limit();
  fmt::print("  resolution       stiffest contact omega_n dt = {:.3f} at t = {:.4g} s (stable below ~{:.2f})\n",
             r.omega_dt, r.time, limit);
  // Brief peaks past the sustained-contact limit come with every filling (the paper protocol
  // reaches 0.84-0.99 with model C); warn when a run goes well past it.
  if (r.omega_dt > 1.5 * limit)
    fmt::print(stderr,
               "flowlayer simulate: warning: the time step resolves the stiffest contacts poorly: {}. Small "
               "particles held past the limit spin up (doc/dem.md, \"Contact resolution\"); lower "
               "--timestep-fraction if the run shows fast particles\n",
               sys.describe_resolution());
}

analysis::Frame snapshot(const dem::System& sys, const analysis::SetupMeta& setup) {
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
  return f;
}

analysis::SetupMeta drum_meta(const dem::DrumParams& p, const std::string& setup_toml) {
  analysis::SetupMeta m;
  m.kind = "drum";
  m.drum_radius = 0.5 * p.diameter;
  m.drum_center_x = 0.0;
  m.drum_center_z = 0.0;
  m.gravity = 9.81;
  m.setup_text = setup_toml;
  return m;
}

namespace {
toml::table material(const dem::Material& m) {
  return toml::table{
      {"name", m.name}, {"density", m.density}, {"shear_modulus", m.shear_modulus}, {"poisson", m.poisson}};
}
toml::table interaction(const dem::Interaction& i) {
  return toml::table{{"restitution", i.restitution}, {"mu_s", i.mu_s}, {"mu_r", i.mu_r}};
}
}  // namespace

std::string drum_to_toml(const dem::DrumParams& p) {
  toml::array scales, fractions;
  for (const auto& c : p.psd.classes) {
    scales.push_back(c.scale);
    fractions.push_back(c.mass_fraction);
  }
  const char* rolling = p.law.rolling == dem::RollingModel::C   ? "C"
                        : p.law.rolling == dem::RollingModel::A ? "A"
                                                                : "none";
  toml::table t{
      {"setup",
       toml::table{{"kind", "drum"}, {"axes", "drum axis +y through the origin; gravity -z; omega > 0 about +y"}}},
      {"geometry", toml::table{{"diameter", p.diameter}, {"width", p.width}}},
      {"psd", toml::table{{"base_diameter", p.psd.base_diameter}, {"scale", scales}, {"mass_fraction", fractions}}},
      {"materials",
       toml::table{
           {"particle", material(p.particle)}, {"drum_wall", material(p.drum_wall)}, {"plates", material(p.plates)}}},
      {"interactions", toml::table{{"particle_particle", interaction(p.particle_particle)},
                                   {"particle_drum", interaction(p.particle_drum)},
                                   {"particle_plates", interaction(p.particle_plates)}}},
      {"contact", toml::table{{"rolling_model", rolling},
                              {"lambda_r", p.law.lambda_r},
                              {"eta_r", p.law.eta_r},
                              {"attractive_normal", p.law.attractive_normal}}},
      {"protocol", toml::table{{"fill_mass", p.fill_mass},
                               {"fill_rate", p.fill_rate},
                               {"fill_time", p.fill_time},
                               {"settle_time", p.settle_time},
                               {"rotation_time", p.rotation_time},
                               {"rpm", p.rpm},
                               {"spin_up_time", p.spin_up_time},
                               {"timestep_fraction", p.timestep_fraction},
                               {"seed", static_cast<std::int64_t>(p.seed)}}},
  };
  std::ostringstream os;
  os << t << '\n';
  return os.str();
}

}  // namespace fl::tools

namespace fl::tools {

using setupfile::Checked;
using setupfile::line_of;

namespace {

void read_material(Checked& parent, const char* key, dem::Material& m, const std::string& source) {
  if (const toml::table* t = parent.table(key)) {
    Checked r(*t, std::string("materials.") + key + ".", source);
    m.name = r.text("name", m.name);
    m.density = r.number("density", m.density);
    m.shear_modulus = r.number("shear_modulus", m.shear_modulus);
    m.poisson = r.number("poisson", m.poisson);
    r.reject_unknown();
  }
}

void read_interaction(Checked& parent, const char* key, dem::Interaction& i, const std::string& source) {
  if (const toml::table* t = parent.table(key)) {
    Checked r(*t, std::string("interactions.") + key + ".", source);
    i.restitution = r.number("restitution", i.restitution);
    i.mu_s = r.number("mu_s", i.mu_s);
    i.mu_r = r.number("mu_r", i.mu_r);
    r.text("note", "");  // free text explaining the choice
    r.reject_unknown();
  }
}

}  // namespace

dem::DrumParams drum_from_toml(const std::string& text, const std::string& source, const dem::DrumParams& base) {
  const toml::table root = setupfile::parse(text, source);
  dem::DrumParams p = base;
  Checked top(root, "", source);
  if (const toml::table* t = top.table("setup")) {
    Checked r(*t, "setup.", source);
    const std::string kind = r.text("kind", "drum");
    r.text("axes", "");
    r.text("description", "");
    r.reject_unknown();
    if (kind != "drum") throw InputError(source, line_of(*t->get("kind")), "setup.kind", "must be \"drum\" here", kind);
  }
  if (const toml::table* t = top.table("geometry")) {
    Checked r(*t, "geometry.", source);
    p.diameter = r.number("diameter", p.diameter);
    p.width = r.number("width", p.width);
    r.reject_unknown();
  }
  if (const toml::table* t = top.table("psd")) setupfile::read_psd(*t, source, p.psd);
  if (const toml::table* t = top.table("materials")) {
    Checked r(*t, "materials.", source);
    read_material(r, "particle", p.particle, source);
    read_material(r, "drum_wall", p.drum_wall, source);
    read_material(r, "plates", p.plates, source);
    r.reject_unknown();
  }
  if (const toml::table* t = top.table("interactions")) {
    Checked r(*t, "interactions.", source);
    read_interaction(r, "particle_particle", p.particle_particle, source);
    read_interaction(r, "particle_drum", p.particle_drum, source);
    read_interaction(r, "particle_plates", p.particle_plates, source);
    r.reject_unknown();
  }
  if (const toml::table* t = top.table("contact")) {
    Checked r(*t, "contact.", source);
    const std::string rolling = r.text("rolling_model", "C");
    p.law.lambda_r = r.number("lambda_r", p.law.lambda_r);
    p.law.eta_r = r.number("eta_r", p.law.eta_r);
    p.law.attractive_normal = r.flag("attractive_normal", p.law.attractive_normal);
    r.reject_unknown();
    if (rolling == "C") {
      p.law.rolling = dem::RollingModel::C;
    } else if (rolling == "A") {
      p.law.rolling = dem::RollingModel::A;
    } else if (rolling == "none") {
      p.law.rolling = dem::RollingModel::None;
    } else {
      throw InputError(source, line_of(*t->get("rolling_model")), "contact.rolling_model", "must be C, A or none",
                       rolling);
    }
  }
  if (const toml::table* t = top.table("protocol")) {
    Checked r(*t, "protocol.", source);
    p.fill_mass = r.number("fill_mass", p.fill_mass);
    p.fill_rate = r.number("fill_rate", p.fill_rate);
    p.fill_time = r.number("fill_time", p.fill_time);
    p.settle_time = r.number("settle_time", p.settle_time);
    p.rotation_time = r.number("rotation_time", p.rotation_time);
    p.rpm = r.number("rpm", p.rpm);
    p.spin_up_time = r.number("spin_up_time", p.spin_up_time);
    p.timestep_fraction = r.number("timestep_fraction", p.timestep_fraction);
    p.seed = r.integer("seed", p.seed);
    r.reject_unknown();
  }
  top.reject_unknown();
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(source, 0, "", e.what());
  }
  return p;
}

}  // namespace fl::tools
