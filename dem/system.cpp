#include "dem/system.hpp"

#include "dem/pair_kernel_simd.hpp"
#include "dem/timestep.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <type_traits>

namespace fl::dem {

// Here, in a portable translation unit, not in the one built for AVX2: this runs on any CPU.
bool simd::simd_kernel_available() {
#if defined(FLOWLAYER_HAVE_AVX2_KERNEL)
  static const bool available = __builtin_cpu_supports("avx2") != 0;
  return available;
#else
  return false;
#endif
}

namespace {
/// The stiffer of two contacts: the larger k_n/m, on a tie the lower particle, then wall (a
/// rule that does not depend on which thread saw which contact first).
bool stiffer(const detail::Stiffest& a, const detail::Stiffest& b) {
  return a.q > b.q || (a.q == b.q && a.q > 0.0 && std::tie(a.i, a.wall) < std::tie(b.i, b.wall));
}

/// Effective radius, mass and rolling inertia of pair (i, j): fixed while the list lives.
detail::PairGeometry pair_geometry(const double* rad, const double* mass, const double* inert, std::size_t i,
                                   std::size_t j) {
  detail::PairGeometry g{};
  const double rsum = rad[i] + rad[j];
  g.R_star = rad[i] * rad[j] / rsum;
  g.m_star = mass[i] * mass[j] / (mass[i] + mass[j]);
  g.I_r = 1.0 / (1.0 / (inert[i] + mass[i] * rad[i] * rad[i]) + 1.0 / (inert[j] + mass[j] * rad[j] * rad[j]));
  g.cut2 = rsum * rsum;
  return g;
}
}  // namespace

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
  nlist_.forget_outer();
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
      pair_constants_[a * nm + b] = make_pair_constants(
          materials_[a].youngs_modulus(), materials_[a].poisson, materials_[b].youngs_modulus(), materials_[b].poisson,
          it.restitution, it.mu_s, it.mu_r, cfg_.law.restitution_mapping, it.cohesion_energy_density);
    }
  }
  const int threads = cfg_.threads > 0 ? cfg_.threads : omp_get_max_threads();
  thread_ft_.assign(static_cast<std::size_t>(threads), {});
  walls_dirty_ = true;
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
    if (s.empty()) continue;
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
  pair_touch_.assign(nlist_.pair_count(), 0);
  walls_dirty_ = true;  // new reference positions for the wall reach test
  pair_geom_dirty_ = true;
  // Each live contact finds its slot in the new list (a pair has one slot, so the threads
  // write disjoint entries).
  const std::uint32_t* off = nlist_.offsets().data();
  const std::size_t noff = nlist_.offsets().size();
  const std::uint32_t* pj = nlist_.pair_j().data();
  ContactState* ps = pair_state_.data();
  std::uint8_t* pt = pair_touch_.data();
  const Entry* lv = live.data();
  const auto nlive = static_cast<std::int64_t>(live.size());
#pragma omp parallel for num_threads(active_threads()) schedule(static)
  for (std::int64_t q = 0; q < nlive; ++q) {
    const Entry& e = lv[q];
    if (e.a + 1 >= noff) continue;
    const std::uint32_t* first = pj + off[e.a];
    const std::uint32_t* last = pj + off[e.a + 1];
    const std::uint32_t* it = std::lower_bound(first, last, e.b);
    if (it != last && *it == e.b) {
      ps[it - pj] = e.s;
      pt[it - pj] = 1;
    }
  }
}

void System::merge_rows(const std::vector<std::uint32_t>& old_off, const std::vector<std::uint32_t>& old_j,
                        const std::vector<ContactState>& old_state, const std::vector<PairGeometry>& old_geo) {
  // The particles kept their indices, so row i of the new list and row i of the old one hold
  // the same particle's pairs, both sorted by j: one merge per row carries each live history
  // (what transfer_history's search would find: the same slot, the same values) and the
  // geometry of pairs listed before (the same values update_pair_geometry computes).
  const std::size_t n = p_.size();
  const std::size_t npairs = nlist_.pair_count();
  pair_state_.resize(npairs);
  pair_touch_.resize(npairs);
  pair_geom_.resize(npairs);
  const std::uint32_t* off = nlist_.offsets().data();
  const std::uint32_t* pj = nlist_.pair_j().data();
  const bool have_geo = old_geo.size() == old_j.size();
  const double* rad = p_.radius.data();
  const double* mass = p_.mass.data();
  const double* inert = p_.inertia.data();
  const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel for num_threads(active_threads()) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::uint32_t ko = old_off[i];
    const std::uint32_t ko_end = old_off[i + 1];
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = pj[k];
      while (ko < ko_end && old_j[ko] < j) ++ko;
      const bool listed = ko < ko_end && old_j[ko] == j;
      const ContactState* s = listed ? &old_state[ko] : nullptr;
      if (s != nullptr && !s->empty()) {
        pair_state_[k] = *s;
        pair_touch_[k] = 1;
      } else {
        pair_state_[k] = ContactState{};
        pair_touch_[k] = 0;
      }
      if (listed && have_geo) {
        pair_geom_[k] = old_geo[ko];
      } else {
        pair_geom_[k] = pair_geometry(rad, mass, inert, i, j);
      }
    }
  }
  walls_dirty_ = true;  // new reference positions for the wall reach test
  pair_geom_dirty_ = false;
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
  std::vector<PairGeometry> old_geo = std::move(pair_geom_);
  if (pair_geom_dirty_ || old_geo.size() != old_j.size()) old_geo.clear();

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
    std::vector<WallSlot> slots(wall_slots_.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      for (int s = 0; s < kWallSlots; ++s) slots[k * kWallSlots + s] = wall_slots_[order[k] * kWallSlots + s];
    wall_slots_.swap(slots);
    nlist_.build(p_.position, p_.radius, cfg_.domain, skin, active_threads());
    transfer_history(old_i, old_j, old_state, &inverse);
  } else if (merge) {
    merge_rows(old_off, old_j, old_state, old_geo);
  } else {
    transfer_history(old_i, old_j, old_state, nullptr);
  }
  row_split_dirty_ = true;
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
  nlist_.forget_outer();
  wall_slots_.swap(slots);
  const double r_min = p_.size() ? *std::min_element(p_.radius.begin(), p_.radius.end()) : 0.0;
  nlist_.build(p_.position, p_.radius, cfg_.domain, cfg_.skin_fraction * 2.0 * r_min, active_threads());
  if (old_state.size() == old_i.size()) {
    transfer_history(old_i, old_j, old_state, &inverse);
  } else {
    pair_state_.assign(nlist_.pair_count(), ContactState{});
    pair_touch_.assign(nlist_.pair_count(), 0);
  }
  walls_dirty_ = true;
  pair_geom_dirty_ = true;
  forces_valid_ = false;
}

