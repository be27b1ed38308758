// flowlayer DEM — the pair kernels: rows of the neighbour list through the contact law, their
// forces and torques added into one thread's buffer, and the choice among them.
//
// The paper's law and the LIGGGHTS-parity law (both rolling model C, no cohesion) get kernels
// with their options fixed at compile time, in a non-periodic domain the AVX2 one where the CPU
// has it and SystemConfig::simd is on (dem/pair_kernel_simd.hpp, the same bits); any other option
// set (the other rolling models, cohesion k > 0) runs the generic scalar kernel.
#pragma once

#include "dem/contact.hpp"
#include "dem/neighbours.hpp"
#include "dem/pair_geometry.hpp"
#include "dem/stiffest.hpp"
#include "dem/thread_buffers.hpp"
#include "dem/vec.hpp"

#include <cstddef>
#include <cstdint>

namespace fl::dem::detail {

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
  const PairGeometry* geo;
  ContactState* state;
  std::uint8_t* touch;
};

struct KernelResult {
  std::size_t contacts = 0;
  Stiffest stiff;
};

/// Rows [r0, r1) added into buffer B, which they touch only in [r0, row reach) (zero there).
using PairKernel = KernelResult (*)(const PairRows&, const ContactLaw&, std::size_t, std::size_t, ForceTorque*);

/// The paper's law: attractive normal, tangential damping, rolling model C, the history's
/// magnitude kept, the paper's rolling stiffness.
[[nodiscard]] bool paper_law(const ContactLaw& l);
/// The LIGGGHTS-parity law: as the paper's, with the history projected and rolling stiffness epsd2.
[[nodiscard]] bool parity_law(const ContactLaw& l);
/// The wall contacts' law in AVX2 lanes (simd::wall_law_avx2): with either law, in any domain.
[[nodiscard]] bool use_vector_wall_law(const ContactLaw& l, bool simd);
/// The AVX2 pair kernel: with either law in a non-periodic domain.
[[nodiscard]] bool use_vector_kernel(const ContactLaw& l, bool periodic, bool simd);
/// The kernel for this law and domain (`simd`: SystemConfig::simd and no cohesion).
[[nodiscard]] PairKernel select_pair_kernel(const ContactLaw& l, bool periodic, bool simd);

}  // namespace fl::dem::detail
