// flowlayer DEM — structure-of-arrays particle store. One array per named field, indexed by
// position (never by pointer); the field names match the HDF5 run-file dataset names.
#pragma once

#include "dem/vec.hpp"

#include <cstdint>
#include <vector>

namespace fl::dem {

struct Particles {
  std::vector<std::int64_t> id;
  std::vector<Vec3> position;          ///< [m]
  std::vector<Vec3> velocity;          ///< [m/s]
  std::vector<Vec3> angular_velocity;  ///< [rad/s]
  std::vector<double> radius;          ///< [m]
  std::vector<double> mass;            ///< [kg]
  std::vector<double> inertia;         ///< moment of inertia [kg m^2] (solid sphere: 2/5 m r^2)
  std::vector<std::int32_t> material;  ///< index into the system's material list
  // Accumulators, same indexing.
  std::vector<Vec3> force;
  std::vector<Vec3> torque;

  [[nodiscard]] std::size_t size() const { return id.size(); }
  /// Append a solid sphere of the given density.
  void add(std::int64_t pid, const Vec3& x, const Vec3& v, double r, double density, std::int32_t mat);
  /// Remove the particles whose flag is true, keeping the order of the rest.
  void remove_if(const std::vector<char>& remove);
  /// Reorder all fields: new index k takes old index order[k].
  void permute(const std::vector<std::size_t>& order);
  void reserve(std::size_t n);
};

}  // namespace fl::dem