namespace {
/// A lower bound on how far a sphere (centre x, radius r) must move before it can touch the
/// wall in its current pose (<= 0: it may touch now). Each is a distance to a set, so it
/// changes by at most the distance the centre moves.
double wall_gap(const Wall& w, const Vec3& x, double r) {
  switch (w.shape()) {
    case Wall::Shape::Plane: {
      const double d = (x - w.point()).dot(w.normal());
      return std::abs(d) - r;
    }
    case Wall::Shape::Rectangle: {
      const Vec3 rel = x - w.point();
      const Vec3 v_axis = w.normal().cross(w.u_axis());
      const double su = std::clamp(rel.dot(w.u_axis()), -w.half_u(), w.half_u());
      const double sv = std::clamp(rel.dot(v_axis), -w.half_v(), w.half_v());
      return (x - (w.point() + su * w.u_axis() + sv * v_axis)).norm() - r;
    }
    case Wall::Shape::Cylinder: {
      const Vec3 rel = x - w.point();
      const double s = rel.dot(w.axis());
      const double radial = w.radius() - r - (rel - s * w.axis()).norm();
      return w.half_length() > 0.0 ? std::max(radial, std::abs(s) - w.half_length()) : radial;
    }
  }
  return 0.0;
}

/// True when the wall's surface does not move through space (fixed, or turning about an axis
/// that maps the surface onto itself: a cylinder about its own axis, a plane about its normal),
/// so a particle far from it stays out of reach until it has moved that far.
bool wall_surface_is_static(const Wall& w) {
  const Kinematics& k = w.motion();
  if (k.type == Kinematics::Type::Fixed) return true;
  if (k.type != Kinematics::Type::Rotation) return false;
  const Vec3 a = k.axis.normalized();
  const double tol = 1e-12;
  if (w.shape() == Wall::Shape::Plane) return w.normal().cross(a).norm() < tol;
  if (w.shape() == Wall::Shape::Cylinder) {
    const Vec3 off = w.point() - k.axis_point;
    return w.axis().cross(a).norm() < tol && off.cross(a).norm() <= tol * std::max(1.0, off.norm());
  }
  return false;
}
/// Everything the pair loop reads (and the history it updates).
struct PairRows {
  std::size_t n;
  const std::uint32_t* pi;
  const std::uint32_t* pj;
  const std::uint32_t* off;
  Domain dom;
  double dt;
  const Vec3 *x, *v, *w;
  const double* rad;
  const std::int32_t* mat;
  const PairConstants* pc;
  std::size_t nm;
  const detail::PairGeometry* geo;
  ContactState* state;
  std::uint8_t* touch;
};

struct KernelResult {
  std::size_t contacts = 0;
  detail::Stiffest stiff;
};

/// Rows [r0, r1) of the half list added into buffer B (zero where they write). The contact law is
/// inlined (flatten) and, for the configurations named in select_pair_kernel, its options
/// are compile-time constants, so the option branches fold away; the arithmetic is the same.
template <bool kPeriodic, bool kFixed, bool kAttractive, bool kDamping, bool kKeep, RollingModel kRoll,
          RollingStiffness kStiff>
[[gnu::flatten]] KernelResult pair_rows(const PairRows& a, const ContactLaw& runtime_law, std::size_t r0,
                                        std::size_t r1, detail::ForceTorque* B) {
  ContactLaw law = runtime_law;
  if constexpr (kFixed) {
    law.attractive_normal = kAttractive;
    law.tangential_damping = kDamping;
    law.history_keep_magnitude = kKeep;
    law.rolling = kRoll;
    law.rolling_stiffness = kStiff;
  }
  const std::uint32_t* pj = a.pj;
  const std::uint32_t* off = a.off;
  const Vec3* x = a.x;
  const Vec3* v = a.v;
  const Vec3* w = a.w;
  const double* rad = a.rad;
  ContactState* state = a.state;
  std::uint8_t* touch = a.touch;
  const Domain& dom = a.dom;
  std::size_t contacts = 0;
  double q_max = 0.0;
  std::uint32_t k_max = 0;
  for (std::size_t i = r0; i < r1; ++i) {
    const std::uint32_t k0 = off[i], k1 = off[i + 1];
    if (k0 == k1) continue;
    // Row i: its force and torque accumulate in registers, starting from what earlier rows
    // of this thread added as "j" (the same summation order as adding pair by pair).
    Vec3 fi = B[i].f, ti = B[i].t;
    const Vec3 xi = x[i], vi = v[i], wi = w[i];
    const double ri = rad[i];
    const PairConstants* pc_row = a.pc + static_cast<std::size_t>(a.mat[i]) * a.nm;
    // The row in chunks: first the contact test for every listed pair of the chunk (no
    // unpredictable branch: the pairs in contact are compacted into `hit`), then the law for
    // the pairs in contact, in the list's order (the same summation order as one loop).
    constexpr std::uint32_t kChunk = 64;
    std::uint32_t hit[kChunk];
    Vec3 dh[kChunk];
    double dist2h[kChunk];
    for (std::uint32_t kc = k0; kc < k1; kc += kChunk) {
      const std::uint32_t ke = std::min(k1, kc + kChunk);
      std::uint32_t m = 0;
      for (std::uint32_t k = kc; k < ke; ++k) {
        const std::uint32_t j = pj[k];
        Vec3 d;
        if constexpr (kPeriodic) {
          d = dom.delta(xi, x[j]);
        } else {
          d = xi - x[j];  // what delta() returns without periodic axes
        }
        const double rsum = ri + rad[j];
        const double dist2 = d.squaredNorm();
        const bool in = dist2 < rsum * rsum;
        if (touch[k] && !in) state[k] = ContactState{};  // the contact ended: drop its history
        touch[k] = in ? 1 : 0;
        hit[m] = k;
        dh[m] = d;
        dist2h[m] = dist2;
        m += in ? 1u : 0u;
      }
      contacts += m;
      for (std::uint32_t h = 0; h < m; ++h) {
        const std::uint32_t k = hit[h];
        const std::uint32_t j = pj[k];
        const Vec3& d = dh[h];
        const double rj = rad[j];
        const double rsum = ri + rj;
        const double dist = std::sqrt(dist2h[h]);
        ContactGeometry g;
        g.n = d / dist;
        g.delta = rsum - dist;
        g.R_star = a.geo[k].R_star;
        g.m_star = a.geo[k].m_star;
        g.I_r = a.geo[k].I_r;
        g.arm_i = ri - 0.5 * g.delta;
        g.arm_j = rj - 0.5 * g.delta;
        const Vec3 v_rel = vi - v[j] - (g.arm_i * wi + g.arm_j * w[j]).cross(g.n);
        const Vec3 w_rel = wi - w[j];
        const ContactForces out = hertz_mindlin(law, pc_row[a.mat[j]], g, v_rel, w_rel, a.dt, state[k]);
        if (out.k_n > q_max * g.m_star) {  // k_n/m* > q_max without a division per contact
          q_max = out.k_n / g.m_star;
          k_max = k;
        }
        fi += out.force_i;
        B[j].f -= out.force_i;
        ti += out.torque_i;
        B[j].t += out.torque_j;
      }
    }
    B[i].f = fi;
    B[i].t = ti;
  }
  KernelResult res;
  res.contacts = contacts;
  if (q_max > 0.0) {
    res.stiff.q = q_max;
    res.stiff.i = static_cast<std::uint32_t>(std::upper_bound(off, off + a.n + 1, k_max) - off - 1);
    res.stiff.j = pj[k_max];
  }
  return res;
}

/// Rows [r0, r1) added into buffer B, which they touch only in [r0, row reach) (zero there).
using PairKernel = KernelResult (*)(const PairRows&, const ContactLaw&, std::size_t, std::size_t, detail::ForceTorque*);

// The AVX2 kernel reads the particle and pair arrays as flat doubles.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && alignof(Vec3) == alignof(double));
static_assert(sizeof(ContactState) == 6 * sizeof(double) && std::is_standard_layout_v<ContactState>);
static_assert(sizeof(detail::ForceTorque) == 6 * sizeof(double));
static_assert(sizeof(detail::PairGeometry) == 4 * sizeof(double));
static_assert(sizeof(PairConstants) == simd::kPairConstantsStride * sizeof(double) &&
              offsetof(PairConstants, mu_r) == 4 * sizeof(double));

/// The AVX2 kernel for rows [r0, r1) (non-periodic domains; see pair_kernel_simd.hpp).
template <simd::Law kLaw>
KernelResult pair_rows_simd(const PairRows& a, const ContactLaw& law, std::size_t r0, std::size_t r1,
                            detail::ForceTorque* B) {
  simd::PairRowsFlat f;
  f.n = a.n;
  f.pi = a.pi;
  f.pj = a.pj;
  f.off = a.off;
  f.dt = a.dt;
  f.x = reinterpret_cast<const double*>(a.x);
  f.v = reinterpret_cast<const double*>(a.v);
  f.w = reinterpret_cast<const double*>(a.w);
  f.rad = a.rad;
  f.mat = a.mat;
  f.pc = reinterpret_cast<const double*>(a.pc);
  f.nm = a.nm;
  f.geo = reinterpret_cast<const double*>(a.geo);
  f.state = reinterpret_cast<double*>(a.state);
  f.touch = a.touch;
  f.lambda_r = law.lambda_r;
  f.eta_r = law.eta_r;
  const simd::KernelStats s = simd::pair_rows_avx2(kLaw, f, r0, r1, reinterpret_cast<double*>(B));
  KernelResult res;
  res.contacts = s.contacts;
  if (s.q_max > 0.0) {
    res.stiff.q = s.q_max;
    res.stiff.i = static_cast<std::uint32_t>(std::upper_bound(a.off, a.off + a.n + 1, s.k_max) - a.off - 1);
    res.stiff.j = a.pj[s.k_max];
  }
  return res;
}

/// The paper's law and the LIGGGHTS-parity law get specialised kernels (in a non-periodic
/// domain the AVX2 one where the CPU has it and `simd` is on); any other option set runs the
/// generic one (same results, option branches at run time). Both are rolling model C: the
/// other rolling models (A, epsd2, epsd3, none) run the generic scalar kernel and wall law.
bool paper_law(const ContactLaw& l) {
  return l.attractive_normal && l.tangential_damping && l.rolling == RollingModel::C && l.history_keep_magnitude &&
         l.rolling_stiffness == RollingStiffness::Paper;
}
bool parity_law(const ContactLaw& l) {
  return l.attractive_normal && l.tangential_damping && l.rolling == RollingModel::C && !l.history_keep_magnitude &&
         l.rolling_stiffness == RollingStiffness::Epsd2;
}
/// The wall contacts' law in AVX2 lanes (simd::wall_law_avx2): with either law, in any domain.
bool use_vector_wall_law(const ContactLaw& l, bool simd) {
  return simd && (paper_law(l) || parity_law(l)) && simd::simd_kernel_available();
}
bool use_vector_kernel(const ContactLaw& l, bool periodic, bool simd) {
  return !periodic && use_vector_wall_law(l, simd);
}

template <bool kPeriodic>
PairKernel select_pair_kernel(const ContactLaw& l, bool simd) {
  using RM = RollingModel;
  using RS = RollingStiffness;
  const bool vector = use_vector_kernel(l, kPeriodic, simd);
  if (l.attractive_normal && l.tangential_damping && l.rolling == RM::C) {
    if (l.history_keep_magnitude && l.rolling_stiffness == RS::Paper)
      return vector ? &pair_rows_simd<simd::Law::Paper>
                    : &pair_rows<kPeriodic, true, true, true, true, RM::C, RS::Paper>;
    if (!l.history_keep_magnitude && l.rolling_stiffness == RS::Epsd2)
      return vector ? &pair_rows_simd<simd::Law::Epsd2>
                    : &pair_rows<kPeriodic, true, true, true, false, RM::C, RS::Epsd2>;
  }
  return &pair_rows<kPeriodic, false, true, true, true, RM::C, RS::Paper>;
}

/// The law for wall contacts, with the options of the paper's and the parity law fixed at compile
/// time (as the pair kernels: the option branches fold away, the arithmetic is the same).
using WallLaw = ContactForces (*)(const ContactLaw&, const PairConstants&, const ContactGeometry&, const Vec3&,
                                  const Vec3&, double, ContactState&);
template <bool kKeep, RollingStiffness kStiff>
[[gnu::flatten]] ContactForces wall_law(const ContactLaw& runtime_law, const PairConstants& pc,
                                        const ContactGeometry& g, const Vec3& v_rel, const Vec3& w_rel, double dt,
                                        ContactState& st) {
  ContactLaw law = runtime_law;
  law.attractive_normal = true;
  law.tangential_damping = true;
  law.history_keep_magnitude = kKeep;
  law.rolling = RollingModel::C;
  law.rolling_stiffness = kStiff;
  return hertz_mindlin(law, pc, g, v_rel, w_rel, dt, st);
}
WallLaw select_wall_law(const ContactLaw& l) {
  if (paper_law(l)) return &wall_law<true, RollingStiffness::Paper>;
  if (parity_law(l)) return &wall_law<false, RollingStiffness::Epsd2>;
  return &hertz_mindlin;
}

/// Velocity Verlet per particle: the half kick v += dt/2 a (used for both half kicks of a step)
/// and the drift with the rebuild test (has it moved more than skin/2 since the list's build?).
/// One definition for the separate opening pass and the pass fused into the force reduction
/// (closing kick, then the next step's opening kick and drift), so all do the same arithmetic.
struct Drift {
  Vec3* x;
  Vec3* v;
  Vec3* w;
  const Vec3* f;
  const Vec3* t;
  const double* m;
  const double* inertia;
  double dt, h;
  Vec3 g;
  Domain dom;
  bool periodic;
  bool list_ok;
  const Vec3* xb;
  double lim2;

