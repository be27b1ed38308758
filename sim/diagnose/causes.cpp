#include "sim/diagnose/causes.hpp"

#include "analysis/io/error.hpp"
#include "sim/setup_io.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fl::sim::diagnose {

namespace {

Cause numeric(std::string name, std::string key, double lo, double hi, std::string what, bool relative = false) {
  Cause c;
  c.name = std::move(name);
  c.parameter = std::move(key);
  c.lo = lo;
  c.hi = hi;
  c.relative = relative;
  c.what = std::move(what);
  return c;
}

Cause discrete(std::string name, std::string key, std::vector<std::string> choices, std::string what) {
  Cause c = numeric(std::move(name), std::move(key), 0.0, static_cast<double>(choices.size() - 1), std::move(what));
  c.choices = std::move(choices);
  return c;
}

std::vector<Cause> common(const std::string& pp) {
  return {
      numeric("particle-friction", pp + ".mu_s", 0.05, 1.0, "particle-particle sliding friction"),
      numeric("particle-rolling", pp + ".mu_r", 0.0, 0.95,
              "particle-particle rolling resistance (particle shape through rolling model C)"),
      discrete("rolling-model", "contact.rolling_model", {"C", "A", "epsd2", "epsd3"},
               "the rolling resistance model: Ai et al.'s C (the paper's) or A, LIGGGHTS' epsd2 or epsd3"),
      numeric("cohesion", pp + ".cohesion_energy_density", 0.0, 1e5,
              "particle-particle SJKR cohesion energy density k [J/m3] (F = k A)"),
      numeric("restitution", pp + ".restitution", 0.1, 0.9, "particle-particle coefficient of restitution"),
      numeric("stiffness", "materials.particle.shear_modulus", 0.1, 10.0,
              "particle shear modulus (the stiffness reduction), factors of the base value", true),
      numeric("time-step", "protocol.timestep_fraction", 0.1, 0.6, "time step as a fraction of the Rayleigh time"),
  };
}

/// The slice's width (`key`) with the fill in proportion, so the bed keeps its depth.
Cause scale(const std::string& key, const std::string& what) {
  Cause c = numeric("scale", key, 0.5, 2.0,
                    what + ", with the fill's mass and rate in proportion (factors of the base)", true);
  c.scaled_with = {"protocol.fill_mass", "protocol.fill_rate"};
  return c;
}

std::vector<Cause> with(std::vector<Cause> a, const std::vector<Cause>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

const std::vector<Cause>& causes_of(SetupKind kind) {
  static const std::vector<Cause> drum =
      with(common("interactions.particle_particle"),
           {numeric("wall-friction", "interactions.particle_drum.mu_s", 0.0, 1.0, "particle-shell sliding friction"),
            numeric("wall-rolling", "interactions.particle_drum.mu_r", 0.0, 0.5, "particle-shell rolling resistance"),
            numeric("end-plate-friction", "interactions.particle_plates.mu_s", 0.0, 1.0,
                    "particle-end plate sliding friction"),
            numeric("end-plate-rolling", "interactions.particle_plates.mu_r", 0.0, 0.5,
                    "particle-end plate rolling resistance"),
            discrete("end-plate-motion", "geometry.end_plates", {"turning", "static"},
                     "end plates turning with the shell or static"),
            scale("geometry.width", "the drum's width between its end plates")});
  static const std::vector<Cause> ledge =
      with(common("interactions.particle_particle"),
           {numeric("wall-friction", "interactions.particle_perspex.mu_s", 0.0, 1.0, "particle-bottom plate friction"),
            numeric("back-plate-friction", "interactions.particle_wood.mu_s", 0.0, 1.0, "particle-back plate friction"),
            scale("geometry.width", "the box's width (a periodic slice or between walls)")});
  static const std::vector<Cause> incline =
      with(common("interactions.particle_particle"),
           {numeric("wall-friction", "interactions.particle_steel.mu_s", 0.0, 1.0, "particle-steel plate friction"),
            numeric("wall-rolling", "interactions.particle_steel.mu_r", 0.0, 0.5, "particle-steel plate rolling"),
            numeric("side-wall-friction", "interactions.particle_perspex.mu_s", 0.0, 1.0,
                    "particle-side wall (perspex) friction"),
            scale("geometry.periodic_width", "the periodic slice's width")});
  switch (kind) {
    case SetupKind::Drum:
      return drum;
    case SetupKind::Ledge:
      return ledge;
    case SetupKind::Incline:
      break;
  }
  return incline;
}

std::vector<Cause> select_causes(SetupKind kind, const std::string& list) {
  const auto& all = causes_of(kind);
  if (list.empty()) return all;
  std::vector<Cause> out;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const Cause& c) { return c.name == name; });
    if (it == all.end()) {
      std::vector<std::string> names;
      for (const Cause& c : all) names.push_back(c.name);
      throw InputError(
          "", 0, "--causes",
          fmt::format("is not a cause of the {} (choose from {})", to_string(kind), fmt::join(names, ", ")), name);
    }
    if (std::none_of(out.begin(), out.end(), [&](const Cause& c) { return c.name == name; })) out.push_back(*it);
  }
  if (out.empty()) throw InputError("", 0, "--causes", "names no cause", list);
  return out;
}

