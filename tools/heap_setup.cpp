#include "tools/heap_setup.hpp"

namespace fl::tools {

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

}  // namespace fl::tools