  void kick(std::size_t i) const {
    v[i] += h * (f[i] / m[i] + g);
    w[i] += (h / inertia[i]) * t[i];
  }
  /// Opening half kick and drift; returns 1 if particle i is now beyond skin/2 of its build position.
  [[nodiscard]] int operator()(std::size_t i) const {
    kick(i);
    return move(i);
  }
  /// The closing half kick of a step and the next step's opening half kick and drift: the two
  /// kicks add the same increments (computed once: the same bits as two kick() calls).
  [[nodiscard]] int kick_kick_drift(std::size_t i) const {
    const Vec3 dv = h * (f[i] / m[i] + g);
    const Vec3 dw = (h / inertia[i]) * t[i];
    v[i] = (v[i] + dv) + dv;
    w[i] = (w[i] + dw) + dw;
    return move(i);
  }

 private:
  [[nodiscard]] int move(std::size_t i) const {
    x[i] += dt * v[i];
    if (periodic) dom.wrap(x[i]);
    if (!list_ok) return 0;
    const Vec3 d = periodic ? dom.delta(x[i], xb[i]) : Vec3(x[i] - xb[i]);
    return d.squaredNorm() > lim2 ? 1 : 0;
  }
};

Drift make_drift(Particles& p, const SystemConfig& cfg, const NeighbourList& nl, double dt) {
  const Domain& dom = cfg.domain;
  return Drift{p.position.data(),
               p.velocity.data(),
               p.angular_velocity.data(),
               p.force.data(),
               p.torque.data(),
               p.mass.data(),
               p.inertia.data(),
               dt,
               0.5 * dt,
               cfg.gravity,
               dom,
               dom.periodic[0] || dom.periodic[1] || dom.periodic[2],
               nl.builds() > 0 && nl.build_positions().size() == p.size(),
               nl.build_positions().data(),
               0.25 * nl.skin() * nl.skin()};
}
}  // namespace

