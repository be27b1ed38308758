#include "dem/system.hpp"

#include "dem/history_transfer.hpp"
#include "dem/timestep.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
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
  if (!(cfg_.outer_skin_factor >= 1.0 && cfg_.outer_skin_factor <= 10.0))
    throw std::invalid_argument("system: outer_skin_factor = " + std::to_string(cfg_.outer_skin_factor) +
                                " (need 1 <= factor <= 10; 1 = no two-level lists)");
  nlist_.set_outer_factor(cfg_.outer_skin_factor);
  if (const char* e = std::getenv("FLOWLAYER_SIMD"); e != nullptr) {
    if (std::strcmp(e, "0") == 0) {
      cfg_.simd = false;
    } else if (std::strcmp(e, "1") != 0) {
      throw std::invalid_argument(std::string("environment variable FLOWLAYER_SIMD = '") + e +
                                  "': use 0 (scalar kernels only) or 1 (AVX2 where the CPU has it)");
    }
  }
}

int System::add_material(const Material& m) {
  m.validate();
  materials_.push_back(m);
  InteractionTable t(materials_.size());
  for (std::size_t a = 0; a + 1 < materials_.size(); ++a)
    for (std::size_t b = a; b + 1 < materials_.size(); ++b) t.set(a, b, table_.get(a, b));
  table_ = std::move(t);
  stale_.setup = true;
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
  stale_.setup = true;
}

int System::add_wall(Wall w) {
  if (w.material() < 0 || w.material() >= static_cast<int>(materials_.size()))
    throw std::out_of_range("add_wall '" + w.name() + "': material index " + std::to_string(w.material()) +
                            " out of range");
  w.update(time_);
  walls_.push_back(std::move(w));
  stale_.setup = true;
  return static_cast<int>(walls_.size() - 1);
}

std::int64_t System::add_particle(const Vec3& x, const Vec3& v, double radius, int material) {
  if (material < 0 || material >= static_cast<int>(materials_.size()))
    throw std::out_of_range("add_particle: material index " + std::to_string(material) + " out of range");
  if (!(radius > 0.0 && std::isfinite(radius)))
    throw std::invalid_argument("add_particle: radius = " + std::to_string(radius) + " (need > 0)");
  const std::int64_t pid = next_id_++;
  p_.add(pid, x, v, radius, materials_[static_cast<std::size_t>(material)].density, material);
  wall_slots_.resize(p_.size());
  nlist_.forget_outer();
  stale_.neighbours = true;
  stale_.forces = true;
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
      pair_constants_[a * nm + b] = make_pair_constants(
          materials_[a].youngs_modulus(), materials_[a].poisson, materials_[b].youngs_modulus(), materials_[b].poisson,
          it.restitution, it.mu_s, it.mu_r, cfg_.law.restitution_mapping, it.cohesion_energy_density);
    }
  }
  const int threads = cfg_.threads > 0 ? cfg_.threads : omp_get_max_threads();
  buffers_.reset(threads);
  stale_.wall_reach = true;
  for (Wall& w : walls_) w.update(time_);
  stale_.setup = false;
}

void System::transfer_history(const std::vector<std::uint32_t>& old_i, const std::vector<std::uint32_t>& old_j,
                              const std::vector<ContactState>& old_state, const std::vector<std::size_t>* inverse) {
  detail::transfer_history(nlist_, old_i, old_j, old_state, inverse, active_threads(), pair_state_, pair_touch_);
  stale_.wall_reach = true;  // new reference positions for the wall reach test
  stale_.pair_geometry = true;
}

