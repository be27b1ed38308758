// flowlayer DEM — the pair kernel with four contacts per instruction (AVX2), internal to
// System. It evaluates the same contact law as the scalar kernel in pair_kernels.cpp (contact.hpp's
// hertz_mindlin with the options fixed at compile time) with the same IEEE operations in the
// same order, lane by lane: no FMA, no reciprocal approximations, both sides of each branch
// computed and the taken one selected. The forces are added in the list's order, so a run
// with it is bit-for-bit the run with the scalar kernel (tests/dem/test_simd_kernel.cpp).
// It has no cohesion: System runs the scalar kernels when any pair has k > 0 (dem/cohesion.hpp).
//
// The interface is plain data (pointers to doubles), so the translation unit built with
// -mavx2 shares no inline function with the rest of the library: a CPU without AVX2 never
// executes an AVX2 instruction (System picks the kernel at run time, see simd_kernel_available).
#pragma once

#include <cstddef>
#include <cstdint>

namespace fl::dem::simd {

/// Doubles per PairConstants record (the kernels read its first five; cohesion, the sixth, is
/// zero for every pair whenever System runs them).
inline constexpr std::size_t kPairConstantsStride = 6;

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
  const double* pc = nullptr;  ///< PairConstants (E*, G*, beta, mu_s, mu_r, cohesion) [nm * nm]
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

/// Rows [r0, r1) added into the force/torque buffer B (6 doubles per particle: f xyz, t xyz),
/// which they touch only at their particles i and partners j (the caller zeroes it). Only call
/// when simd_kernel_available().
KernelStats pair_rows_avx2(Law law, const PairRowsFlat& a, std::size_t r0, std::size_t r1, double* B);

/// Wall contacts for the AVX2 law, as a structure of arrays: the law's inputs, computed by the
/// caller as the scalar wall contact computes them (contact.hpp's ContactGeometry, v_rel,
/// omega_rel), and its outputs. Lanes from `count` on are padding (wall_law_avx2 fills them).
struct WallBatch {
  static constexpr unsigned kCapacity = 64;          ///< contacts per batch
  static constexpr unsigned kLanes = kCapacity + 4;  ///< room for the padded last group
  unsigned count = 0;
  alignas(32) double nx[kLanes], ny[kLanes], nz[kLanes];  ///< unit normal, wall to particle centre
  alignas(32) double delta[kLanes];                       ///< overlap
  alignas(32) double R[kLanes], Ms[kLanes], Ir[kLanes];   ///< R*, m*, I_r (the particle's, for a wall)
  alignas(32) double arm[kLanes];                         ///< lever arm r_i - delta/2
  alignas(32) double vx[kLanes], vy[kLanes], vz[kLanes];  ///< velocity of i relative to the wall at the contact
  alignas(32) double wx[kLanes], wy[kLanes], wz[kLanes];  ///< omega_i - Omega_wall
  const double* pc[kLanes];                               ///< PairConstants (E*, G*, beta, mu_s, mu_r, ...)
  double* state[kLanes];                                  ///< ContactState (shear xyz, roll xyz), updated
  // out: force and torque on the particle, tangent normal stiffness k_n
  alignas(32) double fx[kLanes], fy[kLanes], fz[kLanes];
  alignas(32) double tx[kLanes], ty[kLanes], tz[kLanes];
  alignas(32) double kn[kLanes];
};

/// The law (the pair kernel's, with arm_j = 0) for the batch's `count` wall contacts: the
/// histories stored, forces, torques and k_n written to the outputs, the same IEEE operations as
/// hertz_mindlin lane by lane. Only call when simd_kernel_available().
void wall_law_avx2(Law law, WallBatch& b, double dt, double lambda_r, double eta_r);

}  // namespace fl::dem::simd
