#include "tools/snapshot.hpp"

#include <toml++/toml.h>

#include <sstream>

namespace fl::tools {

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