void System::rebuild_neighbours(bool force_sort) {
  const double r_min = p_.size() ? *std::min_element(p_.radius.begin(), p_.radius.end()) : 0.0;
  const double skin = cfg_.skin_fraction * 2.0 * r_min;
  // Re-sort on every sort_every_builds-th build (counting the one below).
  const bool sort_now =
      p_.size() > 1 &&
      (force_sort ||
       (cfg_.sort_every_builds > 0 && ((nlist_.builds() + 1) % static_cast<std::size_t>(cfg_.sort_every_builds)) == 1));
  // Without a re-sort and with the same particles the rows are merged (merge_rows), which needs
  // no copy of the old rows' i.
  const bool merge = !sort_now && nlist_.offsets().size() == p_.size() + 1;
  // Keep the old list's live contacts for the transfer.
  std::vector<std::uint32_t> old_i, old_j = nlist_.pair_j(), old_off = nlist_.offsets();
  if (!merge) old_i = nlist_.pair_i();
  std::vector<ContactState> old_state = std::move(pair_state_);
  if (old_state.size() != old_j.size()) old_state.assign(old_j.size(), ContactState{});
  std::vector<detail::PairGeometry> old_geo = std::move(pair_geom_);
  if (stale_.pair_geometry || old_geo.size() != old_j.size()) old_geo.clear();

  nlist_.build(p_.position, p_.radius, cfg_.domain, skin, active_threads());
  if (sort_now) {
    // Cell-ordered storage: particles of one cell are contiguous (stable within a cell).
    std::vector<std::size_t> order(p_.size());
    std::iota(order.begin(), order.end(), 0);
    const auto& cell = nlist_.cell_of();
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cell[a] < cell[b]; });
    std::vector<std::size_t> inverse(p_.size());
    for (std::size_t k = 0; k < order.size(); ++k) inverse[order[k]] = k;
    p_.permute(order);
    nlist_.forget_outer();
    wall_slots_.permute(order);
    nlist_.build(p_.position, p_.radius, cfg_.domain, skin, active_threads());
    transfer_history(old_i, old_j, old_state, &inverse);
  } else if (merge) {
    detail::merge_rows(nlist_, p_, old_off, old_j, old_state, old_geo, active_threads(), pair_state_, pair_touch_,
                       pair_geom_);
    stale_.wall_reach = true;  // new reference positions for the wall reach test
    stale_.pair_geometry = false;
  } else {
    transfer_history(old_i, old_j, old_state, nullptr);
  }
  stale_.work_split = true;
  stale_.neighbours = false;
}

void System::remove_particles(const std::vector<char>& remove) {
  if (remove.size() != p_.size()) throw std::invalid_argument("remove_particles: flag count mismatch");
  std::vector<std::size_t> inverse(p_.size(), SIZE_MAX);
  std::size_t k = 0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (remove[i]) continue;
    inverse[i] = k++;
  }
  if (k == p_.size()) return;
  std::vector<std::uint32_t> old_i = nlist_.pair_i(), old_j = nlist_.pair_j();
  std::vector<ContactState> old_state = std::move(pair_state_);
  p_.remove_if(remove);
  nlist_.forget_outer();
  wall_slots_.remove_if(remove);
  const double r_min = p_.size() ? *std::min_element(p_.radius.begin(), p_.radius.end()) : 0.0;
  nlist_.build(p_.position, p_.radius, cfg_.domain, cfg_.skin_fraction * 2.0 * r_min, active_threads());
  if (old_state.size() == old_i.size()) {
    transfer_history(old_i, old_j, old_state, &inverse);
  } else {
    pair_state_.assign(nlist_.pair_count(), ContactState{});
    pair_touch_.assign(nlist_.pair_count(), 0);
  }
  stale_.wall_reach = true;
  stale_.pair_geometry = true;
  stale_.forces = true;
}

const char* System::pair_kernel() const {
  const Domain& d = cfg_.domain;
  return detail::use_vector_kernel(cfg_.law, d.periodic[0] || d.periodic[1] || d.periodic[2], simd_allowed())
             ? "avx2"
             : "scalar";
}

std::string System::describe_resolution() const {
  std::ostringstream os;
  const ContactResolution& r = resolution_;
  os << "stiffest contact so far: omega_n dt = " << r.omega_dt << " at t = " << r.time << " s (particle " << r.id_a;
  if (r.wall >= 0) {
    os << " on wall '" << walls_[static_cast<std::size_t>(r.wall)].name() << "'";
  } else {
    os << " and particle " << r.id_b;
  }
  os << "), stable below about " << resolution_limit();
  return os.str();
}

