// flowlayer DEM — the AVX2 pair kernel (see pair_kernel_simd.hpp). Built with -mavx2
// -mno-fma -ffp-contract=off (dem/CMakeLists.txt): every lane does the scalar kernel's IEEE
// operations in its order. Nothing here is an inline function shared with other translation
// units (no Eigen, no standard-library templates): all helpers have internal linkage.
#include "dem/pair_kernel_simd.hpp"

#if defined(FLOWLAYER_HAVE_AVX2_KERNEL)
#include <immintrin.h>

#include <cstring>

namespace fl::dem::simd {
namespace {

// ---- four lanes of doubles -----------------------------------------------------------------
struct D {
  __m256d v;
};
using Mask = __m256d;

[[gnu::always_inline]] inline D operator+(D a, D b) { return {_mm256_add_pd(a.v, b.v)}; }
[[gnu::always_inline]] inline D operator-(D a, D b) { return {_mm256_sub_pd(a.v, b.v)}; }
[[gnu::always_inline]] inline D operator*(D a, D b) { return {_mm256_mul_pd(a.v, b.v)}; }
[[gnu::always_inline]] inline D operator/(D a, D b) { return {_mm256_div_pd(a.v, b.v)}; }
[[gnu::always_inline]] inline D operator-(D a) { return {_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0))}; }
[[gnu::always_inline]] inline D sqrt4(D a) { return {_mm256_sqrt_pd(a.v)}; }
[[gnu::always_inline]] inline D bc(double s) { return {_mm256_set1_pd(s)}; }
[[gnu::always_inline]] inline Mask gt(D a, D b) { return _mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ); }
/// m ? a : b per lane.
[[gnu::always_inline]] inline D sel(Mask m, D a, D b) { return {_mm256_blendv_pd(b.v, a.v, m)}; }

struct V {  ///< three components, four lanes each
  D x, y, z;
};
[[gnu::always_inline]] inline V operator+(const V& a, const V& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
[[gnu::always_inline]] inline V operator-(const V& a, const V& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
[[gnu::always_inline]] inline V operator*(D s, const V& a) { return {s * a.x, s * a.y, s * a.z}; }
[[gnu::always_inline]] inline V operator-(const V& a) { return {-a.x, -a.y, -a.z}; }
/// Eigen's order for a 3-vector: (x + y) + z.
[[gnu::always_inline]] inline D dot(const V& a, const V& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
[[gnu::always_inline]] inline V cross(const V& a, const V& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
[[gnu::always_inline]] inline V sel(Mask m, const V& a, const V& b) {
  return {sel(m, a.x, b.x), sel(m, a.y, b.y), sel(m, a.z, b.z)};
}
[[gnu::always_inline]] inline V bc3(const double* p) { return {bc(p[0]), bc(p[1]), bc(p[2])}; }

// ---- moving rows of four lanes in and out ----------------------------------------------------
/// Transpose a 4x4 block of doubles: rows r0..r3 in, columns out (its own inverse).
[[gnu::always_inline]] inline void transpose4(__m256d& r0, __m256d& r1, __m256d& r2, __m256d& r3) {
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1);  // a0 a1 c0 c1
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1);  // b0 b1 d0 d1
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);  // a2 a3 c2 c3
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);  // b2 b3 d2 d3
  r0 = _mm256_permute2f128_pd(t0, t2, 0x20);
  r1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  r2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  r3 = _mm256_permute2f128_pd(t1, t3, 0x31);
}

/// Three consecutive doubles (the fourth lane zero; never reads past them).
[[gnu::always_inline]] inline __m256d load3(const double* p) {
  return _mm256_maskload_pd(p, _mm256_set_epi64x(0, -1, -1, -1));
}

/// Vec3 number idx[l] of `base` into lane l.
[[gnu::always_inline]] inline V gather3(const double* base, const std::uint32_t* idx) {
  __m256d r0 = load3(base + 3 * static_cast<std::size_t>(idx[0]));
  __m256d r1 = load3(base + 3 * static_cast<std::size_t>(idx[1]));
  __m256d r2 = load3(base + 3 * static_cast<std::size_t>(idx[2]));
  __m256d r3 = load3(base + 3 * static_cast<std::size_t>(idx[3]));
  transpose4(r0, r1, r2, r3);
  return {{r0}, {r1}, {r2}};
}