void System::update_wall_candidates() {
  // Walls tested only against particles in reach: a particle whose gap to a static-surface
  // wall exceeds 1.25 skin cannot touch it before the next rebuild (each particle moves less
  // than skin/2 from its build position, and this pass may run up to skin/2 after the build).
  // Its slot for that wall is freed here, as the full test would have done at the next step.
  const std::size_t n = p_.size();
  const auto nwalls = walls_.size();
  wall_always_ = 0;
  wall_mask_.assign(n, 0u);
  const double reach = 1.25 * nlist_.skin();
  std::uint32_t tested = 0;  // walls with a reach test (bit w)
  for (std::size_t wi = 0; wi < nwalls && wi < 32; ++wi) {
    const auto bit = static_cast<std::uint32_t>(1u) << wi;
    if (!wall_surface_is_static(walls_[wi]) || !(reach > 0.0)) {
      wall_always_ |= bit;
    } else {
      tested |= bit;
    }
  }
  // (walls from the 33rd on have no mask bit and are always tested)
  if (tested == 0u) {
    wall_candidates_.clear();
    walls_dirty_ = false;
    return;
  }
  const Vec3* x = p_.position.data();
  const double* rad = p_.radius.data();
  std::uint32_t* mask = wall_mask_.data();
  WallSlot* slots = wall_slots_.data();
  const Wall* walls = walls_.data();
  const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel for num_threads(active_threads()) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::uint32_t m = 0;
    for (std::size_t wi = 0; wi < nwalls && wi < 32; ++wi) {
      const auto bit = static_cast<std::uint32_t>(1u) << wi;
      if (!(tested & bit)) continue;
      if (wall_gap(walls[wi], x[i], rad[i]) < reach) {
        m |= bit;
      } else {
        WallSlot* my = slots + i * kWallSlots;
        for (int sl = 0; sl < kWallSlots; ++sl)
          if (my[sl].wall == static_cast<std::int32_t>(wi)) my[sl] = WallSlot{};
      }
    }
    mask[i] = m;
  }
  // The particles in reach of some tested wall, in index order (the pass visits only these).
  wall_candidates_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (mask[i] != 0u) wall_candidates_.push_back(static_cast<std::uint32_t>(i));
  walls_dirty_ = false;
}

