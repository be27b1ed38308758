// flowlayer DEM — System::checkpoint()/restore() and the factory's state (dem/state.hpp).
#include "dem/factory.hpp"
#include "dem/system.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace fl::dem {

SystemState System::checkpoint() const {
  SystemState s;
  s.time = time_;
  s.step = step_;
  s.dt = dt_;
  s.next_id = next_id_;
  s.neighbour_builds = nlist_.builds();
  s.particles = p_;
  // The list's build positions: restore() rebuilds the very same list from them (same order,
  // same pairs, same displacement trigger), so nothing has to be rebuilt here.
  if (!stale_.neighbours && nlist_.builds() > 0 && nlist_.build_positions().size() == p_.size() &&
      pair_state_.size() == nlist_.pair_count())
    s.build_position = nlist_.build_positions();
  s.has_forces = !stale_.forces && p_.force.size() == p_.size();
  for (const ContactRecord& r : pair_history()) s.pairs.push_back({r.id_a, r.id_b, r.state});
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const WallSlot* slots = wall_slots_.of(i);
    if (slots == nullptr) continue;
    for (int k = 0; k < kWallSlots; ++k) {
      const WallSlot& w = slots[k];
      if (w.wall >= 0) s.walls.push_back({p_.id[i], w.wall, k, w.state});
    }
  }
  return s;
}

namespace {
[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument("state: " + field + ": " + what);
}
bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
}  // namespace

void System::restore(const SystemState& s, bool use_forces) {
  const Particles& q = s.particles;
  const std::size_t n = s.size();
  const auto check_size = [n](std::size_t got, const char* field) {  // q.id sets n
    if (got != n) bad(field, std::to_string(got) + " entries for " + std::to_string(n) + " particles");
  };
  check_size(q.position.size(), "position");
  check_size(q.velocity.size(), "velocity");
  check_size(q.angular_velocity.size(), "angular_velocity");
  check_size(q.radius.size(), "radius");
  check_size(q.mass.size(), "mass");
  check_size(q.inertia.size(), "inertia");
  check_size(q.material.size(), "material");
  if (!s.build_position.empty()) check_size(s.build_position.size(), "build_position");
  use_forces = use_forces && s.has_forces;
  if (use_forces) {
    check_size(q.force.size(), "force");
    check_size(q.torque.size(), "torque");
    if (std::abs(s.dt - dt_) > 1e-12 * dt_)
      bad("dt", "an exact restart needs the same time step (state " + std::to_string(s.dt) + " s, system " +
                    std::to_string(dt_) + " s)");
  }
  if (!(std::isfinite(s.time) && s.time >= 0.0)) bad("time", std::to_string(s.time));
  std::unordered_map<std::int64_t, std::uint32_t> index;
  index.reserve(n);
  std::int64_t max_id = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = "particle " + std::to_string(i);
    if (!index.emplace(q.id[i], static_cast<std::uint32_t>(i)).second)
      bad("id", "id " + std::to_string(q.id[i]) + " appears twice");
    max_id = std::max(max_id, q.id[i]);
    if (q.material[i] < 0 || q.material[i] >= static_cast<std::int32_t>(materials_.size()))
      bad("material", at + ": material index " + std::to_string(q.material[i]) + " is not defined in this setup");
    if (!(q.radius[i] > 0.0 && std::isfinite(q.radius[i]))) bad("radius", at + ": " + std::to_string(q.radius[i]));
    if (!(q.mass[i] > 0.0 && std::isfinite(q.mass[i]))) bad("mass", at + ": " + std::to_string(q.mass[i]));
    if (!(q.inertia[i] > 0.0 && std::isfinite(q.inertia[i]))) bad("inertia", at + ": " + std::to_string(q.inertia[i]));
    if (!finite(q.position[i]) || !finite(q.velocity[i]) || !finite(q.angular_velocity[i]))
      bad("position/velocity", at + " (id " + std::to_string(q.id[i]) + ") is not finite");
  }
  // Particles.
  p_ = q;
  if (!use_forces) {
    p_.force.assign(n, Vec3::Zero());
    p_.torque.assign(n, Vec3::Zero());
  }
  // Wall histories.
  wall_slots_.clear(n);
  for (const auto& w : s.walls) {
    const auto it = index.find(w.id);
    if (it == index.end()) bad("wall contacts", "particle id " + std::to_string(w.id) + " is not in the state");
    if (w.wall < 0 || w.wall >= static_cast<std::int32_t>(walls_.size()))
      bad("wall contacts", "wall index " + std::to_string(w.wall) + " is not defined in this setup");
    if (w.slot < 0 || w.slot >= kWallSlots) bad("wall contacts", "slot " + std::to_string(w.slot));
    wall_slots_.ensure(it->second)[w.slot] = WallSlot{w.wall, w.state};
  }
  time_ = s.time;
  step_ = s.step;
  next_id_ = std::max(s.next_id, max_id + 1);
  for (Wall& w : walls_) w.update(time_);
  // Neighbour list from the stored order, and the pair histories on it.
  std::vector<std::uint32_t> old_i, old_j;
  std::vector<ContactState> old_state;
  for (const auto& r : s.pairs) {
    const auto a = index.find(r.id_a), b = index.find(r.id_b);
    if (a == index.end() || b == index.end())
      bad("pair contacts",
          "particle id " + std::to_string(a == index.end() ? r.id_a : r.id_b) + " is not in the state");
    old_i.push_back(a->second);
    old_j.push_back(b->second);
    old_state.push_back(r.state);
  }
  if (n > 0) {
    const double r_min = *std::min_element(p_.radius.begin(), p_.radius.end());
    const bool same_list = !s.build_position.empty();
    nlist_.forget_outer();
    nlist_.build(same_list ? s.build_position : p_.position, p_.radius, cfg_.domain, cfg_.skin_fraction * 2.0 * r_min,
                 active_threads());
    transfer_history(old_i, old_j, old_state, nullptr);
    if (same_list && s.neighbour_builds > 0) nlist_.set_builds(static_cast<std::size_t>(s.neighbour_builds));
    stale_.neighbours = false;
  } else {
    pair_state_.clear();
    pair_touch_.clear();
    stale_.neighbours = true;
  }
  stale_.wall_reach = true;
  stale_.pair_geometry = true;
  stale_.forces = !(use_forces && n > 0);
}

FactoryState Factory::state() const {
  FactoryState s = st_;
  std::ostringstream rng;
  rng << rng_;
  s.rng = rng.str();
  return s;
}

void Factory::restore(const FactoryState& s) {
  if (s.class_mass.size() != st_.class_mass.size() || s.class_count.size() != st_.class_count.size())
    throw std::invalid_argument("factory state: " + std::to_string(s.class_mass.size()) +
                                " size classes, the PSD has " + std::to_string(st_.class_mass.size()));
  std::istringstream rng(s.rng);
  std::mt19937_64 r;
  rng >> r;
  if (rng.fail()) throw std::invalid_argument("factory state: the random-number generator state is not readable");
  rng_ = r;
  st_ = s;
  st_.rng.clear();
}

}  // namespace fl::dem