[[gnu::always_inline]] inline D gather1(const double* base, const std::uint32_t* idx, std::size_t stride,
                                        std::size_t field) {
  return {_mm256_set_pd(base[stride * idx[3] + field], base[stride * idx[2] + field], base[stride * idx[1] + field],
                        base[stride * idx[0] + field])};
}

/// Six doubles per entry (x y z | u v w: a ContactState) as two vectors of lanes.
struct Six {
  V a, b;
};
/// Six doubles at each of four addresses p[l] as two vectors of lanes.
[[gnu::always_inline]] inline Six load6(const double* const* p) {
  __m256d r0 = _mm256_loadu_pd(p[0]), r1 = _mm256_loadu_pd(p[1]), r2 = _mm256_loadu_pd(p[2]),
          r3 = _mm256_loadu_pd(p[3]);
  transpose4(r0, r1, r2, r3);  // columns: a.x a.y a.z b.x
  const __m256d q02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[0] + 4)), _mm_loadu_pd(p[2] + 4), 1);
  const __m256d q13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(p[1] + 4)), _mm_loadu_pd(p[3] + 4), 1);
  return {{{r0}, {r1}, {r2}}, {{r3}, {_mm256_unpacklo_pd(q02, q13)}, {_mm256_unpackhi_pd(q02, q13)}}};
}
/// The first `count` lanes of s back to their addresses (the same layout as load6).
[[gnu::always_inline]] inline void store6(double* const* p, const Six& s, unsigned count) {
  __m256d r0 = s.a.x.v, r1 = s.a.y.v, r2 = s.a.z.v, r3 = s.b.x.v;
  transpose4(r0, r1, r2, r3);
  const __m256d q02 = _mm256_unpacklo_pd(s.b.y.v, s.b.z.v);  // y0 z0 y2 z2
  const __m256d q13 = _mm256_unpackhi_pd(s.b.y.v, s.b.z.v);  // y1 z1 y3 z3
  const __m256d rows[4] = {r0, r1, r2, r3};
  const __m128d tails[4] = {_mm256_castpd256_pd128(q02), _mm256_castpd256_pd128(q13), _mm256_extractf128_pd(q02, 1),
                            _mm256_extractf128_pd(q13, 1)};
  for (unsigned l = 0; l < count; ++l) {
    _mm256_storeu_pd(p[l], rows[l]);
    _mm_storeu_pd(p[l] + 4, tails[l]);
  }
}
/// Entries idx[l] of an array of six doubles each (ContactState): their addresses.
[[gnu::always_inline]] inline void six_at(double* base, const std::uint32_t* idx, double* (&p)[4]) {
  for (int l = 0; l < 4; ++l) p[l] = base + 6 * static_cast<std::size_t>(idx[l]);
}

// ---- the law -------------------------------------------------------------------------------
struct Constants {  ///< PairConstants per lane
  D E, G, beta, mu_s, mu_r;
};

struct Scalars {  ///< what every lane shares
  D dt, lambda_r, two_eta;
  Constants single;  ///< the pair constants when there is one material
};

/// The law's inputs and results for four contacts.
struct LawIn {
  V n;                 ///< unit normal, from j (or the wall) to i
  D delta, R, Ms, Ir;  ///< overlap, R*, m*, I_r
  D arm_i, arm_j;      ///< lever arms (arm_j = 0 for a wall)
  V v_rel, w_rel;      ///< velocity of i relative to j at the contact, omega_i - omega_j
  Constants c;         ///< pair constants per lane
  Six st;              ///< history: shear, rolling torque
};
struct LawOut {
  V force, torque_i, torque_j;
  Six st;  ///< the new history
  D k_n;
};

