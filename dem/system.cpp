#include "dem/system.hpp"

#include "dem/timestep.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace fl::dem {

System::System(SystemConfig config) : cfg_(std::move(config)) {
  cfg_.domain.validate();
  cfg_.law.validate();
  if (!(cfg_.skin_fraction > 0.0 && std::isfinite(cfg_.skin_fraction)))
    throw std::invalid_argument("system: skin_fraction = " + std::to_string(cfg_.skin_fraction) + " (need > 0)");
  if (cfg_.threads < 0) throw std::invalid_argument("system: threads = " + std::to_string(cfg_.threads));
}

int System::add_material(const Material& m) {
  m.validate();
  materials_.push_back(m);
  InteractionTable t(materials_.size());
  for (std::size_t a = 0; a + 1 < materials_.size(); ++a)
    for (std::size_t b = a; b + 1 < materials_.size(); ++b) t.set(a, b, table_.get(a, b));
  table_ = std::move(t);
  prepared_ = false;
  return static_cast<int>(materials_.size() - 1);
}

void System::set_interaction(int a, int b, const Interaction& i) {
  const auto n = static_cast<int>(materials_.size());
  if (a < 0 || b < 0 || a >= n || b >= n)
    throw std::out_of_range("set_interaction: material index " + std::to_string(a) + "/" + std::to_string(b) +
                            " out of range (" + std::to_string(n) + " materials)");
  i.validate("'" + materials_[static_cast<std::size_t>(a)].name + "'-'" + materials_[static_cast<std::size_t>(b)].name +
             "'");
  table_.set(static_cast<std::size_t>(a), static_cast<std::size_t>(b), i);
  prepared_ = false;
}

int System::add_wall(Wall w) {
  if (w.material() < 0 || w.material() >= static_cast<int>(materials_.size()))
    throw std::out_of_range("add_wall '" + w.name() + "': material index " + std::to_string(w.material()) +
                            " out of range");
  w.update(time_);
  walls_.push_back(std::move(w));
  prepared_ = false;
  return static_cast<int>(walls_.size() - 1);
}

std::int64_t System::add_particle(const Vec3& x, const Vec3& v, double radius, int material) {
  if (material < 0 || material >= static_cast<int>(materials_.size()))
    throw std::out_of_range("add_particle: material index " + std::to_string(material) + " out of range");
  if (!(radius > 0.0 && std::isfinite(radius)))
    throw std::invalid_argument("add_particle: radius = " + std::to_string(radius) + " (need > 0)");
  const std::int64_t pid = next_id_++;
  p_.add(pid, x, v, radius, materials_[static_cast<std::size_t>(material)].density, material);
  wall_slots_.resize(p_.size() * kWallSlots);
  force_rebuild_ = true;
  forces_valid_ = false;
  return pid;
}

void System::set_timestep(double dt) {
  if (!(dt > 0.0 && std::isfinite(dt))) throw std::invalid_argument("time step dt = " + std::to_string(dt) + " s");
  dt_ = dt;
}

void System::set_timestep_fraction(double fraction, double r_min, int material) {
  if (!(fraction > 0.0 && fraction <= 1.0)) {
    throw std::invalid_argument("time step fraction = " + std::to_string(fraction) +
                                " of the Rayleigh time is unstable or impossible (need 0 < fraction <= 1; the "
                                "paper found > 70 % unstable)");
  }
  const Material& m = materials_.at(static_cast<std::size_t>(material));
  set_timestep(fraction * rayleigh_time(r_min, m.density, m.shear_modulus, m.poisson));
}

