#include "sim/setup_io.hpp"

#include "analysis/io/error.hpp"
#include "sim/datasets_dir.hpp"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <variant>

namespace fl::sim {

namespace {

// ---------------------------------------------------------------------------------------------
// Names of the enumerations in files

template <class E>
struct Names;
template <>
struct Names<dem::RollingModel> {
  static constexpr std::array<std::pair<dem::RollingModel, std::string_view>, 5> list = {
      {{dem::RollingModel::C, "C"},
       {dem::RollingModel::A, "A"},
       {dem::RollingModel::Epsd2, "epsd2"},
       {dem::RollingModel::Epsd3, "epsd3"},
       {dem::RollingModel::None, "none"}}};
};
template <>
struct Names<dem::RollingStiffness> {
  static constexpr std::array<std::pair<dem::RollingStiffness, std::string_view>, 3> list = {
      {{dem::RollingStiffness::Paper, "paper"},
       {dem::RollingStiffness::Secant, "secant"},
       {dem::RollingStiffness::Epsd2, "epsd2"}}};
};
template <>
struct Names<dem::RestitutionMapping> {
  static constexpr std::array<std::pair<dem::RestitutionMapping, std::string_view>, 2> list = {
      {{dem::RestitutionMapping::LogFormula, "log_formula"}, {dem::RestitutionMapping::Thornton2013, "thornton2013"}}};
};

template <>
struct Names<dem::EndPlates> {
  static constexpr std::array<std::pair<dem::EndPlates, std::string_view>, 2> list = {
      {{dem::EndPlates::Turning, "turning"}, {dem::EndPlates::Static, "static"}}};
};

template <class E>
std::string_view name_of(E e) {
  for (const auto& [v, n] : Names<E>::list)
    if (v == e) return n;
  throw std::logic_error("setup_io: an enumerator without a name");
}

template <class E>
std::string choices() {
  std::string s;
  for (const auto& [v, n] : Names<E>::list) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

// ---------------------------------------------------------------------------------------------
// The binding table: the single list of what a setup file holds

using Target = std::variant<double*, bool*, std::uint64_t*, int*, std::string*, dem::RollingModel*,
                            dem::RollingStiffness*, dem::RestitutionMapping*, dem::EndPlates*, dem::Psd*>;

/// One setting: a section ("geometry", "materials.particle"), a key and where the value lives.
/// A dem::Psd target owns its whole section (base_diameter, scale, mass_fraction).
struct Field {
  std::string section, key;
  Target target;
};

struct Bindings {
  std::string kind, axes;
  std::vector<Field> fields;

  template <class T>
  void add(const std::string& section, const std::string& key, T& v) {
    fields.push_back({section, key, Target{&v}});
  }
  void material(const std::string& name, dem::Material& m) {
    const std::string s = "materials." + name;
    add(s, "name", m.name);
    add(s, "density", m.density);
    add(s, "shear_modulus", m.shear_modulus);
    add(s, "poisson", m.poisson);
  }
  void interaction(const std::string& name, dem::Interaction& i) {
    const std::string s = "interactions." + name;
    add(s, "restitution", i.restitution);
    add(s, "mu_s", i.mu_s);
    add(s, "mu_r", i.mu_r);
    add(s, "cohesion_energy_density", i.cohesion_energy_density);
  }
  void psd(dem::Psd& p) { fields.push_back({"psd", "", Target{&p}}); }
  void law(dem::ContactLaw& l) {
    add("contact", "rolling_model", l.rolling);
    add("contact", "rolling_stiffness", l.rolling_stiffness);
    add("contact", "lambda_r", l.lambda_r);
    add("contact", "eta_r", l.eta_r);
    add("contact", "attractive_normal", l.attractive_normal);
    add("contact", "tangential_damping", l.tangential_damping);
    add("contact", "history_keep_magnitude", l.history_keep_magnitude);
    add("contact", "restitution_mapping", l.restitution_mapping);
  }
};

Bindings bind(dem::DrumParams& p) {
  Bindings b;
  b.kind = "drum";
  b.axes = "drum axis +y through the origin; gravity -z; omega > 0 about +y";
  b.add("geometry", "diameter", p.diameter);
  b.add("geometry", "width", p.width);
  b.add("geometry", "end_plates", p.end_plates);
  b.psd(p.psd);
  b.material("particle", p.particle);
  b.material("drum_wall", p.drum_wall);
  b.material("plates", p.plates);
  b.interaction("particle_particle", p.particle_particle);
  b.interaction("particle_drum", p.particle_drum);
  b.interaction("particle_plates", p.particle_plates);
  b.law(p.law);
  b.add("protocol", "fill_mass", p.fill_mass);
  b.add("protocol", "fill_rate", p.fill_rate);
  b.add("protocol", "fill_time", p.fill_time);
  b.add("protocol", "settle_time", p.settle_time);
  b.add("protocol", "rotation_time", p.rotation_time);
  b.add("protocol", "rpm", p.rpm);
  b.add("protocol", "spin_up_time", p.spin_up_time);
  b.add("protocol", "timestep_fraction", p.timestep_fraction);
  b.add("protocol", "seed", p.seed);
  b.add("protocol", "threads", p.threads);
  b.add("neighbours", "skin_fraction", p.skin_fraction);
  b.add("neighbours", "outer_skin_factor", p.outer_skin_factor);
  return b;
}

Bindings bind(dem::LedgeParams& p) {
  Bindings b;
  b.kind = "ledge";
  b.axes = "flow in yz: back plate at y = 0, hatch at y = length, floor z = 0, periodic across x (width); gravity -z";
  b.add("geometry", "length", p.length);
  b.add("geometry", "height", p.height);
  b.add("geometry", "width", p.width);
  b.add("geometry", "ledge_height", p.ledge_height);
  b.add("geometry", "ledge_inset", p.ledge_inset);
  b.psd(p.psd);
  b.material("particle", p.particle);
  b.material("wood", p.wood);
  b.material("perspex", p.perspex);
  b.material("steel", p.steel);
  b.interaction("particle_particle", p.particle_particle);
  b.interaction("particle_wood", p.particle_wood);
  b.interaction("particle_perspex", p.particle_perspex);
  b.interaction("particle_steel", p.particle_steel);
  b.law(p.law);
  b.add("protocol", "fill_mass", p.fill_mass);
  b.add("protocol", "fill_rate", p.fill_rate);
  b.add("protocol", "fill_bottom", p.fill_bottom);
  b.add("protocol", "fill_speed", p.fill_speed);
  b.add("protocol", "settle_time", p.settle_time);
  b.add("protocol", "hatch_time", p.hatch_time);
  b.add("protocol", "hatch_speed", p.hatch_speed);
  b.add("protocol", "hatch_travel", p.hatch_travel);
  b.add("protocol", "quiet_time", p.quiet_time);
  b.add("protocol", "max_time", p.max_time);
  b.add("protocol", "timestep_fraction", p.timestep_fraction);
  b.add("protocol", "seed", p.seed);
  b.add("protocol", "threads", p.threads);
  return b;
}

Bindings bind(dem::InclineParams& p) {
  Bindings b;
  b.kind = "incline";
  b.axes =
      "flow in xz toward +x: top bin x in [-bin_length, 0], hatch at x = 0, channel to x_end, width along y "
      "centred on 0; tilt about the pivot (x_end, 0, -pivot_depth), axis +y; gravity -z";
  b.add("geometry", "bin_length", p.bin_length);
  b.add("geometry", "bin_width", p.bin_width);
  b.add("geometry", "bin_height", p.bin_height);
  b.add("geometry", "segment1_length", p.segment1_length);
  b.add("geometry", "segment1_width", p.segment1_width);
  b.add("geometry", "segment2_length", p.segment2_length);
  b.add("geometry", "segment2_width", p.segment2_width);
  b.add("geometry", "side_wall_height", p.side_wall_height);
  b.add("geometry", "receiver_length", p.receiver_length);
  b.add("geometry", "receiver_width", p.receiver_width);
  b.add("geometry", "receiver_depth", p.receiver_depth);
  b.add("geometry", "receiver_drop", p.receiver_drop);
  b.add("geometry", "receiver_offset", p.receiver_offset);
  b.add("geometry", "pivot_depth", p.pivot_depth);
  b.add("geometry", "segment1_bottom_perspex", p.segment1_bottom_perspex);
  b.add("geometry", "periodic_width", p.periodic_width);
  b.psd(p.psd);
  b.material("particle", p.particle);
  b.material("steel", p.steel);
  b.material("perspex", p.perspex);
  b.material("aluminium", p.aluminium);
  b.interaction("particle_particle", p.particle_particle);
  b.interaction("particle_steel", p.particle_steel);
  b.interaction("particle_perspex", p.particle_perspex);
  b.interaction("particle_aluminium", p.particle_aluminium);
  b.law(p.law);
  b.add("protocol", "fill_mass", p.fill_mass);
  b.add("protocol", "fill_rate", p.fill_rate);
  b.add("protocol", "fill_bottom", p.fill_bottom);
  b.add("protocol", "fill_speed", p.fill_speed);
  b.add("protocol", "settle_time", p.settle_time);
  b.add("protocol", "hatch_speed", p.hatch_speed);
  b.add("protocol", "hatch_travel", p.hatch_travel);
  b.add("protocol", "hatch_settle", p.hatch_settle);
  b.add("protocol", "tilt_rate_deg", p.tilt_rate_deg);
  b.add("protocol", "tilt_angle_deg", p.tilt_angle_deg);
  b.add("protocol", "after_tilt", p.after_tilt);
  b.add("protocol", "timestep_fraction", p.timestep_fraction);
  b.add("protocol", "seed", p.seed);
  b.add("protocol", "threads", p.threads);
  return b;
}

// ---------------------------------------------------------------------------------------------
// Writing

std::string string_text(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"') {
      out += "\\\"";
    } else if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\u{:04X}", static_cast<unsigned>(u));
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string float_list(const dem::Psd& psd, double dem::PsdClass::*member) {
  std::string s = "[";
  for (std::size_t k = 0; k < psd.classes.size(); ++k) s += (k ? ", " : "") + toml_float(psd.classes[k].*member);
  return s + "]";
}

void write_value(std::string& out, const std::string& key, const Target& target) {
  std::visit(
      [&](auto* v) {
        using T = std::remove_pointer_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          out += key + " = " + toml_float(*v) + "\n";
        } else if constexpr (std::is_same_v<T, bool>) {
          out += key + " = " + (*v ? "true" : "false") + "\n";
        } else if constexpr (std::is_same_v<T, std::uint64_t> || std::is_same_v<T, int>) {
          out += key + " = " + std::to_string(*v) + "\n";
        } else if constexpr (std::is_same_v<T, std::string>) {
          out += key + " = " + string_text(*v) + "\n";
        } else if constexpr (std::is_same_v<T, dem::Psd>) {
          out += "base_diameter = " + toml_float(v->base_diameter) + "\n";
          out += "scale = " + float_list(*v, &dem::PsdClass::scale) + "\n";
          out += "mass_fraction = " + float_list(*v, &dem::PsdClass::mass_fraction) + "\n";
        } else {
          out += key + " = " + string_text(name_of(*v)) + "\n";
        }
      },
      target);
}

std::string write(const Bindings& b) {
  std::string out = "[setup]\nkind = " + string_text(b.kind) + "\naxes = " + string_text(b.axes) + "\n";
  std::string section;
  for (const Field& f : b.fields) {
    if (f.section != section) {
      section = f.section;
      out += "\n[" + section + "]\n";
    }
    write_value(out, f.key, f.target);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Reading

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

std::string text_of(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& x) { os << x; });
  return os.str();
}

/// Called after each value is set, with the dotted key and the line it came from.
using AfterSet = std::function<void(const std::string& key, long line, const toml::node& value)>;

class Reader {
 public:
  Reader(const Bindings& b, const std::string& source, AfterSet after)
      : b_(b), source_(source), after_(std::move(after)) {}

