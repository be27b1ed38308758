#include "dem/pair_kernels.hpp"

#include "dem/pair_kernel_simd.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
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

namespace detail {

namespace {
/// Rows [r0, r1) of the half list added into buffer B (zero where they write). The contact law is
/// inlined (flatten) and, for the configurations named in select_pair_kernel, its options
/// are compile-time constants, so the option branches fold away; the arithmetic is the same.
template <bool kPeriodic, bool kFixed, bool kAttractive, bool kDamping, bool kKeep, RollingModel kRoll,
          RollingStiffness kStiff>
[[gnu::flatten]] KernelResult pair_rows(const PairRows& a, const ContactLaw& runtime_law, std::size_t r0,
                                        std::size_t r1, ForceTorque* B) {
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

// The AVX2 kernel reads the particle and pair arrays as flat doubles.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && alignof(Vec3) == alignof(double));
static_assert(sizeof(ContactState) == 6 * sizeof(double) && std::is_standard_layout_v<ContactState>);
static_assert(sizeof(ForceTorque) == 6 * sizeof(double));
static_assert(sizeof(PairGeometry) == 4 * sizeof(double));
static_assert(sizeof(PairConstants) == simd::kPairConstantsStride * sizeof(double) &&
              offsetof(PairConstants, mu_r) == 4 * sizeof(double));

/// The AVX2 kernel for rows [r0, r1) (non-periodic domains; see pair_kernel_simd.hpp).
template <simd::Law kLaw>
KernelResult pair_rows_simd(const PairRows& a, const ContactLaw& law, std::size_t r0, std::size_t r1, ForceTorque* B) {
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

template <bool kPeriodic>
PairKernel select_for(const ContactLaw& l, bool simd) {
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
}  // namespace

// The paper's law and the LIGGGHTS-parity law get specialised kernels; any other option set runs
// the generic one (same results, option branches at run time). Both are rolling model C: the
// other rolling models (A, epsd2, epsd3, none) run the generic scalar kernel and wall law.
bool paper_law(const ContactLaw& l) {
  return l.attractive_normal && l.tangential_damping && l.rolling == RollingModel::C && l.history_keep_magnitude &&
         l.rolling_stiffness == RollingStiffness::Paper;
}
bool parity_law(const ContactLaw& l) {
  return l.attractive_normal && l.tangential_damping && l.rolling == RollingModel::C && !l.history_keep_magnitude &&
         l.rolling_stiffness == RollingStiffness::Epsd2;
}
bool use_vector_wall_law(const ContactLaw& l, bool simd) {
  return simd && (paper_law(l) || parity_law(l)) && simd::simd_kernel_available();
}
bool use_vector_kernel(const ContactLaw& l, bool periodic, bool simd) {
  return !periodic && use_vector_wall_law(l, simd);
}

PairKernel select_pair_kernel(const ContactLaw& l, bool periodic, bool simd) {
  return periodic ? select_for<true>(l, simd) : select_for<false>(l, simd);
}

}  // namespace detail
}  // namespace fl::dem
