// flowlayer DEM — the pair kernel with four contacts per instruction (AVX2), internal to
// System. It evaluates the same contact law as the scalar kernel in system.cpp (contact.hpp's
// hertz_mindlin with the options fixed at compile time) with the same IEEE operations in the
// same order, lane by lane: no FMA, no reciprocal approximations, both sides of each branch
// computed and the taken one selected. The forces are added in the list's order, so a run
// with it is bit-for-bit the run with the scalar kernel (tests/dem/test_simd_kernel.cpp).
//
// The interface is plain data (pointers to doubles), so the translation unit built with
// -mavx2 shares no inline function with the rest of the library: a CPU without AVX2 never
// executes an AVX2 instruction (System picks the kernel at run time, see simd_kernel_available).
#pragma once

#include <cstddef>
#include <cstdint>

namespace fl::dem::simd {

/// The rows of the half neighbour list, as flat arrays (non-periodic domains only).
struct PairRowsFlat {
  std::size_t n = 0;                   ///< particles
  const std::uint32_t* pi = nullptr;   ///< particle i of each listed pair (its row)
  const std::uint32_t* pj = nullptr;   ///< partner j of each listed pair
  const std::uint32_t* off = nullptr;  ///< row i's pairs are [off[i], off[i+1])
  double dt = 0.0;
  const double* x = nullptr;  ///< 3 per particle
  const double* v = nullptr;  ///< 3 per particle
  const double* w = nullptr;  ///< 3 per particle
  const double* rad = nullptr;
  const std::int32_t* mat = nullptr;
  const double* pc = nullptr;  ///< PairConstants (E*, G*, beta, mu_s, mu_r) [nm * nm]
  std::size_t nm = 0;
  const double* geo = nullptr;    ///< PairGeometry (R*, m*, I_r, (r_i + r_j)^2) per listed pair
  double* state = nullptr;        ///< ContactState (shear xyz, roll xyz) per listed pair
  std::uint8_t* touch = nullptr;  ///< per listed pair: 1 while its history may be non-zero
  double lambda_r = 0.0;          ///< ContactLaw::lambda_r
  double eta_r = 0.0;             ///< ContactLaw::eta_r
};

struct KernelStats {
  std::size_t contacts = 0;
  double q_max = 0.0;       ///< the largest k_n/m* of the rows (0 if no contact)
  std::uint32_t k_max = 0;  ///< the listed pair where it was seen
};

/// The two law configurations with a specialised kernel (see select_pair_kernel).
enum class Law {
  Paper,  ///< attractive normal, tangential damping, history keeps its magnitude, rolling C, Paper k_r
  Epsd2,  ///< the LIGGGHTS-parity law: as Paper, but the history is projected and k_r = k_t R^2, no rolling damping
};

/// True if this build has the AVX2 kernel and the CPU runs it.
bool simd_kernel_available();

/// Rows [r0, r1) into the force/torque buffer B (6 doubles per particle: f xyz, t xyz), which
/// they touch only in [r0, b_end) (zeroed first). Only call when simd_kernel_available().
KernelStats pair_rows_avx2(Law law, const PairRowsFlat& a, std::size_t r0, std::size_t r1, std::size_t b_end,
                           double* B);

}  // namespace fl::dem::simd
