#include "dem/wall_contacts.hpp"

#include "dem/pair_kernels.hpp"  // paper_law, parity_law: the laws with compile-time options

#include <algorithm>
#include <cstddef>

namespace fl::dem::detail {

namespace {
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

/// A wall contact's inputs to the law.
struct WallContactInput {
  ContactGeometry g;
  Vec3 v_rel, w_rel;
  const PairConstants* pc;
};
}  // namespace

WallLaw select_wall_law(const ContactLaw& l) {
  if (paper_law(l)) return &wall_law<true, RollingStiffness::Paper>;
  if (parity_law(l)) return &wall_law<false, RollingStiffness::Epsd2>;
  return &hertz_mindlin;
}

/// The law per contact, its result added at once.
struct WallContacts::ScalarSink {
  WallContacts& wc;
  void operator()(std::size_t i, int wi, int slot, WallSlot* my, const WallContactInput& c) const {
    ContactState scratch;
    ContactState& st = slot >= 0 ? my[slot].state : scratch;
    const ContactForces out = wc.in_.scalar_law(wc.in_.law, *c.pc, c.g, c.v_rel, c.w_rel, wc.in_.dt, st);
    wc.add(i, wi, out.k_n, out.force_i, out.torque_i);
  }
};

/// The contact queued for the AVX2 law (the same inputs), the queue run when full.
struct WallContacts::BatchSink {
  WallContacts& wc;
  void operator()(std::size_t i, int wi, int slot, WallSlot* my, const WallContactInput& c) const {
    simd::WallBatch* wb = &wc.batch_;
    const unsigned e = wb->count;
    ContactState* st = &wc.scratch_[e];  // a contact without a free slot: a zero history
    if (slot >= 0) {
      st = &my[slot].state;
    } else {
      *st = ContactState{};
    }
    wb->nx[e] = c.g.n.x();
    wb->ny[e] = c.g.n.y();
    wb->nz[e] = c.g.n.z();
    wb->delta[e] = c.g.delta;
    wb->R[e] = c.g.R_star;
    wb->Ms[e] = c.g.m_star;
    wb->Ir[e] = c.g.I_r;
    wb->arm[e] = c.g.arm_i;
    wb->vx[e] = c.v_rel.x();
    wb->vy[e] = c.v_rel.y();
    wb->vz[e] = c.v_rel.z();
    wb->wx[e] = c.w_rel.x();
    wb->wy[e] = c.w_rel.y();
    wb->wz[e] = c.w_rel.z();
    wb->pc[e] = reinterpret_cast<const double*>(c.pc);
    wb->state[e] = reinterpret_cast<double*>(st);
    wc.particle_[e] = static_cast<std::uint32_t>(i);
    wc.wall_[e] = wi;
    wb->count = e + 1;
    if (wb->count == simd::WallBatch::kCapacity) wc.flush();
  }
};

void WallContacts::add(std::size_t i, int wi, double k_n, const Vec3& f, const Vec3& t) {
  const Stiffest here{k_n / in_.mass[i], static_cast<std::uint32_t>(i), 0, wi};
  if (stiffer(here, stiff_)) stiff_ = here;
  in_.force[i] += f;
  in_.torque[i] += t;
}

void WallContacts::flush() {
  simd::WallBatch& b = batch_;
  if (b.count == 0) return;
  simd::wall_law_avx2(in_.lanes_law, b, in_.dt, in_.law.lambda_r, in_.law.eta_r);
  for (unsigned e = 0; e < b.count; ++e)
    add(particle_[e], wall_[e], b.kn[e], Vec3(b.fx[e], b.fy[e], b.fz[e]), Vec3(b.tx[e], b.ty[e], b.tz[e]));
  b.count = 0;
}

template <class Sink>
void WallContacts::contacts_of(std::size_t i, std::uint32_t mask, Sink& sink) {
  // The walls of the mask (and every wall from the 33rd).
  const WallInputs& in = in_;
  WallSlot* my = in.slot_pool + std::size_t{in.slot_block[i]} * kWallSlots;
  for (int wi = 0; wi < in.nwalls; ++wi) {
    if (wi < 32 && !(mask & (static_cast<std::uint32_t>(1u) << wi))) continue;
    const Wall& wall = in.walls[static_cast<std::size_t>(wi)];
    const auto c = wall.contact(in.x[i], in.rad[i]);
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
    ++contacts_;
    WallContactInput q;
    ContactGeometry& g = q.g;
    g.n = c->n;
    g.delta = c->delta;
    g.R_star = in.rad[i];
    g.m_star = in.mass[i];
    g.I_r = in.inert[i] + in.mass[i] * in.rad[i] * in.rad[i];
    g.arm_i = in.rad[i] - 0.5 * c->delta;
    g.arm_j = 0.0;
    q.v_rel = in.v[i] - g.arm_i * in.w[i].cross(g.n) - wall.velocity_at(c->point);
    q.w_rel = in.w[i] - wall.angular_velocity();
    q.pc = &in.pc[static_cast<std::size_t>(in.mat[i]) * in.nm + static_cast<std::size_t>(wall.material())];
    sink(i, wi, slot, my, q);
  }
}

template <class Sink>
void WallContacts::chunk_into(std::size_t i0, std::size_t i1, Sink& sink) {
  const WallInputs& in = in_;
  if (in.always != 0u || in.nwalls > 32) {
    for (std::size_t i = i0; i < i1; ++i) contacts_of(i, in.mask[i] | in.always, sink);
    return;
  }
  const auto* c0 = std::lower_bound(in.cand, in.cand_end, static_cast<std::uint32_t>(i0));
  const auto* c1 = std::lower_bound(c0, in.cand_end, static_cast<std::uint32_t>(i1));
  // The wall slots of a later candidate (224 B, a block of the pool) on their
  // way to the cache while this one computes (no effect on the arithmetic).
  constexpr std::ptrdiff_t kAhead = 4;
  for (const auto* c = c0; c != c1; ++c) {
    if (c1 - c > kAhead) {
      const char* s = reinterpret_cast<const char*>(in.slot_pool + std::size_t{in.slot_block[c[kAhead]]} * kWallSlots);
      for (std::size_t b = 0; b < sizeof(WallSlot) * kWallSlots; b += 64) __builtin_prefetch(s + b);
      __builtin_prefetch(s + sizeof(WallSlot) * kWallSlots - 1);
    }
    contacts_of(*c, in.mask[*c], sink);
  }
}

void WallContacts::chunk(std::size_t i0, std::size_t i1) {
  if (in_.batched) {
    BatchSink sink{*this};
    chunk_into(i0, i1, sink);
    flush();
  } else {
    ScalarSink sink{*this};
    chunk_into(i0, i1, sink);
  }
}

}  // namespace fl::dem::detail