/// contact.hpp's hertz_mindlin with the options of the Paper / Epsd2 law, lane by lane: the same
/// IEEE operations in the same order, both sides of each branch computed and the taken one
/// selected.
template <bool kEpsd2>
[[gnu::always_inline]] inline LawOut law_core(const Scalars& sc, const LawIn& in) {
  constexpr double two_sqrt_5_6 = 1.8257418583505538;  // 2 sqrt(5/6), as contact.hpp
  const D zero = bc(0.0);
  const D dt = sc.dt;
  const V& n = in.n;
  const D delta = in.delta, R = in.R, Ms = in.Ms, Ir = in.Ir;
  const V& v_rel = in.v_rel;
  const V& w_rel = in.w_rel;
  const Constants& c = in.c;
  const Six& st = in.st;

  // Normal: eqs. 2, 8, 3.
  const D sqrt_Rd = sqrt4(R * delta);
  const D k_n = (bc(2.0) * c.E) * sqrt_Rd;
  const D fn_elastic = ((bc(4.0 / 3.0) * c.E) * sqrt_Rd) * delta;
  const D v_n = dot(v_rel, n);
  const D damp = bc(two_sqrt_5_6) * c.beta;
  const D fn = fn_elastic - (damp * sqrt4(k_n * Ms)) * v_n;
  const D fn_pos = sel(gt(fn, zero), fn, zero);

  // Tangential: eqs. 9, 5, 6.
  const D k_t = (bc(8.0) * c.G) * sqrt_Rd;
  const V v_t = v_rel - v_n * n;
  const V s0 = st.a;
  const D s_old2 = dot(s0, s0);
  const V s_proj = s0 - dot(s0, n) * n;
  V s1;
  if constexpr (kEpsd2) {
    s1 = sel(gt(s_old2, zero), s_proj, s0);
  } else {
    const D s_new2 = dot(s_proj, s_proj);
    const V s_kept = sel(gt(s_new2, zero), sqrt4(s_old2 / s_new2) * s_proj, s_proj);
    s1 = sel(gt(s_old2, zero), s_kept, s0);
  }
  const V s2 = s1 + dt * v_t;
  const V f_spring = (-k_t) * s2;
  const D f_cap = c.mu_s * fn_pos;
  const D f_cap2 = f_cap * f_cap;
  const D f_spring2 = dot(f_spring, f_spring);
  const Mask sliding = gt(f_spring2, f_cap2);
  // Sliding: on the cap, history truncated; sticking: damped, scaled onto the cap if over.
  const V f_slide = (f_cap / sqrt4(f_spring2)) * f_spring;
  const V s_slide{(-f_slide.x) / k_t, (-f_slide.y) / k_t, (-f_slide.z) / k_t};
  const V f_damped = f_spring - (damp * sqrt4(k_t * Ms)) * v_t;
  const D f_tot2 = dot(f_damped, f_damped);
  const V f_stick = sel(gt(f_tot2, f_cap2), (f_cap / sqrt4(f_tot2)) * f_damped, f_damped);
  const V f_t = sel(sliding, f_slide, f_stick);
  const V shear = sel(sliding, s_slide, s2);

  LawOut out;
  out.force = V{fn * n.x + f_t.x, fn * n.y + f_t.y, fn * n.z + f_t.z};
  V torque_i = cross((-in.arm_i) * n, f_t);
  V torque_j = cross((-in.arm_j) * n, f_t);

  // Rolling resistance, model C (eqs. 10-13), where mu_r > 0.
  const Mask rolling = gt(c.mu_r, zero);
  const V w_r = w_rel - dot(w_rel, n) * n;
  const D m_max = (c.mu_r * R) * fn_pos;
  D k_r;
  if constexpr (kEpsd2) {
    k_r = (k_t * R) * R;
  } else {
    k_r = ((((sc.lambda_r * k_n) * c.mu_r) * c.mu_r) * R) * R;
  }
  const V m0 = st.b;
  V m_k = m0 - dot(m0, n) * n;
  m_k = m_k - (k_r * dt) * w_r;
  const D mk2 = dot(m_k, m_k);
  const Mask at_limit = gt(mk2, m_max * m_max);
  const V m_capped = (m_max / sqrt4(mk2)) * m_k;
  V m_free = m_k;
  if constexpr (!kEpsd2) m_free = m_k - (sc.two_eta * sqrt4(Ir * k_r)) * w_r;
  const V m_r = sel(at_limit, m_capped, m_free);
  const V roll = sel(rolling, sel(at_limit, m_capped, m_k), m0);
  out.torque_i = sel(rolling, torque_i + m_r, torque_i);
  out.torque_j = sel(rolling, torque_j - m_r, torque_j);
  out.st = Six{shear, roll};
  out.k_n = k_n;
  return out;
}