void System::update_pair_geometry() {
  // Effective radius, mass and rolling inertia of each listed pair: fixed while the list
  // lives, so they are computed once per build (the same expressions as per step before).
  const std::size_t npairs = nlist_.pair_count();
  pair_geom_.resize(npairs);
  const auto& pi = nlist_.pair_i();
  const auto& pj = nlist_.pair_j();
  const double* rad = p_.radius.data();
  const double* mass = p_.mass.data();
  const double* inert = p_.inertia.data();
  const auto np = static_cast<std::int64_t>(npairs);
#pragma omp parallel for num_threads(active_threads()) schedule(static)
  for (std::int64_t kk = 0; kk < np; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    pair_geom_[k] = pair_geometry(rad, mass, inert, pi[k], pj[k]);
  }
  pair_geom_dirty_ = false;
}

void System::update_row_split(int nthreads) {
  // Rows (particles i with their pairs j > i) are split into contiguous blocks of about equal
  // work, one per thread; a thread's buffer only sees indices >= its first row. The work of a
  // row is its listed pairs (the contact test) plus kContactWork for each pair in contact at the
  // list's build positions (12 balances the two threads' kernel instructions in the flowing drum,
  // `callgrind --separate-threads`; doc/performance.md). Computed once per list from the build
  // positions, which a checkpoint stores, so a restored run splits its rows as the uninterrupted
  // one did (bit-identical restarts with several threads).
  constexpr std::uint64_t kContactWork = 12;
  const std::size_t n = p_.size();
  const auto nt = static_cast<std::size_t>(nthreads);
  row_split_.assign(nt + 1, n);
  row_split_[0] = 0;
  row_reach_.assign(nt, n);
  if (nt < 2 || n == 0) return;
  if (nlist_.offsets().size() != n + 1) return;  // no list for these particles yet: thread 0 takes every row
  const std::uint32_t* off = nlist_.offsets().data();
  const std::uint32_t* pj = nlist_.pair_j().data();
  const Vec3* xb = nlist_.build_positions().size() == n ? nlist_.build_positions().data() : p_.position.data();
  const double* rad = p_.radius.data();
  const Domain dom = cfg_.domain;
  row_work_.resize(n + 1);
  row_work_[0] = 0;
  const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel for num_threads(nthreads) schedule(static)
  for (std::int64_t ii = 0; ii < ni; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    std::uint64_t w = off[i + 1] - off[i];
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = pj[k];
      const double rsum = rad[i] + rad[j];
      if (dom.delta(xb[i], xb[j]).squaredNorm() < rsum * rsum) w += kContactWork;
    }
    row_work_[i + 1] = w;
  }
  for (std::size_t i = 0; i < n; ++i) row_work_[i + 1] += row_work_[i];
  const std::uint64_t total = row_work_[n];
  for (std::size_t t = 1; t < nt; ++t) {
    const std::uint64_t target = total * t / nt;
    const auto r =
        static_cast<std::size_t>(std::lower_bound(row_work_.begin(), row_work_.end(), target) - row_work_.begin());
    row_split_[t] = std::clamp(r, row_split_[t - 1], n);
  }
  // How far each thread's buffer is written: its rows and their partners j (the buffer is
  // zeroed and reduced only up to there, not to n).
  for (std::size_t t = 0; t < nt; ++t) {
    std::size_t reach = row_split_[t + 1];
    for (std::uint32_t k = off[row_split_[t]]; k < off[row_split_[t + 1]]; ++k)
      reach = std::max(reach, static_cast<std::size_t>(pj[k]) + 1);
    row_reach_[t] = reach;
  }
}

void System::update_pass_chunks(int nthreads) {
  // Chunks of about a sixteenth of a thread's share (at least 64 particles); a chunk needs the
  // kernels of the threads whose buffer range [row_split_[t], row_reach_[t]) meets it: it may
  // not be reduced before they have added to it, nor drifted before they have read its
  // positions and velocities (a thread reads only particles in its buffer range). Which
  // thread runs a chunk does not change its arithmetic.
  const std::size_t n = p_.size();
  const auto nt = static_cast<std::size_t>(nthreads);
  pass_chunk_ = std::max<std::size_t>(64, (n + 16 * nt - 1) / (16 * nt));
  const std::size_t nch = (n + pass_chunk_ - 1) / pass_chunk_;
  chunk_need_.assign(nch, 0);
  chunk_claim_.assign(nch, 0);
  kernel_done_.assign(8 * nt, 0);
  pass_number_ = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t lo = row_split_[t], hi = row_reach_[t];
    if (hi <= lo) continue;
    const std::uint64_t bit = nt > 64 ? ~std::uint64_t{0} : std::uint64_t{1} << t;
    for (std::size_t c = lo / pass_chunk_; c * pass_chunk_ < hi; ++c) chunk_need_[c] |= bit;
  }
}