void System::prepare() {
  if (dt_ <= 0.0) throw std::logic_error("system: set a time step before stepping");
  const std::size_t nm = materials_.size();
  pair_constants_.resize(nm * nm);
  for (std::size_t a = 0; a < nm; ++a) {
    for (std::size_t b = 0; b < nm; ++b) {
      const Interaction& it = table_.get(a, b);
      it.validate("'" + materials_[a].name + "'-'" + materials_[b].name + "'");
      pair_constants_[a * nm + b] =
          make_pair_constants(materials_[a].youngs_modulus(), materials_[a].poisson, materials_[b].youngs_modulus(),
                              materials_[b].poisson, it.restitution, it.mu_s, it.mu_r, cfg_.law.restitution_mapping);
    }
  }
  const int threads = cfg_.threads > 0 ? cfg_.threads : omp_get_max_threads();
  thread_force_.assign(static_cast<std::size_t>(threads), {});
  thread_torque_.assign(static_cast<std::size_t>(threads), {});
  for (Wall& w : walls_) w.update(time_);
  prepared_ = true;
}

void System::transfer_history(const std::vector<std::uint32_t>& old_i, const std::vector<std::uint32_t>& old_j,
                              const std::vector<ContactState>& old_state, const std::vector<std::size_t>* inverse) {
  struct Entry {
    std::uint32_t a, b;
    ContactState s;
  };
  std::vector<Entry> live;
  for (std::size_t k = 0; k < old_state.size(); ++k) {
    const ContactState& s = old_state[k];
    if (s.shear.isZero(0.0) && s.roll_torque.isZero(0.0)) continue;
    std::size_t a = old_i[k], b = old_j[k];
    if (inverse) {
      a = (*inverse)[a];
      b = (*inverse)[b];
      if (a == SIZE_MAX || b == SIZE_MAX) continue;  // a removed particle
    }
    Entry e{static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), s};
    if (e.a > e.b) {  // roles swap: the history is "i relative to j", so it changes sign
      std::swap(e.a, e.b);
      e.s.shear = -e.s.shear;
      e.s.roll_torque = -e.s.roll_torque;
    }
    live.push_back(e);
  }
  pair_state_.assign(nlist_.pair_count(), ContactState{});
  const auto& off = nlist_.offsets();
  const auto& pj = nlist_.pair_j();
  for (const Entry& e : live) {
    if (e.a + 1 >= off.size()) continue;
    auto first = pj.begin() + off[e.a], last = pj.begin() + off[e.a + 1];
    auto it = std::lower_bound(first, last, e.b);
    if (it != last && *it == e.b) pair_state_[static_cast<std::size_t>(it - pj.begin())] = e.s;
  }
}

void System::rebuild_neighbours(bool force_sort) {
  const double r_min = p_.size() ? *std::min_element(p_.radius.begin(), p_.radius.end()) : 0.0;
  const double skin = cfg_.skin_fraction * 2.0 * r_min;
  // Keep the old list's live contacts for the transfer.
  std::vector<std::uint32_t> old_i = nlist_.pair_i(), old_j = nlist_.pair_j();
  std::vector<ContactState> old_state = std::move(pair_state_);
  if (old_state.size() != old_i.size()) old_state.assign(old_i.size(), ContactState{});

  nlist_.build(p_.position, p_.radius, cfg_.domain, skin);
  const bool sort_now = force_sort || (cfg_.sort_every_builds > 0 &&
                                       (nlist_.builds() % static_cast<std::size_t>(cfg_.sort_every_builds)) == 1);
  if (sort_now && p_.size() > 1) {
    // Cell-ordered storage: particles of one cell are contiguous (stable within a cell).
    std::vector<std::size_t> order(p_.size());
    std::iota(order.begin(), order.end(), 0);
    const auto& cell = nlist_.cell_of();
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cell[a] < cell[b]; });
    std::vector<std::size_t> inverse(p_.size());
    for (std::size_t k = 0; k < order.size(); ++k) inverse[order[k]] = k;
    p_.permute(order);
    std::vector<WallSlot> slots(wall_slots_.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      for (int s = 0; s < kWallSlots; ++s) slots[k * kWallSlots + s] = wall_slots_[order[k] * kWallSlots + s];
    wall_slots_.swap(slots);
    nlist_.build(p_.position, p_.radius, cfg_.domain, skin);
    transfer_history(old_i, old_j, old_state, &inverse);
  } else {
    transfer_history(old_i, old_j, old_state, nullptr);
  }
  force_rebuild_ = false;
}