/// The law for four contacts (pairs kk[l] = (ii[l], jj[l]); lanes from `count` on are copies,
/// computed and dropped), their histories stored, their forces and torques added to B lane
/// by lane: in the list's order, as the scalar kernel adds them.
template <bool kEpsd2>
[[gnu::always_inline]] inline void law4(const PairRowsFlat& a, const Scalars& sc, const std::uint32_t* kk,
                                        const std::uint32_t* il, const std::uint32_t* jl, unsigned count, double* B,
                                        KernelStats& out) {
  const D half = bc(0.5);
  // Geometry: n from j to i, overlap, lever arms, relative velocities at the contact.
  const V xi = gather3(a.x, il), xj = gather3(a.x, jl);
  const V d = xi - xj;
  const D dist2 = dot(d, d);
  const D ri = gather1(a.rad, il, 1, 0), rj = gather1(a.rad, jl, 1, 0);
  const D rsum = ri + rj;
  const D dist = sqrt4(dist2);
  LawIn in;
  in.n = V{d.x / dist, d.y / dist, d.z / dist};
  const V& n = in.n;
  in.delta = rsum - dist;
  __m256d g0 = _mm256_loadu_pd(a.geo + 4 * static_cast<std::size_t>(kk[0]));
  __m256d g1 = _mm256_loadu_pd(a.geo + 4 * static_cast<std::size_t>(kk[1]));
  __m256d g2 = _mm256_loadu_pd(a.geo + 4 * static_cast<std::size_t>(kk[2]));
  __m256d g3 = _mm256_loadu_pd(a.geo + 4 * static_cast<std::size_t>(kk[3]));
  transpose4(g0, g1, g2, g3);  // columns: R*, m*, I_r, (r_i + r_j)^2
  in.R = D{g0};
  in.Ms = D{g1};
  in.Ir = D{g2};
  in.arm_i = ri - half * in.delta;
  in.arm_j = rj - half * in.delta;
  const V vi = gather3(a.v, il), vj = gather3(a.v, jl);
  const V wi = gather3(a.w, il), wj = gather3(a.w, jl);
  in.v_rel = (vi - vj) - cross(in.arm_i * wi + in.arm_j * wj, n);
  in.w_rel = wi - wj;
  in.c = sc.single;
  if (a.nm != 1) {
    std::uint32_t ml[4];
    for (int l = 0; l < 4; ++l)
      ml[l] = static_cast<std::uint32_t>(a.mat[il[l]]) * static_cast<std::uint32_t>(a.nm) +
              static_cast<std::uint32_t>(a.mat[jl[l]]);
    constexpr std::size_t s = kPairConstantsStride;
    in.c = {gather1(a.pc, ml, s, 0), gather1(a.pc, ml, s, 1), gather1(a.pc, ml, s, 2), gather1(a.pc, ml, s, 3),
            gather1(a.pc, ml, s, 4)};
  }
  double* st_at[4];
  six_at(a.state, kk, st_at);
  in.st = load6(st_at);
  const LawOut r = law_core<kEpsd2>(sc, in);
  const D& k_n = r.k_n;
  const D& Ms = in.Ms;
  const V& force = r.force;
  const V& torque_i = r.torque_i;
  const V& torque_j = r.torque_j;

  store6(st_at, r.st, count);

  // The stiffest contact, lane by lane in the list's order (as the scalar kernel).
  alignas(32) double kn_l[4], ms_l[4];
  _mm256_store_pd(kn_l, k_n.v);
  _mm256_store_pd(ms_l, Ms.v);
  for (unsigned l = 0; l < count; ++l) {
    if (kn_l[l] > out.q_max * ms_l[l]) {
      out.q_max = kn_l[l] / ms_l[l];
      out.k_max = kk[l];
    }
  }
  // Sums in the list's order: i gets +force, +torque_i; j gets -force, +torque_j (b - f is
  // b + (-f) in IEEE arithmetic: the scalar kernel's B[j].f -= force).
  __m256d fi_rows[4] = {force.x.v, force.y.v, force.z.v, torque_i.x.v};
  transpose4(fi_rows[0], fi_rows[1], fi_rows[2], fi_rows[3]);
  const __m256d ti02 = _mm256_unpacklo_pd(torque_i.y.v, torque_i.z.v);
  const __m256d ti13 = _mm256_unpackhi_pd(torque_i.y.v, torque_i.z.v);
  const __m128d ti_tail[4] = {_mm256_castpd256_pd128(ti02), _mm256_castpd256_pd128(ti13),
                              _mm256_extractf128_pd(ti02, 1), _mm256_extractf128_pd(ti13, 1)};
  __m256d fj_rows[4] = {(-force.x).v, (-force.y).v, (-force.z).v, torque_j.x.v};
  transpose4(fj_rows[0], fj_rows[1], fj_rows[2], fj_rows[3]);
  const __m256d tj02 = _mm256_unpacklo_pd(torque_j.y.v, torque_j.z.v);
  const __m256d tj13 = _mm256_unpackhi_pd(torque_j.y.v, torque_j.z.v);
  const __m128d tj_tail[4] = {_mm256_castpd256_pd128(tj02), _mm256_castpd256_pd128(tj13),
                              _mm256_extractf128_pd(tj02, 1), _mm256_extractf128_pd(tj13, 1)};
  for (unsigned l = 0; l < count; ++l) {
    double* Bi = B + 6 * static_cast<std::size_t>(il[l]);
    _mm256_storeu_pd(Bi, _mm256_add_pd(_mm256_loadu_pd(Bi), fi_rows[l]));
    _mm_storeu_pd(Bi + 4, _mm_add_pd(_mm_loadu_pd(Bi + 4), ti_tail[l]));
    double* Bj = B + 6 * static_cast<std::size_t>(jl[l]);
    _mm256_storeu_pd(Bj, _mm256_add_pd(_mm256_loadu_pd(Bj), fj_rows[l]));
    _mm_storeu_pd(Bj + 4, _mm_add_pd(_mm_loadu_pd(Bj + 4), tj_tail[l]));
  }
}