bool System::compute_forces(bool kick, bool drift) {
  const std::size_t n = p_.size();
  const std::size_t nm = materials_.size();
  const int nthreads = active_threads();
  const std::size_t npairs = nlist_.pair_count();
  const std::uint32_t* pj = nlist_.pair_j().data();
  const std::uint32_t* off = nlist_.offsets().data();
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
  if (pair_touch_.size() != npairs) pair_touch_.assign(npairs, 1);
  ContactState* state = pair_state_.data();
  std::uint8_t* touch = pair_touch_.data();
  std::size_t pair_contacts = 0;
  if (walls_dirty_) update_wall_candidates();
  if (pair_geom_dirty_ || row_split_dirty_ || row_split_.size() != static_cast<std::size_t>(nthreads) + 1 ||
      row_split_.back() != n) {
    update_row_split(nthreads);
    row_split_dirty_ = false;
    update_pass_chunks(nthreads);  // (the chunks follow the rows' split: n, threads, reach)
  }
  if (pair_geom_dirty_ || pair_geom_.size() != npairs) update_pair_geometry();
  const PairGeometry* pgeo = pair_geom_.data();
  // The kernels add into zero buffers: the pass zeroes what it sums, so they are cleared here
  // only when that is not known (new or resized buffers, another thread count, a pass that did
  // not complete).
  bool zero = thread_ft_zero_ == nthreads;
  for (int t = 0; t < nthreads; ++t) {
    auto& buf = thread_ft_[static_cast<std::size_t>(t)];
    if (buf.size() < n) {
      buf.resize(n);
      zero = false;
    }
  }
  if (!zero) {
    for (int t = 0; t < nthreads; ++t) {
      auto& buf = thread_ft_[static_cast<std::size_t>(t)];
      std::fill(buf.begin(), buf.end(), ForceTorque{Vec3::Zero(), Vec3::Zero()});
    }
  }
  thread_ft_zero_ = 0;  // (until this pass has completed)

  PairRows rows{n,   nlist_.pair_i().data(), pj, off,  dom,   dt,   x, v, w, rad,
                mat, pair_constants_.data(), nm, pgeo, state, touch};
  const bool periodic = dom.periodic[0] || dom.periodic[1] || dom.periodic[2];
  const bool use_simd = simd_allowed();
  const auto kernel = periodic ? select_pair_kernel<true>(law, use_simd) : select_pair_kernel<false>(law, use_simd);

  if (thread_stiff_.size() < 2 * static_cast<std::size_t>(nthreads))
    thread_stiff_.resize(2 * static_cast<std::size_t>(nthreads));
  detail::Stiffest* stiff = thread_stiff_.data();
  // One parallel region: each thread's rows of the pair kernel into its buffer; then, per
  // particle in chunks taken by whichever thread is free once the kernels the chunk depends
  // on are done (update_pass_chunks), the buffers reduced in a fixed order, the wall
  // contacts (each wall tested only against the particles in its reach, see
  // update_wall_candidates), the closing half kick and, with drift, the next step's opening
  // half kick and drift.
  std::size_t wall_contacts = 0;
  int moved = 0;
  const Drift drift_one = make_drift(p_, cfg_, nlist_, dt_);
  const WallLaw wall_contact_law = select_wall_law(law);
  const bool vector_walls = use_vector_wall_law(law, use_simd);
  const simd::Law wall_simd_law = parity_law(law) ? simd::Law::Epsd2 : simd::Law::Paper;
  const auto nwalls = static_cast<int>(walls_.size());
  WallSlot* slots = wall_slots_.data();
  const std::uint32_t* wmask = wall_mask_.data();
  const std::uint32_t always = wall_always_;
  const bool every_particle = always != 0u || nwalls > 32;
  const std::uint32_t* cand = wall_candidates_.data();
  const std::uint32_t* cand_end = cand + wall_candidates_.size();
  Vec3* force = p_.force.data();
  Vec3* torque = p_.torque.data();
  const std::size_t* split = row_split_.data();
  const std::size_t* reach = row_reach_.data();
  for (int t = 0; t < nthreads; ++t) stiff[2 * t + 1] = detail::Stiffest{};
  const std::size_t nchunks = chunk_need_.size(), chunk = pass_chunk_;
  const std::uint64_t* need = chunk_need_.data();
  std::uint32_t* claim = chunk_claim_.data();
  std::uint64_t* done = kernel_done_.data();
  std::fill(chunk_claim_.begin(), chunk_claim_.end(), 0u);
  thread_bufs_.resize(static_cast<std::size_t>(nthreads));
  for (int t = 0; t < nthreads; ++t)
    thread_bufs_[static_cast<std::size_t>(t)] = thread_ft_[static_cast<std::size_t>(t)].data();
  ForceTorque* const* bufs = thread_bufs_.data();
  const std::uint64_t pass = ++pass_number_;
#pragma omp parallel num_threads(nthreads) reduction(+ : pair_contacts, wall_contacts) reduction(| : moved)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    // The kernels of rows split t = tid, tid + team, ...: one each when the team has the
    // threads asked for; all of them, in turn, in a smaller team (a call from inside another
    // parallel region, a thread limit) — the same rows, buffers and bits either way.
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    std::uint64_t mine = 0;
    for (std::size_t vt = tid; vt < static_cast<std::size_t>(nthreads); vt += team) {
      const KernelResult r = kernel(rows, law, row_split_[vt], row_split_[vt + 1], thread_ft_[vt].data());
      pair_contacts += r.contacts;
      stiff[2 * vt] = r.stiff;
      // This buffer is complete and its kernel reads no more positions (release: the writes
      // and reads above happen before any chunk that needs it is run).
      std::atomic_ref<std::uint64_t>(done[8 * vt]).store(pass, std::memory_order_release);
      if (nthreads <= 64) mine |= std::uint64_t{1} << vt;
    }
    const auto ready = [&](std::uint64_t mask) {
      for (std::size_t t = 0; t < static_cast<std::size_t>(nthreads); ++t) {
        if (t < 64 && !(mask & (std::uint64_t{1} << t))) continue;
        if (std::atomic_ref<std::uint64_t>(done[8 * t]).load(std::memory_order_acquire) != pass) return false;
      }
      return true;
    };
    const auto take = [&](std::size_t c) {
      return std::atomic_ref<std::uint32_t>(claim[c]).exchange(1u, std::memory_order_acq_rel) == 0u;
    };
    // First the chunks that need only this thread's kernels (in order), then any chunk whose
    // kernels are done (from the top, where the other threads' own chunks end), until every
    // chunk is taken.
    detail::Stiffest& my_stiff = stiff[2 * tid + 1];  // this thread's stiffest wall contact
    std::size_t next_own = 0;
    std::size_t ck = SIZE_MAX;
    int idle = 0;
    const auto next_chunk = [&]() -> bool {
      for (; next_own < nchunks; ++next_own) {
        if ((need[next_own] & ~mine) == 0u && mine != 0u && take(next_own)) {
          ck = next_own++;
          return true;
        }
      }
      for (;;) {
        bool left = false;
        for (std::size_t k = nchunks; k-- > 0;) {
          if (std::atomic_ref<std::uint32_t>(claim[k]).load(std::memory_order_relaxed) != 0u) continue;
          if (!ready(need[k])) {
            left = true;
            continue;
          }
          if (take(k)) {
            ck = k;
            return true;
          }
        }
        if (!left) return false;
        // Waiting for another thread's kernel: spin briefly, then yield the core (with more
        // threads than free cores the thread waited for may need it).
        if (++idle < 1024) {
#if defined(__x86_64__) || defined(__i386__)
          __builtin_ia32_pause();
#endif
        } else {
          std::this_thread::yield();
        }
      }
    };
    // With the paper's or the parity law on an AVX2 CPU, the wall contacts are queued and their
    // law runs four at a time (simd::wall_law_avx2); their forces are then added in the queue's
    // order, which is the order of the contacts: the same sums as one contact at a time.
    simd::WallBatch batch;
    simd::WallBatch* wb = vector_walls ? &batch : nullptr;
    std::array<ContactState, simd::WallBatch::kCapacity> wb_scratch;  // for contacts without a free slot
    std::array<std::uint32_t, simd::WallBatch::kCapacity> wb_particle{};
    std::array<int, simd::WallBatch::kCapacity> wb_wall{};
    // A wall contact's result on particle i (after its pair sums, in the contacts' order).
    const auto add_wall_contact = [&](std::size_t i, int wi, double k_n, const Vec3& f, const Vec3& t) {
      const detail::Stiffest here{k_n / mass[i], static_cast<std::uint32_t>(i), 0, wi};
      if (stiffer(here, my_stiff)) my_stiff = here;
      force[i] += f;
      torque[i] += t;
    };
    const auto flush_walls = [&]() {
      if (wb == nullptr || wb->count == 0) return;
      simd::wall_law_avx2(wall_simd_law, *wb, dt, law.lambda_r, law.eta_r);
      for (unsigned e = 0; e < wb->count; ++e)
        add_wall_contact(wb_particle[e], wb_wall[e], wb->kn[e], Vec3(wb->fx[e], wb->fy[e], wb->fz[e]),
                         Vec3(wb->tx[e], wb->ty[e], wb->tz[e]));
      wb->count = 0;
    };
    // The wall contacts of particle i with the walls of its mask (and every wall from the 33rd).
    const auto wall_contacts_of = [&](std::size_t i, std::uint32_t mask) {
      WallSlot* my = slots + i * kWallSlots;
      for (int wi = 0; wi < nwalls; ++wi) {
        if (wi < 32 && !(mask & (static_cast<std::uint32_t>(1u) << wi))) continue;
        const Wall& wall = walls_[static_cast<std::size_t>(wi)];
        const auto c = wall.contact(x[i], rad[i]);
        int slot = -1;
        for (int sl = 0; sl < kWallSlots; ++sl)
          if (my[sl].wall == wi) slot = sl;
        if (!c) {
          if (slot >= 0) my[slot] = WallSlot{};
          continue;
        }
        if (slot < 0) {
          for (int sl = 0; sl < kWallSlots && slot < 0; ++sl)
            if (my[sl].wall < 0) slot = sl;
          if (slot >= 0) my[slot].wall = wi;
        }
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
        if (wb != nullptr) {  // queued for the AVX2 law (the same inputs)
          const unsigned e = wb->count;
          ContactState* st = &wb_scratch[e];  // a contact without a free slot: a zero history
          if (slot >= 0) {
            st = &my[slot].state;
          } else {
            *st = ContactState{};
          }
          wb->nx[e] = g.n.x();
          wb->ny[e] = g.n.y();
          wb->nz[e] = g.n.z();
          wb->delta[e] = g.delta;
          wb->R[e] = g.R_star;
          wb->Ms[e] = g.m_star;
          wb->Ir[e] = g.I_r;
          wb->arm[e] = g.arm_i;
          wb->vx[e] = v_rel.x();
          wb->vy[e] = v_rel.y();
          wb->vz[e] = v_rel.z();
          wb->wx[e] = w_rel.x();
          wb->wy[e] = w_rel.y();
          wb->wz[e] = w_rel.z();
          wb->pc[e] = reinterpret_cast<const double*>(&pc);
          wb->state[e] = reinterpret_cast<double*>(st);
          wb_particle[e] = static_cast<std::uint32_t>(i);
          wb_wall[e] = wi;
          wb->count = e + 1;
          if (wb->count == simd::WallBatch::kCapacity) flush_walls();
          continue;
        }
        ContactState scratch;
        ContactState& st = slot >= 0 ? my[slot].state : scratch;
        const ContactForces out = wall_contact_law(law, pc, g, v_rel, w_rel, dt, st);
        add_wall_contact(i, wi, out.k_n, out.force_i, out.torque_i);
      }
    };
    while (next_chunk()) {
      const std::size_t i0 = ck * chunk, i1 = std::min(n, i0 + chunk);
      // The buffers that hold parts of this chunk's sums, in thread order (thread t wrote only
      // [split[t], reach[t]); the thread that owns row i always did). Where each of them spans
      // the whole chunk, as nearly always, the sums need no range test per particle. Each entry
      // summed is zeroed for the next step's kernels.
      constexpr int kCover = 8;
      std::array<ForceTorque*, kCover> cover{};
      int ncover = 0;
      bool partial = false;
      for (int t = 0; t < nthreads; ++t) {
        if (i1 <= split[t] || i0 >= reach[t]) continue;
        if (split[t] <= i0 && i1 <= reach[t] && ncover < kCover) {
          cover[static_cast<std::size_t>(ncover++)] = bufs[t];
        } else {
          partial = true;
        }
      }
      // 1. The buffers' sums (per particle in thread order, as one loop over the particles).
      if (!partial) {
        if (ncover == 0) {
          for (std::size_t i = i0; i < i1; ++i) {
            force[i] = Vec3::Zero();
            torque[i] = Vec3::Zero();
          }
        } else {
          ForceTorque* b0 = cover[0];
          for (std::size_t i = i0; i < i1; ++i) {
            force[i] = b0[i].f;
            torque[i] = b0[i].t;
            b0[i].f.setZero();
            b0[i].t.setZero();
          }
          for (int c = 1; c < ncover; ++c) {
            ForceTorque* b = cover[static_cast<std::size_t>(c)];
            for (std::size_t i = i0; i < i1; ++i) {
              force[i] += b[i].f;
              torque[i] += b[i].t;
              b[i].f.setZero();
              b[i].t.setZero();
            }
          }
        }
      } else {
        for (std::size_t i = i0; i < i1; ++i) {
          Vec3 f = Vec3::Zero(), tq = Vec3::Zero();
          bool first = true;
          for (int t = 0; t < nthreads; ++t) {
            if (i < split[t] || i >= reach[t]) continue;
            ForceTorque& b = bufs[t][i];
            if (first) {
              f = b.f;
              tq = b.t;
              first = false;
            } else {
              f += b.f;
              tq += b.t;
            }
            b.f.setZero();
            b.t.setZero();
          }
          force[i] = f;
          torque[i] = tq;
        }
      }
      // 2. The wall contacts of the chunk's particles in reach of a wall (of all its particles
      // when a wall is tested against every particle), added after the pair sums.
      if (every_particle) {
        for (std::size_t i = i0; i < i1; ++i) wall_contacts_of(i, wmask[i] | always);
      } else {
        const auto* c0 = std::lower_bound(cand, cand_end, static_cast<std::uint32_t>(i0));
        const auto* c1 = std::lower_bound(c0, cand_end, static_cast<std::uint32_t>(i1));
        // The wall slots of a later candidate (224 B, scattered over n particles' slots) on their
        // way to the cache while this one computes (no effect on the arithmetic).
        constexpr std::ptrdiff_t kAhead = 4;
        for (const auto* c = c0; c != c1; ++c) {
          if (c1 - c > kAhead) {
            const char* s = reinterpret_cast<const char*>(slots + std::size_t{c[kAhead]} * kWallSlots);
            for (std::size_t b = 0; b < sizeof(WallSlot) * kWallSlots; b += 64) __builtin_prefetch(s + b);
            __builtin_prefetch(s + sizeof(WallSlot) * kWallSlots - 1);
          }
          wall_contacts_of(*c, wmask[*c]);
        }
      }
      flush_walls();
      // 3. The closing half kick and, with drift, the next step's opening half kick and drift.
      if (kick && drift) {
        for (std::size_t i = i0; i < i1; ++i) moved |= drift_one.kick_kick_drift(i);
      } else if (kick) {
        for (std::size_t i = i0; i < i1; ++i) drift_one.kick(i);
      }
    }
  }
  thread_ft_zero_ = nthreads;  // every entry the kernels wrote has been summed and zeroed
  stats_.pair_contacts = pair_contacts;
  stats_.wall_contacts = wall_contacts;
  // The stiffest contact of this pass (pair or wall), in a fixed order: the threads' pairs
  // (their rows are fixed), then the stiffest wall contact of all threads (by the same rule
  // as above, so it does not depend on which thread ran which chunk).
  for (std::size_t t = 1; t < static_cast<std::size_t>(nthreads); ++t)
    if (stiffer(stiff[2 * t + 1], stiff[1])) stiff[1] = stiff[2 * t + 1];
  const auto note = [&](const detail::Stiffest& c) {
    const double omega_dt = std::sqrt(c.q) * dt;
    if (c.q > 0.0 && omega_dt > resolution_.omega_dt) {
      resolution_.omega_dt = omega_dt;
      resolution_.time = time_;
      resolution_.id_a = p_.id[c.i];
      resolution_.id_b = c.wall < 0 ? p_.id[c.j] : -1;
      resolution_.wall = c.wall;
    }
  };
  for (std::size_t t = 0; t < static_cast<std::size_t>(nthreads); ++t) note(stiff[2 * t]);
  note(stiff[1]);
  return moved != 0 || (drift && !drift_one.list_ok);
}