  void read(const toml::table& root) { read_table(root, ""); }

 private:
  [[nodiscard]] bool is_section(const std::string& path) const {
    return std::any_of(b_.fields.begin(), b_.fields.end(), [&](const Field& f) { return f.section == path; });
  }
  [[nodiscard]] bool is_super_section(const std::string& path) const {
    return std::any_of(b_.fields.begin(), b_.fields.end(),
                       [&](const Field& f) { return f.section.rfind(path + ".", 0) == 0; });
  }
  [[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& message) const {
    throw InputError(source_, line_of(n), key, message, text_of(n));
  }
  const toml::table& as_table(const toml::node& n, const std::string& key) const {
    if (const toml::table* t = n.as_table()) return *t;
    fail(n, key, "must be a table");
  }

  void read_table(const toml::table& t, const std::string& path) {
    for (const auto& [k, node] : t) {
      const std::string key = path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
      if (key == "setup") {
        read_setup_section(as_table(node, key));
      } else if (is_section(key)) {
        read_section(as_table(node, key), key);
      } else if (is_super_section(key)) {
        read_table(as_table(node, key), key);
      } else {
        throw InputError(source_, line_of(node), key, "is not a known setting");
      }
    }
  }

  void read_setup_section(const toml::table& t) {
    for (const auto& [k, node] : t) {
      const std::string key = "setup." + std::string(k.str());
      if (k.str() != "kind" && k.str() != "axes" && k.str() != "description")
        throw InputError(source_, line_of(node), key, "is not a known setting");
      const auto s = node.value<std::string>();
      if (!node.is_string() || !s) fail(node, key, "must be a string");
      if (k.str() == "kind") {
        (void)setup_kind_from_string(*s, source_, line_of(node), key);  // a kind at all
        if (*s != b_.kind) fail(node, key, "must be \"" + b_.kind + "\" here");
      }
    }
  }

  void read_section(const toml::table& t, const std::string& section) {
    for (const Field& f : b_.fields)
      if (f.section == section && std::holds_alternative<dem::Psd*>(f.target)) {
        read_psd(t, section, *std::get<dem::Psd*>(f.target));
        return;
      }
    for (const auto& entry : t) {
      // Not a structured binding: clang 14 cannot capture those in the lambdas below.
      const toml::key& k = entry.first;
      const toml::node& node = entry.second;
      const std::string key = section + "." + std::string(k.str());
      const auto field = std::find_if(b_.fields.begin(), b_.fields.end(),
                                      [&](const Field& f) { return f.section == section && f.key == k.str(); });
      if (field == b_.fields.end()) {
        if (k.str() == "note") {  // free text explaining a choice
          if (!node.is_string()) fail(node, key, "must be a string");
          continue;
        }
        throw InputError(source_, line_of(node), key, "is not a known setting");
      }
      std::visit([&](auto* v) { set(*v, node, key); }, field->target);
      if (after_) after_(key, line_of(node), node);
    }
  }

  void set(double& v, const toml::node& n, const std::string& key) const {
    const auto x = n.value<double>();
    if (!x || n.is_boolean() || n.is_string()) fail(n, key, "must be a number");
    if (!std::isfinite(*x)) fail(n, key, "must be a finite number");
    v = *x;
  }
  void set(bool& v, const toml::node& n, const std::string& key) const {
    if (!n.is_boolean()) fail(n, key, "must be true or false");
    v = *n.value<bool>();
  }
  void set(std::uint64_t& v, const toml::node& n, const std::string& key) const {
    if (!n.is_integer() || *n.value<std::int64_t>() < 0) fail(n, key, "must be a non-negative integer");
    v = static_cast<std::uint64_t>(*n.value<std::int64_t>());
  }
  void set(int& v, const toml::node& n, const std::string& key) const {
    if (!n.is_integer() || *n.value<std::int64_t>() < 0 || *n.value<std::int64_t>() > std::numeric_limits<int>::max())
      fail(n, key, "must be a non-negative integer");
    v = static_cast<int>(*n.value<std::int64_t>());
  }
  void set(std::string& v, const toml::node& n, const std::string& key) const {
    if (!n.is_string()) fail(n, key, "must be a string");
    v = *n.value<std::string>();
  }
  template <class E>
  void set(E& v, const toml::node& n, const std::string& key) const {
    const auto s = n.value<std::string>();
    if (!n.is_string() || !s) fail(n, key, "must be a string: one of " + choices<E>());
    for (const auto& [e, name] : Names<E>::list)
      if (name == *s) {
        v = e;
        return;
      }
    fail(n, key, "must be one of " + choices<E>());
  }
  void set(dem::Psd&, const toml::node&, const std::string&) const {}  // read_psd

  /// [psd]: base_diameter, and scale = [...] with mass_fraction = [...] of equal length.
  void read_psd(const toml::table& t, const std::string& section, dem::Psd& psd) {
    std::vector<double> scales, fractions;
    const toml::node* scale_node = nullptr;
    for (const auto& entry : t) {
      // Not a structured binding: clang 14 cannot capture those in the lambdas below.
      const toml::key& k = entry.first;
      const toml::node& node = entry.second;
      const std::string key = section + "." + std::string(k.str());
      if (k.str() == "base_diameter") {
        set(psd.base_diameter, node, key);
        if (after_) after_(key, line_of(node), node);
      } else if (k.str() == "scale" || k.str() == "mass_fraction") {
        const toml::array* a = node.as_array();
        if (!a) fail(node, key, "must be an array of numbers");
        auto& out = k.str() == "scale" ? scales : fractions;
        for (const toml::node& e : *a) {
          double v = 0.0;
          set(v, e, key);
          out.push_back(v);
        }
        if (k.str() == "scale") scale_node = &node;
      } else if (k.str() == "note") {
        if (!node.is_string()) fail(node, key, "must be a string");
      } else {
        throw InputError(source_, line_of(node), key, "is not a known setting");
      }
    }
    if (scales.size() != fractions.size())
      throw InputError(source_, line_of(t), section, "scale and mass_fraction must have the same length",
                       std::to_string(scales.size()) + " vs " + std::to_string(fractions.size()));
    if (!scales.empty()) {
      psd.classes.clear();
      for (std::size_t k = 0; k < scales.size(); ++k) psd.classes.push_back({scales[k], fractions[k]});
      if (after_) after_(section + ".scale", line_of(*scale_node), *scale_node);
    }
  }

  const Bindings& b_;
  const std::string& source_;
  AfterSet after_;
};

toml::table parse(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
}

void validate(const Setup& s) { s.validate(); }

/// Read `root` over `base`. An impossible result is blamed on the first key whose value makes
/// the setup fail with the same message (a second pass, validating after each value).
template <class P>
P read_params(const toml::table& root, const std::string& source, const P& base) {
  P p = base;
  Bindings b = bind(p);
  Reader(b, source, nullptr).read(root);
  std::string message;
  try {
    validate(Setup{p});
    return p;
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  try {
    validate(Setup{base});
  } catch (const std::invalid_argument& e) {
    if (e.what() == message) throw InputError(source, 0, "", message);  // not this text's doing
  }
  P q = base;
  Bindings bq = bind(q);
  Reader(bq, source, [&](const std::string& key, long line, const toml::node& value) {
    try {
      validate(Setup{q});
    } catch (const std::invalid_argument& e) {
      if (e.what() == message) throw InputError(source, line, key, message, text_of(value));
    }
  }).read(root);
  throw InputError(source, 0, "", message);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string to_toml(const Setup& setup) {
  return std::visit([](const auto& p) { return to_toml(p); }, setup.params);
}
std::string to_toml(const dem::DrumParams& p) {
  dem::DrumParams c = p;
  return write(bind(c));
}
std::string to_toml(const dem::LedgeParams& p) {
  dem::LedgeParams c = p;
  return write(bind(c));
}
std::string to_toml(const dem::InclineParams& p) {
  dem::InclineParams c = p;
  return write(bind(c));
}

Setup read_setup(const std::string& text, const std::string& source, const Setup& base) {
  const toml::table root = parse(text, source);
  return std::visit([&](const auto& p) { return Setup{read_params(root, source, p)}; }, base.params);
}

Setup read_setup(const std::string& text, const std::string& source) {
  const toml::table root = parse(text, source);
  const toml::node* kind = root.at_path("setup.kind").node();
  if (!kind)
    throw InputError(source, 1, "setup.kind", "is missing: the file must name its setup (drum, ledge, incline)");
  const auto name = kind->value<std::string>();
  if (!kind->is_string() || !name) throw InputError(source, line_of(*kind), "setup.kind", "must be a string");
  const Setup base = Setup::defaults(setup_kind_from_string(*name, source, line_of(*kind)));
  return std::visit([&](const auto& p) { return Setup{read_params(root, source, p)}; }, base.params);
}

dem::DrumParams drum_from_toml(const std::string& text, const std::string& source, const dem::DrumParams& base) {
  return read_setup(text, source, Setup{base}).get<dem::DrumParams>();
}
dem::LedgeParams ledge_from_toml(const std::string& text, const std::string& source, const dem::LedgeParams& base) {
  return read_setup(text, source, Setup{base}).get<dem::LedgeParams>();
}
dem::InclineParams incline_from_toml(const std::string& text, const std::string& source,
                                     const dem::InclineParams& base) {
  return read_setup(text, source, Setup{base}).get<dem::InclineParams>();
}

std::string read_text_file(const std::filesystem::path& file) {
  std::error_code ec;
  const auto st = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(st)) throw InputError(file.string(), 0, "", "the setup file does not exist");
  if (std::filesystem::is_directory(st)) throw InputError(file.string(), 0, "", "is a directory, not a setup file");
  if (!std::filesystem::is_regular_file(st)) throw InputError(file.string(), 0, "", "is not a regular file");
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "", "cannot open the setup file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file.string(), 0, "", "cannot read the setup file");
  return text.str();
}

Setup apply_setup_file(const Setup& base, const std::filesystem::path& file) {
  return read_setup(read_text_file(file), file.string(), base);
}

std::string toml_float(double x) {
  std::string s = fmt::format("{}", x);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

std::filesystem::path setups_directory() {
  if (const char* env = std::getenv("FLOWLAYER_SETUPS"); env && *env) return env;
  return datasets_directory() / "setups";
}

std::vector<std::string> protocol_names(SetupKind kind, const std::filesystem::path& dir) {
  std::vector<std::string> names;
  const std::string prefix = std::string(to_string(kind)) + ".";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string file = entry.path().filename().string();
    if (file.size() > prefix.size() + 5 && file.rfind(prefix, 0) == 0 && entry.path().extension() == ".toml") {
      const std::string name = file.substr(prefix.size(), file.size() - prefix.size() - 5);
      if (name.find('.') == std::string::npos && name != "paper") names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  names.insert(names.begin(), "paper");
  return names;
}

Setup resolve_setup(SetupKind kind, const std::string& protocol,
                    const std::optional<std::filesystem::path>& setup_file) {
  Setup s = Setup::defaults(kind);
  if (protocol != "paper") {
    const std::filesystem::path dir = setups_directory();
    const std::vector<std::string> names = protocol_names(kind, dir);
    if (std::find(names.begin(), names.end(), protocol) == names.end()) {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError("", 0, "--protocol",
                       fmt::format("unknown {} protocol (choose {}; overlays {}.NAME.toml in {})", to_string(kind),
                                   list, to_string(kind), dir.string()),
                       protocol);
    }
    s = apply_setup_file(s, dir / (std::string(to_string(kind)) + "." + protocol + ".toml"));
  }
  if (setup_file) s = apply_setup_file(s, *setup_file);
  return s;
}

}  // namespace fl::sim