void System::remove_particles(const std::vector<char>& remove) {
  if (remove.size() != p_.size()) throw std::invalid_argument("remove_particles: flag count mismatch");
  std::vector<std::size_t> inverse(p_.size(), SIZE_MAX);
  std::vector<WallSlot> slots;
  std::size_t k = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (remove[i]) continue;
    inverse[i] = k++;
    for (int s = 0; s < kWallSlots; ++s) slots.push_back(wall_slots_[i * kWallSlots + s]);
  }
  if (k == p_.size()) return;
  std::vector<std::uint32_t> old_i = nlist_.pair_i(), old_j = nlist_.pair_j();
  std::vector<ContactState> old_state = std::move(pair_state_);
  p_.remove_if(remove);
  wall_slots_.swap(slots);
  const double r_min = p_.size() ? *std::min_element(p_.radius.begin(), p_.radius.end()) : 0.0;
  nlist_.build(p_.position, p_.radius, cfg_.domain, cfg_.skin_fraction * 2.0 * r_min);
  if (old_state.size() == old_i.size()) {
    transfer_history(old_i, old_j, old_state, &inverse);
  } else {
    pair_state_.assign(nlist_.pair_count(), ContactState{});
  }
  forces_valid_ = false;
}

void System::compute_forces() {
  const std::size_t n = p_.size();
  const std::size_t nm = materials_.size();
  const int nthreads = active_threads();
  const std::size_t npairs = nlist_.pair_count();
  const auto& pi = nlist_.pair_i();
  const auto& pj = nlist_.pair_j();
  const ContactLaw law = cfg_.law;
  const Domain dom = cfg_.domain;
  const double dt = dt_;
  const Vec3* x = p_.position.data();
  const Vec3* v = p_.velocity.data();
  const Vec3* w = p_.angular_velocity.data();
  const double* rad = p_.radius.data();
  const double* mass = p_.mass.data();
  const double* inert = p_.inertia.data();
  const std::int32_t* mat = p_.material.data();
  ContactState* state = pair_state_.data();
  std::size_t pair_contacts = 0;

  for (int t = 0; t < nthreads; ++t) {
    thread_force_[static_cast<std::size_t>(t)].assign(n, Vec3::Zero());
    thread_torque_[static_cast<std::size_t>(t)].assign(n, Vec3::Zero());
  }

#pragma omp parallel num_threads(nthreads) reduction(+ : pair_contacts)
  {
    const int tid = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const std::size_t k0 = npairs * static_cast<std::size_t>(tid) / static_cast<std::size_t>(nt);
    const std::size_t k1 = npairs * static_cast<std::size_t>(tid + 1) / static_cast<std::size_t>(nt);
    Vec3* F = thread_force_[static_cast<std::size_t>(tid)].data();
    Vec3* T = thread_torque_[static_cast<std::size_t>(tid)].data();
    for (std::size_t k = k0; k < k1; ++k) {
      const std::uint32_t i = pi[k], j = pj[k];
      const Vec3 d = dom.delta(x[i], x[j]);
      const double rsum = rad[i] + rad[j];
      const double dist2 = d.squaredNorm();
      if (dist2 >= rsum * rsum) {
        state[k] = ContactState{};
        continue;
      }
      ++pair_contacts;
      const double dist = std::sqrt(dist2);
      ContactGeometry g;
      g.n = d / dist;
      g.delta = rsum - dist;
      g.R_star = rad[i] * rad[j] / rsum;
      g.m_star = mass[i] * mass[j] / (mass[i] + mass[j]);
      g.I_r = 1.0 / (1.0 / (inert[i] + mass[i] * rad[i] * rad[i]) + 1.0 / (inert[j] + mass[j] * rad[j] * rad[j]));
      g.arm_i = rad[i] - 0.5 * g.delta;
      g.arm_j = rad[j] - 0.5 * g.delta;
      const Vec3 v_rel = v[i] - v[j] - (g.arm_i * w[i] + g.arm_j * w[j]).cross(g.n);
      const Vec3 w_rel = w[i] - w[j];
      const PairConstants& pc =
          pair_constants_[static_cast<std::size_t>(mat[i]) * nm + static_cast<std::size_t>(mat[j])];
      const ContactForces out = hertz_mindlin(law, pc, g, v_rel, w_rel, dt, state[k]);
      F[i] += out.force_i;
      F[j] -= out.force_i;
      T[i] += out.torque_i;
      T[j] += out.torque_j;
    }
  }

  // Reduce the per-thread buffers in a fixed order, then add wall contacts per particle.
  std::size_t wall_contacts = 0;
  const auto nwalls = static_cast<int>(walls_.size());
  WallSlot* slots = wall_slots_.data();
  const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel for num_threads(nthreads) schedule(static) reduction(+ : wall_contacts)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    Vec3 f = thread_force_[0][i], tq = thread_torque_[0][i];
    for (int t = 1; t < nthreads; ++t) {
      f += thread_force_[static_cast<std::size_t>(t)][i];
      tq += thread_torque_[static_cast<std::size_t>(t)][i];
    }
    WallSlot* my = slots + i * kWallSlots;
    for (int wi = 0; wi < nwalls; ++wi) {
      const Wall& wall = walls_[static_cast<std::size_t>(wi)];
      const auto c = wall.contact(x[i], rad[i]);
      int slot = -1;
      for (int s = 0; s < kWallSlots; ++s)
        if (my[s].wall == wi) slot = s;
      if (!c) {
        if (slot >= 0) my[slot] = WallSlot{};
        continue;
      }
      if (slot < 0) {
        for (int s = 0; s < kWallSlots && slot < 0; ++s)
          if (my[s].wall < 0) slot = s;
        if (slot >= 0) my[slot].wall = wi;
      }
      ContactState scratch;
      ContactState& st = slot >= 0 ? my[slot].state : scratch;
      ++wall_contacts;
      ContactGeometry g;
      g.n = c->n;
      g.delta = c->delta;
      g.R_star = rad[i];
      g.m_star = mass[i];
      g.I_r = inert[i] + mass[i] * rad[i] * rad[i];
      g.arm_i = rad[i] - 0.5 * c->delta;
      g.arm_j = 0.0;
      const Vec3 v_rel = v[i] - g.arm_i * w[i].cross(g.n) - wall.velocity_at(c->point);
      const Vec3 w_rel = w[i] - wall.angular_velocity();
      const PairConstants& pc =
          pair_constants_[static_cast<std::size_t>(mat[i]) * nm + static_cast<std::size_t>(wall.material())];
      const ContactForces out = hertz_mindlin(law, pc, g, v_rel, w_rel, dt, st);
      f += out.force_i;
      tq += out.torque_i;
    }
    p_.force[i] = f;
    p_.torque[i] = tq;
  }
  stats_.pair_contacts = pair_contacts;
  stats_.wall_contacts = wall_contacts;
}

