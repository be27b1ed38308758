// flowlayer Python module — keyword arguments as the CLI's analysis options (python/options.hpp).
#include "python/options.hpp"

#include <fmt/format.h>

#include <initializer_list>
#include <string>

namespace fl::python {

namespace {

std::string number_text(double v) { return fmt::format("{:.17g}", v); }

/// A number or a sequence of numbers as the CLI's comma list.
std::string list_text(const py::handle& obj) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (!py::isinstance<py::sequence>(obj)) return number_text(obj.cast<double>());
  std::string s;
  for (const auto& x : obj.cast<py::sequence>()) {
    if (!s.empty()) s += ',';
    s += number_text(x.cast<double>());
  }
  return s;
}

std::string choice(const py::handle& v, const char* key, std::initializer_list<const char*> allowed) {
  const auto s = v.cast<std::string>();
  std::string names;
  for (const char* a : allowed) {
    if (s == a) return s;
    if (!names.empty()) names += ", ";
    names += a;
  }
  throw py::value_error(fmt::format("{}: must be one of {} (value '{}')", key, names, s));
}

bool set_reader(tools::Common& o, const std::string& k, const py::handle& v) {
  if (k == "format") {
    o.format = v.cast<std::string>();
  } else if (k == "density") {
    o.density = v.cast<double>();
  } else if (k == "dt") {
    o.dt = v.cast<double>();
  } else if (k == "length_scale") {
    o.length_scale = v.cast<double>();
  } else {
    return false;
  }
  return true;
}

bool set_setup(tools::Common& o, const std::string& k, const py::handle& v) {
  if (k == "setup") {
    o.setup = choice(v, "setup", {"drum", "ledge", "incline", "generic"});
  } else if (k == "drum_radius") {
    o.drum_radius = v.cast<double>();
  } else if (k == "drum_center") {
    o.drum_center = list_text(v);
  } else if (k == "ledge_x") {
    o.ledge_x = v.cast<double>();
  } else if (k == "ledge_axis") {
    o.ledge_axis = choice(v, "ledge_axis", {"x", "y", "z"});
  } else if (k == "ledge_sign") {
    const int s = v.cast<int>();
    if (s != 1 && s != -1) throw py::value_error(fmt::format("ledge_sign: must be +1 or -1 (value {})", s));
    o.ledge_sign = s;
  } else if (k == "gravity") {
    o.gravity = v.cast<double>();
  } else if (k == "plane") {
    o.plane = choice(v, "plane", {"auto", "xz", "yz"});
  } else {
    return false;
  }
  return true;
}

bool set_layer(tools::Common& o, const std::string& k, const py::handle& v) {
  if (k == "bins") {
    o.bins = list_text(v);
  } else if (k == "bins_m") {
    o.bins_m = list_text(v);
  } else if (k == "speed") {
    o.speed = choice(v, "speed", {"inplane", "3d"});
  } else if (k == "normalise") {
    o.normalise = choice(v, "normalise", {"3d", "inplane"});
  } else if (k == "wall_fraction") {
    o.wall_fraction = v.cast<double>();
  } else if (k == "quasi_static_below") {
    o.qs_below = v.cast<double>();
  } else if (k == "gaseous_above") {
    o.gas_above = v.cast<double>();
  } else {
    return false;
  }
  return true;
}

}  // namespace

std::string interval_text(const py::handle& obj) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  std::string s;
  for (const auto& iv : obj.cast<py::sequence>()) {
    const auto pair = iv.cast<py::sequence>();
    if (pair.size() != 2) throw py::value_error("intervals: each interval is a pair (vmin, vmax)");
    if (!s.empty()) s += ',';
    s += number_text(pair[0].cast<double>()) + "-" + number_text(pair[1].cast<double>());
  }
  return s;
}

tools::Common common_options(const py::kwargs& kw, const char* function, OptionGroups g) {
  tools::Common o;
  o.quiet = true;
  for (const auto& [key, value] : kw) {
    const auto k = key.cast<std::string>();
    if (value.is_none()) continue;
    if (g.intervals && k == "intervals") {
      o.intervals = interval_text(value);
      continue;
    }
    if ((g.reader && set_reader(o, k, value)) || (g.setup && set_setup(o, k, value)) ||
        (g.layer && set_layer(o, k, value)))
      continue;
    throw py::type_error(fmt::format("{}() got an unexpected keyword argument '{}'", function, k));
  }
  if (!o.bins.empty() && !o.bins_m.empty()) throw py::value_error("bins and bins_m exclude each other");
  return o;
}

}  // namespace fl::python
