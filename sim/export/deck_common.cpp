#include "sim/export/deck_common.hpp"

#include "sim/export/schedule_formula.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace fl::sim::exporting {

std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::int64_t run_steps(const ExportModel& m) {
  return static_cast<std::int64_t>(std::llround((m.end_time - m.start_time) / m.dt));
}

std::int64_t dump_every_steps(const ExportModel& m) {
  return std::max<std::int64_t>(1, std::llround(m.frame_interval / m.dt));
}

std::string wall_id(std::size_t k) { return "wall" + std::to_string(k + 1); }

std::int64_t prime_seed(std::uint64_t seed, int n) {
  auto prime = [](std::int64_t v) {
    for (std::int64_t d = 2; d * d <= v; ++d)
      if (v % d == 0) return false;
    return true;
  };
  std::int64_t v = 10007 + static_cast<std::int64_t>(seed % 1000000) * 1000;
  for (int found = -1; found < n; ++v)
    if (prime(v) && ++found == n) return v;
  return v;
}

bool wall_moves(const dem::Wall& w) {
  const auto& k = w.motion();
  const dem::Schedule* s = nullptr;
  if (k.type == dem::Kinematics::Type::Rotation) s = &k.omega;
  if (k.type == dem::Kinematics::Type::Translation) s = &k.speed;
  if (!s) return false;
  return std::any_of(s->points().begin(), s->points().end(), [](const auto& p) { return p.second != 0.0; });
}

std::string motion_variables(const dem::Wall& w, const std::string& id) {
  if (!wall_moves(w)) return "";
  const auto& k = w.motion();
  if (k.type == dem::Kinematics::Type::Rotation)
    return fmt::format("variable {}_w equal {}\n", id, schedule_value_formula(k.omega, "v_t"));
  const dem::Vec3 d = k.direction.normalized();
  const std::string v = schedule_value_formula(k.speed, "v_t");
  return fmt::format(
      "variable {0}_vx equal {1}*({4})\nvariable {0}_vy equal {2}*({4})\nvariable {0}_vz equal {3}*({4})\n", id,
      num(d.x()), num(d.y()), num(d.z()), v);
}

std::string deck_banner(const ExportModel& m, const std::string& engine, const std::string& setup_name) {
  return fmt::format(
      "# flowlayer export: the {} setup '{}' as a {} input deck (flowlayer export; doc/export.md).\n"
      "# Deck time 0 is setup time {} s; it runs to setup time {} s in {} steps of {} s\n"
      "# ({} of the Rayleigh time of the smallest particle, as flowlayer). What differs from\n"
      "# flowlayer's law and setup: NOTES.md.\n",
      to_string(m.kind), setup_name, engine, num(m.start_time), num(m.end_time), run_steps(m), num(m.dt),
      num(m.timestep_fraction));
}

}  // namespace fl::sim::exporting
