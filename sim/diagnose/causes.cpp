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

std::vector<Cause> common(const std::string& pp) {
  return {
      {"particle-friction", pp + ".mu_s", 0.05, 1.0, false, "particle-particle sliding friction"},
      {"particle-rolling", pp + ".mu_r", 0.0, 0.95, false,
       "particle-particle rolling resistance (particle shape through rolling model C)"},
      {"restitution", pp + ".restitution", 0.1, 0.9, false, "particle-particle coefficient of restitution"},
      {"stiffness", "materials.particle.shear_modulus", 0.1, 10.0, true,
       "particle shear modulus (the stiffness reduction), factors of the base value"},
      {"time-step", "protocol.timestep_fraction", 0.1, 0.6, false, "time step as a fraction of the Rayleigh time"},
  };
}

std::vector<Cause> with(std::vector<Cause> a, const std::vector<Cause>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

const std::vector<Cause>& causes_of(SetupKind kind) {
  static const std::vector<Cause> drum =
      with(common("interactions.particle_particle"),
           {{"wall-friction", "interactions.particle_drum.mu_s", 0.0, 1.0, false, "particle-shell sliding friction"},
            {"wall-rolling", "interactions.particle_drum.mu_r", 0.0, 0.5, false, "particle-shell rolling resistance"},
            {"end-plate-friction", "interactions.particle_plates.mu_s", 0.0, 1.0, false,
             "particle-end plate sliding friction"},
            {"end-plate-rolling", "interactions.particle_plates.mu_r", 0.0, 0.5, false,
             "particle-end plate rolling resistance"}});
  static const std::vector<Cause> ledge = with(
      common("interactions.particle_particle"),
      {{"wall-friction", "interactions.particle_perspex.mu_s", 0.0, 1.0, false, "particle-bottom plate friction"},
       {"back-plate-friction", "interactions.particle_wood.mu_s", 0.0, 1.0, false, "particle-back plate friction"}});
  static const std::vector<Cause> incline =
      with(common("interactions.particle_particle"),
           {{"wall-friction", "interactions.particle_steel.mu_s", 0.0, 1.0, false, "particle-steel plate friction"},
            {"wall-rolling", "interactions.particle_steel.mu_r", 0.0, 0.5, false, "particle-steel plate rolling"},
            {"side-wall-friction", "interactions.particle_perspex.mu_s", 0.0, 1.0, false,
             "particle-side wall (perspex) friction"}});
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

std::pair<double, double> cause_range(const Cause& c, const Setup& base) {
  if (!c.relative) return {c.lo, c.hi};
  const double v = setup_value(base, c.parameter);
  return {c.lo * v, c.hi * v};
}

std::vector<double> sample_values(const Cause& c, const Setup& base, std::size_t count) {
  const double b = setup_value(base, c.parameter);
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