int System::active_threads() const {
  // Small systems run serially: a parallel region costs more than it saves below ~1000
  // particles per thread (and oversubscribed barriers are very slow).
  const auto max_threads = static_cast<int>(thread_force_.size());
  const auto by_size = static_cast<int>(p_.size() / 1000);
  return std::clamp(by_size, 1, std::max(1, max_threads));
}

void System::step() {
  if (!prepared_) prepare();
  const int nthreads = active_threads();
  if (!forces_valid_) {
    if (force_rebuild_ || nlist_.needs_rebuild(p_.position, cfg_.domain)) rebuild_neighbours();
    if (pair_state_.size() != nlist_.pair_count()) pair_state_.assign(nlist_.pair_count(), ContactState{});
    compute_forces();
    forces_valid_ = true;
  }
  const double dt = dt_, h = 0.5 * dt_;
  const Vec3 g = cfg_.gravity;
  const auto ni = static_cast<std::int64_t>(p_.size());
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    p_.velocity[i] += h * (p_.force[i] / p_.mass[i] + g);
    p_.angular_velocity[i] += (h / p_.inertia[i]) * p_.torque[i];
    p_.position[i] += dt * p_.velocity[i];
    cfg_.domain.wrap(p_.position[i]);
  }
  time_ += dt;
  ++step_;
  for (Wall& w : walls_) w.update(time_);
  if (force_rebuild_ || nlist_.needs_rebuild(p_.position, cfg_.domain)) rebuild_neighbours();
  compute_forces();
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    p_.velocity[i] += h * (p_.force[i] / p_.mass[i] + g);
    p_.angular_velocity[i] += (h / p_.inertia[i]) * p_.torque[i];
  }
}

