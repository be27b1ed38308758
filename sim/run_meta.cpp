#include "sim/run_meta.hpp"

namespace fl::sim {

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

analysis::SetupMeta ledge_meta(const dem::LedgeParams& p, const std::string& setup_toml) {
  analysis::SetupMeta m;
  m.kind = "ledge";
  m.ledge_axis = 1;
  m.ledge_position = p.ledge_position();
  m.ledge_sign = -1;
  m.gravity = 9.81;
  m.setup_text = setup_toml;
  return m;
}

analysis::SetupMeta incline_meta(const dem::InclineParams& p, const std::string& setup_toml) {
  (void)p;
  analysis::SetupMeta m;
  m.kind = "incline";
  m.gravity = 9.81;
  m.setup_text = setup_toml;
  return m;
}

}  // namespace fl::sim
