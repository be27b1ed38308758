// flowlayer DEM — small vector types. SI units everywhere inside dem/.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fl::dem {
using Vec3 = Eigen::Vector3d;
}  // namespace fl::dem