void System::run_until(double t) {
  if (dt_ <= 0.0) throw std::logic_error("system: set a time step before running");
  const auto steps = static_cast<std::int64_t>(std::llround((t - time_) / dt_));
  for (std::int64_t s = 0; s < steps; ++s) step();
}

void System::rebuild_neighbours_now(bool sort) {
  if (!prepared_) prepare();
  rebuild_neighbours(sort);
  forces_valid_ = false;
}

std::vector<System::ContactRecord> System::pair_history() const {
  std::vector<ContactRecord> out;
  const auto& pi = nlist_.pair_i();
  const auto& pj = nlist_.pair_j();
  for (std::size_t k = 0; k < pair_state_.size() && k < pi.size(); ++k) {
    const ContactState& s = pair_state_[k];
    if (s.shear.isZero(0.0) && s.roll_torque.isZero(0.0)) continue;
    ContactRecord r{p_.id[pi[k]], p_.id[pj[k]], s};
    if (r.id_a > r.id_b) {
      std::swap(r.id_a, r.id_b);
      r.state.shear = -r.state.shear;
      r.state.roll_torque = -r.state.roll_torque;
    }
    out.push_back(r);
  }
  std::sort(out.begin(), out.end(), [](const ContactRecord& a, const ContactRecord& b) {
    return std::tie(a.id_a, a.id_b) < std::tie(b.id_a, b.id_b);
  });
  return out;
}

double System::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    e += 0.5 * p_.mass[i] * p_.velocity[i].squaredNorm() + 0.5 * p_.inertia[i] * p_.angular_velocity[i].squaredNorm();
  }
  return e;
}

void System::check_stable(double max_overlap_fraction) const {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!p_.position[i].allFinite() || !p_.velocity[i].allFinite() || !p_.angular_velocity[i].allFinite()) {
      std::ostringstream os;
      os << "simulation became unstable at t = " << time_ << " s (step " << step_ << "): particle id " << p_.id[i]
         << " has a non-finite position or velocity; reduce the time step (now " << dt_ << " s)";
      throw std::runtime_error(os.str());
    }
  }
  const auto& pi = nlist_.pair_i();
  const auto& pj = nlist_.pair_j();
  for (std::size_t k = 0; k < pi.size(); ++k) {
    const std::uint32_t i = pi[k], j = pj[k];
    if (i >= p_.size() || j >= p_.size()) continue;
    const double overlap = p_.radius[i] + p_.radius[j] - cfg_.domain.delta(p_.position[i], p_.position[j]).norm();
    if (overlap > max_overlap_fraction * std::min(p_.radius[i], p_.radius[j])) {
      std::ostringstream os;
      os << "simulation became unstable at t = " << time_ << " s (step " << step_ << "): particles " << p_.id[i]
         << " and " << p_.id[j] << " overlap by " << overlap / std::min(p_.radius[i], p_.radius[j])
         << " of the smaller radius; reduce the time step (now " << dt_ << " s) or the insertion speed";
      throw std::runtime_error(os.str());
    }
  }
}

}  // namespace fl::dem