double setup_value(const Setup& setup, const std::string& key) {
  const toml::table t = toml::parse(to_toml(setup));
  const auto node = t.at_path(key);
  if (const auto v = node.value<double>()) return *v;
  throw InputError("", 0, key, fmt::format("is not a number of the {} setup", to_string(setup.kind())));
}

double cause_value(const Cause& c, const Setup& setup) {
  if (!c.discrete()) return setup_value(setup, c.parameter);
  const toml::table t = toml::parse(to_toml(setup));
  const std::string v = t.at_path(c.parameter).value_or(std::string());
  const auto it = std::find(c.choices.begin(), c.choices.end(), v);
  if (it == c.choices.end())
    throw InputError("", 0, c.parameter, fmt::format("is none of {}", fmt::join(c.choices, ", ")), v);
  return static_cast<double>(it - c.choices.begin());
}

std::string cause_overlay(const Cause& c, double value, const Setup& base) {
  if (c.discrete()) return fmt::format("{} = \"{}\"\n", c.parameter, c.choices.at(static_cast<std::size_t>(value)));
  std::string s = c.parameter + " = " + toml_float(value) + "\n";
  if (c.scaled_with.empty()) return s;
  const double factor = value / setup_value(base, c.parameter);
  for (const std::string& key : c.scaled_with) s += key + " = " + toml_float(setup_value(base, key) * factor) + "\n";
  return s;
}

std::pair<double, double> cause_range(const Cause& c, const Setup& base) {
  if (!c.relative) return {c.lo, c.hi};
  const double v = setup_value(base, c.parameter);
  if (!(v > 0.0))
    throw InputError("", 0, c.parameter,
                     fmt::format("is not positive in the base model, so the {} cause (factors of it) has no range{}",
                                 c.name, c.name == "scale" ? " (a walled channel has no periodic slice)" : ""),
                     toml_float(v));
  return {c.lo * v, c.hi * v};
}

std::vector<double> sample_values(const Cause& c, const Setup& base, std::size_t count) {
  const double b = cause_value(c, base);
  if (c.discrete()) {
    std::vector<double> out;
    for (std::size_t k = 0; k < c.choices.size(); ++k)
      if (static_cast<double>(k) != b) out.push_back(static_cast<double>(k));
    return out;
  }
  const auto [lo, hi] = cause_range(c, base);
  const double from = std::clamp(b, lo, hi);
  std::vector<double> out;
  const bool below = from > lo, above = from < hi;
  const std::size_t n_below = below && above ? std::max<std::size_t>(1, count / 2) : (below ? count : 0);
  const std::size_t n_above = above ? count - n_below : 0;
  const auto share = [](std::size_t k, std::size_t n) { return static_cast<double>(k) / static_cast<double>(n); };
  for (std::size_t k = 0; k < n_below; ++k) out.push_back(lo + (from - lo) * share(k, n_below));
  for (std::size_t k = 1; k <= n_above; ++k) out.push_back(from + (hi - from) * share(k, n_above));
  out.erase(std::remove(out.begin(), out.end(), b), out.end());
  return out;
}

}  // namespace fl::sim::diagnose