/// For a 4-bit mask: the byte shuffle that packs the 32-bit lanes whose bit is set to the front.
/// Built at compile time: no code of this translation unit (built for AVX2) runs before the
/// CPU check, not even a static initialiser.
struct PackTable {
  alignas(16) std::uint8_t shuffle[16][16] = {};
};
constexpr PackTable make_pack_table() {
  PackTable t;
  for (int mask = 0; mask < 16; ++mask) {
    int out = 0;
    for (int l = 0; l < 4; ++l) {
      if (!(mask & (1 << l))) continue;
      for (int b = 0; b < 4; ++b) t.shuffle[mask][4 * out + b] = static_cast<std::uint8_t>(4 * l + b);
      ++out;
    }
    for (int b = 4 * out; b < 16; ++b) t.shuffle[mask][b] = 0x80;  // zero the rest
  }
  return t;
}
constexpr PackTable kPack = make_pack_table();

/// The rows of one thread. First the contact test of every listed pair, four pairs at a time
/// over the flat list (the scalar kernel's arithmetic and history reset); the pairs in contact
/// are queued in the list's order, then the law runs four queued contacts at a time.
template <bool kEpsd2>
KernelStats rows(const PairRowsFlat& a, std::size_t r0, std::size_t r1, double* B) {
  const std::uint32_t* pi = a.pi;
  const std::uint32_t* pj = a.pj;
  const double* x = a.x;
  const double* geo = a.geo;
  std::uint8_t* touch = a.touch;
  double* state = a.state;
  KernelStats out;
  Scalars sc{bc(a.dt), bc(a.lambda_r), bc(2.0 * a.eta_r), {}};
  if (a.nm == 1) sc.single = {bc(a.pc[0]), bc(a.pc[1]), bc(a.pc[2]), bc(a.pc[3]), bc(a.pc[4])};

  constexpr std::uint32_t kQueue = 128;  // queued contacts (a multiple of 4)
  constexpr std::uint32_t kAhead = 8;    // prefetch distance in queued contacts
  alignas(32) std::uint32_t qk[kQueue + 4], qi[kQueue + 4], qj[kQueue + 4];
  std::uint32_t m = 0;
  // The law over the queue's whole groups of four (with `all`, also the last, padded one);
  // what is left moves to the queue's front.
  const auto drain = [&](bool all) {
    std::uint32_t h = 0;
    for (; h + 4 <= m; h += 4) {
      // The histories and pair constants of a later group, scattered over the list, on their way
      // to the cache while this group computes (no effect on the arithmetic).
      for (std::uint32_t q = h + kAhead; q < h + kAhead + 4 && q < m; ++q) {
        const char* s = reinterpret_cast<const char*>(state + 6 * static_cast<std::size_t>(qk[q]));
        _mm_prefetch(s, _MM_HINT_T0);
        _mm_prefetch(s + 40, _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(a.geo + 4 * static_cast<std::size_t>(qk[q])), _MM_HINT_T0);
      }
      law4<kEpsd2>(a, sc, qk + h, qi + h, qj + h, 4, B, out);
    }
    if (all && h < m) {
      const std::uint32_t count = m - h;
      for (std::uint32_t q = m; q < h + 4; ++q) {
        qk[q] = qk[m - 1];
        qi[q] = qi[m - 1];
        qj[q] = qj[m - 1];
      }
      law4<kEpsd2>(a, sc, qk + h, qi + h, qj + h, count, B, out);
      h = m;
    }
    for (std::uint32_t q = h; q < m; ++q) {
      qk[q - h] = qk[q];
      qi[q - h] = qi[q];
      qj[q - h] = qj[q];
    }
    m -= h;
  };
  // A contact that ended drops its history (all six doubles zero).
  const auto reset = [&](std::uint32_t k) {
    double* st = state + 6 * static_cast<std::size_t>(k);
    _mm256_storeu_pd(st, _mm256_setzero_pd());
    _mm_storeu_pd(st + 4, _mm_setzero_pd());
  };
  const std::uint32_t kb = a.off[r0], ke = a.off[r1];
  std::uint32_t k = kb;
  for (; k + 4 <= ke; k += 4) {
    if (m + 4 > kQueue) drain(false);
    const V d = gather3(x, pi + k) - gather3(x, pj + k);
    const D dist2 = dot(d, d);
    // (r_i + r_j)^2 of the four pairs, from their geometry records (the same product as here).
    const double* gk = geo + 4 * static_cast<std::size_t>(k);
    const __m256d cut2 = _mm256_set_pd(gk[15], gk[11], gk[7], gk[3]);
    const auto in = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(dist2.v, cut2, _CMP_LT_OQ)));
    std::uint32_t t4;  // the four touch flags (0 or 1 each)
    std::memcpy(&t4, touch + k, 4);
    const unsigned was = (t4 & 1u) | ((t4 >> 7) & 2u) | ((t4 >> 14) & 4u) | ((t4 >> 21) & 8u);
    for (unsigned ended = was & ~in; ended != 0u; ended &= ended - 1u)
      reset(k + static_cast<std::uint32_t>(__builtin_ctz(ended)));
    const std::uint32_t t_new = (in & 1u) | ((in & 2u) << 7) | ((in & 4u) << 14) | ((in & 8u) << 21);
    std::memcpy(touch + k, &t_new, 4);
    const __m128i pack = _mm_load_si128(reinterpret_cast<const __m128i*>(kPack.shuffle[in]));
    const __m128i kv = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)), _mm_setr_epi32(0, 1, 2, 3));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(qk + m), _mm_shuffle_epi8(kv, pack));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(qi + m),
                     _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(pi + k)), pack));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(qj + m),
                     _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(pj + k)), pack));
    const auto found = static_cast<std::uint32_t>(__builtin_popcount(in));
    m += found;
    out.contacts += found;
  }
  for (; k < ke; ++k) {  // the last listed pairs, one by one
    if (m + 1 > kQueue) drain(false);
    const std::uint32_t i = pi[k], j = pj[k];
    const double* xi = x + 3 * static_cast<std::size_t>(i);
    const double* xj = x + 3 * static_cast<std::size_t>(j);
    const double d0 = xi[0] - xj[0], d1 = xi[1] - xj[1], d2 = xi[2] - xj[2];
    const double dist2 = (d0 * d0 + d1 * d1) + d2 * d2;
    const bool in = dist2 < geo[4 * static_cast<std::size_t>(k) + 3];  // (r_i + r_j)^2, as above
    if (touch[k] && !in) reset(k);
    touch[k] = in ? 1 : 0;
    if (in) {
      qk[m] = k;
      qi[m] = i;
      qj[m] = j;
      ++m;
      ++out.contacts;
    }
  }
  drain(true);
  return out;
}

