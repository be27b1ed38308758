#include "tools/heap_setup.hpp"
#include "tools/setup_file.hpp"

#include "analysis/io/error.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace fl::tools {

namespace {

/// One setting of a setup: a section ("geometry"), a key and where the value lives.
struct Field {
  std::string section, key;
  double* number = nullptr;
  bool* flag = nullptr;
  std::uint64_t* integer = nullptr;
};

/// Everything a heap setup file holds, bound to the parameters it reads or writes.
struct Bindings {
  std::string kind, axes;
  std::vector<Field> fields;
  std::vector<std::pair<std::string, dem::Material*>> materials;
  std::vector<std::pair<std::string, dem::Interaction*>> interactions;
  dem::Psd* psd = nullptr;
  dem::ContactLaw* law = nullptr;
  void num(const char* section, const char* key, double& v) { fields.push_back({section, key, &v, nullptr, nullptr}); }
  void flag(const char* section, const char* key, bool& v) { fields.push_back({section, key, nullptr, &v, nullptr}); }
  void integer(const char* section, const char* key, std::uint64_t& v) {
    fields.push_back({section, key, nullptr, nullptr, &v});
  }
};

Bindings bind(dem::LedgeParams& p) {
  Bindings b;
  b.kind = "ledge";
  b.axes = "flow in yz: back plate at y = 0, hatch at y = length, floor z = 0, periodic across x (width); gravity -z";
  b.num("geometry", "length", p.length);
  b.num("geometry", "height", p.height);
  b.num("geometry", "width", p.width);
  b.num("geometry", "ledge_height", p.ledge_height);
  b.num("geometry", "ledge_inset", p.ledge_inset);
  b.num("protocol", "fill_mass", p.fill_mass);
  b.num("protocol", "fill_rate", p.fill_rate);
  b.num("protocol", "fill_bottom", p.fill_bottom);
  b.num("protocol", "fill_speed", p.fill_speed);
  b.num("protocol", "settle_time", p.settle_time);
  b.num("protocol", "hatch_time", p.hatch_time);
  b.num("protocol", "hatch_speed", p.hatch_speed);
  b.num("protocol", "hatch_travel", p.hatch_travel);
  b.num("protocol", "quiet_time", p.quiet_time);
  b.num("protocol", "max_time", p.max_time);
  b.num("protocol", "timestep_fraction", p.timestep_fraction);
  b.integer("protocol", "seed", p.seed);
  b.materials = {{"particle", &p.particle}, {"wood", &p.wood}, {"perspex", &p.perspex}, {"steel", &p.steel}};
  b.interactions = {{"particle_particle", &p.particle_particle},
                    {"particle_wood", &p.particle_wood},
                    {"particle_perspex", &p.particle_perspex},
                    {"particle_steel", &p.particle_steel}};
  b.psd = &p.psd;
  b.law = &p.law;
  return b;
}

Bindings bind(dem::InclineParams& p) {
  Bindings b;
  b.kind = "incline";
  b.axes =
      "flow in xz toward +x: top bin x in [-bin_length, 0], hatch at x = 0, channel to x_end, width along y "
      "centred on 0; tilt about the pivot (x_end, 0, -pivot_depth), axis +y; gravity -z";
  b.num("geometry", "bin_length", p.bin_length);
  b.num("geometry", "bin_width", p.bin_width);
  b.num("geometry", "bin_height", p.bin_height);
  b.num("geometry", "segment1_length", p.segment1_length);
  b.num("geometry", "segment1_width", p.segment1_width);
  b.num("geometry", "segment2_length", p.segment2_length);
  b.num("geometry", "segment2_width", p.segment2_width);
  b.num("geometry", "side_wall_height", p.side_wall_height);
  b.num("geometry", "receiver_length", p.receiver_length);
  b.num("geometry", "receiver_width", p.receiver_width);
  b.num("geometry", "receiver_depth", p.receiver_depth);
  b.num("geometry", "receiver_drop", p.receiver_drop);
  b.num("geometry", "receiver_offset", p.receiver_offset);
  b.num("geometry", "pivot_depth", p.pivot_depth);
  b.flag("geometry", "segment1_bottom_perspex", p.segment1_bottom_perspex);
  b.num("geometry", "periodic_width", p.periodic_width);
  b.num("protocol", "fill_mass", p.fill_mass);
  b.num("protocol", "fill_rate", p.fill_rate);
  b.num("protocol", "fill_bottom", p.fill_bottom);
  b.num("protocol", "fill_speed", p.fill_speed);
  b.num("protocol", "settle_time", p.settle_time);
  b.num("protocol", "hatch_speed", p.hatch_speed);
  b.num("protocol", "hatch_travel", p.hatch_travel);
  b.num("protocol", "hatch_settle", p.hatch_settle);
  b.num("protocol", "tilt_rate_deg", p.tilt_rate_deg);
  b.num("protocol", "tilt_angle_deg", p.tilt_angle_deg);
  b.num("protocol", "after_tilt", p.after_tilt);
  b.num("protocol", "timestep_fraction", p.timestep_fraction);
  b.integer("protocol", "seed", p.seed);
  b.materials = {{"particle", &p.particle}, {"steel", &p.steel}, {"perspex", &p.perspex}, {"aluminium", &p.aluminium}};
  b.interactions = {{"particle_particle", &p.particle_particle},
                    {"particle_steel", &p.particle_steel},
                    {"particle_perspex", &p.particle_perspex},
                    {"particle_aluminium", &p.particle_aluminium}};
  b.psd = &p.psd;
  b.law = &p.law;
  return b;
}

const char* rolling_name(dem::RollingModel m) {
  return m == dem::RollingModel::C ? "C" : m == dem::RollingModel::A ? "A" : "none";
}

std::string write(const Bindings& b) {
  toml::table root;
  root.insert("setup", toml::table{{"kind", b.kind}, {"axes", b.axes}});
  for (const Field& f : b.fields) {
    if (!root.contains(f.section)) root.insert(f.section, toml::table{});
    toml::table& t = *root[f.section].as_table();
    if (f.number) t.insert(f.key, *f.number);
    if (f.flag) t.insert(f.key, *f.flag);
    if (f.integer) t.insert(f.key, static_cast<std::int64_t>(*f.integer));
  }
  toml::array scales, fractions;
  for (const auto& c : b.psd->classes) {
    scales.push_back(c.scale);
    fractions.push_back(c.mass_fraction);
  }
  root.insert("psd",
              toml::table{{"base_diameter", b.psd->base_diameter}, {"scale", scales}, {"mass_fraction", fractions}});
  toml::table mats, inters;
  for (const auto& [name, m] : b.materials)
    mats.insert(
        name,
        toml::table{
            {"name", m->name}, {"density", m->density}, {"shear_modulus", m->shear_modulus}, {"poisson", m->poisson}});
  for (const auto& [name, i] : b.interactions)
    inters.insert(name, toml::table{{"restitution", i->restitution}, {"mu_s", i->mu_s}, {"mu_r", i->mu_r}});
  root.insert("materials", mats);
  root.insert("interactions", inters);
  root.insert("contact", toml::table{{"rolling_model", rolling_name(b.law->rolling)},
                                     {"lambda_r", b.law->lambda_r},
                                     {"eta_r", b.law->eta_r},
                                     {"attractive_normal", b.law->attractive_normal}});
  std::ostringstream os;
  os << root << '\n';
  return os.str();
}

using setupfile::Checked;
using setupfile::line_of;

void read(const std::string& text, const std::string& source, Bindings& b) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
  Checked top(root, "", source);
  if (const toml::table* t = top.table("setup")) {
    Checked r(*t, "setup.", source);
    const std::string kind = r.text("kind", b.kind);
    r.text("axes", "");
    r.text("description", "");
    r.reject_unknown();
    if (kind != b.kind)
      throw InputError(source, line_of(*t->get("kind")), "setup.kind", "must be \"" + b.kind + "\" here", kind);
  }
  std::vector<std::string> sections;
  for (const Field& f : b.fields)
    if (std::find(sections.begin(), sections.end(), f.section) == sections.end()) sections.push_back(f.section);
  for (const std::string& sec : sections) {
    const toml::table* t = top.table(sec);
    if (!t) continue;
    Checked r(*t, sec + ".", source);
    for (const Field& f : b.fields) {
      if (f.section != sec) continue;
      if (f.number) *f.number = r.number(f.key, *f.number);
      if (f.flag) *f.flag = r.flag(f.key, *f.flag);
      if (f.integer) *f.integer = r.integer(f.key, *f.integer);
    }
    r.reject_unknown();
  }
  if (const toml::table* t = top.table("psd")) setupfile::read_psd(*t, source, *b.psd);
  if (const toml::table* t = top.table("materials")) {
    Checked r(*t, "materials.", source);
    for (auto& [name, m] : b.materials) {
      if (const toml::table* mt = r.table(name)) {
        Checked q(*mt, "materials." + name + ".", source);
        m->name = q.text("name", m->name);
        m->density = q.number("density", m->density);
        m->shear_modulus = q.number("shear_modulus", m->shear_modulus);
        m->poisson = q.number("poisson", m->poisson);
        q.text("note", "");
        q.reject_unknown();
      }
    }
    r.reject_unknown();
  }
  if (const toml::table* t = top.table("interactions")) {
    Checked r(*t, "interactions.", source);
    for (auto& [name, i] : b.interactions) {
      if (const toml::table* it = r.table(name)) {
        Checked q(*it, "interactions." + name + ".", source);
        i->restitution = q.number("restitution", i->restitution);
        i->mu_s = q.number("mu_s", i->mu_s);
        i->mu_r = q.number("mu_r", i->mu_r);
        q.text("note", "");
        q.reject_unknown();
      }
    }
    r.reject_unknown();
  }
  if (const toml::table* t = top.table("contact")) {
    Checked r(*t, "contact.", source);
    const std::string rolling = r.text("rolling_model", rolling_name(b.law->rolling));
    b.law->lambda_r = r.number("lambda_r", b.law->lambda_r);
    b.law->eta_r = r.number("eta_r", b.law->eta_r);
    b.law->attractive_normal = r.flag("attractive_normal", b.law->attractive_normal);
    r.reject_unknown();
    if (rolling == "C") {
      b.law->rolling = dem::RollingModel::C;
    } else if (rolling == "A") {
      b.law->rolling = dem::RollingModel::A;
    } else if (rolling == "none") {
      b.law->rolling = dem::RollingModel::None;
    } else {
      throw InputError(source, line_of(*t->get("rolling_model")), "contact.rolling_model", "must be C, A or none",
                       rolling);
    }
  }
  top.reject_unknown();
}

template <class P>
P from_toml(const std::string& text, const std::string& source, const P& base) {
  P p = base;
  Bindings b = bind(p);
  read(text, source, b);
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(source, 0, "", e.what());
  }
  return p;
}

}  // namespace

std::string ledge_to_toml(const dem::LedgeParams& p) {
  dem::LedgeParams c = p;
  return write(bind(c));
}
dem::LedgeParams ledge_from_toml(const std::string& text, const std::string& source, const dem::LedgeParams& base) {
  return from_toml(text, source, base);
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

std::string incline_to_toml(const dem::InclineParams& p) {
  dem::InclineParams c = p;
  return write(bind(c));
}
dem::InclineParams incline_from_toml(const std::string& text, const std::string& source,
                                     const dem::InclineParams& base) {
  return from_toml(text, source, base);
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
