// flowlayer DEM — materials and the per-pair interaction table.
//
// A material carries the bulk elastic properties (rho, G, nu; E = 2G(1+nu)). An interaction
// carries what belongs to a pair of materials: coefficient of restitution e, static (sliding)
// friction mu_s and rolling friction mu_r (paper Tables 3, 6, 8, 10), and the SJKR cohesion
// energy density k (dem/cohesion.hpp; 0 = none). Walls are materials too.
#pragma once

#include <string>
#include <vector>

namespace fl::dem {

struct Material {
  std::string name;
  double density = 0.0;        ///< rho [kg/m^3]
  double shear_modulus = 0.0;  ///< G [Pa]
  double poisson = 0.0;        ///< nu [-]
  [[nodiscard]] double youngs_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson); }
  /// Throws std::invalid_argument naming the material and the value if a property is impossible.
  void validate() const;
};

struct Interaction {
  double restitution = 0.5;              ///< e in (0, 1]
  double mu_s = 0.5;                     ///< static / sliding friction coefficient, >= 0
  double mu_r = 0.0;                     ///< rolling friction coefficient, >= 0
  double cohesion_energy_density = 0.0;  ///< SJKR k [J/m^3], F = k A while in contact; >= 0
  void validate(const std::string& pair_name) const;
};

/// Symmetric table of interactions between material indices.
class InteractionTable {
 public:
  explicit InteractionTable(std::size_t n_materials = 0) { resize(n_materials); }
  void resize(std::size_t n_materials);
  void set(std::size_t a, std::size_t b, const Interaction& i);
  [[nodiscard]] const Interaction& get(std::size_t a, std::size_t b) const { return table_[a * n_ + b]; }
  [[nodiscard]] std::size_t size() const { return n_; }
  /// True if some pair has cohesion (k > 0).
  [[nodiscard]] bool any_cohesion() const;

 private:
  std::size_t n_ = 0;
  std::vector<Interaction> table_;
};

}  // namespace fl::dem