double System::resolution_limit() const {
  // Measured by bisection on the pressing force for a 0.855 mm sphere of the paper's
  // material on a wall (tests/dem/test_resolution.cpp checks both sides of each value):
  // with the Hertz-Mindlin tangential spring and damping the tangential-rotational mode
  // becomes unstable at omega_n dt ~ 0.83; model C's rolling spring-damper lowers it to 0.65.
  // The EPSD variants epsd2 and epsd3 (model C's spring with other stiffnesses) are given
  // model C's value, not measured for them.
  const RollingModel m = cfg_.law.rolling;
  return m == RollingModel::C || m == RollingModel::Epsd2 || m == RollingModel::Epsd3 ? 0.65 : 0.83;
}

int System::active_threads() const {
  // Small systems run serially: a parallel region costs more than it saves below ~1000
  // particles per thread (and oversubscribed barriers are very slow).
  const int max_threads = buffers_.max_threads();
  const auto by_size = static_cast<int>(p_.size() / 1000);
  return std::clamp(by_size, 1, std::max(1, max_threads));
}

void System::step() { advance(1); }

void System::advance(std::int64_t n) {
  if (n <= 0) return;
  if (stale_.setup) prepare();
  if (stale_.forces) {
    if (stale_.neighbours || nlist_.needs_rebuild(p_.position, cfg_.domain)) rebuild_neighbours();
    if (pair_state_.size() != nlist_.pair_count()) {
      pair_state_.assign(nlist_.pair_count(), ContactState{});
      pair_touch_.assign(nlist_.pair_count(), 0);
    }
    compute_forces(false);
    stale_.forces = false;
  }
  // Velocity Verlet: half kick, drift (with the rebuild test: has any particle moved more than
  // skin/2 since the build?), forces, half kick. After the first step's own drift pass, each
  // step's closing half kick runs in the same per-particle pass as the next step's opening
  // half kick and drift (the same operations on each particle, in the same order).
  bool rebuild = kick_drift();
  for (std::int64_t s = 0; s < n; ++s) {
    time_ += dt_;
    ++step_;
    for (Wall& w : walls_) w.update(time_);
    if (stale_.neighbours || rebuild) rebuild_neighbours();
    rebuild = compute_forces(true, s + 1 < n);
  }
}

void System::run_until(double t) {
  if (dt_ <= 0.0) throw std::logic_error("system: set a time step before running");
  const auto steps = static_cast<std::int64_t>(std::llround((t - time_) / dt_));
  advance(steps);
}

std::int64_t System::steps_until(double t) const {
  const double k = std::ceil((t - 0.5 * dt_ - time_) / dt_);
  if (!(k > 0.0)) return 0;
  return k > 1e9 ? 1000000000 : static_cast<std::int64_t>(k);
}

void System::rebuild_neighbours_now(bool sort) {
  if (stale_.setup) prepare();
  rebuild_neighbours(sort);
  stale_.forces = true;
}

std::vector<System::ContactRecord> System::pair_history() const {
  std::vector<ContactRecord> out;
  const auto& pi = nlist_.pair_i();
  const auto& pj = nlist_.pair_j();
  for (std::size_t k = 0; k < pair_state_.size() && k < pi.size(); ++k) {
    const ContactState& s = pair_state_[k];
    if (s.empty()) continue;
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
    const double speed = p_.velocity[i].norm();
    if (speed > cfg_.max_speed) {
      std::ostringstream os;
      os << "simulation became unstable at t = " << time_ << " s (step " << step_ << "): particle id " << p_.id[i]
         << " moves at " << speed << " m/s, above the setup's bound of " << cfg_.max_speed
         << " m/s (an ejected particle); reduce the time step (now " << dt_ << " s) or stiffen the contacts";
      if (resolution_.omega_dt > 0.0) os << "; " << describe_resolution();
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