const char* System::pair_kernel() const {
  const Domain& d = cfg_.domain;
  return use_vector_kernel(cfg_.law, d.periodic[0] || d.periodic[1] || d.periodic[2], simd_allowed()) ? "avx2"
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
  const auto max_threads = static_cast<int>(thread_ft_.size());
  const auto by_size = static_cast<int>(p_.size() / 1000);
  return std::clamp(by_size, 1, std::max(1, max_threads));
}

bool System::kick_drift() {
  const Drift drift_one = make_drift(p_, cfg_, nlist_, dt_);
  const auto ni = static_cast<std::int64_t>(p_.size());
  int moved = 0;
#pragma omp parallel for num_threads(active_threads()) schedule(static) reduction(| : moved)
  for (std::int64_t ii = 0; ii < ni; ++ii) moved |= drift_one(static_cast<std::size_t>(ii));
  return moved != 0 || !drift_one.list_ok;
}

void System::step() { advance(1); }

void System::advance(std::int64_t n) {
  if (n <= 0) return;
  if (!prepared_) prepare();
  if (!forces_valid_) {
    if (force_rebuild_ || nlist_.needs_rebuild(p_.position, cfg_.domain)) rebuild_neighbours();
    if (pair_state_.size() != nlist_.pair_count()) {
      pair_state_.assign(nlist_.pair_count(), ContactState{});
      pair_touch_.assign(nlist_.pair_count(), 0);
    }
    compute_forces(false);
    forces_valid_ = true;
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
    if (force_rebuild_ || rebuild) rebuild_neighbours();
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