/// The batch's wall contacts, four at a time (arm_j = 0: the wall takes no torque).
template <bool kEpsd2>
void walls(WallBatch& b, double dt, double lambda_r, double eta_r) {
  const unsigned count = b.count;
  if (count == 0) return;
  // Pad the last group of four with copies of the last contact (computed, never stored).
  double* const cols[] = {b.nx, b.ny, b.nz, b.delta, b.R, b.Ms, b.Ir, b.arm, b.vx, b.vy, b.vz, b.wx, b.wy, b.wz};
  for (unsigned q = count; q % 4 != 0; ++q) {
    const unsigned l = count - 1;
    for (double* a : cols) a[q] = a[l];
    b.pc[q] = b.pc[l];
    b.state[q] = b.state[l];
  }
  Scalars sc{bc(dt), bc(lambda_r), bc(2.0 * eta_r), {}};
  const auto ld = [](const double* p) { return D{_mm256_load_pd(p)}; };
  const auto st = [](double* p, D v) { _mm256_store_pd(p, v.v); };
  for (unsigned h = 0; h < count; h += 4) {
    LawIn in;
    in.n = V{ld(b.nx + h), ld(b.ny + h), ld(b.nz + h)};
    in.delta = ld(b.delta + h);
    in.R = ld(b.R + h);
    in.Ms = ld(b.Ms + h);
    in.Ir = ld(b.Ir + h);
    in.arm_i = ld(b.arm + h);
    in.arm_j = bc(0.0);
    in.v_rel = V{ld(b.vx + h), ld(b.vy + h), ld(b.vz + h)};
    in.w_rel = V{ld(b.wx + h), ld(b.wy + h), ld(b.wz + h)};
    const double* const* pc = b.pc + h;
    const auto field = [pc](int f) { return D{_mm256_set_pd(pc[3][f], pc[2][f], pc[1][f], pc[0][f])}; };
    in.c = {field(0), field(1), field(2), field(3), field(4)};
    in.st = load6(b.state + h);
    const LawOut r = law_core<kEpsd2>(sc, in);
    store6(b.state + h, r.st, count - h < 4 ? count - h : 4);
    st(b.fx + h, r.force.x);
    st(b.fy + h, r.force.y);
    st(b.fz + h, r.force.z);
    st(b.tx + h, r.torque_i.x);
    st(b.ty + h, r.torque_i.y);
    st(b.tz + h, r.torque_i.z);
    st(b.kn + h, r.k_n);
  }
}

}  // namespace

void wall_law_avx2(Law law, WallBatch& b, double dt, double lambda_r, double eta_r) {
  if (law == Law::Epsd2) {
    walls<true>(b, dt, lambda_r, eta_r);
  } else {
    walls<false>(b, dt, lambda_r, eta_r);
  }
}

KernelStats pair_rows_avx2(Law law, const PairRowsFlat& a, std::size_t r0, std::size_t r1, double* B) {
  return law == Law::Epsd2 ? rows<true>(a, r0, r1, B) : rows<false>(a, r0, r1, B);
}

}  // namespace fl::dem::simd

#else  // no AVX2 kernel in this build

namespace fl::dem::simd {
KernelStats pair_rows_avx2(Law, const PairRowsFlat&, std::size_t, std::size_t, double*) { return {}; }
void wall_law_avx2(Law, WallBatch&, double, double, double) {}
}  // namespace fl::dem::simd

#endif
