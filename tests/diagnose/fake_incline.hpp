// A stand-in for the incline's DEM in tests of the diagnosis loop: Ψ1, Ψ2, Ψ3 as straight lines
// in the particle-steel and particle-particle friction, a fixed scatter per seed, and no heap —
// the KPIs undefined, as in a DEM run whose bed slides off the plate — below a wall friction of
// kNoHeapBelow. Shared by the stand-in executable and the tests that hide an effect in it.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace fake_incline {

constexpr double kNoHeapBelow = 0.05;
constexpr const char* kNoHeap = "heap: full heap window: fewer than two bins between plateau and toe";

/// Ψ1, Ψ2, Ψ3 [deg] at wall friction `mu_w`, particle friction `mu_p`, seed `seed`.
inline std::map<std::string, double> kpis(double mu_w, double mu_p, std::uint64_t seed) {
  const double noise = seed % 2 == 1 ? 0.2 : -0.2;
  return {{"psi1", 14.0 + 20.0 * mu_w + 4.0 * mu_p + noise},
          {"psi2", 20.0 - 15.0 * mu_w + noise},
          {"psi3", 12.0 + 25.0 * mu_w - noise},
          {"psimax", 10.0 + 10.0 * mu_w}};
}

}  // namespace fake_incline
